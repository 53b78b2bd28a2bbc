#include "scene.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <algorithm>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "perceptive/common/errors.hpp"
#include "perceptive/common/legs.hpp"

namespace perceptive::sim {

namespace {
constexpr int kLegs = 4;    // legs LF, RF, LH, RH
constexpr int kJoints = 12; // joints, order LF,RF,LH,RH x HAA,HFE,KFE
}  // namespace
namespace fs = std::filesystem;

namespace {

constexpr const char* kLegPrefix[4] = {"LF", "RF", "LH", "RH"};
constexpr const char* kJointNames[3] = {"HAA", "HFE", "KFE"};

// Terrain geom attributes: group 0, colliding with the robot's collision geoms (contype/conaffinity 1).
constexpr const char* kTerrainAttrs = R"(group="0" contype="1" conaffinity="1" condim="3")";

std::string fmt(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

// Directory removed (with its contents) when the guard goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "sim_anymal_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw ConfigError("sim_anymal: cannot create a temporary directory from " + pattern);
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw ConfigError("sim_anymal: cannot write " + path.string());
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open the scene file (expected an MJCF file)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

MjModelPtr compile(const fs::path& file, const std::string& what) {
  char error[1024] = "";
  MjModelPtr m(mj_loadXML(file.string().c_str(), nullptr, error, sizeof error));
  if (!m) throw ConfigError(what + ": MuJoCo failed to compile it: " + error);
  return m;
}

// Compiles an MJCF text held in memory (a terrain file without includes) through MuJoCo's VFS.
MjModelPtr compileText(const std::string& text, const std::string& what) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "terrain_alone.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(text.size())) != 0) {
    throw ConfigError(what + ": cannot hold the text in MuJoCo's virtual file system");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], text.data(), text.size());
  char error[1024] = "";
  MjModelPtr m(mj_loadXML(name, vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  if (!m) throw ConfigError(what + ": MuJoCo failed to compile it: " + error);
  return m;
}

// The robot file's text with `extra` appended to the qpos of its keyframe "standing" (the robot is
// included first, so its joints come first in the scene's qpos and the terrain's after them).
std::string robotWithKeyframeFor(const fs::path& robot_xml_path, const mjModel& terrain) {
  std::string text = readFile(robot_xml_path);
  const std::size_t key = text.find("<key name=\"standing\"");
  const std::size_t q = key == std::string::npos ? key : text.find("qpos=\"", key);
  const std::size_t end = q == std::string::npos ? q : text.find('"', q + 6);
  if (end == std::string::npos) {
    throw ModelError(robot_xml_path.string() + ": expected <key name=\"standing\" qpos=\"...\">, found none");
  }
  std::string extra;
  for (int i = 0; i < terrain.nq; ++i) extra += " " + fmt(terrain.qpos0[i]);
  text.insert(end, extra);
  return text;
}

// True if a <compiler ...> element of the text sets angle="degree".
bool setsDegrees(const std::string& text) {
  for (std::size_t pos = text.find("<compiler"); pos != std::string::npos;
       pos = text.find("<compiler", pos + 1)) {
    const std::size_t end = text.find('>', pos);
    const std::string element = text.substr(pos, end == std::string::npos ? end : end - pos);
    if (element.find("angle=\"degree\"") != std::string::npos ||
        element.find("angle='degree'") != std::string::npos) {
      return true;
    }
  }
  return false;
}

int requireId(const mjModel& m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) {
    throw ModelError("scene model: expected " + std::string(what) + " '" + name +
                     "' of models/anymal_c/anymal_c.xml, found none");
  }
  return id;
}

int sensorAdr(const mjModel& m, const std::string& name, mjtSensor type, int dim) {
  const int id = requireId(m, mjOBJ_SENSOR, name, "sensor");
  if (m.sensor_type[id] != type || m.sensor_dim[id] != dim) {
    throw ModelError("scene model: sensor '" + name + "': expected type " + std::to_string(type) +
                     " of dimension " + std::to_string(dim) + ", found type " +
                     std::to_string(m.sensor_type[id]) + " of dimension " +
                     std::to_string(m.sensor_dim[id]));
  }
  return m.sensor_adr[id];
}

// One TerrainBox as MJCF: a world geom, or a free body holding the geom if loose. A loose box has
// priority 1 so that its own friction holds against the ground (MuJoCo otherwise takes the larger of the
// two, the floor's 1.0); against a foot (also priority 1, friction 0.8) the larger one, 0.8.
void writeBox(std::ostringstream& x, const TerrainBox& b, const char* rgba) {
  // Orientation R = Rz(yaw)·Ry(pitch) as the quaternion qz ⊗ qy (w x y z).
  const double cz = std::cos(0.5 * b.yaw_rad), sz = std::sin(0.5 * b.yaw_rad);
  const double cp = std::cos(0.5 * b.pitch_rad), sp = std::sin(0.5 * b.pitch_rad);
  std::ostringstream quat;
  quat << fmt(cz * cp) << " " << fmt(-sz * sp) << " " << fmt(cz * sp) << " " << fmt(sz * cp);
  std::ostringstream pos, size;
  pos << fmt(b.p_W_center.x()) << " " << fmt(b.p_W_center.y()) << " " << fmt(b.p_W_center.z());
  size << fmt(b.half_size_m.x()) << " " << fmt(b.half_size_m.y()) << " " << fmt(b.half_size_m.z());
  const std::string friction = fmt(b.friction) + " 0.005 0.0001";
  if (!b.loose) {
    x << "    <geom name=\"" << b.name << "\" type=\"box\" size=\"" << size.str() << "\" pos=\"" << pos.str()
      << "\" quat=\"" << quat.str() << "\" friction=\"" << friction << "\" " << kTerrainAttrs << " rgba=\"" << rgba
      << "\"/>\n";
    return;
  }
  x << "    <body name=\"" << b.name << "_body\" pos=\"" << pos.str() << "\" quat=\"" << quat.str() << "\">\n"
    << "      <freejoint name=\"" << b.name << "_free\"/>\n"
    << "      <geom name=\"" << b.name << "\" type=\"box\" size=\"" << size.str() << "\" mass=\"" << fmt(b.mass_kg)
    << "\" friction=\"" << friction << "\" priority=\"1\" " << kTerrainAttrs << " rgba=\"" << rgba << "\"/>\n"
    << "    </body>\n";
}

}  // namespace

