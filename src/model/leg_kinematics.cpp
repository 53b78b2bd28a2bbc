#include "perceptive/model/leg_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace perceptive {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Targets this close to the workspace boundary [m] are treated as reachable (acos argument clamped);
// the resulting foot-position error is at most this value.
constexpr double kReachTolerance = 1e-10;
// Below this [m] a direction (e.g. of the target about the HAA axis) is undefined; q_current is kept.
constexpr double kTinyLength = 1e-12;
// Mirror-image closest points whose distances differ by less than this [m] count as tied.
constexpr double kTieTolerance = 1e-12;
// Samples per boundary circle before the golden-section refinement of the closest-point search.
constexpr int kCircleSamples = 64;
// DLS uses a Cholesky solve when λ² exceeds this fraction of trace(JJᵀ), the SVD otherwise.
constexpr double kCholeskyMinDampingRatio = 1e-8;
constexpr int kGoldenIterations = 30;  // bracket ~1e-7 rad, then Newton
constexpr int kNewtonIterations = 6;

/// x-z vector (x, z) of the planar leg problem.
struct Vec2 {
  double x = 0.0;
  double z = 0.0;
};

double norm(const Vec2& v) { return std::hypot(v.x, v.z); }
/// Angle of v measured so that rotY(θ) adds θ: v = |v| (sin ψ, cos ψ).
double angleY(const Vec2& v) { return std::atan2(v.x, v.z); }
/// R_y(θ) restricted to the x-z plane.
Vec2 rotY(double theta, const Vec2& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x + s * v.z, -s * v.x + c * v.z};
}

Eigen::Vector3d rotX(double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
}
Eigen::Vector3d rotY(double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z()};
}

/// Wraps to [-π, π].
double wrapToPi(double a) { return std::remainder(a, kTwoPi); }

/// The 2π-equivalent of `angle` nearest `reference` that lies in [lo, hi]; if no equivalent lies in
/// [lo, hi], the equivalent nearest `reference`.
double nearestEquivalent(double angle, double reference, double lo, double hi) {
  const double nearest = reference + wrapToPi(angle - reference);
  if (nearest >= lo && nearest <= hi) return nearest;
  if (nearest < lo) {
    const double up = nearest + kTwoPi * std::ceil((lo - nearest) / kTwoPi);
    return up <= hi ? up : nearest;
  }
  const double down = nearest - kTwoPi * std::ceil((nearest - hi) / kTwoPi);
  return down >= lo ? down : nearest;
}

/// Constant quantities of the leg, in the hip frame (the frame rotated by HAA).
struct LegPlane {
  double d = 0.0;   // lateral offset of the leg plane from the HAA axis: a_y + b_y + c_y
  double ax = 0.0;  // HFE position in the hip frame, x and z
  double az = 0.0;
  Vec2 b, c;        // x-z parts of HFE->KFE and KFE->FOOT
  double lb = 0.0, lc = 0.0;
  double phi = 0.0;  // knee angle of the fully stretched leg
  double r_min = 0.0, r_max = 0.0;
};

LegPlane makePlane(const LegGeometry& g) {
  LegPlane p;
  p.d = g.p_HAA_HFE.y() + g.p_HFE_KFE.y() + g.p_KFE_FOOT.y();
  p.ax = g.p_HAA_HFE.x();
  p.az = g.p_HAA_HFE.z();
  p.b = {g.p_HFE_KFE.x(), g.p_HFE_KFE.z()};
  p.c = {g.p_KFE_FOOT.x(), g.p_KFE_FOOT.z()};
  p.lb = norm(p.b);
  p.lc = norm(p.c);
  // b · R_y(q)c = lb lc cos(q − φ), maximal (stretched leg) at q = φ.
  p.phi = std::atan2(p.b.x * p.c.z - p.b.z * p.c.x, p.b.x * p.c.x + p.b.z * p.c.z);
  p.r_min = std::abs(p.lb - p.lc);
  p.r_max = p.lb + p.lc;
  return p;
}

/// HFE angle that points the (b, R_y(q_kfe) c) chain along s; keeps `q_hfe_current` if undefined.
double hfeAngle(const LegPlane& p, const Vec2& s, double q_kfe, double q_hfe_current) {
  const Vec2 rc = rotY(q_kfe, p.c);
  const Vec2 w{p.b.x + rc.x, p.b.z + rc.z};
  if (norm(s) < kTinyLength || norm(w) < kTinyLength) return q_hfe_current;
  return angleY(s) - angleY(w);
}

