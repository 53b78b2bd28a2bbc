#include "perceptive/map/elevation_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace perceptive {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

enum class Gated { kReplaced, kFused, kKept };

// The gate of steps 3 and 5 (file comment): measurement z with variance v against the estimate (h, var).
// Higher beyond the gate replaces, lower beyond it is ignored, within it the Kalman update.
//
// The gate compares the Mahalanobis distance m = d / sqrt(S), d = z − h (float), S = var + v (double),
// with ±gate. It is decided from d² against gate² S, without the square root and the division, wherever
// that is unambiguous: d is a float, so d² is exact in double, and gate² S carries a relative error below
// 1e-15, while the quotient m itself is within 4e-16 of the exact ratio; so outside a band of relative
// width 1e-12 around the gate both tests agree. Inside the band m is formed exactly as it always was.
Gated gatedFuse(float& h, float& var, float z, float v, double gate) noexcept {
  const float d = z - h;
  const double S = static_cast<double>(var) + v;
  const double d2 = static_cast<double>(d) * static_cast<double>(d), g2S = gate * gate * S;
  int side = 0;  // +1: beyond the gate above, -1: below, 0: within
  if (d2 > g2S * (1.0 + 1e-12)) {
    side = d > 0.0f ? 1 : -1;
  } else if (!(d2 < g2S * (1.0 - 1e-12))) {
    const double m = d / std::sqrt(S);
    side = m > gate ? 1 : (m < -gate ? -1 : 0);
  }
  if (side > 0) {
    h = z;
    var = v;
    return Gated::kReplaced;
  }
  if (side < 0) return Gated::kKept;
  h = (var * z + v * h) / (var + v);
  var = var * v / (var + v);
  return Gated::kFused;
}
}  // namespace

ElevationMapping::ElevationMapping(const MappingConfig& config, const Eigen::Vector2d& center_W)
    : config_(config), map_(config.grid, {kElevation, kVariance, kUpperBound}, center_W) {
  elevation_ = map_.layerIndex(kElevation);
  variance_ = map_.layerIndex(kVariance);
  upper_bound_ = map_.layerIndex(kUpperBound);
  const std::size_t n = static_cast<std::size_t>(map_.sizeX()) * static_cast<std::size_t>(map_.sizeY());
  scan_h_.assign(n, kNaN);
  scan_var_.assign(n, kNaN);
  scan_cells_.reserve(n);
  drift_diff_.reserve(n);
  col_max_.assign(static_cast<std::size_t>(map_.sizeX()), kNaN);
  row_max_.assign(static_cast<std::size_t>(map_.sizeY()), kNaN);
}

double ElevationMapping::pointSigma(double depth_m) const noexcept {
  const SensorConfig& s = config_.sensor;
  const double e = depth_m - s.quad_offset_m;
  return s.sigma_const_m + s.sigma_quad_per_m * e * e;
}

