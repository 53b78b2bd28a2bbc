#pragma once
/// \file
/// Simulation scenarios (config/scenarios.yaml): terrain, start pose, goal, velocity command, duration.
/// The simulator app builds the scene; the library only describes it.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace perceptive {

/// Ramp up, plateau, ramp down along world x, spanning the whole width in y.
struct SlopeSceneParams {
  double angle_rad = 0.17453292519943295;  ///< ramp inclination [rad], in (0, π/4]; file key angle_deg
  double start_x_m = 1.0;                  ///< x of the foot of the up-ramp [m]
  double ramp_length_m = 1.5;              ///< horizontal length of each ramp [m], > 0
  double plateau_length_m = 1.0;           ///< horizontal length of the top plateau [m], >= 0
  double width_m = 3.0;                    ///< extent in y, centred on y = 0 [m], > 0
};

/// Axis-aligned boxes of random height on flat ground, placed uniformly at random (reproducible by seed)
/// in the rectangle [x_min_m, x_max_m] × [y_min_m, y_max_m].
struct BlocksSceneParams {
  std::uint32_t seed = 1;        ///< random seed, in [0, 2^32 − 1]
  std::int64_t count = 40;       ///< number of blocks, >= 1
  double min_height_m = 0.01;    ///< lowest block top above the ground [m], > 0
  double max_height_m = 0.05;    ///< highest block top [m], >= min_height_m
  double size_m = 0.2;           ///< side of the square block footprint [m], > 0
  double x_min_m = 1.0;          ///< region where block centres lie [m]
  double x_max_m = 4.0;          ///< [m], > x_min_m
  double y_min_m = -1.0;         ///< [m]
  double y_max_m = 1.0;          ///< [m], > y_min_m
};

/// Stairs (and single steps) along world x, spanning width_m in y centred on y = 0: one straight flight of
/// `steps` equal risers. The flight occupies x ∈ [start_x_m, start_x_m + length()], everything outside it
/// (and the bottom floor) is the ground plane z = 0; a flight is a module that issue #13's scene families
/// place and chain.
///   up:   bottom floor (z = 0) of bottom_length_m, then riser k = 1..steps at
///         x_k = start_x_m + bottom_length_m + (k − 1)·tread_m rising to k·rise_m, the top floor
///         (z = steps·rise_m) of top_length_m after the last riser, then the flight ends (a drop to z = 0).
///   down: top floor (z = steps·rise_m) of top_length_m from start_x_m, then riser k = 1..steps at
///         x_k = start_x_m + top_length_m + (k − 1)·tread_m dropping to (steps − k)·rise_m, then the
///         bottom floor of bottom_length_m (a robot walking down starts on the top floor).
/// A single step is steps = 1 (no tread between risers: tread_m is then unused).
struct StairsSceneParams {
  enum class Direction { kUp, kDown };
  double rise_m = 0.17;           ///< height of each riser [m], in (0, 1]
  double tread_m = 0.29;          ///< depth of each tread between two risers [m], > 0 (unused if steps = 1)
  std::int64_t steps = 1;         ///< number of risers, in [1, 100]
  Direction direction = Direction::kUp;  ///< file key direction: up | down
  double start_x_m = 1.0;         ///< x where the flight begins [m]
  double bottom_length_m = 0.0;   ///< length of the bottom floor inside the flight [m], >= 0
  double top_length_m = 1.0;      ///< length of the top floor [m], > 0
  double width_m = 3.0;           ///< extent in y, centred on y = 0 [m], > 0

  /// Height of the top floor above the ground [m].
  double totalRise() const { return static_cast<double>(steps) * rise_m; }
  /// Length of the flight along x [m]: bottom + (steps − 1) treads + top.
  double length() const {
    return bottom_length_m + static_cast<double>(steps - 1) * tread_m + top_length_m;
  }
  /// Height of the flight's surface at x [m] (z = 0 off the flight); at a riser's x the higher side.
  /// Independent of y (callers check |y| <= width_m / 2).
  double surfaceHeight(double x) const;
};

