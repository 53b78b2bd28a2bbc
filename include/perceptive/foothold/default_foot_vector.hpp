#pragma once
/// \file
/// Default foot vector of eq. (3) (paper Sec. IV-A): where a foot sits relative to its thigh on the local
/// terrain plane. It lives in the foothold stage, which uses it for the nominal footholds (eq. (12));
/// planning (terrain_plane.hpp, above foothold in the stage order) re-exports it. Header only, Eigen only.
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

}  // namespace perceptive
