#include "perceptive/config/scenario_config.hpp"

#include <array>
#include <algorithm>
#include <cmath>
#include <random>

#include "perceptive/common/errors.hpp"
#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

namespace {

constexpr double kPi = 3.14159265358979323846;

using Direction = StairsSceneParams::Direction;

// [lo, hi] from a sequence of two numbers, each within `each`, lo <= hi.
ParamRange readRange(const YamlSection& s, const std::string& key, ValueRange each) {
  const std::array<double, 2> v = s.numbers<2>(key, each);
  if (v[0] > v[1]) {
    s.fail(key, "[lo, hi] with lo <= hi",
           "[" + YamlSection::formatNumber(v[0]) + ", " + YamlSection::formatNumber(v[1]) + "]");
  }
  return {v[0], v[1]};
}

// Integer range [lo, hi] from a sequence of two integers within `each`.
void readIntRange(const YamlSection& s, const std::string& key, ValueRange each, std::int64_t& lo,
                  std::int64_t& hi) {
  const ParamRange r = readRange(s, key, each);
  if (r.lo != std::floor(r.lo) || r.hi != std::floor(r.hi)) {
    s.fail(key, "a sequence of 2 integers",
           "[" + YamlSection::formatNumber(r.lo) + ", " + YamlSection::formatNumber(r.hi) + "]");
  }
  lo = static_cast<std::int64_t>(r.lo);
  hi = static_cast<std::int64_t>(r.hi);
}

Direction readDirection(const YamlSection& s) {
  return s.choice("direction", {"up", "down"}) == "up" ? Direction::kUp : Direction::kDown;
}

RandomDirection readRandomDirection(const YamlSection& s) {
  const std::string d = s.choice("direction", {"up", "down", "either"});
  return d == "up" ? RandomDirection::kUp : d == "down" ? RandomDirection::kDown : RandomDirection::kEither;
}

RandomLayout readLayout(const YamlSection& s) {
  RandomLayout l;
  l.start_x_m = s.number("start_x_m");
  l.approach_m = s.number("approach_m", ValueRange::positive());
  l.goal_past_m = s.number("goal_past_m", ValueRange::positive());
  l.start_clearance_m = s.numberOr("start_clearance_m", l.start_clearance_m, ValueRange::positive());
  l.width_m = s.number("width_m", ValueRange::positive());
  return l;
}

// A floor the robot starts or ends on must hold it: at least 0.5 m beyond the start / goal base position.
double readFloorLength(const YamlSection& s, const std::string& key, const RandomLayout& l) {
  return s.number(key, ValueRange::atLeast(std::max(l.approach_m, l.goal_past_m) + 0.5));
}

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
  const std::string generator =
      s.choice("generator", {"flat", "slope", "blocks", "stairs", "beams", "parkour", "random_stairs",
                             "random_steps", "random_blocks", "random_gaps"});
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
    p.direction = readDirection(s);
    p.start_x_m = s.number("start_x_m");
    p.bottom_length_m = s.number("bottom_length_m", ValueRange::nonNegative());
    p.top_length_m = s.number("top_length_m", ValueRange::positive());
    p.width_m = s.number("width_m", ValueRange::positive());
  } else if (generator == "beams") {
    scene.kind = SceneConfig::Kind::kBeams;
    BeamsSceneParams& p = scene.beams;
    p.count = s.integer("count", ValueRange::closed(2, 100));
    p.depth_m = s.number("depth_m", ValueRange::positive());
    p.pitch_m = s.number("pitch_m", ValueRange::atLeast(p.depth_m));
    p.first_height_m = s.number("first_height_m", ValueRange::positive());
    p.rise_m = s.number("rise_m", ValueRange::nonNegative());
    p.platform_length_m = s.number("platform_length_m", ValueRange::atLeast(p.depth_m));
    p.direction = readDirection(s);
    p.start_x_m = s.number("start_x_m");
    p.width_m = s.number("width_m", ValueRange::positive());
  } else if (generator == "parkour") {
    scene.kind = SceneConfig::Kind::kParkour;
    ParkourSceneParams& p = scene.parkour;
    p.seed = static_cast<std::uint64_t>(s.integer("seed", ValueRange::closed(0.0, 9007199254740992.0)));
    p.bricks_x_m = s.number("bricks_x_m");
    p.brick_rows = s.integer("brick_rows", ValueRange::closed(1, 100));
    p.brick_columns = s.integer("brick_columns", ValueRange::closed(1, 100));
    p.brick_size_m = s.vector3("brick_size_m", ValueRange::positive());
    p.brick_jitter_m = s.number("brick_jitter_m", ValueRange::nonNegative());
    // Bricks never overlap: half the footprint diagonal plus the offset stays inside half a cell.
    const double half_diagonal = 0.5 * std::hypot(p.brick_size_m.x(), p.brick_size_m.y());
    p.brick_pitch_m = s.number("brick_pitch_m", ValueRange::atLeast(2.0 * (half_diagonal + p.brick_jitter_m)));
    p.brick_max_yaw_rad = s.number("brick_max_yaw_deg", ValueRange::closed(0.0, 180.0)) * kPi / 180.0;
    p.brick_mass_kg = s.number("brick_mass_kg", ValueRange::positive());
    p.brick_friction = s.number("brick_friction", ValueRange::positive());
    p.platform_x_m = s.number(
        "platform_x_m", ValueRange::atLeast(p.bricks_x_m + static_cast<double>(p.brick_rows) * p.brick_pitch_m));
    p.platform_length_m = s.number("platform_length_m", ValueRange::positive());
    p.platform_height_m = s.number("platform_height_m", ValueRange::positive());
    p.slope_length_m = s.number("slope_length_m", ValueRange::positive());
    p.width_m = s.number("width_m", ValueRange::positive());
  } else if (generator == "random_stairs") {
    scene.kind = SceneConfig::Kind::kRandomStairs;
    RandomStairsFamily& f = scene.random_stairs;
    f.rise_m = readRange(s, "rise_m", {0.0, 1.0, false, true});
    f.tread_m = readRange(s, "tread_m", ValueRange::positive());
    readIntRange(s, "steps", ValueRange::closed(1, 100), f.steps_min, f.steps_max);
    f.direction = readRandomDirection(s);
    f.layout = readLayout(s);
    f.floor_length_m = readFloorLength(s, "floor_length_m", f.layout);
  } else if (generator == "random_steps") {
    scene.kind = SceneConfig::Kind::kRandomSteps;
    RandomStepsFamily& f = scene.random_steps;
    f.height_m = readRange(s, "height_m", {0.0, 1.0, false, true});
    f.direction = readRandomDirection(s);
    f.layout = readLayout(s);
    f.floor_length_m = readFloorLength(s, "floor_length_m", f.layout);
  } else if (generator == "random_blocks") {
    scene.kind = SceneConfig::Kind::kRandomBlocks;
    RandomBlocksFamily& f = scene.random_blocks;
    f.size_m = readRange(s, "size_m", ValueRange::positive());
    f.height_m = readRange(s, "height_m", ValueRange::positive());
    f.cell_m = s.number("cell_m", ValueRange::atLeast(f.size_m.hi));
    f.field_length_m = s.number("field_length_m", ValueRange::atLeast(f.cell_m));
    f.layout = readLayout(s);
  } else if (generator == "random_gaps") {
    scene.kind = SceneConfig::Kind::kRandomGaps;
    RandomGapsFamily& f = scene.random_gaps;
    f.gap_m = readRange(s, "gap_m", ValueRange::positive());
    f.depth_m = readRange(s, "depth_m", ValueRange::positive());
    f.height_m = readRange(s, "height_m", ValueRange::positive());
    f.height_jitter_m = s.number("height_jitter_m", ValueRange::halfOpen(0.0, f.height_m.lo));
    readIntRange(s, "count", ValueRange::closed(1, 100), f.count_min, f.count_max);
    f.stones_probability = s.number("stones_probability", ValueRange::unitInterval());
    f.stone_width_m = readRange(s, "stone_width_m", ValueRange::positive());
    f.layout = readLayout(s);
    f.platform_length_m = readFloorLength(s, "platform_length_m", f.layout);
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

// The uniform mapping of drawScenario (see its comment): identical on every standard library.
class SceneRng {
 public:
  explicit SceneRng(std::uint64_t seed) : g_(seed) {}
  double unit() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  double uniform(const ParamRange& r) { return uniform(r.lo, r.hi); }
  std::int64_t integer(std::int64_t a, std::int64_t b) {
    const double n = static_cast<double>(b - a + 1);
    return std::min(b, a + static_cast<std::int64_t>(std::floor(unit() * n)));
  }
  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937_64 g_;
};

Direction drawDirection(RandomDirection d, SceneRng& rng) {
  if (d == RandomDirection::kUp) return Direction::kUp;
  if (d == RandomDirection::kDown) return Direction::kDown;
  return rng.chance(0.5) ? Direction::kDown : Direction::kUp;
}

// A box standing on the ground (z from 0 to top) over x ∈ [x0, x1], y ∈ [y0, y1].
TerrainBox groundBox(const std::string& name, double x0, double x1, double y0, double y1, double top) {
  TerrainBox b;
  b.name = name;
  b.p_W_center = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * top);
  b.half_size_m = Eigen::Vector3d(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * top);
  return b;
}