/// Squared distance, in the reduced coordinates (x along the HAA axis, distance from it), between the
/// target (u + a_x, ρ) and the foot with leg-plane vector s = R (sin θ, cos θ) from the HFE.
struct CircleProblem {
  double u, rho, d, az, radius;
  /// f at the angle θ with sin θ = s, cos θ = c.
  double at(double s, double c) const {
    const double x = u - radius * s;
    const double z = az + radius * c;
    const double e = rho - std::sqrt(d * d + z * z);
    return x * x + e * e;
  }
  double operator()(double theta) const { return at(std::sin(theta), std::cos(theta)); }
};

double goldenMinimum(const CircleProblem& f, double lo, double hi) {
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < kGoldenIterations; ++i) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  return f1 < f2 ? x1 : x2;
}

/// Derivative of CircleProblem with respect to θ.
double circleDerivative(const CircleProblem& f, double theta) {
  const double s = std::sin(theta), c = std::cos(theta);
  const double x = f.u - f.radius * s;
  const double z = f.az + f.radius * c;
  const double h = std::sqrt(f.d * f.d + z * z);
  const double e = f.rho - h;
  const double dh = h > kTinyLength ? -z * f.radius * s / h : 0.0;
  return -2.0 * x * f.radius * c - 2.0 * e * dh;
}

/// Golden-section search gives θ only to ~sqrt(eps) (f is flat at its minimum), and stops at the
/// bracket end if the minimum lies just outside; a few safeguarded Newton steps on f'(θ) = 0
/// (finite-difference f''), each shorter than `max_step` and reducing |f'|, bring it to full precision.
double polishMinimum(const CircleProblem& f, double theta, double max_step) {
  constexpr double kStep = 1e-6;
  double g = circleDerivative(f, theta);
  for (int i = 0; i < kNewtonIterations; ++i) {
    const double gg = (circleDerivative(f, theta + kStep) - circleDerivative(f, theta - kStep)) / (2.0 * kStep);
    if (!(gg > 0.0)) break;  // not locally convex: keep the golden-section result
    const double next = theta - g / gg;
    if (!(std::abs(next - theta) < max_step)) break;
    const double next_g = circleDerivative(f, next);
    if (!(std::abs(next_g) < std::abs(g))) break;
    theta = next;
    g = next_g;
  }
  return theta;
}

/// A candidate foot placement in the hip frame: leg-plane vector s from the HFE, hip-frame height
/// z = a_z + s_z (selects the HAA branch), knee angle, and distance to the target.
struct Candidate {
  Vec2 s;
  double z = 0.0;
  double q_kfe = 0.0;
  double distance = 0.0;
  bool valid = false;
};

}  // namespace

Eigen::Vector3d legForwardKinematics(const LegGeometry& g, const Eigen::Vector3d& q) {
  const Eigen::Vector3d r_HFE_FOOT = rotY(q.y(), Eigen::Vector3d(g.p_HFE_KFE + rotY(q.z(), g.p_KFE_FOOT)));
  return g.p_B_HAA + rotX(q.x(), Eigen::Vector3d(g.p_HAA_HFE + r_HFE_FOOT));
}

Eigen::Matrix3d legJacobian(const LegGeometry& g, const Eigen::Vector3d& q) {
  const Eigen::Vector3d r_KFE_FOOT = rotY(q.y() + q.z(), g.p_KFE_FOOT);          // hip frame
  const Eigen::Vector3d r_HFE_FOOT = rotY(q.y(), g.p_HFE_KFE) + r_KFE_FOOT;      // hip frame
  const Eigen::Vector3d r_HAA_FOOT = rotX(q.x(), Eigen::Vector3d(g.p_HAA_HFE + r_HFE_FOOT));  // base
  const Eigen::Vector3d e_x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e_y = rotX(q.x(), Eigen::Vector3d::UnitY());  // HFE and KFE axis in base
  Eigen::Matrix3d J;
  J.col(0) = e_x.cross(r_HAA_FOOT);
  J.col(1) = e_y.cross(rotX(q.x(), r_HFE_FOOT));
  J.col(2) = e_y.cross(rotX(q.x(), r_KFE_FOOT));
  return J;
}

