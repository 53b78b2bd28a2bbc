// Issue #13 scenes in the simulator (apps/sim_anymal/scene.hpp): the paper's scenes of
// config/scenarios.yaml compile in MuJoCo and have the stated geometry, measured with vertical rays
// through the compiled model (the beam tops of the stair gap 0.05 m apart with 0.12 m gaps, the stairs'
// rise and tread, the parkour's 0.22 m platform and ramp); the parkour bricks are free bodies that rest
// on the ground, slide when pushed and move when the robot is dropped on them, and the depth camera sees
// them; the robot's free joint need not be the model's first joint; a generated terrain written to a
// file loads through --scene (kind mjcf) with the same terrain geoms; every random family compiles for
// 20 seeds with its start and goal on flat ground, and its drawn rise agrees with the rays.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "depth_camera.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "scene.hpp"
#include "sim_core.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
namespace fs = std::filesystem;
using Eigen::Vector3d;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;

ScenarioConfig scenario(const std::string& name) {
  for (const ScenarioConfig& s : loadScenarios(kRepo + "/config/scenarios.yaml")) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no scenario " << name;
  return {};
}

// A scratch directory removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("sim_scene_families_") + info->name() + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ~ScratchDir() { fs::remove_all(dir_); }
  fs::path operator/(const std::string& f) const { return dir_ / f; }
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

// A loaded scene with its data after mj_forward at qpos0 (terrain poses).
struct Loaded {
  SimScene scene;
  MjDataPtr d;
  explicit Loaded(const SceneConfig& c) : scene(loadScene(c, kRepo)), d(mj_makeData(scene.model.get())) {
    mj_forward(scene.model.get(), d.get());
  }
  // Terrain height at (x, y): vertical ray from 3 m through the terrain collision geoms.
  double height(double x, double y) const {
    const double p[3] = {x, y, 3.0};
    const double down[3] = {0.0, 0.0, -1.0};
    const double t = castRay(*scene.model, *d, scene.index.terrain_collision_geoms, p, down);
    return t < 0.0 ? std::nan("") : 3.0 - t;
  }
};

// Piecewise-constant height profile along x at y, sampled every dx: runs of equal height, each with the
// x where it begins and ends (midpoints between samples, so within dx/2 of the true edges).
struct Segment {
  double x0, x1, height;
};
std::vector<Segment> profile(const Loaded& s, double x0, double x1, double y, double dx = 0.0005) {
  std::vector<Segment> out;
  const int n = static_cast<int>(std::lround((x1 - x0) / dx));
  for (int i = 0; i <= n; ++i) {
    const double x = x0 + dx * i;
    const double h = s.height(x, y);
    if (out.empty() || std::abs(out.back().height - h) > 1e-9) {
      if (!out.empty()) out.back().x1 = x - 0.5 * dx;
      out.push_back({x - 0.5 * dx, x, h});
    }
    out.back().x1 = x;
  }
  return out;
}

void expectProfile(const std::vector<Segment>& got, const std::vector<Segment>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i].height, want[i].height, 1e-9) << what << " segment " << i;
    // Interior edges within one sample (0.5 mm); the scan's own ends are not edges.
    if (i > 0) {
      EXPECT_NEAR(got[i].x0, want[i].x0, 0.0006) << what << " segment " << i;
    }
    if (i + 1 < want.size()) {
      EXPECT_NEAR(got[i].x1, want[i].x1, 0.0006) << what << " segment " << i;
    }
  }
}

int geom(const SimScene& s, const std::string& name) { return mj_name2id(s.model.get(), mjOBJ_GEOM, name.c_str()); }

bool contains(const std::vector<int>& v, int g) { return std::find(v.begin(), v.end(), g) != v.end(); }