SceneIndex SceneIndex::build(const mjModel& m) {
  SceneIndex ix;
  ix.base_body = requireId(m, mjOBJ_BODY, "base", "body");
  const int free_joint = requireId(m, mjOBJ_JOINT, "base_free", "joint");
  if (m.jnt_type[free_joint] != mjJNT_FREE || m.jnt_bodyid[free_joint] != ix.base_body) {
    throw ModelError("scene model: joint 'base_free': expected the free joint of body 'base'");
  }
  ix.base_qpos = m.jnt_qposadr[free_joint];
  ix.base_dof = m.jnt_dofadr[free_joint];
  const int key = requireId(m, mjOBJ_KEY, "standing", "keyframe");
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int j = 0; j < 3; ++j) {
      const int k = 3 * leg + j;
      const std::string name = std::string(kLegPrefix[leg]) + "_" + kJointNames[j];
      const int jid = requireId(m, mjOBJ_JOINT, name, "joint");
      if (m.jnt_type[jid] != mjJNT_HINGE) {
        throw ModelError("scene model: joint '" + name + "': expected a hinge joint");
      }
      ix.joint_qpos[k] = m.jnt_qposadr[jid];
      ix.joint_dof[k] = m.jnt_dofadr[jid];
      ix.actuator[k] = requireId(m, mjOBJ_ACTUATOR, name, "actuator");
      if (m.actuator_trntype[ix.actuator[k]] != mjTRN_JOINT || m.actuator_trnid[2 * ix.actuator[k]] != jid) {
        throw ModelError("scene model: actuator '" + name + "': expected a motor on joint '" + name + "'");
      }
      ix.standing_q[k] = m.key_qpos[key * m.nq + ix.joint_qpos[k]];
    }
    ix.foot_geom[leg] = requireId(m, mjOBJ_GEOM, std::string(kLegPrefix[leg]) + "_foot", "geom");
  }
  ix.camera_site = requireId(m, mjOBJ_SITE, "depth_camera", "site");
  ix.gyro_adr = sensorAdr(m, "imu_gyro", mjSENS_GYRO, 3);
  ix.accelerometer_adr = sensorAdr(m, "imu_accelerometer", mjSENS_ACCELEROMETER, 3);
  ix.imu_quat_adr = sensorAdr(m, "imu_orientation", mjSENS_FRAMEQUAT, 4);

  ix.is_robot_geom.assign(static_cast<std::size_t>(m.ngeom), 0);
  for (int g = 0; g < m.ngeom; ++g) {
    const int body = m.geom_bodyid[g];
    const bool robot = m.body_rootid[body] == ix.base_body;
    ix.is_robot_geom[static_cast<std::size_t>(g)] = robot ? 1 : 0;
    if (!robot) {
      if (m.geom_contype[g] != 0 || m.geom_conaffinity[g] != 0) ix.terrain_collision_geoms.push_back(g);
      // Invisible geoms (alpha 0 of the geom, or of its material) are not seen, as in mj_ray.
      const int mat = m.geom_matid[g];
      const float alpha = mat >= 0 ? m.mat_rgba[4 * mat + 3] : m.geom_rgba[4 * g + 3];
      if (alpha > 0.0f) ix.camera_geoms.push_back(g);
    }
  }
  for (int leg = 0; leg < kLegs; ++leg) ix.camera_geoms.push_back(ix.foot_geom[leg]);
  return ix;
}

