#pragma once
/// \file
/// Local terrain plane, control frame C and default foot vector (paper Sec. IV-A, eq. (3), Sec. V-C).
/// defaultFootVector() itself is defined in foothold/default_foot_vector.hpp (foothold lies beneath
/// planning and uses it) and provided here through that include.
///
/// The plane z = a x + b y + c (world frame W) is fitted by least squares through foot positions:
///  - for the control frame C and the default footholds: the current foot of each grounded leg and the
///    previous stance foot of each swinging leg (Sec. IV-A);
///  - for the torso orientation target: the current foot of each grounded leg and the desired foothold
///    p_i^* of each swinging leg (Sec. V-C).
/// C has its x-axis along the heading (yaw) and its roll/pitch from the plane: x_C is the heading
/// direction lifted vertically onto the plane (so its yaw equals the heading exactly), z_C = n_plane and
/// y_C = z_C x x_C. Everything here is allocation free and never throws.
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"
#include "perceptive/foothold/default_foot_vector.hpp"  // defaultFootVector, eq. (3)

namespace perceptive {

/// Plane z = a x + b y + c in W (a, b dimensionless slopes, c [m]).
struct TerrainPlane {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;

  /// Height [m] of the plane at (x, y) [m].
  double height(double x, double y) const { return a * x + b * y + c; }
  /// Upward unit normal n_plane = (-a, -b, 1) / |(-a, -b, 1)| in W.
  Eigen::Vector3d normal() const { return Eigen::Vector3d(-a, -b, 1.0).normalized(); }
};

enum class PlaneFitStatus {
  kOk,            ///< plane updated
  kTooFewPoints,  ///< fewer than 3 points; plane unchanged
  kDegenerate,    ///< points (nearly) coincident or collinear in xy; plane unchanged
};

/// Least-squares fit of z = a x + b y + c through the columns of p_W (dim 3 x N, [m]), minimising
/// sum_k (a x_k + b y_k + c - z_k)^2. Closed form: the points are centred, (a, b) solve the 2x2
/// normal equations of the centred xy covariance and c follows from the centroid. The fit is
/// declared degenerate when det(cov_xy) <= rel_tol * trace(cov_xy)^2 (collinear in xy) or
/// trace(cov_xy) <= 1e-12 m^2 (coincident); default rel_tol 1e-8.
/// On anything but kOk `plane` keeps its previous value. Allocation free for fixed-size inputs
/// such as Eigen::Matrix<double, 3, 4>.
PlaneFitStatus fitTerrainPlane(const Eigen::Ref<const Eigen::Matrix3Xd>& p_W, TerrainPlane& plane,
                               double rel_tol = 1e-8);

/// The point a swinging leg contributes to the torso plane (Sec. V-C) with the swing blend
/// (TorsoConfig::torso_plane_swing_blend): its lift-off point moved toward its foothold by the smoothstep
/// 3φ² − 2φ³ of the swing phase φ (clamped to [0, 1]): the lift-off point at φ = 0, the foothold at φ = 1.
inline Eigen::Vector3d swingTorsoPlanePoint(const Eigen::Vector3d& p_W_liftoff, const Eigen::Vector3d& p_W_foothold,
                                            double phase) {
  const double phi = phase > 0.0 ? (phase < 1.0 ? phase : 1.0) : 0.0;
  return p_W_liftoff + (phi * phi * (3.0 - 2.0 * phi)) * (p_W_foothold - p_W_liftoff);
}

/// The plane with its slope along the heading (yaw_rad) scaled by `scale` where it falls along the heading
/// (TorsoConfig::downhill_pitch_scale): with s = a cos(yaw) + b sin(yaw) < 0 (downhill), (a, b) loses
/// (1 − scale) s (cos(yaw), sin(yaw)), so the slope across the heading is kept; level or uphill (s >= 0) the
/// plane is returned unchanged, as it is for scale >= 1. c is unchanged (only the orientation is used).
inline TerrainPlane torsoPlaneWithDownhillScale(const TerrainPlane& plane, double yaw_rad, double scale) {
  const double cy = std::cos(yaw_rad);
  const double sy = std::sin(yaw_rad);
  const double s = plane.a * cy + plane.b * sy;
  if (!(s < 0.0) || !(scale < 1.0)) return plane;
  const double k = (1.0 - (scale > 0.0 ? scale : 0.0)) * s;
  TerrainPlane out = plane;
  out.a -= k * cy;
  out.b -= k * sy;
  return out;
}

/// Control-frame orientation R_WC (columns x_C, y_C, z_C in W): x_C = normalise(cos(yaw),
/// sin(yaw), a cos(yaw) + b sin(yaw)) lies in the plane with yaw exactly `yaw_rad`, z_C =
/// plane.normal(), y_C = z_C x x_C. A proper rotation for every finite plane.
Eigen::Matrix3d controlFrameRotation(const TerrainPlane& plane, double yaw_rad);

/// Keeps the per-leg stance foot positions the plane of Sec. IV-A is fitted through and holds the
/// two planes (control/default-foothold plane and torso-orientation plane). Mutable data only;
/// fixed size, allocation free, never throws.
class TerrainPlaneEstimator {
 public:
  /// Starts with every stance foot at `p_WF_initial` and the horizontal plane z = 0 for both planes.
  explicit TerrainPlaneEstimator(
      const std::array<Eigen::Vector3d, kNumLegs>& p_WF_initial = {
          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
          Eigen::Vector3d::Zero()});

  /// Sec. IV-A: records the measured foot p_WF[i] (dim 3, [m]) of each grounded leg as its stance
  /// foot (swinging legs keep their previous stance foot) and refits the control plane through the
  /// four stance feet. Returns the fit status; on failure the previous plane is kept.
  PlaneFitStatus updateControlPlane(const std::array<bool, kNumLegs>& in_contact,
                                    const std::array<Eigen::Vector3d, kNumLegs>& p_WF);

  /// Sec. V-C: fits the torso plane through the measured foot of each grounded leg and the desired
  /// foothold p_WF_desired[i] of each swinging leg (dim 3 each, [m]).
  PlaneFitStatus updateTorsoPlane(const std::array<bool, kNumLegs>& in_contact,
                                  const std::array<Eigen::Vector3d, kNumLegs>& p_WF,
                                  const std::array<Eigen::Vector3d, kNumLegs>& p_WF_desired);

  const TerrainPlane& controlPlane() const { return control_plane_; }
  const TerrainPlane& torsoPlane() const { return torso_plane_; }
  /// Stance foot of leg (current if grounded at the last update, previous if swinging), W [m].
  const Eigen::Vector3d& stanceFoot(Leg leg) const { return p_WF_stance_[index(leg)]; }
  /// R_WC of the control frame for heading `yaw_rad` (see controlFrameRotation).
  Eigen::Matrix3d controlFrame(double yaw_rad) const {
    return controlFrameRotation(control_plane_, yaw_rad);
  }
  /// Torso orientation target R_WB_des (Sec. V-C): the control-frame construction on the torso plane.
  Eigen::Matrix3d torsoOrientationTarget(double yaw_rad) const {
    return controlFrameRotation(torso_plane_, yaw_rad);
  }

 private:
  std::array<Eigen::Vector3d, kNumLegs> p_WF_stance_;
  TerrainPlane control_plane_;
  TerrainPlane torso_plane_;
};

}  // namespace perceptive
