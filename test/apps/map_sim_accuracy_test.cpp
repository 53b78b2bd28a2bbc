// End-to-end accuracy of the elevation map with the simulator's camera, in one process and without LCM
// (issue #11): SimCore / MuJoCo scene → DepthCamera (ray cast, D435-like noise and dropout) →
// ElevationMapping (config/mapping.yaml, every filter on) → TerrainLayers, on flat ground, the 0.17 m
// step (scenario step_up) and the staircase (scenario staircase: 4 × 0.17 m risers, 0.29 m treads).
//
// Truth: the scene's own geometry, by vertical rays onto the terrain geoms (maptool::TerrainTruth), never
// the map (5 × 5 samples per footprint including its boundary, so a riser anywhere in it is found).
// Every valid (finite) cell of the "elevation" layer counts; none is dropped. Cells at an edge are
// ambiguous (maptool::MapAccuracy): the error of a cell is its distance from the interval of true
// heights within its footprint grown by 1 cm on each side (the spread of the camera's noisy points
// along their rays near a riser, and a riser top above the camera's view, make any height in that
// interval a fair reading; on flat ground the interval is one height). Also asserted where it holds and
// always printed: the strict error against the highest true height in the exact footprint (the
// higher-side target of the mapping), and the figures of edge cells apart.
// Criterion (issue #11): 95th percentile of the error <= 2 cm over valid cells; max, strict figures and
// coverage (valid / all cells) are printed; coverage is bounded from below.
//
//  - Standing: the robot in its standing keyframe pose, base fixed (no physics), 6 frames (1 s at 6 Hz).
//  - Trotting: SimCore stepped in lockstep with the in-process control tick (apps/common/control_tick.hpp,
//    the LocomotionController's blind trot, LockstepPlanner for the ZMP plans), 6 Hz frames of the true
//    sensor pose while the robot stands up and trots at 0.2 m/s, 6 s of simulated time, starting 0.6 m
//    back so that its feet stay on the flat ground in front of the first riser (x = 1 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "control_tick.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/model/robot_model.hpp"
#include "sim_core.hpp"
#include "sim_mapping.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::maptool;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;
constexpr double kFrameRate_hz = 6.0;

double standingHeight(const mjModel& m) {
  const int key = mj_name2id(&m, mjOBJ_KEY, "standing");
  return m.key_qpos[key * m.nq + 2];
}

MapAccuracy standingAccuracy(const std::string& scenario) {
  const sim::SimScene scene = loadScenarioScene(kRepo, scenario);
  sim::MjDataPtr d(mj_makeData(scene.model.get()));
  sim::StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, standingHeight(*scene.model));
  sim::setStartPose(*scene.model, scene.index, start, *d);
  SimMapping mapping(*scene.model, scene.index, loadSimMappingOptions(kRepo));
  for (int k = 0; k < 6; ++k) mapping.captureAndIntegrate(*d, k / kFrameRate_hz);
  mapping.computeLayers();
  const TerrainTruth truth(*scene.model, scene.index);
  const MapAccuracy a = compareWithTruth(mapping.map(), mapping.map().layerIndex("elevation"), truth);
  std::printf("[ info ] standing, %s: %s\n", scenario.c_str(), a.summary().c_str());
  return a;
}

// Keeps the last command of the tick for SimCore.
class LastCommand final : public app::CommandSink {
 public:
  void publish(const perceptive_lcm::joint_command_t& msg) noexcept override { msg_ = msg; }
  const perceptive_lcm::joint_command_t& message() const { return msg_; }

 private:
  perceptive_lcm::joint_command_t msg_{};
};

struct TrotResult {
  MapAccuracy accuracy;
  double distance_m = 0.0;
  double min_base_height_m = 0.0;
  std::uint64_t touchdowns = 0;
  int frames = 0;
  int body_contacts = 0;
  double max_foot_x_m = -1e9;
};