TEST(PaperScenes, StairGapUpBeamTopsAreFiveCentimetresApartWithTwelveCentimetreGaps) {
  const ScenarioConfig sc = scenario("stair_gap_up");
  const Loaded s(sc.scene);
  EXPECT_EQ(s.scene.index.terrain_collision_geoms.size(), 6u);  // floor, 4 beams, platform
  // Beams x 1.00, 1.24, 1.48, 1.72 (0.12 m deep), platform 1.96..3.96, tops 0.05 .. 0.25 m.
  std::vector<Segment> want = {{0.5, 1.0, 0.0}};
  for (int k = 0; k < 4; ++k) {
    const double x = 1.0 + 0.24 * k;
    want.push_back({x, x + 0.12, 0.05 * (k + 1)});
    want.push_back({x + 0.12, x + 0.24, 0.0});  // the gap, down to the ground
  }
  want.push_back({1.96, 3.96, 0.25});
  want.push_back({3.96, 4.5, 0.0});
  for (const double y : {-1.4, 0.0, 0.9}) expectProfile(profile(s, 0.5, 4.5, y), want, "y " + std::to_string(y));
  const std::vector<Segment> got = profile(s, 0.5, 4.5, 0.0);
  for (std::size_t i = 1; i + 2 < got.size(); i += 2) {  // beam to beam: +0.05 m and 0.24 m
    EXPECT_NEAR(got[i + 2].height - got[i].height, 0.05, 1e-9);
    EXPECT_NEAR(got[i + 2].x0 - got[i].x0, 0.24, 0.0011);
    EXPECT_NEAR(got[i].x1 - got[i].x0, 0.12, 0.0011);
  }
  // Beams are 3 m wide: beyond |y| = 1.5 the ground.
  EXPECT_NEAR(s.height(1.06, 1.51), 0.0, 1e-12);
  EXPECT_NEAR(s.height(1.06, 1.49), 0.05, 1e-12);
}

TEST(PaperScenes, StairGapDownIsTheMirrorAndStartsOnThePlatform) {
  const ScenarioConfig sc = scenario("stair_gap_down");
  const Loaded s(sc.scene);
  std::vector<Segment> want = {{-0.5, 0.0, 0.0}, {0.0, 2.0, 0.25}};
  for (int k = 0; k < 4; ++k) {
    const double x = 2.12 + 0.24 * k;
    want.push_back({x - 0.12, x, 0.0});
    want.push_back({x, x + 0.12, 0.20 - 0.05 * k});
  }
  want.push_back({2.96, 4.5, 0.0});
  expectProfile(profile(s, -0.5, 4.5, 0.3), want, "down");
  // The start: 0.56 m above the platform, the whole robot (±0.5 m) on it; the goal on the ground past it.
  EXPECT_NEAR(sc.p_W_start.z() - s.height(sc.p_W_start.x(), 0.0), 0.56, 1e-12);
  EXPECT_NEAR(s.height(sc.p_W_start.x() - 0.5, 0.0), 0.25, 1e-12);
  EXPECT_NEAR(s.height(sc.p_W_start.x() + 0.5, 0.0), 0.25, 1e-12);
  EXPECT_NEAR(s.height(sc.p_W_goal_xy.x() - 0.5, 0.0), 0.0, 1e-12);
}

TEST(PaperScenes, StairwaysHaveTwelveStepsOfTheirRiseAndA29CentimetreTread) {
  for (const auto& [name, rise, up] : {std::tuple<const char*, double, bool>{"stairs_moderate_up", 0.10, true},
                                       {"stairs_moderate_down", 0.10, false},
                                       {"stairs_steep_up", 0.17, true},
                                       {"stairs_steep_down", 0.17, false}}) {
    const ScenarioConfig sc = scenario(name);
    const Loaded s(sc.scene);
    const std::vector<Segment> got = profile(s, sc.p_W_start.x() - 0.8, sc.p_W_goal_xy.x() + 0.8, 0.2);
    // Up: the ground, then 12 levels (the last the top floor); down: 12 levels (the first the top floor),
    // then the ground.
    ASSERT_EQ(got.size(), 13u) << name;
    const int first = up ? 1 : 0;
    for (int k = 0; k < 12; ++k) {
      const Segment& g = got[static_cast<std::size_t>(first + k)];
      const double level = up ? rise * (k + 1) : rise * (12 - k);
      EXPECT_NEAR(g.height, level, 1e-9) << name << " level " << k;
      // Treads between risers: 0.29 m (measured between the edges, 1 mm).
      if (k > 0 && k < 11) {
        EXPECT_NEAR(g.x1 - g.x0, 0.29, 0.0011) << name << " level " << k;
      }
    }
    if (up) {
      EXPECT_NEAR(got[0].height, 0.0, 1e-12);
      EXPECT_NEAR(got[1].x0, 1.0, 0.0006);  // the first riser
    } else {
      EXPECT_NEAR(got[12].height, 0.0, 1e-12);
      EXPECT_NEAR(got[12].x0, 2.0 + 11 * 0.29, 0.0006);  // the last riser, 5.19 m
    }
    // Start 0.56 m above the floor under it (on the top floor going down); goal on the far floor.
    const double start_floor = s.height(sc.p_W_start.x(), 0.0);
    EXPECT_NEAR(start_floor, up ? 0.0 : 12 * rise, 1e-9) << name;
    EXPECT_NEAR(sc.p_W_start.z() - start_floor, 0.56, 1e-9) << name;
    EXPECT_NEAR(s.height(sc.p_W_goal_xy.x() - 0.5, 0.0), up ? 12 * rise : 0.0, 1e-9) << name;
    EXPECT_NEAR(s.height(sc.p_W_goal_xy.x() + 0.5, 0.0), up ? 12 * rise : 0.0, 1e-9) << name;
  }
}

