#include "perceptive/map/terrain_layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

namespace perceptive {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// The slope limiter: the smaller of two one-sided differences of the same sign, else 0.
inline double minmod(double a, double b) noexcept {
  if (a * b <= 0.0) return 0.0;
  return std::abs(a) <= std::abs(b) ? a : b;
}

/// ∂h/∂x at (ix, iy) of the row-major image f (rows × cols, cell size r): the minmod of the forward and the
/// backward difference, each a 1-2-1 weighted mean over rows iy − 1, iy, iy + 1 (rows clamped at the
/// border); at the first / last column only the side inside the image. ∂h/∂y is the same on the transpose
/// (the strides swapped).
inline double limitedDerivative(const float* f, int i, int j, int n_i, int n_j, std::ptrdiff_t stride_i,
                                std::ptrdiff_t stride_j, double r) noexcept {
  // i: the index along the derivative's axis, j: across it.
  const auto at = [&](int ii, int jj) { return static_cast<double>(f[ii * stride_i + jj * stride_j]); };
  const int jm = std::max(j - 1, 0), jp = std::min(j + 1, n_j - 1);
  const auto diff = [&](int i0, int i1) {  // 1-2-1 mean of f(i1) − f(i0) over the three lines
    return (at(i1, jm) - at(i0, jm) + 2.0 * (at(i1, j) - at(i0, j)) + at(i1, jp) - at(i0, jp)) / (4.0 * r);
  };
  const bool has_back = i > 0, has_fwd = i + 1 < n_i;
  if (has_back && has_fwd) return minmod(diff(i, i + 1), diff(i - 1, i));
  if (has_fwd) return diff(i, i + 1);
  if (has_back) return diff(i - 1, i);
  return 0.0;
}

inline double clamp01(double x) noexcept { return std::clamp(x, 0.0, 1.0); }

/// Steps 3. and 4.'s images from the height image `filled` (cell size r): Sobel gradients gx, gy (a 3x3
/// Sobel of a plane is 8 r times its slope), the slope s normalised by π/2 and the window × window box
/// means of s, s² and h. The outputs are (re)allocated only if their size or type differs.
void slopeAndWindowMeans(const cv::Mat& filled, double r, int window, cv::Mat& gx, cv::Mat& gy, cv::Mat& s,
                         cv::Mat& mean_s, cv::Mat& mean_s2, cv::Mat& mean_h, cv::Mat& tmp) {
  cv::Sobel(filled, gx, CV_32F, 1, 0, 3, 1.0 / (8.0 * r), 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(filled, gy, CV_32F, 0, 1, 3, 1.0 / (8.0 * r), 0.0, cv::BORDER_REPLICATE);
  s.create(filled.rows, filled.cols, CV_32F);
  for (int iy = 0; iy < filled.rows; ++iy) {
    const float* gxr = gx.ptr<float>(iy);
    const float* gyr = gy.ptr<float>(iy);
    float* sr = s.ptr<float>(iy);
    for (int ix = 0; ix < filled.cols; ++ix) {
      sr[ix] = static_cast<float>(std::atan(std::hypot(gxr[ix], gyr[ix])) / (0.5 * M_PI));
    }
  }
  const cv::Size w(window, window);
  cv::blur(s, mean_s, w, cv::Point(-1, -1), cv::BORDER_REPLICATE);
  cv::multiply(s, s, tmp);
  cv::blur(tmp, mean_s2, w, cv::Point(-1, -1), cv::BORDER_REPLICATE);
  cv::blur(filled, mean_h, w, cv::Point(-1, -1), cv::BORDER_REPLICATE);
}

/// Eq. (5) unscaled, each term normalised to [0, 1]: λ1 · 2σ(s) + λ2 · s̄² + λ3 · |h − h̄| / h_max, from the
/// cell's height h and the window means h̄, s̄ and mean(s²).
inline double eq5(const FootholdScoreConfig& c, double max_step_m, double h, double mean_h, double mean_s,
                  double mean_s2) noexcept {
  const double sigma = std::sqrt(std::max(0.0, mean_s2 - mean_s * mean_s));
  const double rough = std::abs(h - mean_h) / max_step_m;
  return c.lambda_edges * clamp01(2.0 * sigma) + c.lambda_slope * clamp01(mean_s * mean_s) +
         c.lambda_roughness * clamp01(rough);
}

/// Eq. (5) at the edge of a straight step of height max_step_m at cell size r and this window: the
/// highest unscaled score over an image across the step, computed by the same image operations as the map.
double maxStepEdgeScore(const FootholdScoreConfig& c, double max_step_m, double r, int window) {
  const int rows = window + 2, cols = 2 * window + 4;
  cv::Mat f(rows, cols, CV_32F), gx, gy, s, mean_s, mean_s2, mean_h, tmp;
  for (int iy = 0; iy < rows; ++iy) {
    for (int ix = 0; ix < cols; ++ix) f.at<float>(iy, ix) = ix < cols / 2 ? 0.0f : static_cast<float>(max_step_m);
  }
  slopeAndWindowMeans(f, r, window, gx, gy, s, mean_s, mean_s2, mean_h, tmp);
  double best = 0.0;
  for (int iy = 0; iy < rows; ++iy) {
    for (int ix = 0; ix < cols; ++ix) {
      best = std::max(best, eq5(c, max_step_m, f.at<float>(iy, ix), mean_h.at<float>(iy, ix), mean_s.at<float>(iy, ix),
                                mean_s2.at<float>(iy, ix)));
    }
  }
  return best;
}
}  // namespace

struct TerrainLayers::Images {
  cv::Mat h_, unknown_mask_, filled_, gx_, gy_, s_, mean_s_, mean_s2_, mean_h_, tmp_;
  cv::Mat h16_, out16_;  // 16-bit images for cv::inpaint
  cv::Mat blur_, lap_, ero_, edge_, edge_near_;  // edge sharpening
};

TerrainLayers::~TerrainLayers() = default;

TerrainLayers::TerrainLayers(GridMap& map, const FootholdConfig& foothold, const EdgeSharpeningConfig& sharpening,
                             const NormalsConfig& normals)
    : score_(foothold.score), sharpening_(sharpening), normals_(normals), max_step_m_(foothold.max_step_height_m) {
  elevation_ = map.layerIndex("elevation");
  if (elevation_ < 0) throw std::invalid_argument("TerrainLayers: the map has no 'elevation' layer");
  inpainted_ = map.addLayer("elevation_inpainted");
  nx_ = map.addLayer("normal_x");
  ny_ = map.addLayer("normal_y");
  nz_ = map.addLayer("normal_z");
  slope_ = map.addLayer("slope");
  score_layer_ = map.addLayer("score");
  upper_bound_ = map.layerIndex("upper_bound");
  window_ = 2 * std::max(1, static_cast<int>(std::lround(score_.window_radius_m / map.resolution()))) + 1;
  if (score_.scale_to_max_step_edge) {
    const double ref = maxStepEdgeScore(score_, max_step_m_, map.resolution(), window_);
    score_scale_ = ref > 1e-9 ? 1.0 / ref : 1.0;
  }
  // Images in map order: rows = y index, columns = x index.
  const int rows = map.sizeY(), cols = map.sizeX();
  im_ = std::make_unique<Images>();
  Images& I = *im_;
  for (cv::Mat* m : {&I.h_, &I.filled_, &I.gx_, &I.gy_, &I.s_, &I.mean_s_, &I.mean_s2_, &I.mean_h_, &I.tmp_,
                     &I.blur_, &I.lap_, &I.ero_}) {
    m->create(rows, cols, CV_32F);
  }
  I.unknown_mask_.create(rows, cols, CV_8U);
  I.edge_.create(rows, cols, CV_8U);
  I.edge_near_.create(rows, cols, CV_8U);
  I.h16_.create(rows, cols, CV_16U);
  I.out16_.create(rows, cols, CV_16U);
}

void TerrainLayers::compute(GridMap& map) noexcept {
  try {
    Images& I = *im_;
    cv::Mat &h_ = I.h_, &unknown_mask_ = I.unknown_mask_, &filled_ = I.filled_, &gx_ = I.gx_, &gy_ = I.gy_,
            &s_ = I.s_, &mean_s_ = I.mean_s_, &mean_s2_ = I.mean_s2_, &mean_h_ = I.mean_h_, &tmp_ = I.tmp_;
    const int rows = map.sizeY(), cols = map.sizeX();
    // Unroll the circular buffer into map order; NaN → 0 with a mask.
    int known = 0;
    for (int iy = 0; iy < rows; ++iy) {
      float* hr = h_.ptr<float>(iy);
      unsigned char* um = unknown_mask_.ptr<unsigned char>(iy);
      for (int ix = 0; ix < cols; ++ix) {
        const float v = map.at(elevation_, {ix, iy});
        const bool k = std::isfinite(v);
        hr[ix] = k ? v : 0.0f;
        um[ix] = k ? 0 : 255;
        known += k ? 1 : 0;
      }
    }
    if (known == 0) {
      for (int layer : {inpainted_, nx_, ny_, nz_, slope_, score_layer_}) map.fill(layer, kNaN);
      return;
    }
    // 1. In-painting (Telea, radius 3 cells) on a 16-bit image of the known heights scaled to their range
    //    (cv::inpaint's 32-bit float path rounds as for integers and is off by up to ~1 in the image's
    //    units: measured with OpenCV 4.6); known cells keep their measured height.
    if (known < rows * cols) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int iy = 0; iy < rows; ++iy) {
        const float* hr = h_.ptr<float>(iy);
        const unsigned char* um = unknown_mask_.ptr<unsigned char>(iy);
        for (int ix = 0; ix < cols; ++ix) {
          if (um[ix] == 0) {
            lo = std::min(lo, static_cast<double>(hr[ix]));
            hi = std::max(hi, static_cast<double>(hr[ix]));
          }
        }
      }
      const double scale = hi - lo > 1e-9 ? 65535.0 / (hi - lo) : 0.0;
      h_.convertTo(I.h16_, CV_16U, scale, -scale * lo);  // saturating: unknown cells (0) clamp to 0
      cv::inpaint(I.h16_, unknown_mask_, I.out16_, 3.0, cv::INPAINT_TELEA);
      for (int iy = 0; iy < rows; ++iy) {
        float* fr = filled_.ptr<float>(iy);
        const float* hr = h_.ptr<float>(iy);
        const unsigned short* o = I.out16_.ptr<unsigned short>(iy);
        const unsigned char* um = unknown_mask_.ptr<unsigned char>(iy);
        for (int ix = 0; ix < cols; ++ix) {
          fr[ix] = um[ix] ? static_cast<float>(scale > 0.0 ? lo + o[ix] / scale : lo) : hr[ix];
        }
      }
    } else {
      h_.copyTo(filled_);
    }
    // 1a. The free-space bound of unknown cells (rays passed above them at that height).
    if (upper_bound_ >= 0 && known < rows * cols) {
      for (int iy = 0; iy < rows; ++iy) {
        float* fr = filled_.ptr<float>(iy);
        const unsigned char* um = unknown_mask_.ptr<unsigned char>(iy);
        for (int ix = 0; ix < cols; ++ix) {
          const float b = map.at(upper_bound_, {ix, iy});
          if (um[ix] != 0 && b < fr[ix]) fr[ix] = b;  // NaN: no bound
        }
      }
    }
    // 1b. Edge sharpening (Sec. III) of the in-painted cells: where the smoothed layer bends (|Laplacian| >
    //     threshold: an edge, not a plane or a slope), the in-painted cells within the window of such a
    //     bend take the minimum of their window, so a ramp in-painted across an occluded step edge becomes a
    //     step at the edge of the measured upper level. The minimum because a camera's occlusion shadow lies
    //     behind an edge and below the ray that grazed it: past a step down the unseen floor is the lower
    //     level, not the top extended (in-painting extended it and the foot stepped into the void).
    if (sharpening_.enabled && known < rows * cols) {
      const float thr = static_cast<float>(sharpening_.laplacian_threshold_m);
      // OpenCV's Gaussian kernel for a given sigma (CV_32F) has radius round(4 sigma); + 1 for the Laplacian.
      const int border = static_cast<int>(std::lround(4.0 * sharpening_.blur_sigma_cells)) + 1;
      const int w = 2 * static_cast<int>(sharpening_.window_radius_cells) + 1;
      const cv::Mat kernel = cv::Mat::ones(w, w, CV_8U);
      cv::GaussianBlur(filled_, I.blur_, cv::Size(0, 0), sharpening_.blur_sigma_cells, 0.0, cv::BORDER_REPLICATE);
      cv::Laplacian(I.blur_, I.lap_, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
      // Cells within the smoothing kernel of the map border are no edge: the replicated border bends a slope.
      const int b = std::min({border, rows / 2, cols / 2});
      I.edge_.setTo(0);
      for (int iy = b; iy < rows - b; ++iy) {
        const float* l = I.lap_.ptr<float>(iy);
        unsigned char* em = I.edge_.ptr<unsigned char>(iy);
        for (int ix = b; ix < cols - b; ++ix) em[ix] = std::abs(l[ix]) > thr ? 255 : 0;
      }
      cv::dilate(I.edge_, I.edge_near_, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
      // Two passes: the minimum reaches across strips up to twice the window (a strip's cells are in-painted too).
      for (int pass = 0; pass < 2; ++pass) {
        cv::erode(filled_, I.ero_, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
        for (int iy = 0; iy < rows; ++iy) {
          float* f = filled_.ptr<float>(iy);
          const float* e = I.ero_.ptr<float>(iy);
          const unsigned char* um = unknown_mask_.ptr<unsigned char>(iy);
          const unsigned char* en = I.edge_near_.ptr<unsigned char>(iy);
          for (int ix = 0; ix < cols; ++ix) {
            if (um[ix] != 0 && en[ix] != 0) f[ix] = e[ix];
          }
        }
      }
    }
    const double r = map.resolution();
    // 2./3./4. Sobel gradients, the slope normalised by π/2 and the window means (box filters) s̄, mean of
    //    s², h̄; the normals from the Sobel gradients unless they are slope-limited (below).
    slopeAndWindowMeans(filled_, r, window_, gx_, gy_, s_, mean_s_, mean_s2_, mean_h_, tmp_);
    const bool limited = normals_.slope_limited;
    const float* f0 = filled_.ptr<float>(0);
    const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(filled_.step1());
    for (int iy = 0; iy < rows; ++iy) {
      const float* fr = filled_.ptr<float>(iy);
      const float* gxr = gx_.ptr<float>(iy);
      const float* gyr = gy_.ptr<float>(iy);
      const float* sr = s_.ptr<float>(iy);
      const float* msr = mean_s_.ptr<float>(iy);
      const float* ms2r = mean_s2_.ptr<float>(iy);
      const float* mhr = mean_h_.ptr<float>(iy);
      for (int ix = 0; ix < cols; ++ix) {
        const GridIndex i{ix, iy};
        map.at(inpainted_, i) = fr[ix];
        // 2. The normal: slope-limited (minmod) or Sobel partial derivatives.
        const double dhx = limited ? limitedDerivative(f0, ix, iy, cols, rows, 1, row_stride, r) : gxr[ix];
        const double dhy = limited ? limitedDerivative(f0, iy, ix, rows, cols, row_stride, 1, r) : gyr[ix];
        const double nrm = std::sqrt(1.0 + dhx * dhx + dhy * dhy);
        map.at(nx_, i) = static_cast<float>(-dhx / nrm);
        map.at(ny_, i) = static_cast<float>(-dhy / nrm);
        map.at(nz_, i) = static_cast<float>(1.0 / nrm);
        map.at(slope_, i) = static_cast<float>(sr[ix] * 0.5 * M_PI);
        double sf = score_scale_ * eq5(score_, max_step_m_, fr[ix], mhr[ix], msr[ix], ms2r[ix]);  // eq. (5)
        if (unknown_mask_.ptr<unsigned char>(iy)[ix] != 0) sf = std::max(sf, score_.unobserved_score);  // in-painted
        map.at(score_layer_, i) = static_cast<float>(clamp01(sf));
      }
    }
  } catch (...) {
    // OpenCV reports errors as exceptions (e.g. out of memory): the layers are then unknown.
    for (int layer : {inpainted_, nx_, ny_, nz_, slope_, score_layer_}) map.fill(layer, kNaN);
  }
}

}  // namespace perceptive
