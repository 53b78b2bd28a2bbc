#pragma once
/// \file
/// Elevation mapping parameters (config/mapping.yaml), paper Sec. III and Sec. IV-B; the height filter
/// follows Fankhauser et al. 2014 (the paper's ref. [10]).
#include <cstdint>
#include <string>

namespace perceptive {

/// Robot-centric elevation grid (paper Sec. IV-B: 1.6 m × 1.6 m, 0.035 m cells). The map stage decides
/// how a length that is not a multiple of the resolution is rounded to whole cells.
struct GridConfig {
  double length_x_m = 1.6;     ///< extent along the map x axis [m], > 0
  double length_y_m = 1.6;     ///< extent along the map y axis [m], > 0
  double resolution_m = 0.035; ///< cell side [m], > 0
  /// The map's centre lies this far ahead of the base along its heading [m] (the mapper). The camera sees
  /// the ground from ~0.8 m ahead, the edge of a map centred on the base: the floor past a step down
  /// entered the map only in the camera's occlusion shadow and was never seen. Optional key, default 0.
  double center_ahead_m = 0.0;
};

/// Depth sensor and its noise model. Height standard deviation of one point at depth d:
/// σ_z(d) = sigma_const_m + sigma_quad_per_m · (d − quad_offset_m)²; lateral σ_xy(d) = sigma_lateral · d.
struct SensorConfig {
  double min_range_m = 0.3;       ///< points closer than this are discarded [m], >= 0
  double max_range_m = 3.0;       ///< points farther than this are discarded [m], > min_range_m
  double update_rate_hz = 6.0;    ///< point cloud rate [Hz], > 0 (paper Sec. VI: 6 Hz)
  double sigma_const_m = 0.0012;  ///< constant part of σ_z [m], >= 0
  double sigma_quad_per_m = 0.0019;  ///< quadratic coefficient of σ_z [1/m], >= 0
  double quad_offset_m = 0.4;     ///< depth of the minimum of σ_z [m], >= 0
  double sigma_lateral = 0.0014;  ///< lateral σ per metre of depth [-], >= 0
  /// Points within this distance of a foot are rejected (paper Sec. III) [m], >= 0.
  double foot_rejection_radius_m = 0.1;
  /// Points within this distance of a robot body capsule (the legs' links: PointCloudInput::body_capsules)
  /// beyond the capsule's own radius are rejected [m], >= 0. Optional key, default 0.03.
  double body_margin_m = 0.03;
};

/// Per-cell height variance (Kalman-style fusion of measurements).
struct HeightVarianceConfig {
  double min_m2 = 1e-6;                ///< lower clamp of the cell variance [m²], > 0
  double max_m2 = 0.01;                ///< upper clamp; larger means "unknown" [m²], > min_m2
  double process_noise_m2_per_s = 1e-4; ///< variance growth of unobserved cells [m²/s], >= 0
  double mahalanobis_threshold = 2.5;  ///< gate beyond which a measurement replaces the cell [-], > 0
};

/// Height drift compensation (paper Sec. III): shift the map height to agree with the latest scan.
struct DriftCompensationConfig {
  bool enabled = true;  ///< on/off. Optional key, default true.
  double gain = 1.0;    ///< fraction of the median scan/map height offset corrected per scan [-], in [0, 1]
  /// An estimate from fewer cells known in both scan and map is not applied (a scan that sees almost
  /// nothing of the map: e.g. the body pitched up at the top of a stair, one cell in common) [-], >= 1.
  /// Optional key, default 50.
  std::int64_t min_cells = 50;
  /// An estimate beyond this magnitude is an outlier, not drift, and is not applied [m], > 0. Optional
  /// key, default 0.1 (z drift of the state estimate is millimetres per scan).
  double max_offset_m = 0.1;
};

/// Visibility cleanup: a map cell whose height lies above a ray that passed through it is cleared (moving
/// obstacles, the paper's loose bricks).
struct VisibilityCleanupConfig {
  bool enabled = true;
  double clearance_m = 0.03;  ///< the cell must stand this far above the ray [m], >= 0
  std::int64_t ray_stride = 8;  ///< every ray_stride-th point casts a ray [-], >= 1
  std::int64_t skip_cells = 2;  ///< cells next to the point's cell that are not checked [-], >= 0
  /// Free-space upper bound: an unknown cell crossed by a ray cannot stand higher than the ray at the
  /// cell's centre (+ upper_bound_margin_m); the layer "upper_bound" keeps the lowest such bound, and
  /// TerrainLayers caps its in-painting with it. A narrow deep gap whose floor the camera never sees (the
  /// platform edge hides it) then reads as a hole below the grazing rays, not as in-painted platform.
  /// Keys optional.
  bool upper_bound = false;
  double upper_bound_margin_m = 0.01;  ///< [m], >= 0 (the points' noise; clearance_m is for known cells)
};

/// Edge sharpening (paper Sec. III) of the in-painted layer (TerrainLayers), on the cells that in-painting
/// filled: where the Gaussian-smoothed layer bends (|Laplacian| > laplacian_threshold_m: an edge, not a
/// plane or a constant slope), each in-painted cell within window_radius_cells of such a bend takes the
/// minimum of its (2 window_radius_cells + 1)² neighbourhood. The ramp that in-painting leaves across an
/// occluded step edge becomes a step at the edge of the measured upper level: a camera's occlusion shadow
/// lies behind an edge and below the ray that grazed it, so the unseen cells are the lower level (past a
/// step down, in-painting alone extends the top over the void). Measured cells are never changed.
/// Optional section; keys optional with these defaults.
struct EdgeSharpeningConfig {
  bool enabled = true;
  double laplacian_threshold_m = 0.005;   ///< |Δh| (4-neighbour, of the smoothed layer) that marks an edge [m], > 0
  double blur_sigma_cells = 1.0;          ///< Gaussian smoothing before the Laplacian [cells], > 0
  std::int64_t window_radius_cells = 3;   ///< neighbourhood of the max / min [cells], >= 1 (the widest strip / 2)
};

/// Surface normals of the map (TerrainLayers, the layers "normal_x/y/z" that the WBC's friction cones are
/// aligned with). slope_limited: the gradient along each axis is the minmod of the one-sided differences
/// (each averaged over the three rows / columns with Sobel's weights 1, 2, 1): on a plane both sides agree
/// and the normal is the plane's, exactly as Sobel's; next to a step edge the side across the edge is
/// discarded and the normal is that of the cell's own level. Off: the 3x3 Sobel gradient, which tilts
/// the cells on either side of an edge by atan(step / 2 r): 35 deg at a 0.05 m step, 68 deg at a 0.17 m
/// one (r = 0.035 m), and on a 0.12 m beam leaves one or two of its 3-4 cells with the beam's normal. The slope and score layers (eq. (5)) keep the
/// Sobel gradient either way: their edge term needs the edges. Optional section; key optional.
struct NormalsConfig {
  bool slope_limited = true;
};

/// Immutable elevation mapping parameters.
struct MappingConfig {
  GridConfig grid;
  SensorConfig sensor;
  HeightVarianceConfig variance;
  DriftCompensationConfig drift_compensation;
  VisibilityCleanupConfig visibility_cleanup;
  EdgeSharpeningConfig edge_sharpening;
  NormalsConfig normals;
};

/// Loads config/mapping.yaml (or a file of the same layout: sections grid, sensor, variance,
/// drift_compensation, visibility_cleanup, edge_sharpening, normals whose keys mirror the fields above). Optional:
/// `sensor.body_margin_m`, `drift_compensation.enabled` (default true), `.min_cells`, `.max_offset_m`, the sections `edge_sharpening` and `normals` and each of their keys. Cross-field checks: `sensor.max_range_m` > `sensor.min_range_m`, `variance.max_m2` >
/// `variance.min_m2`.
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown.
MappingConfig loadMappingConfig(const std::string& path);

}  // namespace perceptive
