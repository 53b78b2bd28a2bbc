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
  ASSERT_EQ(s.size(), 3u);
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
}

TEST(Scenarios, ShippedScenariosAreFeasible) {
  const std::vector<ScenarioConfig> s = loadScenarios(test::repoPath("config/scenarios.yaml"));
  const RobotConfig robot = loadRobotConfig(test::repoPath("config/robot.yaml"));
  for (const ScenarioConfig& c : s) {
    // Spawn above the standing height (feet not in the ground) but within 5 cm of it.
    EXPECT_GT(c.p_W_start.z(), robot.nominal_base_height_m) << c.name;
    EXPECT_LT(c.p_W_start.z(), robot.nominal_base_height_m + 0.05) << c.name;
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
                                      "scene: {generator: stairs}");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'flat.scene.generator': expected one of 'flat', 'slope', 'blocks', got 'stairs'");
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