TEST(PaperScenes, StepDownIsOneSeventeenCentimetreRiserFromTheTop) {
  const ScenarioConfig sc = scenario("step_down");
  const Loaded s(sc.scene);
  expectProfile(profile(s, -0.5, 4.0, 0.0), {{-0.5, 0.0, 0.0}, {0.0, 2.0, 0.17}, {2.0, 4.0, 0.0}}, "step_down");
  EXPECT_NEAR(sc.p_W_start.z(), 0.17 + 0.56, 1e-12);
  EXPECT_NEAR(s.height(sc.p_W_start.x() - 0.5, 0.0), 0.17, 1e-12);
  EXPECT_NEAR(s.height(sc.p_W_goal_xy.x() - 0.5, 0.0), 0.0, 1e-12);
}

TEST(PaperScenes, ParkourPlatformRampAndBricksAreTerrainTheCameraSees) {
  const ScenarioConfig sc = scenario("parkour");
  const Loaded s(sc.scene);
  const mjModel& m = *s.scene.model;
  // Platform 0.22 m over x 2.8..4.0; ramp from its top edge to the ground at 5.2 m (linear, 10.4 deg).
  EXPECT_NEAR(s.height(2.79, 1.2), 0.0, 1e-12);
  EXPECT_NEAR(s.height(2.81, 1.2), 0.22, 1e-12);
  EXPECT_NEAR(s.height(3.99, -1.2), 0.22, 1e-12);
  for (const double f : {0.1, 0.25, 0.5, 0.75, 0.9}) {
    EXPECT_NEAR(s.height(4.0 + 1.2 * f, 0.0), 0.22 * (1.0 - f), 1e-9) << f;
  }
  EXPECT_NEAR(s.height(5.21, 0.0), 0.0, 1e-12);
  // 15 bricks: each a free body of 2 kg, a terrain collision geom the camera sees (not a robot geom).
  int bricks = 0;
  for (int i = 0; i < 15; ++i) {
    const int g = geom(s.scene, "brick_" + std::to_string(i));
    ASSERT_GE(g, 0) << i;
    ++bricks;
    const int body = m.geom_bodyid[g];
    EXPECT_EQ(m.body_jntnum[body], 1);
    EXPECT_EQ(m.jnt_type[m.body_jntadr[body]], mjJNT_FREE);
    EXPECT_NEAR(m.body_mass[body], 2.0, 1e-12);
    EXPECT_NEAR(m.geom_friction[3 * g], 0.7, 1e-12);
    EXPECT_EQ(s.scene.index.is_robot_geom[static_cast<std::size_t>(g)], 0);
    EXPECT_TRUE(contains(s.scene.index.terrain_collision_geoms, g)) << i;
    EXPECT_TRUE(contains(s.scene.index.camera_geoms, g)) << i;
    // A vertical ray through the brick's centre hits its top, 0.065 m.
    EXPECT_NEAR(s.height(s.d->geom_xpos[3 * g], s.d->geom_xpos[3 * g + 1]), 0.065, 1e-9) << i;
  }
  EXPECT_EQ(bricks, 15);
  // The robot's free joint stays at qpos/qvel address 0 (the robot is included first), the bricks after it.
  EXPECT_EQ(s.scene.index.base_qpos, 0);
  EXPECT_EQ(m.nq, 7 + 12 + 15 * 7);

  // The depth camera at the start pose sees the bricks: points at brick-top height over the field.
  MjDataPtr d(mj_makeData(&m));
  StartPose start;
  start.p_WB = sc.p_W_start;
  setStartPose(m, s.scene.index, start, *d);
  DepthCameraConfig cc;
  cc.noise_a_m = cc.noise_b_per_m = cc.dropout_probability = 0.0;
  DepthCamera camera(m, s.scene.index, cc);
  DepthFrame frame;
  camera.capture(*d, frame);
  int on_bricks = 0;
  const Eigen::Matrix3d R_WS = frame.q_WS.toRotationMatrix();
  for (const Eigen::Vector3f& p : frame.points) {
    const Vector3d p_W = frame.p_WS + R_WS * p.cast<double>();
    if (p_W.x() > 1.0 && p_W.x() < 2.1 && std::abs(p_W.z() - 0.065) < 1e-6) ++on_bricks;
  }
  EXPECT_GT(on_bricks, 200);
  RecordProperty("camera_points_on_brick_tops", on_bricks);
}

