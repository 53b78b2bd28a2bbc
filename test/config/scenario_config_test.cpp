// config/scenarios.yaml loads the flat, slope and blocks scenarios consistently with the robot config,
// optional keys default to 0, and malformed copies fail with exact messages. Issue #13: the beams (stair
// gap) and parkour boxes have the paper's geometry in closed form; the random families draw the same
// terrain for a seed (golden values: the draw does not depend on the standard library), different
// terrain for different seeds, and every drawn parameter within its YAML range over 200 seeds.
#include "perceptive/config/scenario_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "config_test_util.hpp"
#include "perceptive/config/robot_config.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

constexpr double kPi = 3.14159265358979323846;

TEST(Scenarios, ShippedFileLoads) {
  const std::vector<ScenarioConfig> s = loadScenarios(test::repoPath("config/scenarios.yaml"));
  ASSERT_EQ(s.size(), 17u);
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

// ---- Issue #13: paper scenes and random families.

ScenarioConfig shipped(const std::string& name) {
  for (const ScenarioConfig& s : loadScenarios(test::repoPath("config/scenarios.yaml"))) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no scenario " << name;
  return {};
}

TEST(Scenes13, StairGapBeamsAreFiveCentimetresApartWithTwelveCentimetreGaps) {
  const ScenarioConfig up = shipped("stair_gap_up");
  ASSERT_EQ(up.scene.kind, SceneConfig::Kind::kBeams);
  const std::vector<TerrainBox> b = beamBoxes(up.scene.beams);
  ASSERT_EQ(b.size(), 5u);
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double x0 = b[k].p_W_center.x() - b[k].half_size_m.x();
    EXPECT_NEAR(x0, 1.0 + 0.24 * static_cast<double>(k), 1e-12) << k;       // shifted 0.24 m
    EXPECT_NEAR(b[k].topHeight(), 0.05 * static_cast<double>(k + 1), 1e-12) << k;  // 0.05 m higher
    EXPECT_NEAR(b[k].p_W_center.z() - b[k].half_size_m.z(), 0.0, 1e-15) << k;  // solid down to the ground
    EXPECT_NEAR(2.0 * b[k].half_size_m.y(), 3.0, 1e-15);
    EXPECT_NEAR(2.0 * b[k].half_size_m.x(), k < 4 ? 0.12 : 2.0, 1e-12) << k;  // the last one: the platform
    if (k > 0) {
      const double gap = x0 - (b[k - 1].p_W_center.x() + b[k - 1].half_size_m.x());
      EXPECT_NEAR(gap, 0.12, 1e-12) << k;
    }
  }
  EXPECT_EQ(b[4].name, "beam_platform");
  EXPECT_NEAR(up.scene.beams.topHeight(), 0.25, 1e-15);
  // Start on the floor 1 m before the first beam, goal on the platform (front feet 0.36 m ahead: x 3.36 < 3.96).
  EXPECT_LT(up.p_W_start.x() + 0.5, 1.0);
  EXPECT_GT(up.p_W_goal_xy.x() - 0.5, 1.96);
  EXPECT_LT(up.p_W_goal_xy.x() + 0.5, 3.96);

  // Down is the mirror image: the platform x 0..2 first, then tops 0.20 .. 0.05.
  const ScenarioConfig down = shipped("stair_gap_down");
  const std::vector<TerrainBox> d = beamBoxes(down.scene.beams);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].name, "beam_platform");
  EXPECT_NEAR(d[0].p_W_center.x() - d[0].half_size_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(d[0].p_W_center.x() + d[0].half_size_m.x(), 2.0, 1e-12);
  for (std::size_t k = 1; k < 5; ++k) {
    EXPECT_NEAR(d[k].topHeight(), 0.25 - 0.05 * static_cast<double>(k), 1e-12) << k;
    EXPECT_NEAR(d[k].p_W_center.x() - d[k].half_size_m.x(), 2.0 + 0.12 + 0.24 * static_cast<double>(k - 1), 1e-12);
  }
  EXPECT_NEAR(down.p_W_start.z(), 0.25 + 0.56, 1e-12);  // on the top
  EXPECT_GT(down.p_W_goal_xy.x() - 0.5, 2.96);           // past the last beam
}