/// Beams along x standing on the ground (the stair gap of the paper, Sec. VI-B, Fig. 5): `count` boxes of
/// depth depth_m along x and width width_m in y (centred on y = 0), solid from z = 0 to their top. Going
/// up, beam k = 0..count−1 starts at x = start_x_m + k·pitch_m and its top is first_height_m + k·rise_m;
/// the last beam is widened to platform_length_m (the supporting platform). Between two beams lies a gap
/// of pitch_m − depth_m down to the ground. `down` is the mirror image of `up` about the middle of the
/// flight x ∈ [start_x_m, start_x_m + length()]: the platform first, then the beams descending.
struct BeamsSceneParams {
  std::int64_t count = 5;            ///< number of beams including the platform, in [2, 100]
  double depth_m = 0.12;             ///< depth of each beam along x [m], > 0
  double pitch_m = 0.24;             ///< x shift of each beam from the one before [m], >= depth_m
  double first_height_m = 0.05;      ///< top of the lowest beam above the ground [m], > 0
  double rise_m = 0.05;              ///< height added per beam [m], >= 0
  double platform_length_m = 1.5;    ///< depth of the last (highest) beam, the platform [m], >= depth_m
  StairsSceneParams::Direction direction = StairsSceneParams::Direction::kUp;  ///< file key direction
  double start_x_m = 1.0;            ///< x where the flight begins [m]
  double width_m = 3.0;              ///< extent in y [m], > 0

  /// Length of the flight along x [m]: (count − 1)·pitch + platform.
  double length() const { return static_cast<double>(count - 1) * pitch_m + platform_length_m; }
  /// Top of the platform (the highest beam) above the ground [m].
  double topHeight() const { return first_height_m + static_cast<double>(count - 1) * rise_m; }
};

/// One axis-aligned box of generated terrain (possibly rotated about z by yaw and then about y by pitch):
/// a fixed geom of the world body, or, if `loose`, a free body (a brick that moves when stepped on).
struct TerrainBox {
  std::string name;                              ///< geom name (the body is "<name>_body" if loose)
  Eigen::Vector3d p_W_center = Eigen::Vector3d::Zero();  ///< box centre in W [m]
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Constant(0.05);  ///< half extents along the box axes [m]
  double yaw_rad = 0.0;     ///< rotation about world z [rad]
  double pitch_rad = 0.0;   ///< rotation about the box's y axis after the yaw [rad] (ramps)
  bool loose = false;       ///< true: a free body (<freejoint/>) of mass mass_kg
  double mass_kg = 0.0;     ///< mass of a loose box [kg], > 0 if loose
  double friction = 1.0;    ///< sliding friction coefficient (MuJoCo's geom friction[0])

  /// Top of the box above the ground [m] for an unrotated box (yaw only): centre z + half height.
  double topHeight() const { return p_W_center.z() + half_size_m.z(); }
};

/// The obstacle parkour of Sec. VI-C, Fig. 7, in order along x: a field of loose bricks lying on the
/// ground (free bodies, rows × columns on a grid of pitch_m, each centred in its cell with a uniform
/// offset of at most jitter_m along x and y and a yaw in [−max_yaw_rad, max_yaw_rad], drawn from
/// std::mt19937_64(seed) as in drawScenario), then the platform (a step up of platform_height_m, the
/// paper's 0.22 m = 33 % of the leg length), then a ramp from the platform's top back down to the ground
/// over slope_length_m. The paper's slope is loose too; here it is fixed (a moving ramp under a trot is
/// not what the trial measures).
struct ParkourSceneParams {
  std::uint64_t seed = 7;             ///< placement of the bricks
  double bricks_x_m = 1.0;            ///< x where the brick field begins [m]
  std::int64_t brick_rows = 3;        ///< bricks along x, >= 1
  std::int64_t brick_columns = 5;     ///< bricks along y (centred on y = 0), >= 1
  double brick_pitch_m = 0.35;        ///< grid pitch of the brick field [m] (x and y)
  double brick_jitter_m = 0.03;       ///< maximum offset of a brick from its cell centre [m], >= 0
  double brick_max_yaw_rad = 0.3;     ///< maximum |yaw| of a brick [rad]; file key brick_max_yaw_deg
  Eigen::Vector3d brick_size_m = Eigen::Vector3d(0.22, 0.11, 0.065);  ///< full brick extents [m]
  double brick_mass_kg = 2.0;         ///< [kg], > 0
  double brick_friction = 0.7;        ///< sliding friction of brick on ground / foot
  double platform_x_m = 2.8;          ///< x of the platform's front face [m]
  double platform_length_m = 1.2;     ///< [m], > 0
  double platform_height_m = 0.22;    ///< [m], > 0
  double slope_length_m = 1.2;        ///< horizontal length of the ramp down from the platform [m], > 0
  double width_m = 3.0;               ///< extent in y of platform and ramp [m], > 0

