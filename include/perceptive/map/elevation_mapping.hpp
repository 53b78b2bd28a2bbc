#pragma once
/// \file
/// ElevationMapping: integrates depth point clouds into the robot-centric elevation map (paper Sec. III,
/// after Fankhauser et al. 2014, the paper's [10]): a per-cell 1-D Kalman filter on the height with the
/// sensor's noise model, and the paper's height drift compensation. (First part of issue #11: the
/// image filters, normals and the foothold-score layer of eq. (5) follow.)
///
/// One update, for a cloud of points p_S in the sensor frame S with the sensor pose (p_WS, R_WS):
///  1. Process noise: every known cell's variance grows by process_noise · Δt; a cell whose variance
///     exceeds variance.max_m2 becomes unknown (NaN).
///  2. Point rejection: the whole cloud if its sensor pose is corrupt (kMaxSensorDistance_m); non-finite
///     points; points whose distance from the sensor is outside
///     [min_range_m, max_range_m]; points within foot_rejection_radius_m of a given robot body point
///     (feet and knees: the paper's spikes when walking down); points within body_margin_m of a given
///     body capsule (the legs' links: a front thigh in view when the body pitches up a stair once put a
///     0.4 m spike into the map); points off the map.
///  3. The scan, per cell: each point p_W = p_WS + R_WS p_S measures the cell's height z = p_W.z with
///     σ_z(d) = sigma_const + sigma_quad · (d − quad_offset)², d the point's depth along the sensor's
///     optical axis (its z in S). Points of one cell are fused with the same gate as below, so a cell
///     holding an edge takes its higher side.
///  4. Drift compensation (Sec. III, footnote 1: only z drifts): the median over cells known in both of
///     (scan height − map height) is the map's offset from the latest scan; the map is shifted by
///     gain × that offset so that it agrees with the scan. An estimate from fewer than min_cells cells or
///     larger than max_offset_m is not applied (drift_rejected): one cell in common once gave 0.41 m.
///  4b. Visibility cleanup (visibility_cleanup section): every ray_stride-th point's ray from the sensor is
///     walked over the map (supercover line); a known cell standing more than clearance_m above the ray
///     at that cell is cleared, except the skip_cells cells around the point's own (grazing rays). A ray
///     is walked only from the first map column (or row) whose highest known cell could stand above it;
///     the cells cleared are those of the whole walk. With upper_bound, the walk also lowers the layer
///     "upper_bound" of every unknown cell it crosses (but the point's own) to the ray's height at the
///     cell's centre + upper_bound_margin_m (the same walk; a ray skipped above is not walked).
///  5. Fusion of the scan into the map, per cell: an unknown cell takes the scan; otherwise with the
///     Mahalanobis distance m = (z_scan − h) / sqrt(σ²_map + σ²_scan): m > threshold, the scan is higher
///     (a new obstacle): it replaces the cell; m < −threshold, the scan is lower (the cell may hide an
///     occluded part): the cell is kept; else the Kalman update h ← (σ²_s h + σ²_m z) / (σ²_m + σ²_s),
///     σ² ← σ²_m σ²_s / (σ²_m + σ²_s), clamped to [min_m2, max_m2].
/// The lateral noise σ_xy of the sensor model is not propagated into the height variance.
///
/// All buffers are sized at construction: update() does not allocate and never throws.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/grid_map.hpp"