TrotResult trottingAccuracy(const std::string& scenario) {
  // The controller, as perceptive_controller builds it for --controller blind --controller-kind trot.
  const RobotConfig robot = loadRobotConfig(kRepo + "/config/robot.yaml");
  const ControllerConfig ccfg = loadControllerConfig(kRepo + "/config/controller.yaml");
  RobotModelOptions mopt;
  mopt.armature = JointArmature::fromPerType(robot.armature_kgm2);
  const RobotModel model = RobotModel::fromUrdfFile(kRepo + "/" + robot.urdf, mopt);
  LocomotionControllerParams lp = ccfg.locomotion;
  lp.terrain_normals = false;
  lp.gait_adaptation = false;
  LocomotionController controller(model, robot, ccfg, loadGaits(kRepo + "/config/gaits.yaml"),
                                  loadFootholdConfig(kRepo + "/config/foothold.yaml"), lp);
  LockstepPlanner planner(controller, ccfg.zmp.lockstep_latency_ticks);
  app::LoopStats stats(app::TimeMode::kLockstep);
  app::ControlTick tick(controller, stats);
  OperatorCommand command;
  command.vx_mps = 0.2;
  tick.setOperatorCommand(command);
  LastCommand sink;

  sim::SimScene scene = loadScenarioScene(kRepo, scenario);
  sim::StartPose start;
  start.p_WB = Eigen::Vector3d(-0.6, 0.0, 0.56);
  sim::SimCoreConfig core;
  core.watchdog_enabled = false;  // lockstep: every command answers its state
  sim::SimCore sim(std::move(scene), start, core);
  SimMapping mapping(sim.model(), sim.index(), loadSimMappingOptions(kRepo));

  TrotResult r;
  r.min_base_height_m = sim.heightAboveTerrain();
  perceptive_lcm::robot_state_t state{};
  const double duration_s = 6.0;
  const auto ticks = static_cast<std::int64_t>(std::lround(duration_s / sim.controlPeriod()));
  const auto frame_every = static_cast<std::int64_t>(std::lround(1.0 / (kFrameRate_hz * sim.controlPeriod())));
  for (std::int64_t k = 0; k < ticks; ++k) {
    if (k % frame_every == 0) {
      mapping.captureAndIntegrate(sim.data(), sim.time());
      ++r.frames;
    }
    sim.fillRobotState(state);
    planner.beforeTick();
    tick.run(state, sink);
    planner.afterTick();
    sim.setCommand(sink.message(), sim.time());
    sim.step(sim.time());
    if (k > 400) r.min_base_height_m = std::min(r.min_base_height_m, sim.heightAboveTerrain());
    r.body_contacts += sim.bodyContactGeom() >= 0 ? 1 : 0;
  }
  mapping.computeLayers();
  r.distance_m = sim.basePosition().x() - start.p_WB.x();
  for (const Eigen::Vector3d& f : sim.footPositions()) r.max_foot_x_m = std::max(r.max_foot_x_m, f.x());
  r.touchdowns = controller.counters().touchdowns;
  const TerrainTruth truth(sim.model(), sim.index());
  r.accuracy = compareWithTruth(mapping.map(), mapping.map().layerIndex("elevation"), truth);
  std::printf("[ info ] trotting, %s: %d frames, walked %.3f m, %llu touchdowns, lowest base %.3f m; %s\n",
              scenario.c_str(), r.frames, r.distance_m, static_cast<unsigned long long>(r.touchdowns),
              r.min_base_height_m, r.accuracy.summary().c_str());
  return r;
}

void expectAccurate(const MapAccuracy& a, double min_coverage) {
  EXPECT_LE(a.p95_m, 0.02);
  EXPECT_LE(a.flat_p95_m, 0.02);
  EXPECT_LT(std::abs(a.mean_signed_m), 0.002);  // no bias off the edges
  EXPECT_GE(a.coverage, min_coverage);
  EXPECT_GT(a.valid, 0u);
}

// The trot really happened: about 4.5 s of walking at 0.2 m/s, no fall, no shell on the ground, the
// feet still in front of the first riser.
void expectTrotted(const TrotResult& r) {
  EXPECT_EQ(r.frames, 36);
  EXPECT_GT(r.touchdowns, 16u);
  EXPECT_GT(r.distance_m, 0.6);
  EXPECT_GT(r.min_base_height_m, 0.45);
  EXPECT_EQ(r.body_contacts, 0);
  EXPECT_LT(r.max_foot_x_m, 0.95);
}