// Brick positions (geom centres in W) after mj_forward.
std::vector<Vector3d> brickPositions(const SimScene& s, const mjData& d) {
  std::vector<Vector3d> out;
  for (int i = 0; i < 15; ++i) out.emplace_back(Eigen::Map<const Vector3d>(d.geom_xpos + 3 * geom(s, "brick_" + std::to_string(i))));
  return out;
}

TEST(PaperScenes, ParkourBricksRestSlideWhenPushedAndMoveUnderTheDroppedRobot) {
  const SimScene s = loadScene(scenario("parkour").scene, kRepo);
  const mjModel& m = *s.model;
  MjDataPtr d(mj_makeData(&m));
  // The robot far from the bricks (x = -3), joints held by a PD law on the standing pose.
  StartPose away;
  away.p_WB = Vector3d(-3.0, 0.0, 0.56);
  const auto hold = [&] {
    for (int j = 0; j < 12; ++j) {
      const double q = d->qpos[s.index.joint_qpos[static_cast<std::size_t>(j)]];
      const double qd = d->qvel[s.index.joint_dof[static_cast<std::size_t>(j)]];
      const double tau = 300.0 * (s.index.standing_q[static_cast<std::size_t>(j)] - q) - 10.0 * qd;
      d->ctrl[s.index.actuator[static_cast<std::size_t>(j)]] = std::clamp(tau, -80.0, 80.0);
    }
  };
  const auto simulate = [&](double seconds) {
    const int n = static_cast<int>(std::lround(seconds / m.opt.timestep));
    for (int i = 0; i < n; ++i) {
      hold();
      mj_step(&m, d.get());
    }
    mj_forward(&m, d.get());
  };
  setStartPose(m, s.index, away, *d);
  const std::vector<Vector3d> p0 = brickPositions(s, *d);
  simulate(1.0);
  const std::vector<Vector3d> p_rest = brickPositions(s, *d);
  double rest_max = 0.0;
  for (std::size_t i = 0; i < p0.size(); ++i) rest_max = std::max(rest_max, (p_rest[i] - p0[i]).norm());
  EXPECT_LT(rest_max, 0.001);  // lying still on the ground

  // 20 N along +x for 0.3 s on brick 14 (the last row: free space ahead). The brick's priority makes its
  // own friction μ = 0.7 hold against the floor (friction 1.0), so it slides against μ·m·g = 13.7 N:
  // Coulomb predicts a = (20 − 13.7) / 2 for 0.3 s, then a stop at μ·g: x = a·T²/2 + (a·T)² / (2·μ·g).
  const int b14 = geom(s, "brick_14");
  const int pushed = m.geom_bodyid[b14];
  EXPECT_GT(m.geom_priority[b14], m.geom_priority[geom(s, "sim_floor")]);
  const double mu = m.geom_friction[3 * b14];
  EXPECT_EQ(mu, 0.7);
  const double g = -m.opt.gravity[2], F = 20.0, T = 0.3, mass = m.body_mass[pushed];
  const double a = (F - mu * mass * g) / mass;
  const double predicted = 0.5 * a * T * T + (a * T) * (a * T) / (2.0 * mu * g);
  d->xfrc_applied[6 * pushed + 0] = F;
  simulate(T);
  d->xfrc_applied[6 * pushed + 0] = 0.0;
  simulate(1.0);
  const double slide = brickPositions(s, *d)[14].x() - p_rest[14].x();
  EXPECT_GT(slide, 0.05);
  EXPECT_NEAR(slide, predicted, 0.3 * predicted);
  RecordProperty("pushed_brick_slide_m", std::to_string(slide));
  RecordProperty("pushed_brick_slide_coulomb_m", std::to_string(predicted));

  // The robot dropped standing onto the field (base over its first two rows, 12 cm above standing on the
  // bricks) while moving at (1.2, 0.4) m/s: its legs land on and against bricks, which move.
  const std::vector<Vector3d> before = brickPositions(s, *d);
  std::vector<double> qpos_bricks(d->qpos + 19, d->qpos + m.nq);
  StartPose over;
  over.p_WB = Vector3d(1.45, 0.05, 0.56 + 0.065 + 0.12);
  setStartPose(m, s.index, over, *d);  // resets the bricks to qpos0: restore the slid state
  std::copy(qpos_bricks.begin(), qpos_bricks.end(), d->qpos + 19);
  d->qvel[s.index.base_dof] = 1.2;  // landing with a forward speed: the feet shove the bricks
  d->qvel[s.index.base_dof + 1] = 0.4;
  mj_forward(&m, d.get());
  simulate(1.5);
  int moved = 0;
  double moved_max = 0.0;
  const std::vector<Vector3d> after = brickPositions(s, *d);
  for (std::size_t i = 0; i < after.size(); ++i) {
    const double dist = (after[i] - before[i]).norm();
    moved += dist > 0.005 ? 1 : 0;
    moved_max = std::max(moved_max, dist);
  }
  EXPECT_GE(moved, 1);
  RecordProperty("bricks_moved_by_robot", moved);
  RecordProperty("brick_max_displacement_m", std::to_string(moved_max));
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "MuJoCo warning " << w;
}

