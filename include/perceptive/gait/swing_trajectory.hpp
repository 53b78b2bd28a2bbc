#pragma once
/// \file
/// Swing-foot trajectory (paper Sec. II, "conjoined splines through the desired foothold and the
/// previous stance foot location"), re-planned every tick while the foothold moves (Sec. IV-C.3).
///
/// Horizontal motion: one quintic in (x, y) from the lift-off state to the foothold at rest
/// (zero velocity and acceleration) at touch-down.
/// Vertical motion: two conjoined quintics, lift-off -> apex and apex -> touch-down. At the apex knot
/// (time t_lo + apex_fraction * (t_td - t_lo)) the height is z_apex, vertical velocity and
/// acceleration are 0, so the knot is C2 and, the quintics being rest-to-rest minimum-jerk curves,
/// z_apex is the highest point of the swing (for small touch-down speed). Touch-down has vertical
/// velocity -touchdown_speed (small downward) and zero acceleration.
/// Apex height: z_apex = max(h_obstacle + clearance_m, max(z_lo, z_td) + apex_height_m), with
/// h_obstacle the highest terrain point on the segment lift-off foot -> foothold (eq. (13)).
///
/// replan(t_now, t_td, target, h_obstacle) starts every segment that is not yet finished from the
/// trajectory's own state (position, velocity, acceleration) at t_now, so position, velocity and
/// acceleration stay continuous however the foothold or touch-down time (eq. (14)) change.
/// Below min_replan_time_s before touch-down the target is frozen (a quintic over a vanishing
/// horizon would demand unbounded acceleration); likewise the apex height is frozen within
/// min_replan_time_s before the apex (the descent still re-targets).
/// Shaped swings (SwingShape, chosen by chooseSwingShape of swing_clearance.hpp): the apex may be held
/// for part of the swing and the horizontal motion confined to a sub-interval, so that the foot rises
/// before it moves toward an obstacle next to its lift-off (a riser in front of it) and stops moving
/// before it descends past one next to its foothold (the edge it steps down from). The nominal shape
/// (xy over the whole swing, no hold) is the trajectory described above, bit for bit.
/// Every call after construction is allocation free and never throws.
#include <algorithm>

#include <Eigen/Core>

#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// One quintic polynomial segment of dimension Dim on [t0, t0 + duration], built from position,
/// velocity and acceleration at both ends. Outside the interval it is clamped to the end state
/// (position and velocity of the nearest end, zero acceleration).
template <int Dim>
class QuinticSegment {
 public:
  using Vec = Eigen::Matrix<double, Dim, 1>;

  QuinticSegment() {
    const Vec z = Vec::Zero();
    set(0.0, 1.0, z, z, z, z, z, z);
  }

  /// Precondition duration > 0.
  void set(double t0, double duration, const Vec& p0, const Vec& v0, const Vec& a0, const Vec& p1,
           const Vec& v1, const Vec& a1) {
    t0_ = t0;
    d_ = duration;
    // Normalised time s = (t - t0) / d; boundary derivatives scale by d and d^2.
    const Vec h = p1 - p0;
    const Vec V0 = v0 * d_, V1 = v1 * d_, A0 = a0 * d_ * d_, A1 = a1 * d_ * d_;
    c_.col(0) = p0;
    c_.col(1) = V0;
    c_.col(2) = 0.5 * A0;
    c_.col(3) = 10.0 * h - 6.0 * V0 - 4.0 * V1 - 1.5 * A0 + 0.5 * A1;
    c_.col(4) = -15.0 * h + 8.0 * V0 + 7.0 * V1 + 1.5 * A0 - A1;
    c_.col(5) = 6.0 * h - 3.0 * V0 - 3.0 * V1 - 0.5 * A0 + 0.5 * A1;
  }

  /// Position, velocity and acceleration at absolute time t.
  void evaluate(double t, Vec& p, Vec& v, Vec& a) const {
    // Clamping is decided on absolute time: at t = t0 + d, s may round to 1 + eps.
    const bool clamped = t < t0_ || t > t0_ + d_;
    double s = (t - t0_) / d_;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    // Horner evaluation of p(s) = sum_k c_k s^k and its first two derivatives.
    p = c_.col(0) +
        s * (c_.col(1) + s * (c_.col(2) + s * (c_.col(3) + s * (c_.col(4) + s * c_.col(5)))));
    v = (c_.col(1) +
         s * (2.0 * c_.col(2) +
              s * (3.0 * c_.col(3) + s * (4.0 * c_.col(4) + s * 5.0 * c_.col(5))))) /
        d_;
    a = (2.0 * c_.col(2) +
         s * (6.0 * c_.col(3) + s * (12.0 * c_.col(4) + s * 20.0 * c_.col(5)))) /
        (d_ * d_);
    if (clamped) a.setZero();
  }

  double startTime() const { return t0_; }
  double endTime() const { return t0_ + d_; }

 private:
  Eigen::Matrix<double, Dim, 6> c_;
  double t0_ = 0.0;
  double d_ = 1.0;
};

/// Parameters of the swing trajectory (immutable "model").
struct SwingTrajectoryParams {
  double apex_height_m = 0.10;     ///< nominal apex above the higher of lift-off and foothold [m]
  double clearance_m = 0.05;       ///< margin of the apex above h_obstacle [m]
  double apex_fraction = 0.5;      ///< apex time as fraction of the swing, in (0, 1)
  double touchdown_speed = 0.05;   ///< downward foot speed at touch-down [m/s], >= 0
  double min_replan_time_s = 0.05; ///< freeze horizon before touch-down / apex [s], > 0
};