LegIkResult solveLegIk(const LegGeometry& g, const Eigen::Vector3d& p_B_foot,
                       const Eigen::Vector3d& q_current) {
  const LegPlane p = makePlane(g);
  const Eigen::Vector3d t = p_B_foot - g.p_B_HAA;  // HAA -> target, base frame
  const double rho = std::hypot(t.y(), t.z());      // distance from the HAA axis
  const double u = t.x() - p.ax;                    // target x relative to the HFE
  const double abs_d = std::abs(p.d);

  // HAA angle that rotates the hip-frame point (·, d, z) onto the target's direction about x.
  auto haaAngle = [&](double z) {
    if (rho < kTinyLength) return q_current.x();  // target on the HAA axis: any HAA is equivalent
    return nearestEquivalent(std::atan2(t.z(), t.y()) - std::atan2(z, p.d), q_current.x(), g.q_min.x(),
                             g.q_max.x());
  };
  const double knee_sign = wrapToPi(q_current.z() - p.phi) >= 0.0 ? 1.0 : -1.0;
  // Knee angle on the current knee branch for a leg-plane distance n between HFE and foot.
  auto kneeAngle = [&](double n) {
    const double denom = 2.0 * p.lb * p.lc;
    const double cos_arg = denom > 0.0 ? (n * n - p.lb * p.lb - p.lc * p.lc) / denom : 1.0;
    return p.phi + knee_sign * std::acos(std::clamp(cos_arg, -1.0, 1.0));
  };

  Candidate best;
  bool reachable = false;

  // Reachable target: the hip-frame height is ±sqrt(ρ² − d²) (two HAA branches); keep the branches whose
  // leg-plane distance lies in the annulus [r_min, r_max] and take the one with HAA nearest q_current.
  if (rho >= abs_d - kReachTolerance) {
    const double z_abs = std::sqrt(std::max(rho * rho - p.d * p.d, 0.0));
    double best_haa_gap = 0.0;
    for (const double sign : {-1.0, 1.0}) {
      const double z = sign * z_abs;
      const Vec2 s{u, z - p.az};
      const double n = norm(s);
      if (n > p.r_max + kReachTolerance || n < p.r_min - kReachTolerance) continue;
      const double gap = std::abs(haaAngle(z) - q_current.x());
      if (!best.valid || gap < best_haa_gap) {
        best = {s, z, kneeAngle(n), 0.0, true};
        best_haa_gap = gap;
      }
    }
    reachable = best.valid;
  }

  if (!reachable) {
    // Closest workspace point. Eliminating the HAA angle (it turns the leg plane toward the target),
    // the squared distance of a foot at leg-plane vector s is
    //   f(s) = (u − s_x)² + (ρ − sqrt(d² + (a_z + s_z)²))²,
    // minimised over the annulus r_min ≤ |s| ≤ r_max. Its only interior critical point off the
    // workspace is s = (u, −a_z) (foot level with the HAA axis, f = (|d| − ρ)², the global minimum,
    // possible only for ρ < |d|); otherwise the minimum lies on one of the two boundary circles.
    const Vec2 s_level{u, -p.az};
    const double n_level = norm(s_level);
    if (rho < abs_d && n_level <= p.r_max && n_level >= p.r_min) {
      best = {s_level, 0.0, kneeAngle(n_level), abs_d - rho, true};
    } else {
      // Per circle and per HAA branch (sign of the hip-frame height z): best of kCircleSamples samples,
      // refined by golden-section search over one sample spacing either side, then Newton-polished.
      std::array<Candidate, 4> candidates{};
      const std::array<double, 2> radii{p.r_max, p.r_min};
      const std::array<double, 2> knees{p.phi, p.phi + kPi};  // stretched, fully folded
      const double step = kTwoPi / kCircleSamples;
      // Lower bound for any fully folded foot: its 3-D distance from the HFE is
      // ℓ_in = sqrt(r_min² + (b_y + c_y)²), and the HFE circles the HAA axis at radius sqrt(a_y² + a_z²).
      const double lateral_hfe_foot = p.d - g.p_HAA_HFE.y();
      const double folded_lower_bound =
          std::hypot(u, rho - std::hypot(g.p_HAA_HFE.y(), p.az)) -
          std::sqrt(p.r_min * p.r_min + lateral_hfe_foot * lateral_hfe_foot);
      double best_stretched = kInfinity;
      for (std::size_t ci = 0; ci < radii.size(); ++ci) {
        const double radius = radii[ci];
        if (radius < kTinyLength) continue;
        if (ci == 1 && folded_lower_bound > best_stretched) continue;  // folded leg cannot be closer
        const CircleProblem f{u, rho, p.d, p.az, radius};
        std::array<double, 2> best_value{kInfinity, kInfinity};
        std::array<double, 2> best_theta{0.0, 0.0};
        // Sample angles k·step, with sin/cos advanced by the rotation recurrence.
        const double sin_step = std::sin(step), cos_step = std::cos(step);
        double sin_k = 0.0, cos_k = 1.0;
        for (int k = 0; k < kCircleSamples; ++k) {
          const std::size_t branch = p.az + radius * cos_k >= 0.0 ? 1 : 0;
          const double value = f.at(sin_k, cos_k);
          if (value < best_value[branch]) {
            best_value[branch] = value;
            best_theta[branch] = k * step;
          }
          const double sin_next = sin_k * cos_step + cos_k * sin_step;
          cos_k = cos_k * cos_step - sin_k * sin_step;
          sin_k = sin_next;
        }
        for (std::size_t branch = 0; branch < 2; ++branch) {
          if (!std::isfinite(best_value[branch])) continue;
          const double lo = best_theta[branch] - step, hi = best_theta[branch] + step;
          const double theta = polishMinimum(f, goldenMinimum(f, lo, hi), step);
          Candidate& cand = candidates[2 * ci + branch];
          cand.s = {radius * std::sin(theta), radius * std::cos(theta)};
          cand.z = p.az + cand.s.z;
          cand.q_kfe = knees[ci];
          cand.distance = std::sqrt(f(theta));
          cand.valid = true;
          if (ci == 0) best_stretched = std::min(best_stretched, cand.distance);
        }
      }
      double best_haa_gap = 0.0;
      for (const Candidate& cand : candidates) {
        if (!cand.valid) continue;
        const double gap = std::abs(haaAngle(cand.z) - q_current.x());
        const bool tied = best.valid && std::abs(cand.distance - best.distance) <= kTieTolerance;
        if (!best.valid || (tied && gap < best_haa_gap) ||
            (!tied && cand.distance < best.distance)) {
          best = cand;
          best_haa_gap = gap;
        }
      }
    }
  }

  LegIkResult result;
  result.status = reachable ? LegIkStatus::kOk : LegIkStatus::kUnreachable;
  result.q.x() = haaAngle(best.z);
  result.q.z() = nearestEquivalent(best.q_kfe, q_current.z(), g.q_min.z(), g.q_max.z());
  result.q.y() = nearestEquivalent(hfeAngle(p, best.s, result.q.z(), q_current.y()), q_current.y(),
                                   g.q_min.y(), g.q_max.y());
  for (int i = 0; i < 3; ++i) {
    if (result.q[i] < g.q_min[i] || result.q[i] > g.q_max[i]) {
      result.q[i] = std::clamp(result.q[i], g.q_min[i], g.q_max[i]);
      result.status = result.status | LegIkStatus::kJointLimit;
    }
  }
  result.p_B_foot_reached = legForwardKinematics(g, result.q);
  return result;
}