// A flight (stairs or one step) drawn into c: start before the first riser (on the top floor going
// down), goal after the last riser.
void placeFlight(const StairsSceneParams& p, const RandomLayout& l, ScenarioConfig& c) {
  const bool up = p.direction == Direction::kUp;
  const double x_first = p.start_x_m + (up ? p.bottom_length_m : p.top_length_m);
  const double x_last = x_first + static_cast<double>(p.steps - 1) * p.tread_m;
  c.scene.kind = SceneConfig::Kind::kStairs;
  c.scene.stairs = p;
  c.p_W_start = Eigen::Vector3d(x_first - l.approach_m, 0.0, (up ? 0.0 : p.totalRise()) + l.start_clearance_m);
  c.p_W_goal_xy = Eigen::Vector2d(x_last + l.goal_past_m, 0.0);
}

/// A flight from values already drawn (the draw order of the callers is the families' documented one).
void placeDrawnFlight(Direction direction, std::int64_t steps, double rise_m, double tread_m,
                      const RandomLayout& layout, double floor_length_m, ScenarioConfig& c) {
  StairsSceneParams p;
  p.direction = direction;
  p.steps = steps;
  p.rise_m = rise_m;
  p.tread_m = tread_m;
  p.start_x_m = layout.start_x_m;
  p.bottom_length_m = 0.0;
  p.top_length_m = floor_length_m;
  p.width_m = layout.width_m;
  placeFlight(p, layout, c);
}