namespace perceptive {

/// A capsule of the robot's body (segment a–b swept by a sphere of `radius`), world frame [m].
struct BodyCapsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// One point cloud and the robot's body points to reject (world frame W unless named).
struct PointCloudInput {
  double t_s = 0.0;                                          ///< capture time [s]
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();            ///< sensor origin [m]
  Eigen::Quaterniond q_WS = Eigen::Quaterniond::Identity();  ///< sensor orientation (R_WS: S → W)
  const float* points_S = nullptr;  ///< num_points (x, y, z) triples in S [m], contiguous
  std::size_t num_points = 0;
  const Eigen::Vector3d* p_W_body = nullptr;  ///< feet, knees, ... [m]
  std::size_t num_body = 0;
  const BodyCapsule* body_capsules = nullptr;  ///< leg links (thighs, shanks) [m]
  std::size_t num_body_capsules = 0;
};

/// What one update did (counts of points, then of cells).
struct ElevationUpdateStats {
  std::size_t points = 0;            ///< points given
  std::size_t rejected_invalid = 0;  ///< non-finite
  std::size_t rejected_range = 0;    ///< outside [min_range_m, max_range_m]
  std::size_t rejected_body = 0;     ///< near a robot body point
  std::size_t off_map = 0;           ///< outside the map
  std::size_t used = 0;              ///< points in the scan
  std::size_t cells_new = 0;         ///< unknown cells that got a height
  std::size_t cells_fused = 0;       ///< Kalman updates
  std::size_t cells_replaced = 0;    ///< scan higher beyond the gate
  std::size_t cells_kept = 0;        ///< scan lower beyond the gate
  std::size_t cells_expired = 0;     ///< cells that became unknown by process noise
  std::size_t cells_cleared = 0;     ///< cells cleared by the visibility cleanup
  std::size_t drift_cells = 0;       ///< cells known in scan and map (drift estimate)
  double drift_offset_m = 0.0;       ///< median scan − map height over them [m]
  double drift_correction_m = 0.0;   ///< shift applied to the map [m]
  bool drift_rejected = false;       ///< an estimate was made but not applied (too few cells, or an outlier)
};

class ElevationMapping {
 public:
  /// Body capsules beyond this many are ignored (four legs, up to eight thigh and eight shank shapes each).
  static constexpr std::size_t kMaxBodyCapsules = 64;
  /// A sensor pose is corrupt, and its whole cloud rejected (rejected_invalid), if its position is
  /// non-finite or farther than this from the origin of W, or its quaternion is non-finite or its norm lies
  /// outside [0.5, 2] (the controller's state check). Beyond 10 km the float layers could not hold a height
  /// to a millimetre; the fuzzer found a pose at 1e300 m that wrote an infinite height (issue #15).
  static constexpr double kMaxSensorDistance_m = 1e4;
  /// Layer names of the map.
  static constexpr const char* kElevation = "elevation";
  static constexpr const char* kVariance = "variance";
  /// Free-space bound of unknown cells (VisibilityCleanupConfig::upper_bound) [m]; NaN: none.
  static constexpr const char* kUpperBound = "upper_bound";

  /// A map of config.grid centred at center_W, all unknown. Parameters as loaded (and range-checked) by
  /// loadMappingConfig. \throws std::invalid_argument from GridMap on a bad grid.
  explicit ElevationMapping(const MappingConfig& config, const Eigen::Vector2d& center_W = Eigen::Vector2d::Zero());

  /// Moves the map with the robot (GridMap::moveTo: whole cells, nothing copied).
  void recenter(const Eigen::Vector2d& center_W) noexcept { map_.moveTo(center_W); }
  /// Integrates one cloud (file comment). Never allocates or throws.
  ElevationUpdateStats update(const PointCloudInput& cloud) noexcept;

  const GridMap& map() const noexcept { return map_; }
  GridMap& map() noexcept { return map_; }
  const MappingConfig& config() const noexcept { return config_; }
  /// Height standard deviation of one point at depth d along the optical axis [m].
  double pointSigma(double depth_m) const noexcept;

 private:
  MappingConfig config_;
  GridMap map_;
  int elevation_ = -1, variance_ = -1, upper_bound_ = -1;
  std::vector<float> scan_h_, scan_var_;      // per storage cell, NaN: not in this scan
  std::vector<int> scan_cells_;               // storage indices touched by this scan
  std::vector<float> drift_diff_;             // scan − map over common cells (median)
  struct GrownCapsule {
    Eigen::Vector3d a, ab;  // segment start, start -> end
    double r2 = 0.0;        // (radius + margin)^2
    Eigen::Vector3d lo, hi; // bounding box
  };
  std::array<GrownCapsule, kMaxBodyCapsules> caps_{};
  std::vector<float> col_max_, row_max_;      // highest known cell per map column / row (visibility cleanup)
  double t_last_ = 0.0;
  bool have_last_ = false;
};

}  // namespace perceptive