TEST(Scenes13, PaperStairwaysAndSteps) {
  struct Case { const char* name; double rise; StairsSceneParams::Direction dir; std::int64_t steps; };
  const auto kUp = StairsSceneParams::Direction::kUp, kDown = StairsSceneParams::Direction::kDown;
  for (const Case& c : {Case{"stairs_moderate_up", 0.10, kUp, 12}, Case{"stairs_moderate_down", 0.10, kDown, 12},
                        Case{"stairs_steep_up", 0.17, kUp, 12}, Case{"stairs_steep_down", 0.17, kDown, 12},
                        Case{"step_up", 0.17, kUp, 1}, Case{"step_down", 0.17, kDown, 1}}) {
    const ScenarioConfig s = shipped(c.name);
    ASSERT_EQ(s.scene.kind, SceneConfig::Kind::kStairs) << c.name;
    const StairsSceneParams& p = s.scene.stairs;
    EXPECT_EQ(p.rise_m, c.rise) << c.name;
    EXPECT_EQ(p.steps, c.steps) << c.name;
    EXPECT_EQ(p.direction, c.dir) << c.name;
    if (c.steps > 1) {
      EXPECT_EQ(p.tread_m, 0.29) << c.name;
    }
    // The trial covers the whole flight: start and goal on the floors at either end, with the whole
    // robot (±0.5 m) on them; a down trial starts on the top.
    const double top = p.totalRise();
    const double start_surface = p.surfaceHeight(s.p_W_start.x());
    EXPECT_EQ(p.surfaceHeight(s.p_W_start.x() - 0.5), start_surface) << c.name;
    EXPECT_EQ(p.surfaceHeight(s.p_W_start.x() + 0.5), start_surface) << c.name;
    EXPECT_EQ(p.surfaceHeight(s.p_W_goal_xy.x() - 0.5), p.surfaceHeight(s.p_W_goal_xy.x() + 0.5)) << c.name;
    EXPECT_NEAR(start_surface, c.dir == kUp ? 0.0 : top, 1e-12) << c.name;
    EXPECT_NEAR(p.surfaceHeight(s.p_W_goal_xy.x()), c.dir == kUp ? top : 0.0, 1e-12) << c.name;
    EXPECT_NEAR(s.p_W_start.z(), start_surface + 0.56, 1e-12) << c.name;
  }
}

TEST(Scenes13, ParkourPlatformSlopeAndLooseBricks) {
  const ScenarioConfig s = shipped("parkour");
  ASSERT_EQ(s.scene.kind, SceneConfig::Kind::kParkour);
  const ParkourSceneParams& p = s.scene.parkour;
  const std::vector<TerrainBox> boxes = parkourBoxes(p);
  ASSERT_EQ(boxes.size(), 15u + 2u);
  int loose = 0;
  for (std::size_t i = 0; i < 15; ++i) {
    const TerrainBox& b = boxes[i];
    EXPECT_TRUE(b.loose);
    loose += b.loose ? 1 : 0;
    EXPECT_EQ(b.mass_kg, 2.0);
    EXPECT_EQ(b.friction, 0.7);
    EXPECT_NEAR(b.p_W_center.z(), 0.0325, 1e-15);  // lying on the ground
    EXPECT_LE(std::abs(b.yaw_rad), 20.0 * kPi / 180.0);
    EXPECT_GE(b.p_W_center.x(), 1.0);
    EXPECT_LE(b.p_W_center.x(), 2.05);
    for (std::size_t j = 0; j < i; ++j) {  // never overlapping: centres farther apart than the diagonal
      EXPECT_GT((b.p_W_center - boxes[j].p_W_center).norm(), std::hypot(0.22, 0.11)) << i << " " << j;
    }
  }
  EXPECT_EQ(loose, 15);
  const TerrainBox& platform = boxes[15];
  EXPECT_EQ(platform.name, "platform");
  EXPECT_FALSE(platform.loose);
  EXPECT_NEAR(platform.topHeight(), 0.22, 1e-15);
  const TerrainBox& ramp = boxes[16];
  EXPECT_EQ(ramp.name, "ramp");
  EXPECT_NEAR(ramp.pitch_rad, std::atan2(0.22, 1.2), 1e-15);
  EXPECT_GT(s.p_W_goal_xy.x() - 0.5, p.endX());  // goal past the ramp, on the ground
}

// The families of config/scenarios.yaml.
std::vector<ScenarioConfig> families() {
  std::vector<ScenarioConfig> out;
  for (const ScenarioConfig& s : loadScenarios(test::repoPath("config/scenarios.yaml"))) {
    if (s.scene.isRandomFamily()) out.push_back(s);
  }
  return out;
}

