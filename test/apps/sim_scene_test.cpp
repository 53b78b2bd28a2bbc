// Tests of the scene composition of sim_anymal (apps/sim_anymal/scene.hpp): every scenario of
// config/scenarios.yaml builds and compiles; the generated terrain has the configured shape (vertical
// rays through the terrain against the closed-form profile); a user terrain file without a floor gets
// one, with a floor gets none; terrain collides with the robot; the robot starts at the start pose;
// configuration errors name the file and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "perceptive/common/errors.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "scene.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
namespace fs = std::filesystem;
using Eigen::Vector3d;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;

class TerrainFile {
 public:
  explicit TerrainFile(const std::string& text) {
    dir_ = fs::temp_directory_path() / ("sim_scene_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(dir_);
    path_ = dir_ / "terrain.xml";
    std::ofstream(path_) << text;
  }
  ~TerrainFile() { fs::remove_all(dir_); }
  std::string path() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  fs::path dir_, path_;
};

ScenarioConfig scenario(const std::string& name) {
  for (const ScenarioConfig& s : loadScenarios(kRepo + "/config/scenarios.yaml")) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no scenario " << name;
  return {};
}

int countPlanes(const mjModel& m) {
  int n = 0;
  for (int g = 0; g < m.ngeom; ++g) n += m.geom_type[g] == mjGEOM_PLANE ? 1 : 0;
  return n;
}

// Terrain height at (x, y): vertical ray from 2 m height through the terrain collision geoms.
double terrainHeight(const SimScene& s, const mjData& d, double x, double y) {
  const double p[3] = {x, y, 2.0};
  const double down[3] = {0.0, 0.0, -1.0};
  const double t = castRay(*s.model, d, s.index.terrain_collision_geoms, p, down);
  return t < 0.0 ? std::nan("") : 2.0 - t;
}

bool collides(const mjModel& m, int g1, int g2) {
  return (m.geom_contype[g1] & m.geom_conaffinity[g2]) != 0 || (m.geom_contype[g2] & m.geom_conaffinity[g1]) != 0;
}

void expectTerrainCollidesWithRobot(const SimScene& s) {
  ASSERT_FALSE(s.index.terrain_collision_geoms.empty());
  const int base_main = mj_name2id(s.model.get(), mjOBJ_GEOM, "base_main");
  for (int g : s.index.terrain_collision_geoms) {
    for (int foot : s.index.foot_geom) EXPECT_TRUE(collides(*s.model, g, foot)) << g;
    EXPECT_TRUE(collides(*s.model, g, base_main)) << g;
  }
}

TEST(SimScene, FlatScenarioHasOnlyTheFloor) {
  const ScenarioConfig sc = scenario("flat");
  const SimScene s = loadScene(sc.scene, kRepo);
  EXPECT_EQ(countPlanes(*s.model), 1);
  ASSERT_EQ(s.index.terrain_collision_geoms.size(), 1u);
  EXPECT_STREQ(mj_id2name(s.model.get(), mjOBJ_GEOM, s.index.terrain_collision_geoms[0]), "sim_floor");
  EXPECT_EQ(s.index.camera_geoms.size(), 1u + 4u);  // floor + four foot spheres
  expectTerrainCollidesWithRobot(s);
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  EXPECT_NEAR(terrainHeight(s, *d, 3.0, -1.0), 0.0, 1e-12);
}

TEST(SimScene, SlopeScenarioFollowsRampPlateauRampProfile) {
  const ScenarioConfig sc = scenario("slope");
  ASSERT_EQ(sc.scene.kind, SceneConfig::Kind::kSlope);
  const SimScene s = loadScene(sc.scene, kRepo);
  expectTerrainCollidesWithRobot(s);
  EXPECT_EQ(s.index.terrain_collision_geoms.size(), 4u);  // floor, ramp_up, plateau, ramp_down
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  const SlopeSceneParams& p = sc.scene.slope;
  const double x0 = p.start_x_m, L = p.ramp_length_m, P = p.plateau_length_m;
  const double rise = L * std::tan(p.angle_rad);
  EXPECT_NEAR(rise, 1.5 * std::tan(10.0 * M_PI / 180.0), 1e-12);  // 0.2645 m, the file's comment
  const auto profile = [&](double x) {
    if (x <= x0) return 0.0;
    if (x <= x0 + L) return (x - x0) * std::tan(p.angle_rad);
    if (x <= x0 + L + P) return rise;
    if (x <= x0 + 2 * L + P) return rise - (x - x0 - L - P) * std::tan(p.angle_rad);
    return 0.0;
  };
  for (int i = 0; i <= 140; ++i) {
    const double x = -0.5 + 0.05 * i + 0.0123;  // off the joints of the pieces
    for (const double y : {-1.4, 0.0, 1.4}) {
      EXPECT_NEAR(terrainHeight(s, *d, x, y), profile(x), 1e-9) << "x " << x << " y " << y;
    }
  }
  // Beyond the width the ground is flat.
  EXPECT_NEAR(terrainHeight(s, *d, x0 + L + 0.5 * P, 1.6), 0.0, 1e-12);
}

TEST(SimScene, BlocksScenarioPlacesConfiguredBlocks) {
  const ScenarioConfig sc = scenario("blocks");
  const BlocksSceneParams& b = sc.scene.blocks;
  const SimScene s = loadScene(sc.scene, kRepo);
  expectTerrainCollidesWithRobot(s);
  EXPECT_EQ(static_cast<long>(s.index.terrain_collision_geoms.size()), 1 + b.count);
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  double h_min = 1.0, h_max = 0.0;
  for (long i = 0; i < b.count; ++i) {
    const int g = mj_name2id(s.model.get(), mjOBJ_GEOM, ("block_" + std::to_string(i)).c_str());
    ASSERT_GE(g, 0) << i;
    const double* c = d->geom_xpos + 3 * g;
    const double* size = s.model->geom_size + 3 * g;
    EXPECT_GE(c[0], b.x_min_m);
    EXPECT_LE(c[0], b.x_max_m);
    EXPECT_GE(c[1], b.y_min_m);
    EXPECT_LE(c[1], b.y_max_m);
    EXPECT_NEAR(size[0], 0.5 * b.size_m, 1e-15);
    EXPECT_NEAR(size[1], 0.5 * b.size_m, 1e-15);
    const double h = 2.0 * size[2];
    EXPECT_NEAR(c[2], 0.5 * h, 1e-15);  // base on the ground
    EXPECT_GE(h, b.min_height_m);
    EXPECT_LE(h, b.max_height_m);
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
    // The terrain at the block centre is at least the block's top (another block may overlap it).
    EXPECT_GE(terrainHeight(s, *d, c[0], c[1]), h - 1e-12);
  }
  EXPECT_LE(h_max, 0.05);
  EXPECT_GT(h_max - h_min, 0.02);  // heights really vary over [0.01, 0.05]
  // Same seed, same scene.
  EXPECT_EQ(generateTerrainXml(sc.scene), generateTerrainXml(sc.scene));
  SceneConfig other = sc.scene;
  other.blocks.seed += 1;
  EXPECT_NE(generateTerrainXml(sc.scene), generateTerrainXml(other));
}

// Stairs: the terrain under vertical rays is the flight's closed-form surface (StairsSceneParams::
// surfaceHeight), checked at hand-computed points too; one box per raised level.
void expectStairsProfile(const SimScene& s, const StairsSceneParams& p) {
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  int checked = 0;
  for (int i = 0; i <= 200; ++i) {
    const double x = p.start_x_m - 0.5 + 0.025 * i + 0.0037;  // off the risers
    for (const double y : {-0.49 * p.width_m, 0.0, 0.49 * p.width_m}) {
      EXPECT_NEAR(terrainHeight(s, *d, x, y), p.surfaceHeight(x), 1e-9) << "x " << x << " y " << y;
      ++checked;
    }
    // Beyond the width the ground is flat.
    EXPECT_NEAR(terrainHeight(s, *d, x, 0.5 * p.width_m + 0.01), 0.0, 1e-12) << x;
  }
  EXPECT_EQ(checked, 603);
}

TEST(SimScene, StepUpScenarioIsOneRiserOfSeventeenCentimetres) {
  const ScenarioConfig sc = scenario("step_up");
  ASSERT_EQ(sc.scene.kind, SceneConfig::Kind::kStairs);
  const StairsSceneParams& p = sc.scene.stairs;
  EXPECT_EQ(p.steps, 1);
  EXPECT_EQ(p.rise_m, 0.17);
  const SimScene s = loadScene(sc.scene, kRepo);
  expectTerrainCollidesWithRobot(s);
  EXPECT_EQ(s.index.terrain_collision_geoms.size(), 2u);  // floor, stair_1
  EXPECT_GE(mj_name2id(s.model.get(), mjOBJ_GEOM, "stair_1"), 0);
  expectStairsProfile(s, p);
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  EXPECT_NEAR(terrainHeight(s, *d, 0.999, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(terrainHeight(s, *d, 1.001, 0.0), 0.17, 1e-12);
  EXPECT_NEAR(terrainHeight(s, *d, 2.999, 0.0), 0.17, 1e-12);
  EXPECT_NEAR(terrainHeight(s, *d, 3.001, 0.0), 0.0, 1e-12);
}

TEST(SimScene, StaircaseScenarioRisesFourStepsToItsTopFloor) {
  const ScenarioConfig sc = scenario("staircase");
  const StairsSceneParams& p = sc.scene.stairs;
  const SimScene s = loadScene(sc.scene, kRepo);
  expectTerrainCollidesWithRobot(s);
  EXPECT_EQ(s.index.terrain_collision_geoms.size(), 5u);  // floor, stair_1..stair_4
  expectStairsProfile(s, p);
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  // Risers at x = 1.00, 1.29, 1.58, 1.87; top floor to 3.37 m at 0.68 m.
  const double expected[][2] = {{0.99, 0.0}, {1.01, 0.17}, {1.28, 0.17}, {1.30, 0.34}, {1.57, 0.34},
                                {1.59, 0.51}, {1.86, 0.51}, {1.88, 0.68}, {3.36, 0.68}, {3.38, 0.0}};
  for (const auto& e : expected) EXPECT_NEAR(terrainHeight(s, *d, e[0], 0.3), e[1], 1e-12) << e[0];
}

TEST(SimScene, StairsDownStartOnTheTopFloorAndEndOnTheGround) {
  SceneConfig c;
  c.kind = SceneConfig::Kind::kStairs;
  StairsSceneParams& p = c.stairs;
  p.rise_m = 0.15;
  p.tread_m = 0.3;
  p.steps = 3;
  p.direction = StairsSceneParams::Direction::kDown;
  p.start_x_m = -0.5;
  p.top_length_m = 1.0;
  p.bottom_length_m = 0.4;
  p.width_m = 2.0;
  EXPECT_NEAR(p.length(), 1.0 + 2 * 0.3 + 0.4, 1e-15);
  const SimScene s = loadScene(c, kRepo);
  expectStairsProfile(s, p);
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  // Top floor 0.45 m over [-0.5, 0.5), risers down at 0.5, 0.8, 1.1.
  const double expected[][2] = {{-0.51, 0.0}, {-0.49, 0.45}, {0.49, 0.45}, {0.51, 0.30},
                                {0.79, 0.30}, {0.81, 0.15}, {1.09, 0.15}, {1.11, 0.0}};
  for (const auto& e : expected) EXPECT_NEAR(terrainHeight(s, *d, e[0], -0.2), e[1], 1e-12) << e[0];
  const std::vector<StairLevel> levels = stairLevels(p);
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_EQ(levels[0].name, "stair_top");
  EXPECT_EQ(levels[2].name, "stair_1");
}

TEST(SimScene, UserFileWithoutFloorGetsOneWithFloorDoesNot) {
  TerrainFile no_floor(R"(<mujoco><worldbody>
  <geom name="step" type="box" size="0.5 1 0.1" pos="2 0 0.1"/>
  <body name="rock" pos="1 1 0"><geom name="rock" type="sphere" size="0.2"/></body>
</worldbody></mujoco>)");
  SceneConfig c;
  c.kind = SceneConfig::Kind::kMjcf;
  c.mjcf = no_floor.path();
  const SimScene a = loadScene(c, kRepo);
  EXPECT_TRUE(a.floor_added);
  EXPECT_EQ(countPlanes(*a.model), 1);
  EXPECT_GE(mj_name2id(a.model.get(), mjOBJ_GEOM, "sim_floor"), 0);
  EXPECT_GE(mj_name2id(a.model.get(), mjOBJ_GEOM, "step"), 0);
  EXPECT_GE(mj_name2id(a.model.get(), mjOBJ_GEOM, "rock"), 0);
  EXPECT_EQ(a.index.terrain_collision_geoms.size(), 3u);
  EXPECT_EQ(a.index.camera_geoms.size(), 3u + 4u);
  expectTerrainCollidesWithRobot(a);

  TerrainFile with_floor(R"(<mujoco><worldbody>
  <geom name="my_ground" type="plane" size="5 5 0.1" pos="0 0 -0.1"/>
  <geom name="step" type="box" size="0.5 1 0.1" pos="2 0 0.0"/>
  <geom name="invisible_wall" type="box" size="0.1 1 0.5" pos="4 0 0.5" rgba="1 1 1 0"/>
</worldbody></mujoco>)");
  c.mjcf = with_floor.path();
  const SimScene b = loadScene(c, kRepo);
  EXPECT_FALSE(b.floor_added);
  EXPECT_EQ(countPlanes(*b.model), 1);
  EXPECT_LT(mj_name2id(b.model.get(), mjOBJ_GEOM, "sim_floor"), 0);
  MjDataPtr d(mj_makeData(b.model.get()));
  mj_forward(b.model.get(), d.get());
  EXPECT_NEAR(terrainHeight(b, *d, 0.5, 0.0), -0.1, 1e-12);  // the user's floor, not one at z = 0
  EXPECT_NEAR(terrainHeight(b, *d, 2.0, 0.0), 0.1, 1e-12);
  // The invisible wall collides but the camera does not see it (as mj_ray).
  const int wall = mj_name2id(b.model.get(), mjOBJ_GEOM, "invisible_wall");
  EXPECT_EQ(b.index.terrain_collision_geoms.size(), 3u);
  EXPECT_EQ(std::count(b.index.camera_geoms.begin(), b.index.camera_geoms.end(), wall), 0);
  EXPECT_EQ(b.index.camera_geoms.size(), 2u + 4u);

  // The composed main file includes both by relative path and adds no floor when there is one.
  const ComposedScene text = composeScene(c, kRepo, kRepo + "/models/anymal_c/anymal_c.xml", fs::temp_directory_path().string());
  EXPECT_EQ(text.main_xml.find("sim_floor"), std::string::npos);
  EXPECT_NE(text.main_xml.find("anymal_c.xml\"/>"), std::string::npos);
}

TEST(SimScene, UserFileWithAssetsAndDefaultsAndRelativePath) {
  // A file with its own <default> and <asset> and a relative mjcf path (resolved against the repo root
  // for scenario files).
  TerrainFile file(R"(<mujoco>
  <default><default class="rough"><geom friction="1.2 0.01 0.001" rgba="0.3 0.3 0.3 1"/></default></default>
  <asset><material name="stone" rgba="0.5 0.5 0.5 1"/></asset>
  <worldbody>
    <geom name="slab" class="rough" type="box" size="1 1 0.05" pos="2 0 0.05" material="stone"/>
  </worldbody>
</mujoco>)");
  SceneConfig c;
  c.kind = SceneConfig::Kind::kMjcf;
  c.mjcf = fs::relative(file.path(), kRepo).string();
  const SimScene s = loadScene(c, kRepo);
  const int slab = mj_name2id(s.model.get(), mjOBJ_GEOM, "slab");
  ASSERT_GE(slab, 0);
  EXPECT_DOUBLE_EQ(s.model->geom_friction[3 * slab], 1.2);
  EXPECT_TRUE(s.floor_added);
}

TEST(SimScene, StartPoseSetsFreeJointAndStandingJoints) {
  const SimScene s = loadScene(scenario("flat").scene, kRepo);
  MjDataPtr d(mj_makeData(s.model.get()));
  StartPose start;
  start.p_WB = Vector3d(1.5, -2.0, 0.61);
  start.yaw = 0.7;
  setStartPose(*s.model, s.index, start, *d);
  EXPECT_DOUBLE_EQ(d->xpos[3 * s.index.base_body + 0], 1.5);
  EXPECT_DOUBLE_EQ(d->xpos[3 * s.index.base_body + 1], -2.0);
  EXPECT_DOUBLE_EQ(d->xpos[3 * s.index.base_body + 2], 0.61);
  const double* R = d->xmat + 9 * s.index.base_body;  // row-major
  EXPECT_NEAR(std::atan2(R[3], R[0]), 0.7, 1e-12);
  EXPECT_NEAR(R[8], 1.0, 1e-12);  // level
  const int key = mj_name2id(s.model.get(), mjOBJ_KEY, "standing");
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(d->qpos[7 + j], s.model->key_qpos[key * s.model->nq + 7 + j]) << j;
    EXPECT_EQ(s.index.standing_q[static_cast<std::size_t>(j)], d->qpos[7 + j]);
  }
  EXPECT_EQ(s.index.standing_q[1], 0.6);
  EXPECT_EQ(s.index.standing_q[2], -0.9);
  EXPECT_EQ(s.index.standing_q[7], -0.6);
  for (int i = 0; i < s.model->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0);
  EXPECT_NEAR(baseHeightAboveTerrain(*s.model, s.index, *d), 0.61, 1e-12);
}

TEST(SimScene, ErrorsNameTheFileAndTheExpectation) {
  SceneConfig c;
  c.kind = SceneConfig::Kind::kMjcf;
  c.mjcf = "/nonexistent/terrain.xml";
  try {
    loadScene(c, kRepo);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/terrain.xml: cannot open the scene file (expected an MJCF file)");
  }
  TerrainFile degrees(R"(<mujoco><compiler angle="degree"/><worldbody><geom type="box" size="1 1 1" euler="0 10 0"/></worldbody></mujoco>)");
  c.mjcf = degrees.path();
  try {
    loadScene(c, kRepo);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(degrees.path() + ": element 'compiler': expected angle=\"radian\""),
              std::string::npos) << e.what();
  }
  TerrainFile broken(R"(<mujoco><worldbody><geom type="box" size="1 1"/></worldbody></mujoco>)");
  c.mjcf = broken.path();
  try {
    loadScene(c, kRepo);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(broken.path() + ": MuJoCo failed to compile it: ", 0), 0u) << e.what();
  }
  // A name that clashes with the robot's fails in the composed scene, quoting MuJoCo.
  TerrainFile clash(R"(<mujoco><worldbody><geom name="base_main" type="box" size="1 1 0.1"/></worldbody></mujoco>)");
  c.mjcf = clash.path();
  EXPECT_THROW(loadScene(c, kRepo), ConfigError);
  SceneConfig flat;
  EXPECT_THROW(loadScene(flat, "/nonexistent_repo"), ConfigError);
  SceneConfig mjcf_kind;
  mjcf_kind.kind = SceneConfig::Kind::kMjcf;
  EXPECT_THROW(generateTerrainXml(mjcf_kind), ConfigError);
}

}  // namespace