// The measure itself: a map holding the scene's heights scores 0, an offset of 3 cm scores 3 cm, and a
// riser cell at its lower side is 0 in the primary error but 0.17 m in the strict one.
TEST(MapSimAccuracy, TheMeasureSeesOffsetsAndTheLowerSideOfAnEdge) {
  const sim::SimScene scene = loadScenarioScene(kRepo, "step_up");
  const TerrainTruth truth(*scene.model, scene.index);
  EXPECT_NEAR(truth.height(0.99, 0.3), 0.0, 1e-12);
  EXPECT_NEAR(truth.height(1.01, 0.3), 0.17, 1e-12);
  GridMap m(1.6, 1.6, 0.035, {"elevation"}, Eigen::Vector2d(1.0, 0.0));
  GridIndex riser;
  ASSERT_TRUE(m.index(Eigen::Vector2d(1.0, 0.0), riser));
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      // The higher side within the cell: 0.17 from the riser's cell column on.
      m.at(0, {ix, iy}) = ix >= riser.ix ? 0.17f : 0.0f;
    }
  }
  MapAccuracy a = compareWithTruth(m, 0, truth);
  EXPECT_EQ(a.valid, 2116u);
  EXPECT_EQ(a.coverage, 1.0);
  EXPECT_LT(a.max_m, 1e-6);
  EXPECT_LT(a.strict_max_m, 1e-6);
  EXPECT_EQ(a.edge_cells, 46u);  // the riser's column (its neighbours are more than 1 cm from the riser)
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(0, {ix, iy}) += 0.03f;
  }
  a = compareWithTruth(m, 0, truth);
  EXPECT_NEAR(a.p95_m, 0.03, 1e-6);
  EXPECT_NEAR(a.p50_m, 0.03, 1e-6);
  EXPECT_NEAR(a.mean_signed_m, 0.03, 1e-6);
  EXPECT_EQ(a.within_2cm, 0.0);
  // The riser column at the lower side: inside its interval [0, 0.17], 0.17 below its top.
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(0, {ix, iy}) = ix > riser.ix ? 0.17f : 0.0f;
  }
  a = compareWithTruth(m, 0, truth);
  EXPECT_LT(a.max_m, 1e-6);
  EXPECT_NEAR(a.strict_max_m, 0.17, 1e-6);
  m.at(0, {3, 3}) = std::nanf("");
  EXPECT_EQ(compareWithTruth(m, 0, truth).valid, 2115u);  // unknown cells are not valid
}

TEST(MapSimAccuracy, StandingFlatGround) {
  const MapAccuracy a = standingAccuracy("flat");
  expectAccurate(a, 0.5);
  EXPECT_EQ(a.edge_cells, 0u);
  EXPECT_LE(a.max_m, 0.02);
  EXPECT_LE(a.strict_p95_m, 0.02);
}

TEST(MapSimAccuracy, StandingBeforeTheSeventeenCentimetreStep) {
  const MapAccuracy a = standingAccuracy("step_up");
  expectAccurate(a, 0.5);
  EXPECT_LE(a.strict_p95_m, 0.02);  // also against the higher side of the riser cells
  EXPECT_GE(a.edge_cells, 30u);  // the riser crosses the whole map width (46 cells), most of it seen
}

TEST(MapSimAccuracy, StandingBeforeTheStaircase) {
  // The strict error is not bounded here (printed): the riser at x = 1.58 m lies 5 mm behind a cell
  // boundary and its near-horizontal rays spread its points (up to the camera's height, 0.5 m) into the
  // cell in front (0.34 m true), and the cells holding the risers above 0.5 m read the highest height
  // the camera can see, not the riser's top (docs/results.md).
  const MapAccuracy a = standingAccuracy("staircase");
  expectAccurate(a, 0.4);
  EXPECT_GE(a.edge_cells, 60u);
}

TEST(MapSimAccuracy, TrottingOnFlatGround) {
  const TrotResult r = trottingAccuracy("flat");
  expectTrotted(r);
  expectAccurate(r.accuracy, 0.8);  // the map moved with the robot: more of it seen than standing
  EXPECT_LE(r.accuracy.strict_p95_m, 0.02);
}

TEST(MapSimAccuracy, TrottingBeforeTheSeventeenCentimetreStep) {
  const TrotResult r = trottingAccuracy("step_up");
  expectTrotted(r);
  expectAccurate(r.accuracy, 0.8);
  EXPECT_LE(r.accuracy.strict_p95_m, 0.02);
  EXPECT_GE(r.accuracy.edge_cells, 30u);
}

TEST(MapSimAccuracy, TrottingBeforeTheStaircase) {
  const TrotResult r = trottingAccuracy("staircase");
  expectTrotted(r);
  expectAccurate(r.accuracy, 0.7);
  EXPECT_GE(r.accuracy.edge_cells, 60u);
}

}  // namespace
