#include "perceptive/gait/swing_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "perceptive/common/errors.hpp"

namespace perceptive {
namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;

Vec1 s1(double x) { return Vec1::Constant(x); }

bool finite3(const Eigen::Vector3d& p) { return p.allFinite(); }

/// End of the horizontal motion of a swing t_lo .. t_td of shape `shape`: t_td itself for xy_end = 1 (the
/// nominal shape, bit for bit: t_lo + 1 · (t_td − t_lo) may round away from t_td).
double horizontalEnd(double t_lo, double t_td, const SwingShape& shape) {
  return shape.xy_end >= 1.0 ? t_td : t_lo + shape.xy_end * (t_td - t_lo);
}

}  // namespace

void validateSwingTrajectoryParams(const SwingTrajectoryParams& p) {
  auto fail = [](const char* key, const char* expected, double got) {
    std::ostringstream os;
    os << "SwingTrajectoryParams: key '" << key << "': expected " << expected << ", got " << got;
    throw ConfigError(os.str());
  };
  if (!std::isfinite(p.apex_height_m) || p.apex_height_m < 0.0) {
    fail("apex_height_m", "a finite number >= 0 [m]", p.apex_height_m);
  }
  if (!std::isfinite(p.clearance_m) || p.clearance_m < 0.0) {
    fail("clearance_m", "a finite number >= 0 [m]", p.clearance_m);
  }
  if (!(p.apex_fraction > 0.0 && p.apex_fraction < 1.0)) {
    fail("apex_fraction", "a number in (0, 1)", p.apex_fraction);
  }
  if (!std::isfinite(p.touchdown_speed) || p.touchdown_speed < 0.0) {
    fail("touchdown_speed", "a finite number >= 0 [m/s]", p.touchdown_speed);
  }
  if (!std::isfinite(p.min_replan_time_s) || p.min_replan_time_s <= 0.0) {
    fail("min_replan_time_s", "a finite number > 0 [s]", p.min_replan_time_s);
  }
}

SwingTrajectory::SwingTrajectory(const SwingTrajectoryParams& params) : params_(params) {
  validateSwingTrajectoryParams(params_);
  start(0.0, 1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
}

double SwingTrajectory::obstacleHeight(const Eigen::Vector3d& p_target,
                                       const Terrain& terrain) const {
  const double h = terrain.maxHeightAlongSegment(p_lo_.head<2>(), p_target.head<2>());
  return std::isfinite(h) ? h : std::max(p_lo_.z(), p_target.z());
}

SwingStatus SwingTrajectory::start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                                   const Eigen::Vector3d& p_W_target, double h_obstacle_m) {
  return start(t_lo_s, t_td_s, p_W_liftoff, p_W_target, h_obstacle_m, SwingShape::nominal(params_.apex_fraction));
}

SwingStatus SwingTrajectory::start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                                   const Eigen::Vector3d& p_W_target, double h_obstacle_m,
                                   const SwingShape& shape) {
  if (!std::isfinite(t_lo_s) || !std::isfinite(t_td_s) || !(t_td_s > t_lo_s) ||
      !finite3(p_W_liftoff) || !finite3(p_W_target) || std::isnan(h_obstacle_m) || !shape.isValid()) {
    return SwingStatus::kInvalidInput;
  }
  t_lo_ = t_lo_s;
  t_td_ = t_td_s;
  const double T = t_td_ - t_lo_;
  t_apex_ = t_lo_ + shape.apex_begin * T;
  t_descent_ = t_apex_ + (shape.apex_end - shape.apex_begin) * T;
  t_xy0_ = t_lo_ + shape.xy_begin * T;
  t_xy1_ = horizontalEnd(t_lo_, t_td_, shape);
  p_lo_ = p_W_liftoff;
  p_td_ = p_W_target;
  z_apex_ = apexHeightFor(p_lo_.z(), p_td_.z(), h_obstacle_m);
  const Eigen::Vector2d zero2 = Eigen::Vector2d::Zero();
  xy_.set(t_xy0_, t_xy1_ - t_xy0_, p_lo_.head<2>(), zero2, zero2, p_td_.head<2>(), zero2, zero2);
  z_up_.set(t_lo_, t_apex_ - t_lo_, s1(p_lo_.z()), s1(0.0), s1(0.0), s1(z_apex_), s1(0.0), s1(0.0));
  z_down_.set(t_descent_, t_td_ - t_descent_, s1(z_apex_), s1(0.0), s1(0.0), s1(p_td_.z()),
              s1(-params_.touchdown_speed), s1(0.0));
  return SwingStatus::kOk;
}

SwingStatus SwingTrajectory::start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                                   const Eigen::Vector3d& p_W_target, const Terrain& terrain) {
  if (!finite3(p_W_liftoff) || !finite3(p_W_target)) return SwingStatus::kInvalidInput;
  const double h = terrain.maxHeightAlongSegment(p_W_liftoff.head<2>(), p_W_target.head<2>());
  return start(t_lo_s, t_td_s, p_W_liftoff, p_W_target,
               std::isfinite(h) ? h : std::max(p_W_liftoff.z(), p_W_target.z()));
}

SwingStatus SwingTrajectory::replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                                    double h_obstacle_m) {
  return replan(t_now_s, t_td_s, p_W_target, h_obstacle_m, SwingShape::nominal(params_.apex_fraction));
}

