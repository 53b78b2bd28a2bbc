#pragma once
/// \file
/// Default foot vector of eq. (3) (paper Sec. IV-A): where a foot sits relative to its thigh on the local
/// terrain plane. It lives in the foothold stage, which uses it for the nominal footholds (eq. (12));
/// planning (terrain_plane.hpp, above foothold in the stage order) re-exports it. Header only, Eigen only.
#include <cmath>

#include <Eigen/Core>

namespace perceptive {

/// Default vector from the limb thigh (HFE centre) to the default foot location, eq. (3):
/// p_thigh->foot = -l_nom * (kappa * e_z + (1 - kappa) * n_plane), in W [m].
/// \param l_nom_m nominal leg extension [m]; \param kappa in [0, 1] (kappa < 1 leans back uphill);
/// \param n_plane_W unit plane normal (dim 3). Not normalised afterwards, exactly as eq. (3).
inline Eigen::Vector3d defaultFootVector(double l_nom_m, double kappa,
                                         const Eigen::Vector3d& n_plane_W) {
  return -l_nom_m * (kappa * Eigen::Vector3d::UnitZ() + (1.0 - kappa) * n_plane_W);  // eq. (3)
}

/// The κ of eq. (3) for the walking direction. The paper picks κ < 1 so that the robot leans back when
/// climbing (Sec. VI-E); the same κ makes it lean *forward* going down (the foot then sits behind its
/// thigh by l_nom (1 − κ) sin(slope)), so descents get their own κ:
///   κ = κ_up + s (κ_down − κ_up),  s = max(0, cos ∠(heading, fall line)),
/// s = 1 walking straight down the plane, 0 across it or uphill. Continuous in the heading and the normal
/// (on level ground κ does not matter: eq. (3) gives −l_nom e_z). \param heading_W the heading (x axis of
/// the control frame C; only its horizontal part is used).
/// The downhill weight of kappaForHeading(): the cosine between the heading and the plane's fall line
/// (the normal's horizontal part) clamped to [0, 1]; 0 for a level plane or a horizontal-less heading.
inline double downhillWeight(const Eigen::Vector3d& n_plane_W, const Eigen::Vector3d& heading_W) {
  const double nh = std::hypot(n_plane_W.x(), n_plane_W.y());  // the fall line is the normal's horizontal part
  const double hh = std::hypot(heading_W.x(), heading_W.y());
  if (!(nh > 1e-12 && hh > 1e-12)) return 0.0;
  const double c = (n_plane_W.x() * heading_W.x() + n_plane_W.y() * heading_W.y()) / (nh * hh);
  return c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0;
}

/// The fade of downhillSlopeWeight(): min(1, sin(slope) / sin(full_slope_rad)), the slope being the plane's
/// inclination (sin = the normal's horizontal length over its length); 1 for full_slope_rad <= 0 (no fade).
inline double downhillSlopeFade(const Eigen::Vector3d& n_plane_W, double full_slope_rad) {
  if (!(full_slope_rad > 0.0)) return 1.0;
  const double n = n_plane_W.norm();
  const double s = n > 0.0 ? std::hypot(n_plane_W.x(), n_plane_W.y()) / n : 0.0;
  const double r = s / std::sin(full_slope_rad < 1.5707963267948966 ? full_slope_rad : 1.5707963267948966);
  return r < 1.0 ? r : 1.0;
}

/// downhillWeight() faded in with the slope (downhillSlopeFade()): a nearly level plane then weighs nearly 0
/// however its fall line points; full_slope_rad <= 0 gives downhillWeight() itself.
inline double downhillSlopeWeight(const Eigen::Vector3d& n_plane_W, const Eigen::Vector3d& heading_W,
                                  double full_slope_rad) {
  return downhillWeight(n_plane_W, heading_W) * downhillSlopeFade(n_plane_W, full_slope_rad);
}

inline double kappaForHeading(double kappa_uphill, double kappa_downhill, const Eigen::Vector3d& n_plane_W,
                              const Eigen::Vector3d& heading_W) {
  return kappa_uphill + downhillWeight(n_plane_W, heading_W) * (kappa_downhill - kappa_uphill);
}

}  // namespace perceptive
