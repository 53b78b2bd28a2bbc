#pragma once
/// \file
/// Pictures of a map's layers (issue #11's picture tool): top view, world x to the right and world y up,
/// each cell a square of px_per_cell pixels; unknown (NaN) cells grey.
///   elevation  "elevation" (or any height layer) through an OpenCV colour map (default viridis), range
///              [lo, hi] = the layer's finite min and max unless given, with a colour bar and its values;
///   score      "score" (eq. (5), s_f ∈ [0, 1]) through a colour map (default turbo) over [0, 1], colour bar;
///   normal     "normal_x/_y/_z" as colour: B = 255 · n_z, G = 255 · (n_y + 1) / 2, R = 255 · (n_x + 1) / 2
///              (flat ground is (128, 128, 255) in RGB), with that legend instead of a colour bar.
/// Every picture has a title, a metre scale bar below the map, and the footholds (if any) drawn as
/// white rings with a black centre dot.
///
/// Layout (pixels): margin m = 12; title band 22; the map panel W × H = nx·px × ny·px at (m, m + 22);
/// the colour bar 18 wide at x = m + W + 12, as high as the panel, value labels to its right (band of
/// 64); below the panel a band of 34 for the scale bar. Image size (m + W + 12 + 18 + 64) × (m + 22 + H +
/// 34 + m) for every layer (the normal legend sits where the bar is), i.e. (W + 106) × (H + 80).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>  // cv::COLORMAP_*

#include "perceptive/map/grid_map.hpp"

namespace perceptive::maptool {

enum class LayerKind { kElevation, kScore, kNormal };

struct RenderOptions {
  int px_per_cell = 8;        ///< pixels per cell side, >= 1
  bool fixed_range = false;   ///< use [range_lo, range_hi] instead of the layer's min / max (elevation)
  double range_lo = 0.0, range_hi = 1.0;
  int elevation_colormap = cv::COLORMAP_VIRIDIS;
  int score_colormap = cv::COLORMAP_TURBO;
  std::vector<Eigen::Vector2d> footholds_W;  ///< (x, y) in W [m]; those off the map are not drawn
};

/// Where things are in a rendered picture (for tests and callers that annotate).
struct RenderLayout {
  int px_per_cell = 8;
  int nx = 0, ny = 0;
  cv::Rect panel;      ///< the map
  cv::Rect bar;        ///< the colour bar (empty for normals)
  double lo = 0.0, hi = 1.0;  ///< colour range
  /// Pixel at the centre of cell (ix, iy).
  cv::Point cellCentre(const GridIndex& i) const;
  /// Pixel of a point (x, y) of W on the map `map` (may lie outside the panel).
  cv::Point pixelOf(const GridMap& map, const Eigen::Vector2d& p_W) const;
  /// Row of the colour bar showing `value` (top = hi, bottom = lo).
  int barRow(double value) const;
};

/// The colour map's colour for `value` in [lo, hi] (clamped; lo == hi gives the lowest colour): level
/// round(255 (value − lo) / (hi − lo)) of cv::applyColorMap's table `colormap` (BGR).
cv::Vec3b colourOf(double value, double lo, double hi, int colormap);

/// Renders one layer kind of `map` (8-bit BGR). `layer` names the height layer for kElevation (e.g.
/// "elevation" or "elevation_inpainted"); kScore reads "score", kNormal "normal_x/_y/_z".
/// \throws std::invalid_argument if a needed layer is missing or px_per_cell < 1.
cv::Mat renderLayer(const GridMap& map, LayerKind kind, const RenderOptions& options,
                    const std::string& layer = "elevation", RenderLayout* layout = nullptr);

/// Writes `image` as PNG. \throws std::runtime_error naming the file if OpenCV cannot write it.
void writePng(const std::string& path, const cv::Mat& image);

}  // namespace perceptive::maptool