void drawStairs(const RandomStairsFamily& f, SceneRng& rng, ScenarioConfig& c) {
  const Direction direction = drawDirection(f.direction, rng);
  const std::int64_t steps = rng.integer(f.steps_min, f.steps_max);
  const double rise = rng.uniform(f.rise_m);
  const double tread = rng.uniform(f.tread_m);
  placeDrawnFlight(direction, steps, rise, tread, f.layout, f.floor_length_m, c);
}

void drawSteps(const RandomStepsFamily& f, SceneRng& rng, ScenarioConfig& c) {
  const Direction direction = drawDirection(f.direction, rng);
  const double rise = rng.uniform(f.height_m);
  placeDrawnFlight(direction, 1, rise, StairsSceneParams{}.tread_m, f.layout, f.floor_length_m, c);
}

void drawBlocks(const RandomBlocksFamily& f, SceneRng& rng, ScenarioConfig& c) {
  const RandomLayout& l = f.layout;
  const std::int64_t nx = std::max<std::int64_t>(1, std::llround(f.field_length_m / f.cell_m));
  const std::int64_t ny = std::max<std::int64_t>(1, std::llround(l.width_m / f.cell_m));
  const double y_min = -0.5 * static_cast<double>(ny) * f.cell_m;
  c.scene.kind = SceneConfig::Kind::kBoxes;
  c.scene.boxes.clear();
  for (std::int64_t i = 0; i < nx; ++i) {
    for (std::int64_t j = 0; j < ny; ++j) {
      const double sx = rng.uniform(f.size_m);
      const double sy = rng.uniform(f.size_m);
      const double h = rng.uniform(f.height_m);
      const double x0 = l.start_x_m + static_cast<double>(i) * f.cell_m + rng.uniform(0.0, f.cell_m - sx);
      const double y0 = y_min + static_cast<double>(j) * f.cell_m + rng.uniform(0.0, f.cell_m - sy);
      c.scene.boxes.push_back(
          groundBox("block_" + std::to_string(c.scene.boxes.size()), x0, x0 + sx, y0, y0 + sy, h));
    }
  }
  c.p_W_start = Eigen::Vector3d(l.start_x_m - l.approach_m, 0.0, l.start_clearance_m);
  c.p_W_goal_xy = Eigen::Vector2d(l.start_x_m + static_cast<double>(nx) * f.cell_m + l.goal_past_m, 0.0);
}

