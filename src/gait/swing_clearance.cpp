#include "perceptive/gait/swing_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "perceptive/common/errors.hpp"

namespace perceptive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTimeSamples = 40;  // instants j / 40 of the swing checked by swingClearanceMargin

/// Rest-to-rest minimum-jerk progress 10 s^3 - 15 s^4 + 6 s^5 (the quintics of SwingTrajectory).
double minimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

SwingShape familyShape(double apex_fraction, double lift, double land, const SwingClearanceParams& p) {
  SwingShape s;
  s.xy_begin = lift * p.xy_begin_max;
  s.apex_begin = apex_fraction - lift * (apex_fraction - p.apex_begin_min);
  s.xy_end = 1.0 - land * (1.0 - p.xy_end_min);
  s.apex_end = apex_fraction + land * (p.apex_end_max - apex_fraction);
  return s;
}

}  // namespace

void validateSwingClearanceParams(const SwingClearanceParams& p, double apex_fraction) {
  auto fail = [](const char* key, const char* expected, double got) {
    std::ostringstream os;
    os << "SwingClearanceParams: key '" << key << "': expected " << expected << ", got " << got;
    throw ConfigError(os.str());
  };
  auto nonNegative = [&](const char* key, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(key, "a finite number >= 0 [m]", v);
  };
  nonNegative("path_clearance_m", p.path_clearance_m);
  nonNegative("lateral_m", p.lateral_m);
  nonNegative("endpoint_tolerance_m", p.endpoint_tolerance_m);
  nonNegative("foot_bottom_m", p.foot_bottom_m);
  if (!std::isfinite(p.window_m) || p.window_m <= 0.0) fail("window_m", "a finite number > 0 [m]", p.window_m);
  if (p.levels < 1) fail("levels", "an integer >= 1", p.levels);
  if (!(p.apex_begin_min > 0.0 && p.apex_begin_min <= apex_fraction)) {
    fail("apex_begin_min", "a fraction in (0, apex fraction]", p.apex_begin_min);
  }
  if (!(p.apex_end_max >= apex_fraction && p.apex_end_max < 1.0)) {
    fail("apex_end_max", "a fraction in [apex fraction, 1)", p.apex_end_max);
  }
  if (!(p.xy_begin_max >= 0.0 && p.xy_begin_max < p.xy_end_min)) {
    fail("xy_begin_max", "a fraction in [0, xy_end_min)", p.xy_begin_max);
  }
  if (!(p.xy_end_min <= 1.0)) fail("xy_end_min", "a fraction in (xy_begin_max, 1]", p.xy_end_min);
  if (!familyShape(apex_fraction, 1.0, 1.0, p).isValid()) {
    fail("apex_begin_min", "a boxiest shape that is a valid SwingShape", p.apex_begin_min);
  }
}

void sampleSwingEnvelope(const Terrain& terrain, const Eigen::Vector2d& xy_liftoff,
                         const Eigen::Vector2d& xy_foothold, const SwingClearanceParams& params,
                         SwingEnvelope& envelope) noexcept {
  const Eigen::Vector2d d = xy_foothold - xy_liftoff;
  const double length = d.norm();
  envelope.length_m = length;
  const Eigen::Vector2d u = length > 1e-9 ? Eigen::Vector2d(d / length) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d half = params.window_m * u;
  constexpr int K = SwingEnvelope::kSamples;
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d c = xy_liftoff + (static_cast<double>(k) / (K - 1)) * d;
    double h = terrain.maxHeightAlongSegment(c - half, c + half);
    if (params.lateral_m > 0.0) {
      const Eigen::Vector2d o = params.lateral_m * n;
      h = std::fmax(h, terrain.maxHeightAlongSegment(c - half + o, c + half + o));
      h = std::fmax(h, terrain.maxHeightAlongSegment(c - half - o, c + half - o));
    }
    envelope.h[static_cast<std::size_t>(k)] = std::isnan(h) ? -kInf : h;
  }
}

double swingClearanceMargin(const SwingEnvelope& envelope, const SwingShape& shape, double z_liftoff,
                            double z_apex, double z_target, double ground_liftoff, double ground_target,
                            const SwingClearanceParams& params) noexcept {
  constexpr int K = SwingEnvelope::kSamples;
  const double L = envelope.length_m;
  // Near an end point (within the window of the foot standing there) terrain no higher than that end
  // point's ground (+ tolerance) is the ground itself.
  const double r_end = params.window_m + L / (K - 1);
  double margin = kInf;
  for (int j = 1; j < kTimeSamples; ++j) {
    const double tau = static_cast<double>(j) / kTimeSamples;
    if (tau <= shape.xy_begin || tau >= shape.xy_end) continue;  // at rest horizontally: vertical moves only
    const double sigma = minimumJerk((tau - shape.xy_begin) / (shape.xy_end - shape.xy_begin));
    if (!(sigma > 0.0 && sigma < 1.0)) continue;
    double z;
    if (tau < shape.apex_begin) {
      z = z_liftoff + (z_apex - z_liftoff) * minimumJerk(tau / shape.apex_begin);
    } else if (tau < shape.apex_end) {
      z = z_apex;
    } else {
      z = z_apex + (z_target - z_apex) * minimumJerk((tau - shape.apex_end) / (1.0 - shape.apex_end));
    }
    const double u = sigma * (K - 1);
    const int k0 = std::clamp(static_cast<int>(u), 0, K - 1);
    const int k1 = std::min(k0 + 1, K - 1);
    const double H = std::max(envelope.h[static_cast<std::size_t>(k0)], envelope.h[static_cast<std::size_t>(k1)]);
    if (!std::isfinite(H)) continue;  // nothing known near the foot
    const double s = sigma * L;
    if (s < r_end && H <= ground_liftoff + params.endpoint_tolerance_m) continue;
    if (s > L - r_end && H <= ground_target + params.endpoint_tolerance_m) continue;
    margin = std::min(margin, z - params.foot_bottom_m - H - params.path_clearance_m);
  }
  return margin;
}

SwingShapeChoice chooseSwingShape(const SwingEnvelope& envelope, double apex_fraction, double z_liftoff,
                                  double z_apex, double z_target, double ground_liftoff, double ground_target,
                                  const SwingClearanceParams& params) noexcept {
  const int L = std::max(1, params.levels);
  SwingShapeChoice best;
  best.shape = SwingShape::nominal(apex_fraction);
  best.min_margin_m = -kInf;
  for (int total = 0; total <= 2 * L; ++total) {
    for (int lift = std::max(0, total - L); lift <= std::min(total, L); ++lift) {
      const int land = total - lift;
      // Level 0 on both sides is SwingShape::nominal(apex_fraction) exactly (x - 0 * y = x).
      const SwingShape shape =
          familyShape(apex_fraction, static_cast<double>(lift) / L, static_cast<double>(land) / L, params);
      const double m = swingClearanceMargin(envelope, shape, z_liftoff, z_apex, z_target, ground_liftoff,
                                            ground_target, params);
      if (m >= 0.0) return {shape, m, true, lift, land};
      if (m > best.min_margin_m) best = {shape, m, false, lift, land};
    }
  }
  return best;
}

}  // namespace perceptive