std::vector<StairLevel> stairLevels(const StairsSceneParams& p) {
  std::vector<StairLevel> out;
  const bool up = p.direction == StairsSceneParams::Direction::kUp;
  const double end = p.start_x_m + p.length();
  const double x_first = p.start_x_m + (up ? p.bottom_length_m : p.top_length_m);
  const auto riser = [&](std::int64_t k) { return x_first + static_cast<double>(k) * p.tread_m; };  // 0-based
  if (up) {
    // Level k (1-based) from riser k − 1 to riser k (the last one to the end of the top floor).
    for (std::int64_t k = 1; k <= p.steps; ++k) {
      out.push_back({"stair_" + std::to_string(k), riser(k - 1), k == p.steps ? end : riser(k),
                     static_cast<double>(k) * p.rise_m});
    }
  } else {
    // The top floor, then after riser k (1-based, k < steps) the level (steps − k) · rise.
    out.push_back({"stair_top", p.start_x_m, riser(0), p.totalRise()});
    for (std::int64_t k = 1; k < p.steps; ++k) {
      out.push_back({"stair_" + std::to_string(p.steps - k), riser(k - 1), riser(k),
                     static_cast<double>(p.steps - k) * p.rise_m});
    }
  }
  return out;
}

std::string generateTerrainXml(const SceneConfig& scene) {
  std::ostringstream x;
  x << "<mujoco model=\"generated_terrain\">\n"
    << "  <asset>\n"
    << "    <texture name=\"sim_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.45 0.5 0.55\" "
       "rgb2=\"0.35 0.4 0.45\" width=\"512\" height=\"512\"/>\n"
    << "    <material name=\"sim_grid\" texture=\"sim_grid\" texrepeat=\"1 1\" texuniform=\"true\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light name=\"sim_sun\" pos=\"0 0 4\" dir=\"0 0 -1\" directional=\"true\" diffuse=\"0.8 0.8 0.8\"/>\n"
    << "    <geom name=\"sim_floor\" type=\"plane\" size=\"0 0 0.05\" material=\"sim_grid\" " << kTerrainAttrs
    << "/>\n";
  switch (scene.kind) {
    case SceneConfig::Kind::kFlat:
      break;
    case SceneConfig::Kind::kSlope: {
      const SlopeSceneParams& s = scene.slope;
      const double a = s.angle_rad;
      const double rise = s.ramp_length_m * std::tan(a);
      const double half_thickness = 0.05;
      const double half_length = 0.5 * s.ramp_length_m / std::cos(a);
      const double half_width = 0.5 * s.width_m;
      // A ramp is a box whose top face is exactly the inclined surface: centre = midpoint of the top
      // face minus half_thickness along the face normal. Up-ramp normal (-sin a, 0, cos a).
      const double x_up = s.start_x_m + 0.5 * s.ramp_length_m;
      x << "    <geom name=\"ramp_up\" type=\"box\" size=\"" << fmt(half_length) << " " << fmt(half_width)
        << " " << fmt(half_thickness) << "\" pos=\"" << fmt(x_up + half_thickness * std::sin(a)) << " 0 "
        << fmt(0.5 * rise - half_thickness * std::cos(a)) << "\" euler=\"0 " << fmt(-a) << " 0\" "
        << kTerrainAttrs << " rgba=\"0.6 0.6 0.55 1\"/>\n";
      const double x_plateau0 = s.start_x_m + s.ramp_length_m;
      if (s.plateau_length_m > 0.0) {
        x << "    <geom name=\"plateau\" type=\"box\" size=\"" << fmt(0.5 * s.plateau_length_m) << " "
          << fmt(half_width) << " " << fmt(0.5 * rise) << "\" pos=\""
          << fmt(x_plateau0 + 0.5 * s.plateau_length_m) << " 0 " << fmt(0.5 * rise) << "\" " << kTerrainAttrs
          << " rgba=\"0.6 0.6 0.55 1\"/>\n";
      }
      // Down-ramp normal (sin a, 0, cos a).
      const double x_down = x_plateau0 + s.plateau_length_m + 0.5 * s.ramp_length_m;
      x << "    <geom name=\"ramp_down\" type=\"box\" size=\"" << fmt(half_length) << " " << fmt(half_width)
        << " " << fmt(half_thickness) << "\" pos=\"" << fmt(x_down - half_thickness * std::sin(a)) << " 0 "
        << fmt(0.5 * rise - half_thickness * std::cos(a)) << "\" euler=\"0 " << fmt(a) << " 0\" "
        << kTerrainAttrs << " rgba=\"0.6 0.6 0.55 1\"/>\n";
      break;
    }
    case SceneConfig::Kind::kBlocks: {
      const BlocksSceneParams& b = scene.blocks;
      std::mt19937 rng(b.seed);
      std::uniform_real_distribution<double> ux(b.x_min_m, b.x_max_m);
      std::uniform_real_distribution<double> uy(b.y_min_m, b.y_max_m);
      std::uniform_real_distribution<double> uh(b.min_height_m, b.max_height_m);
      for (std::int64_t i = 0; i < b.count; ++i) {
        const double cx = ux(rng);
        const double cy = uy(rng);
        const double h = b.max_height_m > b.min_height_m ? uh(rng) : b.min_height_m;
        x << "    <geom name=\"block_" << i << "\" type=\"box\" size=\"" << fmt(0.5 * b.size_m) << " "
          << fmt(0.5 * b.size_m) << " " << fmt(0.5 * h) << "\" pos=\"" << fmt(cx) << " " << fmt(cy) << " "
          << fmt(0.5 * h) << "\" " << kTerrainAttrs << " rgba=\"0.55 0.5 0.45 1\"/>\n";
      }
      break;
    }
    case SceneConfig::Kind::kStairs: {
      for (const StairLevel& l : stairLevels(scene.stairs)) {
        x << "    <geom name=\"" << l.name << "\" type=\"box\" size=\"" << fmt(0.5 * (l.x1_m - l.x0_m)) << " "
          << fmt(0.5 * scene.stairs.width_m) << " " << fmt(0.5 * l.height_m) << "\" pos=\""
          << fmt(0.5 * (l.x0_m + l.x1_m)) << " 0 " << fmt(0.5 * l.height_m) << "\" " << kTerrainAttrs
          << " rgba=\"0.6 0.58 0.52 1\"/>\n";
      }
      break;
    }
    case SceneConfig::Kind::kBeams:
      for (const TerrainBox& b : beamBoxes(scene.beams)) writeBox(x, b, "0.6 0.58 0.52 1");
      break;
    case SceneConfig::Kind::kParkour:
      for (const TerrainBox& b : parkourBoxes(scene.parkour)) {
        writeBox(x, b, b.loose ? "0.7 0.35 0.25 1" : "0.6 0.6 0.55 1");
      }
      break;
    case SceneConfig::Kind::kBoxes:
      for (const TerrainBox& b : scene.boxes) writeBox(x, b, b.loose ? "0.7 0.35 0.25 1" : "0.55 0.5 0.45 1");
      break;
    case SceneConfig::Kind::kRandomStairs:
    case SceneConfig::Kind::kRandomSteps:
    case SceneConfig::Kind::kRandomBlocks:
    case SceneConfig::Kind::kRandomGaps:
      throw ConfigError("generateTerrainXml: a random scene family has no terrain until drawn (expected "
                        "the scene of drawScenario(scenario, seed))");
    case SceneConfig::Kind::kMjcf:
      throw ConfigError(
          "generateTerrainXml: scene kind 'mjcf' has no generator (expected flat, slope, blocks or stairs)");
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

std::string describeScene(const SceneConfig& scene) {
  std::ostringstream o;
  o << std::setprecision(4);
  const auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
  const auto dir = [](StairsSceneParams::Direction d) { return d == StairsSceneParams::Direction::kUp ? "up" : "down"; };
  switch (scene.kind) {
    case SceneConfig::Kind::kMjcf: o << "file " << scene.mjcf; break;
    case SceneConfig::Kind::kFlat: o << "flat"; break;
    case SceneConfig::Kind::kSlope: o << "slope " << r4(scene.slope.angle_rad * 180.0 / M_PI) << " deg"; break;
    case SceneConfig::Kind::kBlocks:
      o << "blocks: " << scene.blocks.count << ", tops " << r4(scene.blocks.min_height_m) << ".."
        << r4(scene.blocks.max_height_m);
      break;
    case SceneConfig::Kind::kStairs: {
      const StairsSceneParams& p = scene.stairs;
      o << "stairs " << dir(p.direction) << ": " << p.steps << (p.steps == 1 ? " step" : " steps") << ", rise "
        << r4(p.rise_m);
      if (p.steps > 1) o << ", tread " << r4(p.tread_m);
      break;
    }
    case SceneConfig::Kind::kBeams: {
      const BeamsSceneParams& p = scene.beams;
      o << "beams " << dir(p.direction) << ": " << p.count << ", depth " << r4(p.depth_m) << ", pitch " << r4(p.pitch_m)
        << ", tops " << r4(p.first_height_m) << ".." << r4(p.topHeight());
      break;
    }
    case SceneConfig::Kind::kParkour: {
      const ParkourSceneParams& p = scene.parkour;
      o << "parkour: " << p.brick_rows * p.brick_columns << " loose bricks, platform " << r4(p.platform_height_m)
        << ", ramp " << r4(p.slope_length_m);
      break;
    }
    case SceneConfig::Kind::kBoxes: {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo, x0 = lo, x1 = -lo;
      int stones = 0;
      for (const TerrainBox& b : scene.boxes) {
        lo = std::min(lo, b.topHeight());
        hi = std::max(hi, b.topHeight());
        x0 = std::min(x0, b.p_W_center.x() - b.half_size_m.x());
        x1 = std::max(x1, b.p_W_center.x() + b.half_size_m.x());
        stones += b.name.find("_stone_") != std::string::npos ? 1 : 0;
      }
      o << "boxes: " << scene.boxes.size();
      if (stones > 0) o << " (" << stones << " stepping stones)";
      if (!scene.boxes.empty()) o << ", tops " << r4(lo) << ".." << r4(hi) << ", x " << r4(x0) << ".." << r4(x1);
      break;
    }
    case SceneConfig::Kind::kRandomStairs:
    case SceneConfig::Kind::kRandomSteps:
    case SceneConfig::Kind::kRandomBlocks:
    case SceneConfig::Kind::kRandomGaps:
      o << "random family (not drawn)";
      break;
  }
  return o.str();
}

void writeTerrainFile(const SceneConfig& scene, const std::string& path) {
  writeFile(path, generateTerrainXml(scene));
}

namespace {

// The robot text with the payload body inserted into the base (after its free joint).
void addPayload(const fs::path& robot_xml_path, const Payload& payload, std::string& robot_xml) {
  if (!(payload.mass_kg > 0.0)) return;
  if (!std::isfinite(payload.mass_kg) || !payload.p_B.allFinite()) {
    throw ConfigError("payload: expected a finite mass > 0 and a finite position, got " + fmt(payload.mass_kg) + " kg");
  }
  if (robot_xml.empty()) robot_xml = readFile(robot_xml_path);
  const std::string anchor = "<freejoint name=\"base_free\"/>";
  const std::size_t at = robot_xml.find(anchor);
  if (at == std::string::npos) {
    throw ModelError(robot_xml_path.string() + ": expected " + anchor + " in the base body (payload), found none");
  }
  const double i = payload.mass_kg * 0.2 * 0.2 / 6.0;  // uniform cube of side 0.2 m
  std::ostringstream body;
  body << "\n      <body name=\"payload\" pos=\"" << fmt(payload.p_B.x()) << " " << fmt(payload.p_B.y()) << " "
       << fmt(payload.p_B.z()) << "\">\n        <inertial pos=\"0 0 0\" mass=\"" << fmt(payload.mass_kg)
       << "\" diaginertia=\"" << fmt(i) << " " << fmt(i) << " " << fmt(i) << "\"/>\n      </body>";
  robot_xml.insert(at + anchor.size(), body.str());
}

}  // namespace

ComposedScene composeScene(const SceneConfig& scene, const std::string& repo_dir,
                           const std::string& robot_xml_path, const std::string& main_dir, const Payload& payload) {
  ComposedScene out;
  // MuJoCo 2.2 prefixes every include / asset path with the main file's directory, absolute or not.
  const auto relative = [&](const fs::path& p) { return fs::relative(p, main_dir).generic_string(); };
  std::ostringstream main;
  main << "<mujoco model=\"sim_anymal_scene\">\n";
  if (scene.kind == SceneConfig::Kind::kMjcf) {
    fs::path file(scene.mjcf);
    if (file.is_relative()) file = fs::path(repo_dir) / file;
    file = fs::absolute(file).lexically_normal();
    const std::string text = readFile(file);
    if (setsDegrees(text)) {
      throw ConfigError(file.string() + ": element 'compiler': expected angle=\"radian\" (the robot model "
                        "models/anymal_c/anymal_c.xml needs radians for the whole scene), got angle=\"degree\"");
    }
    const MjModelPtr alone = compile(file, file.string());
    bool has_plane = false;
    for (int g = 0; g < alone->ngeom; ++g) has_plane = has_plane || alone->geom_type[g] == mjGEOM_PLANE;
    out.terrain_file = file.string();
    out.floor_added = !has_plane;
    if (alone->nq > 0) out.robot_xml = robotWithKeyframeFor(robot_xml_path, *alone);
    addPayload(robot_xml_path, payload, out.robot_xml);
    const std::string dir = relative(file.parent_path());
    main << "  <compiler meshdir=\"" << dir << "\" texturedir=\"" << dir << "\"/>\n";
    main << "  <include file=\"" << (out.robot_xml.empty() ? relative(robot_xml_path) : "robot.xml") << "\"/>\n";
    main << "  <include file=\"" << relative(file) << "\"/>\n";
    if (out.floor_added) {
      main << "  <worldbody>\n"
           << "    <geom name=\"sim_floor\" type=\"plane\" size=\"0 0 0.05\" rgba=\"0.4 0.45 0.5 1\" "
           << kTerrainAttrs << "/>\n"
           << "  </worldbody>\n";
    }
  } else {
    out.terrain_xml = generateTerrainXml(scene);
    if (out.terrain_xml.find("<freejoint") != std::string::npos) {
      out.robot_xml = robotWithKeyframeFor(robot_xml_path, *compileText(out.terrain_xml, "generated terrain"));
    }
    addPayload(robot_xml_path, payload, out.robot_xml);
    main << "  <include file=\"" << (out.robot_xml.empty() ? relative(robot_xml_path) : "robot.xml") << "\"/>\n";
    main << "  <include file=\"terrain.xml\"/>\n";  // written next to the main file
  }
  main << "</mujoco>\n";
  out.main_xml = main.str();
  return out;
}

SimScene loadScene(const SceneConfig& scene, const std::string& repo_dir, const Payload& payload) {
  const fs::path robot = fs::absolute(fs::path(repo_dir) / "models/anymal_c/anymal_c.xml").lexically_normal();
  if (!fs::exists(robot)) {
    throw ConfigError(robot.string() + ": robot model not found (expected models/anymal_c/anymal_c.xml below "
                      "the repository root '" + repo_dir + "')");
  }
  TempDir tmp;
  const ComposedScene composed = composeScene(scene, repo_dir, robot.string(), tmp.path().string(), payload);
  if (!composed.terrain_xml.empty()) writeFile(tmp.path() / "terrain.xml", composed.terrain_xml);
  if (!composed.robot_xml.empty()) writeFile(tmp.path() / "robot.xml", composed.robot_xml);
  const fs::path main_file = tmp.path() / "scene.xml";
  writeFile(main_file, composed.main_xml);

  SimScene out;
  out.description = composed.terrain_file.empty() ? "generated terrain" : composed.terrain_file;
  out.model = compile(main_file, "composed scene (" + out.description + ")");
  out.index = SceneIndex::build(*out.model);
  out.floor_added = composed.floor_added;
  return out;
}

void setStartPose(const mjModel& m, const SceneIndex& index, const StartPose& start, mjData& d) {
  mj_resetData(&m, &d);
  double* q = d.qpos + index.base_qpos;
  q[0] = start.p_WB.x();
  q[1] = start.p_WB.y();
  q[2] = start.p_WB.z();
  q[3] = std::cos(0.5 * start.yaw);
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(0.5 * start.yaw);
  for (int k = 0; k < kJoints; ++k) d.qpos[index.joint_qpos[k]] = index.standing_q[k];
  mj_forward(&m, &d);
}

double castRay(const mjModel& m, const mjData& d, const std::vector<int>& geoms, const double p[3],
               const double vec[3], int* hit_geom) {
  double best = -1.0;
  int best_geom = -1;
  for (const int g : geoms) {
    double t;
    switch (m.geom_type[g]) {
      case mjGEOM_HFIELD:
        t = mj_rayHfield(&m, &d, g, p, vec);
        break;
      case mjGEOM_MESH:
        t = mj_rayMesh(&m, &d, g, p, vec);
        break;
      default:
        t = mju_rayGeom(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g, m.geom_size + 3 * g, p, vec,
                        m.geom_type[g]);
        break;
    }
    if (t >= 0.0 && (best < 0.0 || t < best)) {
      best = t;
      best_geom = g;
    }
  }
  if (hit_geom != nullptr) *hit_geom = best_geom;
  return best;
}

double baseHeightAboveTerrain(const mjModel& m, const SceneIndex& index, const mjData& d) {
  const double* p = d.xpos + 3 * index.base_body;
  const double down[3] = {0.0, 0.0, -1.0};
  const double t = castRay(m, d, index.terrain_collision_geoms, p, down);
  return t < 0.0 ? std::numeric_limits<double>::infinity() : t;
}

}  // namespace perceptive::sim