void drawGaps(const RandomGapsFamily& f, SceneRng& rng, ScenarioConfig& c) {
  const RandomLayout& l = f.layout;
  const double half_w = 0.5 * l.width_m;
  const double H = rng.uniform(f.height_m);
  const std::int64_t count = rng.integer(f.count_min, f.count_max);
  const bool stones = rng.chance(f.stones_probability);
  std::vector<TerrainBox>& boxes = c.scene.boxes;
  c.scene.kind = SceneConfig::Kind::kBoxes;
  boxes.clear();
  double x = l.start_x_m + f.platform_length_m;  // the first edge
  boxes.push_back(groundBox("gap_entry", l.start_x_m, x, -half_w, half_w, H));
  c.p_W_start = Eigen::Vector3d(x - l.approach_m, 0.0, H + l.start_clearance_m);
  for (std::int64_t k = 0; k < count; ++k) {
    x += rng.uniform(f.gap_m);
    const double depth = rng.uniform(f.depth_m);
    const double top = H + rng.uniform(-f.height_jitter_m, f.height_jitter_m);
    const std::string name = "gap_beam_" + std::to_string(k + 1);
    if (!stones) {
      boxes.push_back(groundBox(name, x, x + depth, -half_w, half_w, top));
    } else {
      // Stones across the width: the last one may reach past +width/2 (all widths stay in range).
      int n = 0;
      for (double y = -half_w; y < half_w; ++n) {
        const double w = rng.uniform(f.stone_width_m);
        boxes.push_back(groundBox(name + "_stone_" + std::to_string(n), x, x + depth, y, y + w, top));
        y += w + rng.uniform(f.gap_m);
      }
    }
    x += depth;
  }
  x += rng.uniform(f.gap_m);
  boxes.push_back(groundBox("gap_exit", x, x + f.platform_length_m, -half_w, half_w, H));
  c.p_W_goal_xy = Eigen::Vector2d(x + l.goal_past_m, 0.0);
}

}  // namespace

ScenarioConfig drawScenario(const ScenarioConfig& scenario, std::uint64_t seed) {
  ScenarioConfig c = scenario;
  SceneRng rng(seed);
  switch (scenario.scene.kind) {
    case SceneConfig::Kind::kRandomStairs: drawStairs(scenario.scene.random_stairs, rng, c); break;
    case SceneConfig::Kind::kRandomSteps: drawSteps(scenario.scene.random_steps, rng, c); break;
    case SceneConfig::Kind::kRandomBlocks: drawBlocks(scenario.scene.random_blocks, rng, c); break;
    case SceneConfig::Kind::kRandomGaps: drawGaps(scenario.scene.random_gaps, rng, c); break;
    default: break;
  }
  return c;
}