// A text of everything drawn (bit-exact: hexfloat).
std::string describe(const ScenarioConfig& c) {
  std::ostringstream o;
  o << std::hexfloat << static_cast<int>(c.scene.kind) << " " << c.p_W_start.transpose() << " "
    << c.p_W_goal_xy.transpose();
  if (c.scene.kind == SceneConfig::Kind::kStairs) {
    const StairsSceneParams& p = c.scene.stairs;
    o << " " << p.rise_m << " " << p.tread_m << " " << p.steps << " " << static_cast<int>(p.direction);
  }
  for (const TerrainBox& b : c.scene.boxes) o << " " << b.name << " " << b.p_W_center.transpose() << " " << b.half_size_m.transpose();
  return o.str();
}

TEST(RandomFamilies, ShippedFamiliesLoadWithTheirRanges) {
  const std::vector<ScenarioConfig> f = families();
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].name, "random_stairs");
  const RandomStairsFamily& st = f[0].scene.random_stairs;
  EXPECT_EQ(st.rise_m.lo, 0.08);
  EXPECT_EQ(st.rise_m.hi, 0.18);
  EXPECT_EQ(st.tread_m.lo, 0.25);
  EXPECT_EQ(st.tread_m.hi, 0.35);
  EXPECT_EQ(st.steps_min, 4);
  EXPECT_EQ(st.steps_max, 12);
  EXPECT_EQ(st.direction, RandomDirection::kEither);
  EXPECT_EQ(f[1].name, "random_steps");
  EXPECT_EQ(f[1].scene.random_steps.height_m.lo, 0.05);
  EXPECT_EQ(f[1].scene.random_steps.height_m.hi, 0.22);
  EXPECT_EQ(f[2].name, "random_blocks");
  EXPECT_EQ(f[2].scene.random_blocks.size_m.lo, 0.3);
  EXPECT_EQ(f[2].scene.random_blocks.size_m.hi, 0.5);
  EXPECT_EQ(f[2].scene.random_blocks.height_m.lo, 0.02);
  EXPECT_EQ(f[2].scene.random_blocks.height_m.hi, 0.12);
  EXPECT_EQ(f[3].name, "random_gaps");
  EXPECT_EQ(f[3].scene.random_gaps.gap_m.hi, 0.15);
}

TEST(RandomFamilies, SameSeedSameTerrainDifferentSeedsDiffer) {
  for (const ScenarioConfig& f : families()) {
    std::vector<std::string> seen;
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      const std::string a = describe(drawScenario(f, seed));
      EXPECT_EQ(a, describe(drawScenario(f, seed))) << f.name << " seed " << seed;
      for (const std::string& b : seen) EXPECT_NE(a, b) << f.name << " seed " << seed;
      seen.push_back(a);
    }
  }
  // A scenario that is not a family is returned unchanged.
  EXPECT_EQ(describe(drawScenario(shipped("staircase"), 3)), describe(shipped("staircase")));
}

// Golden draws of seed 1 and 2 (mt19937_64 and the mapping of drawScenario are fully specified, so these
// hold on every machine and standard library).
TEST(RandomFamilies, DrawIsTheSameOnEveryMachine) {
  const std::vector<ScenarioConfig> f = families();
  const ScenarioConfig st1 = drawScenario(f[0], 1), st2 = drawScenario(f[0], 2);
  EXPECT_EQ(st1.scene.stairs.direction, StairsSceneParams::Direction::kDown);
  EXPECT_EQ(st1.scene.stairs.steps, 5);
  EXPECT_EQ(st1.scene.stairs.rise_m, 0.1251214903844538);
  EXPECT_EQ(st1.scene.stairs.tread_m, 0.25210242284167272);
  EXPECT_EQ(st2.scene.stairs.direction, StairsSceneParams::Direction::kUp);
  EXPECT_EQ(st2.scene.stairs.steps, 11);
  EXPECT_EQ(st2.scene.stairs.rise_m, 0.15838204654021482);
  EXPECT_EQ(st2.scene.stairs.tread_m, 0.34253171001154076);
  EXPECT_EQ(drawScenario(f[1], 1).scene.stairs.rise_m, 0.07318919618225353);
  EXPECT_EQ(drawScenario(f[1], 2).scene.stairs.rise_m, 0.19454014372788769);
  const ScenarioConfig bl = drawScenario(f[2], 1);
  ASSERT_EQ(bl.scene.boxes.size(), 24u);
  EXPECT_EQ(bl.scene.boxes[1].p_W_center.x(), 1.2512382775217583);
  EXPECT_EQ(bl.scene.boxes[1].topHeight(), 0.027442504007116668);
  const ScenarioConfig g1 = drawScenario(f[3], 1), g2 = drawScenario(f[3], 2);
  EXPECT_EQ(g1.scene.boxes.size(), 29u);  // stepping stones
  EXPECT_EQ(g2.scene.boxes.size(), 10u);  // entry, 8 beams, exit
  EXPECT_EQ(g1.p_W_goal_xy.x(), 3.6211998144415491);
  EXPECT_EQ(g2.p_W_start.z(), 0.75036040261939951);
}

