#pragma once
/// \file
/// The layers the foothold search reads, computed from the elevation layer with OpenCV image operations
/// (paper Sec. III and eq. (5)). On the map's cells in map order (the circular buffer is unrolled into a
/// preallocated image first):
///  1. In-painting: unknown cells (occlusions behind step edges, the shadows of the legs) are filled from
///     their known surroundings (cv::inpaint, Telea's method) into the layer "elevation_inpainted"; known
///     cells keep their height. Then edge sharpening (Sec. III; EdgeSharpeningConfig: cv::GaussianBlur,
///     cv::Laplacian, cv::dilate of the edge mask and cv::erode) turns the ramps that in-painting leaves
///     across occluded step edges into steps at the edge of the measured upper level. Where the map has a
///     layer "upper_bound" (ElevationMapping's free-space bound), an in-painted cell is capped by it before
///     the sharpening. The result feeds 2.–4. and is what the controller and the
///     foothold search read; "elevation" stays the measured map.
///  2. Normals "normal_x", "normal_y", "normal_z": n = (−∂h/∂x, −∂h/∂y, 1) / ‖·‖. With
///     NormalsConfig::slope_limited (the default) each partial derivative is the minmod of the forward and
///     the backward difference, each averaged over the three neighbouring rows (columns) with Sobel's
///     weights 1, 2, 1: minmod(a, b) = a if |a| ≤ |b| and ab > 0, b if |b| < |a| and ab > 0, else 0 (the
///     slope limiter of TVD schemes). On a plane a = b = the Sobel value, so the normal is the plane's;
///     next to a step edge the difference across the edge is discarded and the cell keeps its own level's
///     normal (the WBC aligns its friction cones with it, Sec. V). At the map border the one side that
///     exists is used. Off: ∂h from 3×3 Sobel gradients (divided by 8 r; exact on planes, but both sides of
///     an edge tilt by atan(step / 2 r)).
///  3. Slope "slope" [rad]: atan ‖∇h‖ of the Sobel gradient (not limited: the edge term of eq. (5) is the
///     spread of this slope over the window, so edges must show in it).
///  4. Foothold score "score", eq. (5), over a square window of radius window_radius_m (box filters):
///       s_f = λ1 σ(s) + λ2 s̄² + λ3 |h − h̄|,
///     with the slope s normalised by π/2 and the roughness |h − h̄| by max_step_height_m, each term and
///     the sum clamped to [0, 1]. σ(s) is the standard deviation of the normalised slope in the window
///     (edges), s̄ its mean (slopes), h̄ the mean height (roughness). "All quantities are normalized to the
///     unit interval" (Sec. IV-C.2) is applied to σ too: the standard deviation of a quantity in [0, 1] is
///     at most 1/2, so the edge term is λ1 · 2σ (with σ itself, a vertical edge scored at most λ1 / 2 and
///     a 0.17 m step 0.26 in all, too little for the search to leave it at the paper's weight order).
///     With FootholdScoreConfig::scale_to_max_step_edge (the default) the sum is then divided by its value
///     at the edge of a step of max_step_height_m (computed at set-up by these same operations on a
///     synthetic step; 0.47 at 0.035 m cells and a 2-cell window) and clamped: Sec. IV-C.2's "close to 1
///     indicates edges" (a 0.17 m step's edge scores 0.86, the edge of a step of h_max 1).
/// Cells that stay unknown after in-painting (a map with no known cell) are NaN in every output layer.
/// Set-up allocates the images once; compute() reuses them (OpenCV may still allocate internal buffers,
/// e.g. inpaint's; this runs on the mapping thread, never in the 400 Hz loop).
#include <memory>

#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/grid_map.hpp"

namespace perceptive {

class TerrainLayers {
 public:
  /// Adds the output layers to `map` (if missing) and sizes the images for it. The map must have an
  /// "elevation" layer. \throws std::invalid_argument otherwise.
  TerrainLayers(GridMap& map, const FootholdConfig& foothold, const EdgeSharpeningConfig& sharpening = {},
                const NormalsConfig& normals = {});
  ~TerrainLayers();
  TerrainLayers(const TerrainLayers&) = delete;
  TerrainLayers& operator=(const TerrainLayers&) = delete;
  /// Recomputes every output layer of `map` (the same map, or one of the same size and layers).
  void compute(GridMap& map) noexcept;
  /// Window of eq. (5) in cells: 2 k + 1 with k = round(window_radius_m / resolution), at least 3.
  int windowCells() const noexcept { return window_; }
  /// The factor s_f is scaled by before clamping: 1 / (eq. (5) at the edge of a max_step_height_m step)
  /// with FootholdScoreConfig::scale_to_max_step_edge, else 1.
  double scoreScale() const noexcept { return score_scale_; }

 private:
  FootholdScoreConfig score_;
  EdgeSharpeningConfig sharpening_;
  NormalsConfig normals_;
  double max_step_m_;
  int window_ = 3;
  double score_scale_ = 1.0;  // 1 / eq. (5) at a max_step_height_m step's edge (scale_to_max_step_edge), else 1
  int elevation_, inpainted_, nx_, ny_, nz_, slope_, score_layer_;
  int upper_bound_ = -1;  // "upper_bound" if the map has it (ElevationMapping), else -1
  struct Images;  // OpenCV images (private: OpenCV stays out of the public headers)
  std::unique_ptr<Images> im_;
};

}  // namespace perceptive