  /// x where the ramp meets the ground [m].
  double endX() const { return platform_x_m + platform_length_m + slope_length_m; }
};

/// A closed interval [lo, hi] of a random family's parameter (file: a sequence [lo, hi], lo <= hi).
struct ParamRange {
  double lo = 0.0;
  double hi = 0.0;
  bool contains(double x) const { return x >= lo && x <= hi; }
};

/// Which way a random flight or step goes: always up, always down, or drawn (probability 1/2 each).
enum class RandomDirection { kUp, kDown, kEither };

/// Layout shared by the random families: where the obstacle begins and where start and goal lie.
/// The start base position is approach_m before the obstacle's first edge (on the floor before it, or on
/// the top floor for a flight down), at height start_clearance_m above the surface below it; the goal lies
/// goal_past_m after the obstacle's last edge (on flat ground).
struct RandomLayout {
  double start_x_m = 1.0;           ///< x where the obstacle begins [m]
  double approach_m = 1.0;          ///< start → first edge [m], > 0
  double goal_past_m = 0.8;         ///< last edge → goal [m], > 0
  double start_clearance_m = 0.56;  ///< start base height above the surface below it [m], > 0
  double width_m = 3.0;             ///< extent in y of the obstacle [m], > 0
};

/// random_stairs: one straight flight with steps, rise and tread drawn uniformly; floors of
/// floor_length_m at the top (and the ground at the bottom).
struct RandomStairsFamily {
  ParamRange rise_m{0.08, 0.18};
  ParamRange tread_m{0.25, 0.35};
  std::int64_t steps_min = 4, steps_max = 12;
  RandomDirection direction = RandomDirection::kEither;
  double floor_length_m = 2.0;  ///< top floor [m], > approach_m and > goal_past_m
  RandomLayout layout;
};

/// random_steps: one step of height drawn uniformly, up or down.
struct RandomStepsFamily {
  ParamRange height_m{0.05, 0.22};
  RandomDirection direction = RandomDirection::kEither;
  double floor_length_m = 2.0;  ///< top floor [m], > approach_m and > goal_past_m
  RandomLayout layout;
};

/// random_blocks: a field of field_length_m (x) × layout.width_m (y), tiled by square cells of
/// cell_m; each cell holds one box standing on the ground, footprint size_x × size_y (each drawn from
/// size_m, <= cell_m), top drawn from height_m, placed uniformly inside its cell.
struct RandomBlocksFamily {
  ParamRange size_m{0.3, 0.5};
  ParamRange height_m{0.02, 0.12};
  double cell_m = 0.5;          ///< >= size_m.hi
  double field_length_m = 3.0;  ///< > 0; the number of cells along x is round(field_length_m / cell_m)
  RandomLayout layout;          ///< width_m: the field's extent in y (cells: round(width_m / cell_m))
};