TEST(RandomFamilies, EveryDrawnParameterLiesInItsRangeOver200Seeds) {
  const std::vector<ScenarioConfig> f = families();
  constexpr int kSeeds = 200;
  // random_stairs: rise, tread, steps in range; both directions drawn; the draws span their ranges.
  {
    const RandomStairsFamily& fam = f[0].scene.random_stairs;
    double rise_lo = 1, rise_hi = 0, tread_lo = 1, tread_hi = 0;
    std::int64_t steps_lo = 100, steps_hi = 0;
    int down = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const ScenarioConfig c = drawScenario(f[0], static_cast<std::uint64_t>(seed));
      ASSERT_EQ(c.scene.kind, SceneConfig::Kind::kStairs);
      const StairsSceneParams& p = c.scene.stairs;
      EXPECT_TRUE(fam.rise_m.contains(p.rise_m)) << seed << " " << p.rise_m;
      EXPECT_TRUE(fam.tread_m.contains(p.tread_m)) << seed << " " << p.tread_m;
      EXPECT_GE(p.steps, 4);
      EXPECT_LE(p.steps, 12);
      rise_lo = std::min(rise_lo, p.rise_m), rise_hi = std::max(rise_hi, p.rise_m);
      tread_lo = std::min(tread_lo, p.tread_m), tread_hi = std::max(tread_hi, p.tread_m);
      steps_lo = std::min(steps_lo, p.steps), steps_hi = std::max(steps_hi, p.steps);
      const bool is_down = p.direction == StairsSceneParams::Direction::kDown;
      down += is_down ? 1 : 0;
      // Start on flat ground (the whole robot, ±0.5 m), on the top going down; goal past the last riser.
      const double top = p.totalRise();
      for (const double dx : {-0.5, 0.0, 0.5}) {
        EXPECT_NEAR(p.surfaceHeight(c.p_W_start.x() + dx), is_down ? top : 0.0, 1e-12) << seed;
        EXPECT_NEAR(p.surfaceHeight(c.p_W_goal_xy.x() + dx), is_down ? 0.0 : top, 1e-12) << seed;
      }
      EXPECT_NEAR(c.p_W_start.z(), (is_down ? top : 0.0) + 0.56, 1e-12);
    }
    EXPECT_LT(rise_lo, 0.08 + 0.005);
    EXPECT_GT(rise_hi, 0.18 - 0.005);
    EXPECT_LT(tread_lo, 0.25 + 0.005);
    EXPECT_GT(tread_hi, 0.35 - 0.005);
    EXPECT_EQ(steps_lo, 4);
    EXPECT_EQ(steps_hi, 12);
    EXPECT_GT(down, 70);  // binomial(200, 1/2): 100 ± 7
    EXPECT_LT(down, 130);
  }
  // random_steps: one riser of 0.05..0.22 m, up and down.
  {
    double lo = 1, hi = 0;
    int down = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const ScenarioConfig c = drawScenario(f[1], static_cast<std::uint64_t>(seed));
      const StairsSceneParams& p = c.scene.stairs;
      EXPECT_EQ(p.steps, 1);
      EXPECT_GE(p.rise_m, 0.05);
      EXPECT_LE(p.rise_m, 0.22);
      lo = std::min(lo, p.rise_m), hi = std::max(hi, p.rise_m);
      const bool is_down = p.direction == StairsSceneParams::Direction::kDown;
      down += is_down ? 1 : 0;
      for (const double dx : {-0.5, 0.0, 0.5}) {
        EXPECT_NEAR(p.surfaceHeight(c.p_W_start.x() + dx), is_down ? p.rise_m : 0.0, 1e-12) << seed;
        EXPECT_NEAR(p.surfaceHeight(c.p_W_goal_xy.x() + dx), is_down ? 0.0 : p.rise_m, 1e-12) << seed;
      }
    }
    EXPECT_LT(lo, 0.05 + 0.005);
    EXPECT_GT(hi, 0.22 - 0.005);
    EXPECT_GT(down, 70);
    EXPECT_LT(down, 130);
  }
  // random_blocks: 6 x 4 blocks, each 0.3..0.5 m along x and y, 0.02..0.12 m high, on the ground, inside its
  // 0.5 m cell of the field x 1..4, |y| <= 1; start and goal off the field.
  {
    double h_lo = 1, h_hi = 0, s_lo = 1, s_hi = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const ScenarioConfig c = drawScenario(f[2], static_cast<std::uint64_t>(seed));
      ASSERT_EQ(c.scene.boxes.size(), 24u);
      for (std::size_t n = 0; n < 24; ++n) {
        const TerrainBox& b = c.scene.boxes[n];
        const double sx = 2 * b.half_size_m.x(), sy = 2 * b.half_size_m.y(), h = b.topHeight();
        EXPECT_TRUE(sx >= 0.3 && sx <= 0.5 && sy >= 0.3 && sy <= 0.5) << seed << " " << n;
        EXPECT_TRUE(h >= 0.02 && h <= 0.12) << seed << " " << n << " " << h;
        EXPECT_NEAR(b.p_W_center.z() - b.half_size_m.z(), 0.0, 1e-15);
        const double cell_x0 = 1.0 + 0.5 * static_cast<double>(n / 4), cell_y0 = -1.0 + 0.5 * static_cast<double>(n % 4);
        EXPECT_GE(b.p_W_center.x() - b.half_size_m.x(), cell_x0 - 1e-12) << seed << " " << n;
        EXPECT_LE(b.p_W_center.x() + b.half_size_m.x(), cell_x0 + 0.5 + 1e-12) << seed << " " << n;
        EXPECT_GE(b.p_W_center.y() - b.half_size_m.y(), cell_y0 - 1e-12) << seed << " " << n;
        EXPECT_LE(b.p_W_center.y() + b.half_size_m.y(), cell_y0 + 0.5 + 1e-12) << seed << " " << n;
        h_lo = std::min(h_lo, h), h_hi = std::max(h_hi, h), s_lo = std::min(s_lo, sx), s_hi = std::max(s_hi, sx);
      }
      EXPECT_EQ(c.p_W_start, Eigen::Vector3d(0.0, 0.0, 0.56));
      EXPECT_EQ(c.p_W_goal_xy, Eigen::Vector2d(5.0, 0.0));  // 1 m past the field's end at x = 4
    }
    EXPECT_LT(h_lo, 0.02 + 0.001);
    EXPECT_GT(h_hi, 0.12 - 0.001);
    EXPECT_LT(s_lo, 0.3 + 0.001);
    EXPECT_GT(s_hi, 0.5 - 0.001);
  }
  // random_gaps: 4..8 beams (or rows of stones), gaps 0.05..0.15 m in x (and between stones in y), depths
  // 0.2..0.4 m, tops H ± 0.03 with H in 0.10..0.20 m; start on the entry, goal on the exit platform.
  {
    int with_stones = 0;
    double gap_lo = 1, gap_hi = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const ScenarioConfig c = drawScenario(f[3], static_cast<std::uint64_t>(seed));
      const std::vector<TerrainBox>& b = c.scene.boxes;
      ASSERT_GE(b.size(), 6u);
      const TerrainBox& entry = b.front();
      const TerrainBox& exit = b.back();
      ASSERT_EQ(entry.name, "gap_entry");
      ASSERT_EQ(exit.name, "gap_exit");
      const double H = entry.topHeight();
      EXPECT_TRUE(H >= 0.10 && H <= 0.20) << seed;
      EXPECT_EQ(exit.topHeight(), H);
      EXPECT_NEAR(c.p_W_start.z(), H + 0.56, 1e-12);
      // Whole robot on the entry platform at the start, and on the exit platform at the goal.
      EXPECT_LE(c.p_W_start.x() + 0.5, entry.p_W_center.x() + entry.half_size_m.x());
      EXPECT_GE(c.p_W_start.x() - 0.5, entry.p_W_center.x() - entry.half_size_m.x());
      EXPECT_GE(c.p_W_goal_xy.x() - 0.5, exit.p_W_center.x() - exit.half_size_m.x());
      EXPECT_LE(c.p_W_goal_xy.x() + 0.5, exit.p_W_center.x() + exit.half_size_m.x());
      // Beams: consecutive x intervals separated by a gap in range.
      double prev_x1 = entry.p_W_center.x() + entry.half_size_m.x();
      int beams = 0;
      bool stones = false;
      for (std::size_t i = 1; i + 1 < b.size(); ++i) {
        const double x0 = b[i].p_W_center.x() - b[i].half_size_m.x();
        const double depth = 2 * b[i].half_size_m.x();
        const bool same_beam = i > 1 && std::abs(x0 - (b[i - 1].p_W_center.x() - b[i - 1].half_size_m.x())) < 1e-12;
        if (same_beam) {
          stones = true;
          const double gap_y = (b[i].p_W_center.y() - b[i].half_size_m.y()) - (b[i - 1].p_W_center.y() + b[i - 1].half_size_m.y());
          EXPECT_TRUE(gap_y >= 0.05 - 1e-12 && gap_y <= 0.15 + 1e-12) << seed << " " << gap_y;
          EXPECT_EQ(b[i].topHeight(), b[i - 1].topHeight());
        } else {
          ++beams;
          const double gap = x0 - prev_x1;
          EXPECT_TRUE(gap >= 0.05 - 1e-12 && gap <= 0.15 + 1e-12) << seed << " " << gap;
          gap_lo = std::min(gap_lo, gap), gap_hi = std::max(gap_hi, gap);
          prev_x1 = x0 + depth;
        }
        EXPECT_TRUE(depth >= 0.2 - 1e-12 && depth <= 0.4 + 1e-12) << seed;
        EXPECT_LE(std::abs(b[i].topHeight() - H), 0.03 + 1e-12) << seed;
        if (stones) {
          const double w = 2 * b[i].half_size_m.y();
          EXPECT_TRUE(w >= 0.3 - 1e-12 && w <= 0.5 + 1e-12) << seed << " " << w;
        }
      }
      const double last_gap = (exit.p_W_center.x() - exit.half_size_m.x()) - prev_x1;
      EXPECT_TRUE(last_gap >= 0.05 - 1e-12 && last_gap <= 0.15 + 1e-12) << seed;
      EXPECT_GE(beams, 4) << seed;
      EXPECT_LE(beams, 8) << seed;
      with_stones += stones ? 1 : 0;
    }
    EXPECT_GT(with_stones, 70);
    EXPECT_LT(with_stones, 130);
    EXPECT_LT(gap_lo, 0.05 + 0.002);
    EXPECT_GT(gap_hi, 0.15 - 0.002);
  }
}