std::vector<TerrainBox> beamBoxes(const BeamsSceneParams& p) {
  std::vector<TerrainBox> out;
  const double end = p.start_x_m + p.length();
  for (std::int64_t k = 0; k < p.count; ++k) {
    const bool last = k == p.count - 1;
    // Up: beam k over [x0, x1]; down: its mirror image about the middle of the flight.
    const double x0 = p.start_x_m + static_cast<double>(k) * p.pitch_m;
    const double x1 = x0 + (last ? p.platform_length_m : p.depth_m);
    const double top = p.first_height_m + static_cast<double>(k) * p.rise_m;
    const std::string name = last ? "beam_platform" : "beam_" + std::to_string(k + 1);
    const bool up = p.direction == Direction::kUp;
    out.push_back(groundBox(name, up ? x0 : p.start_x_m + end - x1, up ? x1 : p.start_x_m + end - x0,
                            -0.5 * p.width_m, 0.5 * p.width_m, top));
  }
  if (p.direction == Direction::kDown) std::reverse(out.begin(), out.end());
  return out;
}

std::vector<TerrainBox> parkourBoxes(const ParkourSceneParams& p) {
  std::vector<TerrainBox> out;
  SceneRng rng(p.seed);
  const Eigen::Vector3d half = 0.5 * p.brick_size_m;
  for (std::int64_t r = 0; r < p.brick_rows; ++r) {
    for (std::int64_t col = 0; col < p.brick_columns; ++col) {
      TerrainBox b;
      b.name = "brick_" + std::to_string(out.size());
      const double cx = p.bricks_x_m + (static_cast<double>(r) + 0.5) * p.brick_pitch_m;
      const double cy = (static_cast<double>(col) - 0.5 * static_cast<double>(p.brick_columns - 1)) * p.brick_pitch_m;
      const double ox = rng.uniform(-p.brick_jitter_m, p.brick_jitter_m);
      const double oy = rng.uniform(-p.brick_jitter_m, p.brick_jitter_m);
      b.yaw_rad = rng.uniform(-p.brick_max_yaw_rad, p.brick_max_yaw_rad);
      b.p_W_center = Eigen::Vector3d(cx + ox, cy + oy, half.z());
      b.half_size_m = half;
      b.loose = true;
      b.mass_kg = p.brick_mass_kg;
      b.friction = p.brick_friction;
      out.push_back(b);
    }
  }
  const double x1 = p.platform_x_m + p.platform_length_m;
  out.push_back(groundBox("platform", p.platform_x_m, x1, -0.5 * p.width_m, 0.5 * p.width_m, p.platform_height_m));
  // The ramp: a box whose top face runs from (x1, h) down to (x1 + L, 0); its normal is (sin a, 0, cos a).
  const double a = std::atan2(p.platform_height_m, p.slope_length_m);
  const double t = 0.05;  // half thickness
  TerrainBox ramp;
  ramp.name = "ramp";
  ramp.pitch_rad = a;
  ramp.half_size_m = Eigen::Vector3d(0.5 * std::hypot(p.slope_length_m, p.platform_height_m), 0.5 * p.width_m, t);
  ramp.p_W_center = Eigen::Vector3d(x1 + 0.5 * p.slope_length_m - t * std::sin(a), 0.0,
                                    0.5 * p.platform_height_m - t * std::cos(a));
  out.push_back(ramp);
  return out;
}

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

    if (c.scene.isRandomFamily()) {
      // drawScenario computes start and goal from the drawn terrain.
      for (const char* key : {"start", "goal"}) {
        if (e.has(key)) e.fail(key, "no start or goal for a random family (drawn with the terrain)", "one");
      }
    } else {
      const YamlSection start = e.section("start");
      c.p_W_start = Eigen::Vector3d(start.number("x"), start.number("y"),
                                    start.number("z", ValueRange::positive()));
      c.yaw_start = start.numberOr("yaw", c.yaw_start, ValueRange::closed(-kPi, kPi));

      const YamlSection goal = e.section("goal");
      c.p_W_goal_xy = Eigen::Vector2d(goal.number("x"), goal.number("y"));
    }

    const YamlSection cmd = e.section("command");
    c.twist_command = Eigen::Vector3d(cmd.number("vx"), cmd.numberOr("vy", 0.0), cmd.numberOr("wz", 0.0));

    c.duration_s = e.number("duration_s", ValueRange::positive());
    out.push_back(c);
  }
  file.checkNoUnknownKeys();
  return out;
}

}  // namespace perceptive