SwingStatus SwingTrajectory::replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                                    double h_obstacle_m, const SwingShape& shape) {
  if (!std::isfinite(t_now_s) || !std::isfinite(t_td_s) || !finite3(p_W_target) ||
      std::isnan(h_obstacle_m) || !shape.isValid()) {
    return SwingStatus::kInvalidInput;
  }
  if (t_now_s <= t_lo_) return start(t_lo_, t_td_s, p_lo_, p_W_target, h_obstacle_m, shape);
  const double min_dt = params_.min_replan_time_s;
  if (t_td_s - t_now_s < min_dt) return SwingStatus::kTargetFrozen;

  // Current state of the trajectory: every new segment starts from it (C2 at t_now).
  Eigen::Vector3d p, v, a;
  evaluate(t_now_s, p, v, a);
  const Eigen::Vector2d zero2 = Eigen::Vector2d::Zero();
  const double vz_td = -params_.touchdown_speed;
  const double T = t_td_s - t_lo_;
  const double hold = (shape.apex_end - shape.apex_begin) * T;

  // Vertical: rise (before t_apex), hold (t_apex .. t_descent), descent.
  if (t_now_s < t_apex_) {
    const double t_apex_new = t_lo_ + shape.apex_begin * T;
    if (t_apex_new - t_now_s >= min_dt) {
      const double z_apex_new = apexHeightFor(p_lo_.z(), p_W_target.z(), h_obstacle_m);
      z_up_.set(t_now_s, t_apex_new - t_now_s, s1(p.z()), s1(v.z()), s1(a.z()), s1(z_apex_new),
                s1(0.0), s1(0.0));
      t_apex_ = t_apex_new;
      z_apex_ = z_apex_new;
    } else if (t_td_s - t_apex_ < min_dt) {
      return SwingStatus::kTargetFrozen;
    }
    // The apex state (z_apex, 0, 0) is the start of the descent: the knot stays C2.
    t_descent_ = std::clamp(t_apex_ + hold, t_apex_, std::max(t_apex_, t_td_s - min_dt));
    z_down_.set(t_descent_, t_td_s - t_descent_, s1(z_apex_), s1(0.0), s1(0.0), s1(p_W_target.z()),
                s1(vz_td), s1(0.0));
  } else if (t_now_s < t_descent_) {
    // Holding the apex (state (z_apex, 0, 0)): only the start of the descent moves.
    t_descent_ = std::clamp(t_apex_ + hold, t_now_s, t_td_s - min_dt);
    z_down_.set(t_descent_, t_td_s - t_descent_, s1(z_apex_), s1(0.0), s1(0.0), s1(p_W_target.z()),
                s1(vz_td), s1(0.0));
  } else {
    z_down_.set(t_now_s, t_td_s - t_now_s, s1(p.z()), s1(v.z()), s1(a.z()), s1(p_W_target.z()),
                s1(vz_td), s1(0.0));
  }

  // Horizontal: at rest at lift-off before t_xy0, moving until t_xy1, at rest above the foothold after.
  const double t_xy1_new = horizontalEnd(t_lo_, t_td_s, shape);
  if (t_now_s < t_xy0_) {
    const double t1 = std::min(t_td_s, std::max(t_xy1_new, t_now_s + min_dt));
    const double t0 = std::clamp(t_lo_ + shape.xy_begin * T, t_now_s, t1 - min_dt);
    xy_.set(t0, t1 - t0, p_lo_.head<2>(), zero2, zero2, p_W_target.head<2>(), zero2, zero2);
    t_xy0_ = t0;
    t_xy1_ = t1;
    p_td_ = p_W_target;
  } else if (t_now_s < t_xy1_ && t_xy1_new - t_now_s >= min_dt) {
    const double t1 = std::min(t_td_s, t_xy1_new);
    xy_.set(t_now_s, t1 - t_now_s, p.head<2>(), v.head<2>(), a.head<2>(), p_W_target.head<2>(), zero2, zero2);
    t_xy1_ = t1;
    p_td_ = p_W_target;
  } else {
    p_td_.z() = p_W_target.z();  // horizontal motion over or nearly: its end point is frozen
  }
  t_td_ = t_td_s;
  return SwingStatus::kOk;
}

SwingStatus SwingTrajectory::replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                                    const Terrain& terrain) {
  if (!finite3(p_W_target)) return SwingStatus::kInvalidInput;
  return replan(t_now_s, t_td_s, p_W_target, obstacleHeight(p_W_target, terrain));
}

void SwingTrajectory::evaluate(double t_s, Eigen::Vector3d& p_WF, Eigen::Vector3d& v_WF,
                               Eigen::Vector3d& a_WF) const {
  Eigen::Vector2d p2, v2, a2;
  xy_.evaluate(t_s, p2, v2, a2);
  Vec1 pz, vz, az;
  // z_up_ is clamped to the apex state (z_apex, 0, 0) after t_apex: the hold until t_descent.
  (t_s < t_descent_ ? z_up_ : z_down_).evaluate(t_s, pz, vz, az);
  p_WF << p2, pz(0);
  v_WF << v2, vz(0);
  a_WF << a2, az(0);
}

Eigen::Vector3d SwingTrajectory::position(double t_s) const {
  Eigen::Vector3d p, v, a;
  evaluate(t_s, p, v, a);
  return p;
}

}  // namespace perceptive