TEST(RandomFamilies, RangeWithLoAboveHi) {
  const std::string p = mutatedConfig("scenarios.yaml", "rise_m: [0.08, 0.18]", "rise_m: [0.18, 0.08]");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'random_stairs.scene.rise_m': expected [lo, hi] with lo <= hi, got [0.18, 0.08]");
}

TEST(RandomFamilies, StartIsDrawnNotGiven) {
  const std::string p = test::writeFixture("scenarios.yaml",
                                           "steps:\n"
                                           "  scene: {generator: random_steps, height_m: [0.05, 0.22], direction: up,\n"
                                           "          floor_length_m: 2.0, start_x_m: 1.0, approach_m: 1.0,\n"
                                           "          goal_past_m: 0.8, width_m: 3.0}\n"
                                           "  start: {x: 0.0, y: 0.0, z: 0.56}\n"
                                           "  command: {vx: 0.3}\n"
                                           "  duration_s: 20.0\n");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'steps.start': expected no start or goal for a random family (drawn with the terrain), got one");
}

TEST(RandomFamilies, FloorTooShortForTheRobot) {
  const std::string p = test::writeFixture("scenarios.yaml",
                                           "steps:\n"
                                           "  scene: {generator: random_steps, height_m: [0.05, 0.22], direction: up,\n"
                                           "          floor_length_m: 1.0, start_x_m: 1.0, approach_m: 1.0,\n"
                                           "          goal_past_m: 0.8, width_m: 3.0}\n"
                                           "  command: {vx: 0.3}\n"
                                           "  duration_s: 20.0\n");
  EXPECT_EQ(configError([&] { loadScenarios(p); }),
            p + ": key 'steps.scene.floor_length_m': expected a number >= 1.5, got 1.0");
}

}  // namespace
}  // namespace perceptive
