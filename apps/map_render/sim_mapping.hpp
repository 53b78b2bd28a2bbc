#pragma once
/// \file
/// The mapping stage fed by the simulator's camera in one process, without LCM: a scene (scene.hpp) seen
/// by the DepthCamera (depth_camera.hpp), integrated by ElevationMapping and turned into the foothold
/// layers by TerrainLayers. Used by map_render (pictures), the end-to-end accuracy tests
/// (test/apps/map_sim_accuracy_test.cpp) and the benchmarks (bench/map_sim_camera_bench.cpp).
///
/// Ground truth (TerrainTruth) comes from the scene itself: a vertical ray from above straight down onto
/// the terrain collision geoms (castRay, exact geometry), never from the map.
///
/// Map placement: the map is robot-centric but the camera looks ahead (D435 pitched 30° down: it sees the
/// ground from about 0.8 m in front of the base), so the map centre is put `ahead_m` in front of the base
/// along its heading (SimMappingOptions::ahead_m, default 1.0 m: the 1.6 m map then spans −0.2 … 1.8 m).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "depth_camera.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "perceptive/map/elevation_mapping.hpp"
#include "perceptive/map/terrain_layers.hpp"
#include "scene.hpp"

namespace perceptive::maptool {

/// True terrain heights of a compiled scene (the terrain is static: geom poses from one mj_forward).
class TerrainTruth {
 public:
  /// `m` and `index` must outlive this object.
  TerrainTruth(const mjModel& m, const sim::SceneIndex& index);
  /// Height of the terrain at (x, y) [m]: a ray from z = 10 m straight down onto the terrain collision
  /// geoms; NaN if it hits none.
  double height(double x, double y) const;
  /// Lowest and highest true height over the closed cell footprint [x0, x0 + r] × [y0, y0 + r], sampled
  /// on a k × k lattice that includes the footprint's boundary (k = samples ≥ 2; the upper boundary inset
  /// by 1 µm, since cells are half-open). An axis-aligned step inside the footprint is always found (each
  /// side touches the boundary). NaN if no sample hits the terrain.
  void footprintRange(const Eigen::Vector2d& corner_W, double r, int samples, double& lo, double& hi) const;

 private:
  const mjModel& m_;
  const sim::SceneIndex& index_;
  sim::MjDataPtr d_;
};

/// How well a map layer reproduces the true heights. Every valid (finite) cell is compared; none is left
/// out. A cell next to or across an edge is legitimately ambiguous: its points come from both sides (the
/// camera's depth noise moves a point along its ray, several mm at 1–2 m), and the mapping keeps the
/// higher side (elevation_mapping.hpp, steps 3 and 5), which may lie above the camera's view. So:
///  - error (primary, p50/p95/max): the distance of the cell's height from the interval [lo, hi] of the
///    true heights within the cell's footprint grown by margin_m on every side (0 inside it). On flat or
///    gently sloped ground the interval is (nearly) one height and this is |h − h_true|;
///  - strict error (strict_p95/strict_max): |h − the highest true height within the exact footprint|,
///    the value the higher-side rule targets;
///  - edge cells: cells whose grown footprint holds heights differing by more than edge_threshold_m;
///    their primary error is reported apart too.
struct MapAccuracy {
  std::size_t cells = 0;          ///< cells of the map
  std::size_t valid = 0;          ///< finite cells of the layer
  std::size_t edge_cells = 0;     ///< valid cells next to or across an edge
  double coverage = 0.0;          ///< valid / cells
  double p50_m = 0.0, p95_m = 0.0, max_m = 0.0;  ///< primary error over valid cells [m]
  double strict_p95_m = 0.0, strict_max_m = 0.0; ///< strict error over valid cells [m]
  double flat_p95_m = 0.0;        ///< primary p95 over valid non-edge cells [m]
  double edge_p95_m = 0.0;        ///< primary p95 over valid edge cells [m] (0 if none)
  double mean_signed_m = 0.0;     ///< mean of h − h_ref over non-edge cells [m] (bias)
  double within_2cm = 0.0;        ///< fraction of valid cells with primary error <= 0.02 m
  /// One line with every figure.
  std::string summary() const;
};

/// Compares `layer` of `map` with the truth (MapAccuracy). `samples`: footprint lattice per axis.
MapAccuracy compareWithTruth(const GridMap& map, int layer, const TerrainTruth& truth, int samples = 5,
                             double edge_threshold_m = 0.01, double margin_m = 0.01);

/// Parameters of the in-process mapping.
struct SimMappingOptions {
  MappingConfig mapping;       ///< config/mapping.yaml
  FootholdConfig foothold;     ///< config/foothold.yaml (score window, weights of eq. (5))
  sim::DepthCameraConfig camera;  ///< D435-like defaults
  double ahead_m = 1.0;        ///< map centre in front of the base along its heading [m]
};

/// Loads config/mapping.yaml and config/foothold.yaml below `repo_dir` (the camera keeps its defaults).
/// \throws ConfigError from the loaders.
SimMappingOptions loadSimMappingOptions(const std::string& repo_dir);

/// The scene of the scenario `name` of config/scenarios.yaml below `repo_dir`.
/// \throws ConfigError if there is no such scenario (the message lists the names), or from loadScene.
sim::SimScene loadScenarioScene(const std::string& repo_dir, const std::string& name);

/// Camera → ElevationMapping → TerrainLayers on one scene. Construction allocates; integrate() and
/// computeLayers() reuse the buffers.
class SimMapping {
 public:
  /// `m` and `index` must outlive this object. The map starts empty, centred ahead of the origin.
  SimMapping(const mjModel& m, const sim::SceneIndex& index, const SimMappingOptions& options);

  /// Captures a frame in the kinematic state `d` (current geom and site poses), recentres the map ahead
  /// of the base and integrates the frame at time t_s, rejecting points near the four feet. Returns the
  /// update's statistics.
  ElevationUpdateStats captureAndIntegrate(const mjData& d, double t_s);
  /// Recomputes the TerrainLayers (in-painting, normals, slope, score eq. (5)).
  void computeLayers() { layers_.compute(mapping_.map()); }

  /// The map centre for a base at p_WB with yaw (ahead_m along the heading).
  Eigen::Vector2d mapCentre(const Eigen::Vector3d& p_WB, double yaw) const;

  const sim::DepthFrame& frame() const { return frame_; }
  sim::DepthCamera& camera() { return camera_; }
  ElevationMapping& mapping() { return mapping_; }
  const GridMap& map() const { return mapping_.map(); }
  GridMap& map() { return mapping_.map(); }

 private:
  const sim::SceneIndex& index_;
  SimMappingOptions options_;
  sim::DepthCamera camera_;
  sim::DepthFrame frame_;
  ElevationMapping mapping_;
  TerrainLayers layers_;
  std::array<Eigen::Vector3d, 4> feet_W_;
};

/// The PointCloudInput of a frame (points viewed in place: `frame` must outlive the result).
PointCloudInput cloudOf(const sim::DepthFrame& frame, double t_s, const Eigen::Vector3d* p_W_body = nullptr,
                        std::size_t num_body = 0);

/// Every (n / count)-th point of `frame` (index floor(i · n / count), i = 0..count − 1), so exactly
/// `count` points spread over the whole image (count ≤ n; all points if count ≥ n), as float triples.
std::vector<float> subsamplePoints(const sim::DepthFrame& frame, std::size_t count);

}  // namespace perceptive::maptool