ElevationUpdateStats ElevationMapping::update(const PointCloudInput& in) noexcept {
  ElevationUpdateStats st;
  st.points = in.num_points;
  float* h = map_.data(elevation_);
  float* var = map_.data(variance_);
  float* ub = map_.data(upper_bound_);
  const std::size_t n_cells = scan_h_.size();
  const HeightVarianceConfig& vc = config_.variance;
  const auto vmin = static_cast<float>(vc.min_m2), vmax = static_cast<float>(vc.max_m2);
  const double gate = vc.mahalanobis_threshold;

  // 1. Process noise since the last update.
  const double dt = have_last_ && std::isfinite(in.t_s) ? std::max(0.0, in.t_s - t_last_) : 0.0;
  if (std::isfinite(in.t_s)) {
    t_last_ = in.t_s;
    have_last_ = true;
  }
  const auto q = static_cast<float>(vc.process_noise_m2_per_s * dt);
  for (std::size_t c = 0; c < n_cells; ++c) {
    if (std::isnan(h[c])) continue;
    var[c] += q;
    if (!(var[c] <= vmax)) {
      h[c] = var[c] = kNaN;
      ++st.cells_expired;
    }
  }

  // 2.-3. Points into the per-cell scan.
  const double q_norm = in.q_WS.coeffs().norm();  // NaN if any coefficient is (the comparisons then fail)
  const bool pose_ok = in.p_WS.allFinite() && in.p_WS.norm() <= kMaxSensorDistance_m && q_norm >= 0.5 && q_norm <= 2.0;
  if (!pose_ok || (in.points_S == nullptr && in.num_points > 0)) {
    st.rejected_invalid = in.num_points;
    return st;
  }
  const Eigen::Matrix3d R = in.q_WS.normalized().toRotationMatrix();
  const double r_body2 = config_.sensor.foot_rejection_radius_m * config_.sensor.foot_rejection_radius_m;
  const double dmin2 = config_.sensor.min_range_m * config_.sensor.min_range_m;
  const double dmax2 = config_.sensor.max_range_m * config_.sensor.max_range_m;
  const auto inRange = [&](const Eigen::Vector3d& p_S) {
    const double d2 = p_S.squaredNorm();
    return d2 >= dmin2 && d2 <= dmax2;
  };
  // Body capsules grown by the margin, each with its bounding box (most points skip the distance test).
  const double margin = config_.sensor.body_margin_m;
  const std::size_t n_caps = in.body_capsules == nullptr ? 0 : std::min(in.num_body_capsules, kMaxBodyCapsules);
  Eigen::Vector3d caps_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d caps_hi = -caps_lo;
  for (std::size_t b = 0; b < n_caps; ++b) {
    const BodyCapsule& cap = in.body_capsules[b];
    const double r = cap.radius + margin;
    caps_[b] = {cap.a, cap.b - cap.a, r * r, (cap.a.cwiseMin(cap.b).array() - r).matrix(),
                (cap.a.cwiseMax(cap.b).array() + r).matrix()};
    caps_lo = caps_lo.cwiseMin(caps_[b].lo);
    caps_hi = caps_hi.cwiseMax(caps_[b].hi);
  }
  const auto onCapsule = [&](const Eigen::Vector3d& p) {
    if (n_caps == 0 || (p.array() < caps_lo.array()).any() || (p.array() > caps_hi.array()).any()) return false;
    for (std::size_t b = 0; b < n_caps; ++b) {
      const GrownCapsule& c = caps_[b];
      if ((p.array() < c.lo.array()).any() || (p.array() > c.hi.array()).any()) continue;
      const Eigen::Vector3d d = p - c.a;
      const double len2 = c.ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp(d.dot(c.ab) / len2, 0.0, 1.0) : 0.0;
      if ((d - t * c.ab).squaredNorm() < c.r2) return true;
    }
    return false;
  };
  scan_cells_.clear();
  for (std::size_t k = 0; k < in.num_points; ++k) {
    const Eigen::Vector3d p_S(in.points_S[3 * k], in.points_S[3 * k + 1], in.points_S[3 * k + 2]);
    if (!p_S.allFinite()) {
      ++st.rejected_invalid;
      continue;
    }
    if (!inRange(p_S)) {
      ++st.rejected_range;
      continue;
    }
    const Eigen::Vector3d p_W = in.p_WS + R * p_S;
    bool on_body = false;
    for (std::size_t b = 0; b < in.num_body && !on_body; ++b) on_body = (p_W - in.p_W_body[b]).squaredNorm() < r_body2;
    on_body = on_body || onCapsule(p_W);
    if (on_body) {
      ++st.rejected_body;
      continue;
    }
    GridIndex i;
    if (!map_.index(p_W.head<2>(), i)) {
      ++st.off_map;
      continue;
    }
    ++st.used;
    const int c = map_.storageIndex(i);
    const double sigma = pointSigma(std::max(0.0, p_S.z()));
    const auto z = static_cast<float>(p_W.z());
    const auto v = static_cast<float>(std::max(vc.min_m2, sigma * sigma));
    float& sh = scan_h_[static_cast<std::size_t>(c)];
    float& sv = scan_var_[static_cast<std::size_t>(c)];
    if (std::isnan(sh)) {
      sh = z;
      sv = v;
      scan_cells_.push_back(c);  // within the reserved capacity (one entry per cell)
      continue;
    }
    gatedFuse(sh, sv, z, v, gate);  // a higher point is the cell's top
  }

  // 4. Drift compensation: median of scan − map over the cells known in both.
  drift_diff_.clear();
  for (const int c : scan_cells_) {
    if (!std::isnan(h[c])) drift_diff_.push_back(scan_h_[static_cast<std::size_t>(c)] - h[c]);
  }
  st.drift_cells = drift_diff_.size();
  if (!drift_diff_.empty()) {
    const auto mid = drift_diff_.begin() + static_cast<std::ptrdiff_t>(drift_diff_.size() / 2);
    std::nth_element(drift_diff_.begin(), mid, drift_diff_.end());
    st.drift_offset_m = *mid;
    const auto& dc = config_.drift_compensation;
    st.drift_rejected = static_cast<std::int64_t>(drift_diff_.size()) < dc.min_cells ||
                        !(std::abs(st.drift_offset_m) <= dc.max_offset_m);
    if (dc.enabled && !st.drift_rejected) {
      st.drift_correction_m = config_.drift_compensation.gain * st.drift_offset_m;
      const auto shift = static_cast<float>(st.drift_correction_m);
      for (std::size_t c = 0; c < n_cells; ++c) {
        if (!std::isnan(h[c])) h[c] += shift;
        if (!std::isnan(ub[c])) ub[c] += shift;
      }
    }
  }

  // 4b. Visibility cleanup against the (drift-corrected) map, before the scan is fused: a cell crossed by
  // the ray from the sensor to a point, whose height stands more than clearance_m above the ray there,
  // cannot be there any more (the ray passed through it).
  const VisibilityCleanupConfig& vis = config_.visibility_cleanup;
  if (vis.enabled && !scan_cells_.empty()) {
    // Only where the ray runs below the highest known cell (minus the clearance) can it pass under a
    // cell: each ray is walked from there on. Finer: per map column (row) the highest known cell; a ray
    // can clear a cell of a column only if that column's maximum stands above the ray's lowest point over
    // the column (the check projects cell centres onto the ray: up to half a cell diagonal outside the
    // column's stretch of the ray, hence the margin of one cell). So each ray starts at the first column
    // (for rays closer to the y axis: row) that passes this test, or is skipped if none does. Clearing
    // only lowers cells, so the maxima stay upper bounds during the walks: exactly the cells of the
    // whole walk from t0 are cleared.
    const float neg_inf = -std::numeric_limits<float>::infinity();
    std::fill(col_max_.begin(), col_max_.end(), neg_inf);
    std::fill(row_max_.begin(), row_max_.end(), neg_inf);
    float h_top = neg_inf;
    for (int iy = 0; iy < map_.sizeY(); ++iy) {
      float& rm = row_max_[static_cast<std::size_t>(iy)];
      for (int ix = 0; ix < map_.sizeX(); ++ix) {
        const float v = h[map_.storageIndex({ix, iy})];  // NaN compares false below
        if (v > rm) rm = v;
        float& cm = col_max_[static_cast<std::size_t>(ix)];
        if (v > cm) cm = v;
      }
      if (rm > h_top) h_top = rm;
    }
    const double z_check = static_cast<double>(h_top) - vis.clearance_m;
    const Eigen::Vector2d s_xy = in.p_WS.head<2>();
    const double s_z = in.p_WS.z();
    const auto stride = static_cast<std::size_t>(vis.ray_stride);
    const double res = map_.resolution();
    const double skip2 = std::pow((static_cast<double>(vis.skip_cells) + 0.5) * res, 2);
    // The ray parameter at which the walk of the ray s → p (from t0) must begin; > 1: nothing to clear.
    const auto firstClearable = [&](double t0, const Eigen::Vector2d& dxy, double L2, double p_z) {
      const bool along_x = std::abs(dxy.x()) >= std::abs(dxy.y());
      const double s = along_x ? s_xy.x() : s_xy.y();
      const double d = along_x ? dxy.x() : dxy.y();  // the larger component: |d| >= sqrt(L2 / 2) > 0
      const int origin = along_x ? map_.cornerCellX() : map_.cornerCellY();
      const int n = along_x ? map_.sizeX() : map_.sizeY();
      const float* m = along_x ? col_max_.data() : row_max_.data();
      const double margin_t = res / std::sqrt(L2);
      const double dz = p_z - s_z;
      const auto z_at = [&](double t) { return s_z + std::clamp(t, 0.0, 1.0) * dz; };
      int g = static_cast<int>(std::floor((s + t0 * d) / res));
      const int g_end = static_cast<int>(std::floor((s + d) / res));
      const int step = d > 0.0 ? 1 : -1;
      double ta = t0;
      for (;; g += step) {
        double tb = ((d > 0.0 ? g + 1 : g) * res - s) / d;  // where the ray leaves column g
        const bool last = (g - g_end) * step >= 0 || tb >= 1.0;
        if (last) tb = 1.0;
        const int i = g - origin;
        if (i >= 0 && i < n &&
            static_cast<double>(m[i]) > std::min(z_at(ta - margin_t), z_at(tb + margin_t)) + vis.clearance_m) {
          return ta > t0 ? std::max(t0, ta - 1e-9) : t0;  // just before the column: no cell of it is missed
        }
        if (last) return 2.0;
        ta = tb;
      }
    };
    for (std::size_t k = 0; k < in.num_points; k += stride) {
      const Eigen::Vector3d p_S(in.points_S[3 * k], in.points_S[3 * k + 1], in.points_S[3 * k + 2]);
      if (!p_S.allFinite() || !inRange(p_S)) continue;
      const Eigen::Vector3d p_W = in.p_WS + R * p_S;
      const Eigen::Vector2d dxy = p_W.head<2>() - s_xy;
      const double L2 = dxy.squaredNorm();
      if (L2 < 1e-12) continue;  // a vertical ray crosses only the point's own cell
      if (p_W.z() >= z_check) continue;  // the whole ray runs above every cell
      const double t0 = s_z > z_check ? (s_z - z_check) / (s_z - p_W.z()) : 0.0;
      const double t1 = firstClearable(t0, dxy, L2, p_W.z());
      if (t1 > 1.0) continue;
      GridIndex own{-1, -1};
      if (vis.upper_bound && !map_.index(p_W.head<2>(), own)) own = GridIndex{-1, -1};
      map_.forEachOnLine(s_xy + t1 * dxy, p_W.head<2>(), [&](const GridIndex& i) {
        const Eigen::Vector2d c = map_.position(i);
        const int ci = map_.storageIndex(i);
        const auto zRay = [&] {
          const double t = std::clamp((c - s_xy).dot(dxy) / L2, 0.0, 1.0);
          return s_z + t * (p_W.z() - s_z);
        };
        if (std::isnan(h[ci])) {  // unknown: the ray bounds it from above (not the point's own cell)
          if (vis.upper_bound && i != own) {
            const auto bound = static_cast<float>(zRay() + vis.upper_bound_margin_m);
            if (!(ub[ci] <= bound)) ub[ci] = bound;  // NaN: the first bound
          }
          return;
        }
        if ((c - p_W.head<2>()).squaredNorm() <= skip2) return;  // the point's cell and its neighbours
        const double z_ray = zRay();
        if (h[ci] > z_ray + vis.clearance_m) {
          h[ci] = var[ci] = kNaN;
          ++st.cells_cleared;
        }
      });
    }
  }

  // 5. Fusion into the map.
  for (const int ci : scan_cells_) {
    const auto c = static_cast<std::size_t>(ci);
    const float z = scan_h_[c], v = scan_var_[c];
    scan_h_[c] = scan_var_[c] = kNaN;  // ready for the next scan
    if (std::isnan(h[c])) {
      h[c] = z;
      var[c] = std::clamp(v, vmin, vmax);
      ++st.cells_new;
      continue;
    }
    switch (gatedFuse(h[c], var[c], z, v, gate)) {
      case Gated::kReplaced: ++st.cells_replaced; break;
      case Gated::kFused: ++st.cells_fused; break;
      case Gated::kKept: ++st.cells_kept; break;
    }
    var[c] = std::clamp(var[c], vmin, vmax);
  }
  return st;
}

}  // namespace perceptive
