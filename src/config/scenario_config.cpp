#include "perceptive/config/scenario_config.hpp"

#include "perceptive/common/errors.hpp"
#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

namespace {

constexpr double kPi = 3.14159265358979323846;

SceneConfig readScene(const YamlSection& s) {
  SceneConfig scene;
  const bool has_mjcf = s.has("mjcf");
  const bool has_generator = s.has("generator");
  if (has_mjcf == has_generator) {
    s.fail("", "exactly one of 'mjcf' and 'generator'", has_mjcf ? "both" : "neither");
  }
  if (has_mjcf) {
    scene.kind = SceneConfig::Kind::kMjcf;
    scene.mjcf = s.string("mjcf");
    return scene;
  }
  const std::string generator = s.choice("generator", {"flat", "slope", "blocks", "stairs"});
  if (generator == "flat") {
    scene.kind = SceneConfig::Kind::kFlat;
  } else if (generator == "slope") {
    scene.kind = SceneConfig::Kind::kSlope;
    SlopeSceneParams& p = scene.slope;
    p.angle_rad = s.number("angle_deg", {0.0, 45.0, false, true}) * kPi / 180.0;
    p.start_x_m = s.number("start_x_m");
    p.ramp_length_m = s.number("ramp_length_m", ValueRange::positive());
    p.plateau_length_m = s.number("plateau_length_m", ValueRange::nonNegative());
    p.width_m = s.number("width_m", ValueRange::positive());
  } else if (generator == "stairs") {
    scene.kind = SceneConfig::Kind::kStairs;
    StairsSceneParams& p = scene.stairs;
    p.rise_m = s.number("rise_m", {0.0, 1.0, false, true});
    p.steps = s.integer("steps", ValueRange::closed(1, 100));
    // One riser has no tread between risers: the key may be left out.
    p.tread_m = p.steps == 1 ? s.numberOr("tread_m", p.tread_m, ValueRange::positive())
                             : s.number("tread_m", ValueRange::positive());
    p.direction = s.choice("direction", {"up", "down"}) == "up" ? StairsSceneParams::Direction::kUp
                                                                : StairsSceneParams::Direction::kDown;
    p.start_x_m = s.number("start_x_m");
    p.bottom_length_m = s.number("bottom_length_m", ValueRange::nonNegative());
    p.top_length_m = s.number("top_length_m", ValueRange::positive());
    p.width_m = s.number("width_m", ValueRange::positive());
  } else {
    scene.kind = SceneConfig::Kind::kBlocks;
    BlocksSceneParams& p = scene.blocks;
    p.seed = static_cast<std::uint32_t>(s.integer("seed", ValueRange::closed(0.0, 4294967295.0)));
    p.count = s.integer("count", ValueRange::atLeast(1));
    p.min_height_m = s.number("min_height_m", ValueRange::positive());
    p.max_height_m = s.number("max_height_m", ValueRange::atLeast(p.min_height_m));
    p.size_m = s.number("size_m", ValueRange::positive());
    p.x_min_m = s.number("x_min_m");
    p.x_max_m = s.number("x_max_m", ValueRange::above(p.x_min_m));
    p.y_min_m = s.number("y_min_m");
    p.y_max_m = s.number("y_max_m", ValueRange::above(p.y_min_m));
  }
  return scene;
}

}  // namespace

double StairsSceneParams::surfaceHeight(double x) const {
  const double end = start_x_m + length();
  if (x < start_x_m || x > end) return 0.0;
  const bool up = direction == Direction::kUp;
  // x of the first riser; riser k (0-based) is at x0 + k · tread.
  const double x0 = start_x_m + (up ? bottom_length_m : top_length_m);
  // Risers at or before x (the higher side at a riser: up counts it, down does not).
  std::int64_t passed = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double xk = x0 + static_cast<double>(k) * tread_m;
    if (up ? x >= xk : x > xk) passed = k + 1;
  }
  return up ? static_cast<double>(passed) * rise_m : static_cast<double>(steps - passed) * rise_m;
}

std::vector<ScenarioConfig> loadScenarios(const std::string& path) {
  // Scenario names are the top-level keys; YamlFile rejects a repeated key, so names are unique.
  const YamlFile file(path);
  const YamlSection root = file.root();
  const std::vector<std::string> names = root.keys();
  if (names.empty()) {
    throw ConfigError(path + ": top level: expected at least one scenario, got an empty map");
  }
  std::vector<ScenarioConfig> out;
  out.reserve(names.size());
  for (const std::string& name : names) {
    const YamlSection e = root.section(name);
    ScenarioConfig c;
    c.name = name;
    c.scene = readScene(e.section("scene"));

    const YamlSection start = e.section("start");
    c.p_W_start = Eigen::Vector3d(start.number("x"), start.number("y"),
                                  start.number("z", ValueRange::positive()));
    c.yaw_start = start.numberOr("yaw", c.yaw_start, ValueRange::closed(-kPi, kPi));

    const YamlSection goal = e.section("goal");
    c.p_W_goal_xy = Eigen::Vector2d(goal.number("x"), goal.number("y"));

    const YamlSection cmd = e.section("command");
    c.twist_command = Eigen::Vector3d(cmd.number("vx"), cmd.numberOr("vy", 0.0), cmd.numberOr("wz", 0.0));

    c.duration_s = e.number("duration_s", ValueRange::positive());
    out.push_back(c);
  }
  file.checkNoUnknownKeys();
  return out;
}

}  // namespace perceptive