/// random_gaps: an entry platform, `count` beams (or rows of stepping stones) separated by gaps, and an
/// exit platform, all standing on the ground. The entry and exit tops are at a drawn height H; each beam's
/// top is H + a uniform offset in [−height_jitter_m, height_jitter_m]; gaps (x) and beam depths drawn per
/// beam. With probability stones_probability the beams are split along y into stones of a drawn width
/// with gaps (y) drawn from gap_m as well.
struct RandomGapsFamily {
  ParamRange gap_m{0.05, 0.15};
  ParamRange depth_m{0.2, 0.4};        ///< beam depth along x
  ParamRange height_m{0.10, 0.20};     ///< H
  double height_jitter_m = 0.03;       ///< >= 0, < height_m.lo
  std::int64_t count_min = 4, count_max = 8;
  double stones_probability = 0.5;     ///< in [0, 1]
  ParamRange stone_width_m{0.3, 0.5};  ///< stone extent in y
  double platform_length_m = 1.5;      ///< entry and exit platform [m], > approach_m and > goal_past_m
  RandomLayout layout;
};

/// The terrain of a scenario: an MJCF file, one of the generators with its parameters, an explicit box
/// list (a drawn random family), or a random family not yet drawn (see drawScenario).
/// Exactly one of the file keys `mjcf` and `generator` is given.
struct SceneConfig {
  enum class Kind {
    kMjcf, kFlat, kSlope, kBlocks, kStairs, kBeams, kParkour, kBoxes,
    kRandomStairs, kRandomSteps, kRandomBlocks, kRandomGaps
  };
  Kind kind = Kind::kFlat;
  std::string mjcf;         ///< MJCF path relative to the repository root (kind kMjcf only)
  SlopeSceneParams slope;   ///< parameters of kind kSlope (defaults otherwise)
  BlocksSceneParams blocks; ///< parameters of kind kBlocks (defaults otherwise)
  StairsSceneParams stairs; ///< parameters of kind kStairs (defaults otherwise)
  BeamsSceneParams beams;   ///< parameters of kind kBeams
  ParkourSceneParams parkour;  ///< parameters of kind kParkour
  std::vector<TerrainBox> boxes;  ///< kind kBoxes: the boxes on the ground plane
  RandomStairsFamily random_stairs;  ///< kind kRandomStairs
  RandomStepsFamily random_steps;    ///< kind kRandomSteps
  RandomBlocksFamily random_blocks;  ///< kind kRandomBlocks
  RandomGapsFamily random_gaps;      ///< kind kRandomGaps

  /// True for the kinds kRandom* (drawScenario turns them into a concrete scene).
  bool isRandomFamily() const {
    return kind == Kind::kRandomStairs || kind == Kind::kRandomSteps || kind == Kind::kRandomBlocks ||
           kind == Kind::kRandomGaps;
  }
};

/// One scenario. For a random family, p_W_start and p_W_goal_xy are filled by drawScenario (the file
/// has no start and goal keys for it).
struct ScenarioConfig {
  std::string name;  ///< the scenario's key in the file
  SceneConfig scene;
  Eigen::Vector3d p_W_start = Eigen::Vector3d::Zero();  ///< initial base position in world [m], z > 0
  double yaw_start = 0.0;                            ///< initial base yaw about world z [rad], in [-π, π]
  Eigen::Vector2d p_W_goal_xy = Eigen::Vector2d::Zero();  ///< goal base position (x, y) in world [m]
  /// Commanded twist in the control frame (vx [m/s], vy [m/s], wz [rad/s]).
  Eigen::Vector3d twist_command = Eigen::Vector3d::Zero();
  double duration_s = 10.0;                          ///< simulated time [s], > 0
};