/// Throws ConfigError if a parameter is out of range (see SwingTrajectoryParams).
void validateSwingTrajectoryParams(const SwingTrajectoryParams& params);

/// Timing of a swing as fractions of its duration T = t_td − t_lo: the foot rises to the apex over
/// [0, apex_begin], holds the apex height over [apex_begin, apex_end] and descends over [apex_end, 1];
/// it moves horizontally over [xy_begin, xy_end] and rests at the lift-off point before and above the
/// foothold after. Valid: 0 <= xy_begin < xy_end <= 1 and 0 < apex_begin <= apex_end < 1.
struct SwingShape {
  double xy_begin = 0.0;
  double xy_end = 1.0;
  double apex_begin = 0.5;
  double apex_end = 0.5;
  /// The paper's conjoined splines: xy over the whole swing, apex knot at apex_fraction, no hold.
  static SwingShape nominal(double apex_fraction) { return {0.0, 1.0, apex_fraction, apex_fraction}; }
  bool isValid() const {
    return xy_begin >= 0.0 && xy_begin < xy_end && xy_end <= 1.0 && apex_begin > 0.0 &&
           apex_begin <= apex_end && apex_end < 1.0;
  }
};

enum class SwingStatus {
  kOk,
  kTargetFrozen,   ///< replan(): within min_replan_time_s of touch-down; nothing changed
  kInvalidInput,   ///< non-finite input or t_td <= t_lo; nothing changed
};

/// Swing trajectory of one foot in the world frame W.
class SwingTrajectory {
 public:
  /// \throws ConfigError if params are invalid.
  explicit SwingTrajectory(const SwingTrajectoryParams& params = {});

  /// Plans a new swing: lift-off at t_lo_s from p_W_liftoff at rest (dim 3, [m]), touch-down at
  /// t_td_s > t_lo_s on p_W_target (dim 3, [m]); h_obstacle_m as in the file comment.
  SwingStatus start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                    const Eigen::Vector3d& p_W_target, double h_obstacle_m);
  /// Same with a shaped swing (kInvalidInput, nothing changed, if !shape.isValid()).
  SwingStatus start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                    const Eigen::Vector3d& p_W_target, double h_obstacle_m, const SwingShape& shape);

  /// Same, with h_obstacle = terrain.maxHeightAlongSegment(lift-off xy, target xy). If no point of
  /// the segment is valid, the higher endpoint is used.
  SwingStatus start(double t_lo_s, double t_td_s, const Eigen::Vector3d& p_W_liftoff,
                    const Eigen::Vector3d& p_W_target, const Terrain& terrain);

  /// Moves the foothold to p_W_target (dim 3, [m]) and the touch-down to t_td_s (e.g. grown by
  /// eq. (14)) at time t_now_s, continuing from the current state (see file comment). For
  /// t_now_s <= t_lo the swing is re-planned from lift-off at rest. Returns kTargetFrozen, changing
  /// nothing, if t_td_s - t_now_s < min_replan_time_s. After a replan only times >= t_now_s are
  /// meaningful: the executed past is not kept (evaluate() before t_now_s is clamped per segment).
  SwingStatus replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                     double h_obstacle_m);
  /// Same with a shaped swing. Parts of the shape already executed keep their timing: once the foot
  /// moves horizontally xy_begin no longer applies, once it holds the apex apex_begin no longer does,
  /// once it descends apex_end no longer does. Within min_replan_time_s of the end of the horizontal
  /// motion the foothold's (x, y) is frozen (its height still re-targets the descent).
  SwingStatus replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                     double h_obstacle_m, const SwingShape& shape);
  SwingStatus replan(double t_now_s, double t_td_s, const Eigen::Vector3d& p_W_target,
                     const Terrain& terrain);

  /// Foot position p_WF, velocity v_WF and acceleration a_WF (dim 3 each) at time t [s]; clamped to
  /// the lift-off state before t_lo and to the touch-down state after t_td.
  void evaluate(double t_s, Eigen::Vector3d& p_WF, Eigen::Vector3d& v_WF,
                Eigen::Vector3d& a_WF) const;
  Eigen::Vector3d position(double t_s) const;

  double liftoffTime() const { return t_lo_; }
  double touchdownTime() const { return t_td_; }
  double apexTime() const { return t_apex_; }       ///< the foot reaches the apex height
  double descentTime() const { return t_descent_; } ///< the foot leaves the apex height (>= apexTime)
  double horizontalStartTime() const { return t_xy0_; }
  double horizontalEndTime() const { return t_xy1_; }
  /// The apex height a swing from height z_liftoff to z_target over h_obstacle gets (file comment).
  double apexHeightFor(double z_liftoff, double z_target, double h_obstacle) const {
    return std::max(h_obstacle + params_.clearance_m, std::max(z_liftoff, z_target) + params_.apex_height_m);
  }
  double apexHeight() const { return z_apex_; }
  const Eigen::Vector3d& liftoffPosition() const { return p_lo_; }
  const Eigen::Vector3d& target() const { return p_td_; }
  const SwingTrajectoryParams& params() const { return params_; }

 private:
  double obstacleHeight(const Eigen::Vector3d& p_target, const Terrain& terrain) const;

  SwingTrajectoryParams params_;
  double t_lo_ = 0.0, t_apex_ = 0.5, t_descent_ = 0.5, t_td_ = 1.0, z_apex_ = 0.0;
  double t_xy0_ = 0.0, t_xy1_ = 1.0;  // horizontal motion
  Eigen::Vector3d p_lo_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_td_ = Eigen::Vector3d::Zero();
  QuinticSegment<2> xy_;
  QuinticSegment<1> z_up_;
  QuinticSegment<1> z_down_;
};

}  // namespace perceptive