// A model whose first joint is a brick's free joint, the robot after it: the index and the simulator
// address the robot's free joint where it is, not at qpos 0.
TEST(SceneIndexFreeJoint, RobotFreeJointNeedNotBeTheFirst) {
  ScratchDir dir;
  // The robot file with the brick's pose first in its keyframe (MuJoCo needs the whole qpos there).
  std::ifstream robot_in(fs::path(kRepo) / "models/anymal_c/anymal_c.xml");
  std::stringstream robot_text;
  robot_text << robot_in.rdbuf();
  std::string robot_xml = robot_text.str();
  const std::size_t q = robot_xml.find("qpos=\"", robot_xml.find("<key name=\"standing\""));
  ASSERT_NE(q, std::string::npos);
  robot_xml.insert(q + 6, "3 0.5 0.0325 1 0 0 0 ");
  std::ofstream(dir / "robot.xml") << robot_xml;
  const fs::path robot = dir / "robot.xml";
  std::ofstream(dir / "scene.xml") << "<mujoco>\n"
                                   << "  <worldbody>\n"
                                   << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 0.05\"/>\n"
                                   << "    <body name=\"brick_body\" pos=\"3 0.5 0.0325\"><freejoint/>\n"
                                   << "      <geom name=\"brick\" type=\"box\" size=\"0.11 0.055 0.0325\" mass=\"2\"/></body>\n"
                                   << "  </worldbody>\n"
                                   << "  <include file=\"" << fs::relative(robot, dir.path()).generic_string() << "\"/>\n"
                                   << "</mujoco>\n";
  char error[1024] = "";
  MjModelPtr model(mj_loadXML((dir / "scene.xml").string().c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(model) << error;
  ASSERT_EQ(model->jnt_type[0], mjJNT_FREE);
  ASSERT_NE(model->jnt_bodyid[0], mj_name2id(model.get(), mjOBJ_BODY, "base"));  // the brick's joint first
  const SceneIndex index = SceneIndex::build(*model);
  EXPECT_EQ(index.base_qpos, 7);
  EXPECT_EQ(index.base_dof, 6);
  const int brick = mj_name2id(model.get(), mjOBJ_GEOM, "brick");
  EXPECT_TRUE(contains(index.terrain_collision_geoms, brick));
  EXPECT_TRUE(contains(index.camera_geoms, brick));

  SimScene scene;
  scene.model = std::move(model);
  scene.index = index;
  StartPose start;
  start.p_WB = Vector3d(0.4, -0.3, 0.58);
  start.yaw = 0.5;
  SimCore core(std::move(scene), start, SimCoreConfig{});
  const mjData& d = core.data();
  // The brick keeps its pose; the robot stands where the start pose says.
  EXPECT_EQ(d.qpos[0], 3.0);
  EXPECT_EQ(d.qpos[1], 0.5);
  EXPECT_EQ(d.qpos[2], 0.0325);
  EXPECT_EQ(core.basePosition(), Vector3d(0.4, -0.3, 0.58));
  EXPECT_DOUBLE_EQ(d.xpos[3 * core.index().base_body + 0], 0.4);
  EXPECT_NEAR(std::atan2(core.baseRotation()(1, 0), core.baseRotation()(0, 0)), 0.5, 1e-12);
  perceptive_lcm::robot_state_t msg{};
  core.fillRobotState(msg);
  EXPECT_EQ(msg.p_WB[0], 0.4);
  EXPECT_EQ(msg.p_WB[2], 0.58);
  EXPECT_NEAR(msg.quat_WB[0], std::cos(0.25), 1e-15);
  EXPECT_NEAR(msg.quat_WB[3], std::sin(0.25), 1e-15);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(msg.q[j], core.index().standing_q[static_cast<std::size_t>(j)]) << j;
  // Stepping moves both bodies consistently: the published base is the robot's, not the brick's.
  core.step(0.0);
  core.fillRobotState(msg);
  EXPECT_NEAR(msg.p_WB[0], 0.4, 0.01);
  EXPECT_NEAR(msg.p_WB[1], -0.3, 0.01);
  EXPECT_EQ(msg.v_WB_W[0], d.qvel[6]);
  EXPECT_NEAR(d.qpos[0], 3.0, 1e-6);
}

// Every terrain geom of a (non-robot) model: name → (type, size, world pose, friction, body mass, joints).
std::string terrainSignature(const SimScene& s, const mjData& d, int g) {
  const mjModel& m = *s.model;
  std::ostringstream o;
  o.precision(17);
  o << mj_id2name(&m, mjOBJ_GEOM, g) << " type " << m.geom_type[g] << " contype " << m.geom_contype[g] << " size";
  for (int i = 0; i < 3; ++i) o << " " << m.geom_size[3 * g + i];
  o << " pos";
  for (int i = 0; i < 3; ++i) o << " " << d.geom_xpos[3 * g + i];
  o << " mat";
  for (int i = 0; i < 9; ++i) o << " " << d.geom_xmat[9 * g + i];
  o << " friction " << m.geom_friction[3 * g] << " mass " << m.body_mass[m.geom_bodyid[g]] << " joints "
    << m.body_jntnum[m.geom_bodyid[g]];
  return o.str();
}

std::vector<std::string> terrainSignatures(const SimScene& s) {
  MjDataPtr d(mj_makeData(s.model.get()));
  mj_forward(s.model.get(), d.get());
  std::vector<std::string> out;
  for (int g = 0; g < s.model->ngeom; ++g) {
    if (!s.index.is_robot_geom[static_cast<std::size_t>(g)]) out.push_back(terrainSignature(s, *d, g));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(WrittenScenes, AWrittenTerrainFileLoadsThroughSceneWithTheSameTerrainGeoms) {
  ScratchDir dir;
  int checked = 0;
  for (const ScenarioConfig& named : loadScenarios(kRepo + "/config/scenarios.yaml")) {
    for (const std::uint64_t seed : {1u, 2u}) {
      if (seed == 2 && !named.scene.isRandomFamily()) continue;
      const ScenarioConfig sc = drawScenario(named, seed);
      if (sc.scene.kind == SceneConfig::Kind::kMjcf) continue;
      const std::string file = (dir / (sc.name + "_" + std::to_string(seed) + ".xml")).string();
      writeTerrainFile(sc.scene, file);
      SceneConfig as_file;
      as_file.kind = SceneConfig::Kind::kMjcf;
      as_file.mjcf = file;
      const SimScene generated = loadScene(sc.scene, kRepo);
      const SimScene loaded = loadScene(as_file, kRepo);
      EXPECT_FALSE(loaded.floor_added) << sc.name;  // the file holds sim_floor
      EXPECT_EQ(loaded.model->ngeom, generated.model->ngeom) << sc.name;
      EXPECT_EQ(loaded.model->nq, generated.model->nq) << sc.name;
      EXPECT_EQ(loaded.index.camera_geoms.size(), generated.index.camera_geoms.size()) << sc.name;
      const std::vector<std::string> a = terrainSignatures(generated), b = terrainSignatures(loaded);
      EXPECT_EQ(a, b) << sc.name;
      EXPECT_GE(a.size(), 1u) << sc.name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 17 + 4);  // 17 generated scenarios (seed 1), the 4 families again with seed 2
}

#ifdef SIM_ANYMAL_EXE
TEST(WrittenScenes, SimAnymalWriteSceneWritesTheFileAndPrintsItsStartAndGoal) {
  ScratchDir dir;
  const std::string file = (dir / "gaps.xml").string();
  const std::string cmd = std::string(SIM_ANYMAL_EXE) + " --repo " + kRepo + " --scenario random_gaps --seed 5 --write-scene " + file;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[1024] = "";
  ASSERT_NE(std::fgets(line, sizeof line, pipe), nullptr);
  EXPECT_EQ(pclose(pipe), 0);
  const ScenarioConfig sc = drawScenario(scenario("random_gaps"), 5);
  char expected[1024];
  std::snprintf(expected, sizeof expected, "--scene %s --start %.17g,%.17g,%.17g,%.17g --goal %.17g,%.17g\n", file.c_str(),
                sc.p_W_start.x(), sc.p_W_start.y(), sc.p_W_start.z(), sc.yaw_start, sc.p_W_goal_xy.x(), sc.p_W_goal_xy.y());
  EXPECT_STREQ(line, expected);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), generateTerrainXml(sc.scene));
}
#endif

TEST(RandomScenes, EveryFamilyCompilesForTwentySeedsWithStartAndGoalOnFlatGround) {
  for (const ScenarioConfig& family : loadScenarios(kRepo + "/config/scenarios.yaml")) {
    if (!family.scene.isRandomFamily()) continue;
    EXPECT_THROW(generateTerrainXml(family.scene), ConfigError) << family.name;  // not drawn yet
    std::vector<std::string> texts;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const ScenarioConfig sc = drawScenario(family, seed);
      const std::string text = generateTerrainXml(sc.scene);
      EXPECT_EQ(text, generateTerrainXml(drawScenario(family, seed).scene)) << family.name << " " << seed;
      for (const std::string& t : texts) EXPECT_NE(text, t) << family.name << " " << seed;
      texts.push_back(text);
      const Loaded s(sc.scene);
      const std::string what = family.name + " seed " + std::to_string(seed);
      // Start 0.56 m above the surface, flat under the whole robot (±0.5 m x, ±0.3 m y); goal likewise.
      const double h_start = s.height(sc.p_W_start.x(), sc.p_W_start.y());
      EXPECT_NEAR(sc.p_W_start.z() - h_start, 0.56, 1e-9) << what;
      const double h_goal = s.height(sc.p_W_goal_xy.x(), sc.p_W_goal_xy.y());
      for (const double dx : {-0.5, 0.5}) {
        for (const double dy : {-0.3, 0.3}) {
          EXPECT_NEAR(s.height(sc.p_W_start.x() + dx, sc.p_W_start.y() + dy), h_start, 1e-9) << what;
          EXPECT_NEAR(s.height(sc.p_W_goal_xy.x() + dx, sc.p_W_goal_xy.y() + dy), h_goal, 1e-9) << what;
        }
      }
      EXPECT_GT(sc.p_W_goal_xy.x(), sc.p_W_start.x() + 1.5) << what;
      MjDataPtr d(mj_makeData(s.scene.model.get()));
      StartPose start;
      start.p_WB = sc.p_W_start;
      setStartPose(*s.scene.model, s.scene.index, start, *d);
      EXPECT_NEAR(baseHeightAboveTerrain(*s.scene.model, s.scene.index, *d), 0.56, 1e-9) << what;
      // Stairs and steps: the rays measure the drawn rise at every riser (two ways agree).
      if (sc.scene.kind == SceneConfig::Kind::kStairs) {
        const StairsSceneParams& p = sc.scene.stairs;
        const std::vector<Segment> got = profile(s, sc.p_W_start.x(), sc.p_W_goal_xy.x(), 0.1, 0.001);
        ASSERT_EQ(got.size(), static_cast<std::size_t>(p.steps + 1)) << what;
        for (std::size_t k = 1; k < got.size(); ++k) {
          EXPECT_NEAR(std::abs(got[k].height - got[k - 1].height), p.rise_m, 1e-9) << what << " riser " << k;
        }
        EXPECT_TRUE(p.rise_m >= (family.name == "random_steps" ? 0.05 : 0.08)) << what;
        EXPECT_TRUE(p.rise_m <= (family.name == "random_steps" ? 0.22 : 0.18)) << what;
      }
    }
  }
}

TEST(RandomScenes, DescribeSceneNamesTheDrawnTerrain) {
  // Seed 1 of random_stairs: down, 5 steps, rise 0.12512…, tread 0.25210… (golden values of the config test).
  EXPECT_EQ(describeScene(drawScenario(scenario("random_stairs"), 1).scene), "stairs down: 5 steps, rise 0.1251, tread 0.2521");
  EXPECT_EQ(describeScene(drawScenario(scenario("random_steps"), 2).scene), "stairs up: 1 step, rise 0.1945");
  EXPECT_EQ(describeScene(scenario("stair_gap_up").scene), "beams up: 5, depth 0.12, pitch 0.24, tops 0.05..0.25");
  const std::string gaps = describeScene(drawScenario(scenario("random_gaps"), 1).scene);
  EXPECT_EQ(gaps.rfind("boxes: 29 (27 stepping stones), tops ", 0), 0u) << gaps;
  EXPECT_EQ(describeScene(scenario("random_blocks").scene), "random family (not drawn)");
}

TEST(RandomScenes, StairsModerateUpCameraSeesTheSteps) {
  const ScenarioConfig sc = scenario("stairs_moderate_up");
  const SimScene s = loadScene(sc.scene, kRepo);
  MjDataPtr d(mj_makeData(s.model.get()));
  StartPose start;
  start.p_WB = sc.p_W_start;
  setStartPose(*s.model, s.index, start, *d);
  DepthCameraConfig cc;
  cc.noise_a_m = cc.noise_b_per_m = cc.dropout_probability = 0.0;
  DepthCamera camera(*s.model, s.index, cc);
  DepthFrame frame;
  camera.capture(*d, frame);
  // Points on the treads of levels 1..k lie at z = 0.1·k exactly (no noise).
  std::vector<int> per_level(13, 0);
  const Eigen::Matrix3d R_WS = frame.q_WS.toRotationMatrix();
  for (const Eigen::Vector3f& p : frame.points) {
    const Vector3d p_W = frame.p_WS + R_WS * p.cast<double>();
    const double k = p_W.z() / 0.1;
    if (std::abs(k - std::round(k)) < 1e-4 && k > 0.5) ++per_level[static_cast<std::size_t>(std::lround(k))];
  }
  EXPECT_GT(per_level[1], 50);
  EXPECT_GT(per_level[2], 50);
  RecordProperty("points_on_tread_1", per_level[1]);
  RecordProperty("points_on_tread_2", per_level[2]);
}

}  // namespace