/// Loads a scenario file of the layout
/// ```
/// slope:                                             # scenario name (unique top-level key)
///   scene: {generator: slope, angle_deg: 10, start_x_m: 1.0, ramp_length_m: 1.5,
///           plateau_length_m: 1.0, width_m: 3.0}        # or {mjcf: models/anymal_c/scene_x.xml}
///   start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}         # yaw optional, default 0
///   goal: {x: 6.0, y: 0.0}
///   command: {vx: 0.3, vy: 0.0, wz: 0.0}               # vy, wz optional, default 0
///   duration_s: 30.0
/// ```
/// Generators: `flat` (no parameters), `slope` (SlopeSceneParams, angle in degrees in (0, 45]), `blocks`
/// (BlocksSceneParams; keys seed, count, min_height_m, max_height_m, size_m, x_min_m, x_max_m, y_min_m,
/// y_max_m), `stairs` (StairsSceneParams; keys rise_m, tread_m, steps, direction, start_x_m, bottom_length_m,
/// top_length_m, width_m; tread_m may be left out when steps is 1), `beams` (BeamsSceneParams; keys
/// count, depth_m, pitch_m, first_height_m, rise_m, platform_length_m, direction, start_x_m, width_m),
/// `parkour` (ParkourSceneParams; keys seed, bricks_x_m, brick_rows, brick_columns, brick_pitch_m,
/// brick_jitter_m, brick_max_yaw_deg, brick_size_m [3], brick_mass_kg, brick_friction, platform_x_m,
/// platform_length_m, platform_height_m, slope_length_m, width_m; bricks may not overlap or reach the
/// platform), and the random families (ranges as [lo, hi]; layout keys start_x_m, approach_m, goal_past_m,
/// width_m, optional start_clearance_m): `random_stairs` (rise_m, tread_m, steps, direction up | down |
/// either, floor_length_m), `random_steps` (height_m, direction, floor_length_m), `random_blocks` (size_m,
/// height_m, cell_m, field_length_m), `random_gaps` (gap_m, depth_m, height_m, height_jitter_m, count,
/// stones_probability, stone_width_m, platform_length_m). A random family has no start and goal keys
/// (drawScenario computes them). All other scene parameters are required for their generator. Returns
/// the scenarios in file order (at least one).
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown, a name repeats (`duplicate key`), the
///   file holds no scenario, or a scene has both or neither of `mjcf` and `generator`:
///   `<file>: key 'flat.scene': expected exactly one of 'mjcf' and 'generator', got both`.
std::vector<ScenarioConfig> loadScenarios(const std::string& path);

/// The scenario that `--scenario NAME --seed N` runs. For a random family (scene.isRandomFamily()) the
/// terrain, start and goal are drawn from std::mt19937_64 seeded with `seed` (the trial's --seed, used as
/// is): the result has kind kStairs (random_stairs, random_steps) or kBoxes (random_blocks, random_gaps),
/// the start and goal of the family's RandomLayout, and the family's command and duration. The draw is
/// the same on every machine: uniform numbers are a + (b − a)·u with u = (r >> 11)·2^−53 from one 64-bit
/// output r (not std::uniform_real_distribution, whose output is implementation-defined), an integer in
/// [a, b] is a + floor(u·(b − a + 1)), a choice with probability p is u < p. Draw order: random_stairs:
/// direction (if either), steps, rise, tread; random_steps: direction, height; random_blocks: per cell
/// (x-major, then y): size x, size y, height, offset x, offset y; random_gaps: H, count, stones?, then per
/// beam: gap, depth, height offset, then per stone (if stones): stone width, gap in y; last the gap before
/// the exit platform. Any other
/// scenario is returned unchanged (the seed then only drives the simulator's camera noise).
/// No allocation beyond the returned scenario; never throws for a scenario returned by loadScenarios.
ScenarioConfig drawScenario(const ScenarioConfig& scenario, std::uint64_t seed);

/// The boxes of a beams flight (stair gap), in order of increasing x: names "beam_<k>" (k = 1..count, 1 the
/// lowest) and "beam_platform" for the last one; their tops are BeamsSceneParams' heights.
std::vector<TerrainBox> beamBoxes(const BeamsSceneParams& beams);

/// The boxes of the parkour: bricks "brick_<i>" (loose, on the ground), "platform", and the ramp "ramp"
/// (a box whose top face is exactly the inclined surface from the platform's top edge to the ground).
std::vector<TerrainBox> parkourBoxes(const ParkourSceneParams& parkour);

}  // namespace perceptive