Eigen::Vector3d legDifferentialIk(const LegGeometry& g, const Eigen::Vector3d& q_leg,
                                  const Eigen::Vector3d& v_B_foot, double damping) {
  // Sec. V-B: damped least squares q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ v.
  const Eigen::Matrix3d J = legJacobian(g, q_leg);
  const Eigen::Matrix3d JJt = J * J.transpose();
  const double lambda_sq = damping * damping;
  if (lambda_sq > kCholeskyMinDampingRatio * JJt.trace()) {
    // JJᵀ + λ²I ⪰ λ²I is positive definite with condition number ≤ 1/kCholeskyMinDampingRatio.
    return J.transpose() * (JJt + lambda_sq * Eigen::Matrix3d::Identity()).llt().solve(v_B_foot);
  }
  // Small or zero λ: Σ σ_i/(σ_i² + λ²) v_i u_iᵀ v from the SVD J = U Σ Vᵀ; singular values below
  // 1e-12·σ_max count as zero, so λ = 0 gives the Moore–Penrose pseudo-inverse at singular J.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d& sigma = svd.singularValues();
  const double threshold = 1e-12 * sigma(0);
  const Eigen::Vector3d utv = svd.matrixU().transpose() * v_B_foot;
  Eigen::Vector3d scaled = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (sigma(i) > threshold) scaled(i) = sigma(i) / (sigma(i) * sigma(i) + lambda_sq) * utv(i);
  }
  return svd.matrixV() * scaled;
}

Eigen::Vector3d footVelocityRelativeToBase(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W,
                                           const Eigen::Vector3d& w_WB_B,
                                           const Eigen::Vector3d& p_B_foot,
                                           const Eigen::Vector3d& v_W_foot) {
  return R_WB.transpose() * (v_W_foot - v_WB_W) - w_WB_B.cross(p_B_foot);
}

Eigen::Vector3d legDifferentialIkWorld(const LegGeometry& g, const Eigen::Vector3d& q_leg,
                                       const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W,
                                       const Eigen::Vector3d& w_WB_B, const Eigen::Vector3d& v_W_foot,
                                       double damping) {
  const Eigen::Vector3d v_B_foot =
      footVelocityRelativeToBase(R_WB, v_WB_W, w_WB_B, legForwardKinematics(g, q_leg), v_W_foot);
  return legDifferentialIk(g, q_leg, v_B_foot, damping);
}

}  // namespace perceptive
