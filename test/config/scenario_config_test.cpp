// config/scenarios.yaml loads the flat, slope and blocks scenarios consistently with the robot config,
// optional keys default to 0, and malformed copies fail with exact messages.
#include "perceptive/config/scenario_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config_test_util.hpp"
#include "perceptive/config/robot_config.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

constexpr double kPi = 3.14159265358979323846;

TEST(Scenarios, ShippedFileLoads) {
  const std::vector<ScenarioConfig> s = loadScenarios(test::repoPath("config/scenarios.yaml"));
  ASSERT_EQ(s.size(), 16u);
  EXPECT_EQ(s[0].name, "flat");
  EXPECT_EQ(s[0].scene.kind, SceneConfig::Kind::kFlat);
  EXPECT_EQ(s[0].p_W_start, Eigen::Vector3d(0.0, 0.0, 0.56));
  EXPECT_EQ(s[0].yaw_start, 0.0);
  EXPECT_EQ(s[0].p_W_goal_xy, Eigen::Vector2d(5.0, 0.0));
  EXPECT_EQ(s[0].twist_command, Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_EQ(s[0].duration_s, 25.0);

  EXPECT_EQ(s[1].name, "slope");
  ASSERT_EQ(s[1].scene.kind, SceneConfig::Kind::kSlope);
  const SlopeSceneParams& slope = s[1].scene.slope;
  EXPECT_NEAR(slope.angle_rad, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(slope.start_x_m, 1.0);
  EXPECT_EQ(slope.ramp_length_m, 1.5);
  EXPECT_EQ(slope.plateau_length_m, 1.0);
  EXPECT_EQ(slope.width_m, 3.0);
  EXPECT_NEAR(std::tan(slope.angle_rad) * slope.ramp_length_m, 0.264490, 1e-6);  // rise quoted in the file

  EXPECT_EQ(s[2].name, "blocks");
  ASSERT_EQ(s[2].scene.kind, SceneConfig::Kind::kBlocks);
  const BlocksSceneParams& b = s[2].scene.blocks;
  EXPECT_EQ(b.seed, 42u);
  EXPECT_EQ(b.count, 40);
  EXPECT_EQ(b.min_height_m, 0.01);
  EXPECT_EQ(b.max_height_m, 0.05);
  EXPECT_EQ(b.size_m, 0.2);
  EXPECT_EQ(b.x_min_m, 1.0);
  EXPECT_EQ(b.x_max_m, 4.0);
  EXPECT_EQ(b.y_min_m, -1.0);
  EXPECT_EQ(b.y_max_m, 1.0);

  EXPECT_EQ(s[3].name, "step_up");
  ASSERT_EQ(s[3].scene.kind, SceneConfig::Kind::kStairs);
  const StairsSceneParams& step = s[3].scene.stairs;
  EXPECT_EQ(step.rise_m, 0.17);
  EXPECT_EQ(step.steps, 1);
  EXPECT_EQ(step.tread_m, 0.29);  // left out of the file: the default, unused for one riser
  EXPECT_EQ(step.direction, StairsSceneParams::Direction::kUp);
  EXPECT_EQ(step.start_x_m, 1.0);
  EXPECT_EQ(step.bottom_length_m, 0.0);
  EXPECT_EQ(step.top_length_m, 2.0);
  EXPECT_EQ(step.width_m, 3.0);

  EXPECT_EQ(s[4].name, "staircase");
  ASSERT_EQ(s[4].scene.kind, SceneConfig::Kind::kStairs);
  const StairsSceneParams& st = s[4].scene.stairs;
  EXPECT_EQ(st.rise_m, 0.17);
  EXPECT_EQ(st.tread_m, 0.29);
  EXPECT_EQ(st.steps, 4);
  EXPECT_EQ(st.direction, StairsSceneParams::Direction::kUp);
  EXPECT_NEAR(st.totalRise(), 0.68, 1e-15);
  EXPECT_NEAR(st.length(), 3 * 0.29 + 1.5, 1e-15);
}

TEST(Scenarios, StairsSurfaceHeightTakesTheHigherSideAtARiser) {
  StairsSceneParams p;
  p.rise_m = 0.2;
  p.tread_m = 0.25;
  p.steps = 2;
  p.start_x_m = 1.0;
  p.bottom_length_m = 0.5;
  p.top_length_m = 1.0;
  // Up: bottom floor [1.0, 1.5), risers at 1.5 and 1.75, top floor to 2.75.
  EXPECT_EQ(p.surfaceHeight(0.9), 0.0);
  EXPECT_EQ(p.surfaceHeight(1.2), 0.0);
  EXPECT_EQ(p.surfaceHeight(1.5), 0.2);
  EXPECT_EQ(p.surfaceHeight(1.74), 0.2);
  EXPECT_EQ(p.surfaceHeight(1.75), 0.4);
  EXPECT_EQ(p.surfaceHeight(2.75), 0.4);
  EXPECT_EQ(p.surfaceHeight(2.76), 0.0);
  // Down: top floor [1.0, 2.0), risers at 2.0 and 2.25, bottom floor to 2.75.
  p.direction = StairsSceneParams::Direction::kDown;
  EXPECT_EQ(p.surfaceHeight(1.0), 0.4);
  EXPECT_EQ(p.surfaceHeight(2.0), 0.4);
  EXPECT_EQ(p.surfaceHeight(2.01), 0.2);
  EXPECT_EQ(p.surfaceHeight(2.25), 0.2);
  EXPECT_EQ(p.surfaceHeight(2.26), 0.0);
}

TEST(Scenarios, StairsUnknownDirection) {
  const std::string p = mutatedConfig("scenarios.yaml", "steps: 4\n    direction: up", "steps: 4\n    direction: sideways");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'staircase.scene.direction': expected one of 'up', 'down', got 'sideways'");
}

TEST(Scenarios, StairsRiseOutOfRange) {
  const std::string p = mutatedConfig("scenarios.yaml", "rise_m: 0.17\n    steps: 1", "rise_m: 0.0\n    steps: 1");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'step_up.scene.rise_m': expected a number in (0, 1], got 0.0");
}

TEST(Scenarios, StairsZeroSteps) {
  const std::string p = mutatedConfig("scenarios.yaml", "steps: 4", "steps: 0");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'staircase.scene.steps': expected an integer in [1, 100], got 0");
}

TEST(Scenarios, StairsTreadRequiredForSeveralSteps) {
  const std::string p = mutatedConfig("scenarios.yaml", "    tread_m: 0.29\n", "");
  EXPECT_EQ(configError([&] { loadScenarios(p); }), p + ": key 'staircase.scene.tread_m': missing (expected a number > 0)");
}

TEST(Scenarios, StairsTopFloorMustHaveLength) {
  const std::string p = mutatedConfig("scenarios.yaml", "top_length_m: 1.5", "top_length_m: 0.0");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'staircase.scene.top_length_m': expected a number > 0, got 0.0");
}

TEST(Scenarios, StairsUnknownKey) {
  const std::string p = mutatedConfig("scenarios.yaml", "    tread_m: 0.29\n", "    tread_m: 0.29\n    nosing_m: 0.02\n");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'staircase.scene.nosing_m': unknown key (allowed: mjcf, generator, rise_m, steps, tread_m, "
                "direction, start_x_m, bottom_length_m, top_length_m, width_m)");
}

// Height of the terrain under the start position (the generators' closed forms; 0 for the others).
double startSurfaceHeight(const ScenarioConfig& c) {
  const double x = c.p_W_start.x();
  switch (c.scene.kind) {
    case SceneConfig::Kind::kStairs: return c.scene.stairs.surfaceHeight(x);
    case SceneConfig::Kind::kBeams: {
      for (const TerrainBox& b : beamBoxes(c.scene.beams)) {
        if (std::abs(x - b.p_W_center.x()) <= b.half_size_m.x()) return b.topHeight();
      }
      return 0.0;
    }
    case SceneConfig::Kind::kBoxes: {
      for (const TerrainBox& b : c.scene.boxes) {
        if (std::abs(x - b.p_W_center.x()) <= b.half_size_m.x() && std::abs(c.p_W_start.y() - b.p_W_center.y()) <= b.half_size_m.y()) {
          return b.topHeight();
        }
      }
      return 0.0;
    }
    default: return 0.0;
  }
}

TEST(Scenarios, ShippedScenariosAreFeasible) {
  const std::vector<ScenarioConfig> s = loadScenarios(test::repoPath("config/scenarios.yaml"));
  const RobotConfig robot = loadRobotConfig(test::repoPath("config/robot.yaml"));
  for (const ScenarioConfig& named : s) {
    // A random family with its terrain of seed 1 (start and goal are drawn with it).
    const ScenarioConfig c = drawScenario(named, 1);
    // Spawn above the standing height over the surface below (feet not in it) but within 5 cm of it.
    const double surface = startSurfaceHeight(c);
    EXPECT_GT(c.p_W_start.z() - surface, robot.nominal_base_height_m) << c.name;
    EXPECT_LT(c.p_W_start.z() - surface, robot.nominal_base_height_m + 0.05) << c.name;
    // The goal is reachable at the commanded speed within the duration.
    const double distance = (c.p_W_goal_xy - c.p_W_start.head<2>()).norm();
    EXPECT_LT(distance / c.twist_command.x(), c.duration_s) << c.name;
  }
  EXPECT_LE(s[2].scene.blocks.max_height_m, 0.05);  // "small" blocks
}

TEST(Scenarios, OptionalKeysDefaultToZero) {
  const std::string p = test::writeFixture("scenarios.yaml",
                                           "walk:\n"
                                           "  scene: {mjcf: models/anymal_c/scene_flat.xml}\n"
                                           "  start: {x: 1.0, y: -2.0, z: 0.6}\n"
                                           "  goal: {x: 3.0, y: 4.0}\n"
                                           "  command: {vx: 0.5}\n"
                                           "  duration_s: 12.5\n");
  const std::vector<ScenarioConfig> s = loadScenarios(p);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "walk");
  EXPECT_EQ(s[0].scene.kind, SceneConfig::Kind::kMjcf);
  EXPECT_EQ(s[0].scene.mjcf, "models/anymal_c/scene_flat.xml");
  EXPECT_EQ(s[0].p_W_start, Eigen::Vector3d(1.0, -2.0, 0.6));
  EXPECT_EQ(s[0].yaw_start, 0.0);
  EXPECT_EQ(s[0].p_W_goal_xy, Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(s[0].twist_command, Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_EQ(s[0].duration_s, 12.5);
}

TEST(Scenarios, SceneWithBothMjcfAndGenerator) {
  const std::string p = mutatedConfig("scenarios.yaml", "scene: {generator: flat}",
                                      "scene: {generator: flat, mjcf: a.xml}");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat.scene': expected exactly one of 'mjcf' and 'generator', got both");
}

TEST(Scenarios, SceneWithNeither) {
  const std::string p = mutatedConfig("scenarios.yaml", "scene: {generator: flat}", "scene: {}");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat.scene': expected exactly one of 'mjcf' and 'generator', got neither");
}

TEST(Scenarios, UnknownGenerator) {
  const std::string p = mutatedConfig("scenarios.yaml", "scene: {generator: flat}",
                                      "scene: {generator: spiral}");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat.scene.generator': expected one of 'flat', 'slope', 'blocks', 'stairs', 'beams', 'parkour', 'random_stairs', "
            "'random_steps', 'random_blocks', 'random_gaps', got 'spiral'");
}

TEST(Scenarios, ParameterOfAnotherGenerator) {
  const std::string p = mutatedConfig("scenarios.yaml", "scene: {generator: flat}",
                                      "scene: {generator: flat, angle_deg: 5}");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat.scene.angle_deg': unknown key (allowed: mjcf, generator)");
}

TEST(Scenarios, NegativeSeed) {
  const std::string p = mutatedConfig("scenarios.yaml", "seed: 42", "seed: -1");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'blocks.scene.seed': expected an integer in [0, 4294967295], got -1");
}

TEST(Scenarios, BlockHeightsOrdered) {
  const std::string p = mutatedConfig("scenarios.yaml", "max_height_m: 0.05", "max_height_m: 0.005");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'blocks.scene.max_height_m': expected a number >= 0.01, got 0.005");
}

TEST(Scenarios, DuplicateScenarioName) {
  const std::string p = mutatedConfig("scenarios.yaml", "\nslope:\n", "\nflat:\n");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat': duplicate key (expected each key once per map)");
}

TEST(Scenarios, GoalOfWrongLength) {
  // The goal is a map {x, y}; a sequence is a type error at that key.
  const std::string p = mutatedConfig("scenarios.yaml", "  goal: {x: 6.0, y: 0.0}", "  goal: [6.0, 0.0]");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'slope.goal': expected a map, got a sequence of 2");
}

}  // namespace
}  // namespace perceptive
