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

/// The terrain of a scenario: an MJCF file, or one of the generators with its parameters.
/// Exactly one of the file keys `mjcf` and `generator` is given.
struct SceneConfig {
  enum class Kind { kMjcf, kFlat, kSlope, kBlocks, kStairs };
  Kind kind = Kind::kFlat;
  std::string mjcf;         ///< MJCF path relative to the repository root (kind kMjcf only)
  SlopeSceneParams slope;   ///< parameters of kind kSlope (defaults otherwise)
  BlocksSceneParams blocks; ///< parameters of kind kBlocks (defaults otherwise)
  StairsSceneParams stairs; ///< parameters of kind kStairs (defaults otherwise)
};

/// One scenario.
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
/// top_length_m, width_m; tread_m may be left out when steps is 1). All other scene parameters are
/// required for their generator. Returns the scenarios in file order
/// (at least one).
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown, a name repeats (`duplicate key`), the
///   file holds no scenario, or a scene has both or neither of `mjcf` and `generator`:
///   `<file>: key 'flat.scene': expected exactly one of 'mjcf' and 'generator', got both`.
std::vector<ScenarioConfig> loadScenarios(const std::string& path);

}  // namespace perceptive
