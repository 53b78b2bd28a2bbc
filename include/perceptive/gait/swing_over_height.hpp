#pragma once
/// \file
/// Eq. (13): heights of the highest terrain point between the previous stance foot and the chosen
/// foothold, above each of them. Their sum h_max is the swing-over step height of eq. (14)
/// (ContactSchedule::adaptSwing) and h_obstacle sets the swing apex (SwingTrajectory).
#include <cmath>

#include <Eigen/Core>

#include "perceptive/map/terrain.hpp"

namespace perceptive {

struct SwingOverHeight {
  double h_obstacle = 0.0;  ///< h_obstacle(p_stance, p*) [m], W
  double h_stance = 0.0;    ///< h_obstacle - p_z,stance [m]
  double h_star = 0.0;      ///< h_obstacle - p*_z [m]
};

/// Eq. (13) for the previous stance foot p_W_stance and the foothold p_W_star (dim 3 each, W, [m]).
/// The segment maximum is taken over the terrain and both endpoints' own heights, so h_stance and
/// h_star are >= 0 even where the map is invalid or a foot stands slightly above the map.
/// Allocation free, never throws.
inline SwingOverHeight swingOverHeight(const Terrain& terrain, const Eigen::Vector3d& p_W_stance,
                                       const Eigen::Vector3d& p_W_star) {
  double h = terrain.maxHeightAlongSegment(p_W_stance.head<2>(), p_W_star.head<2>());
  h = std::fmax(h, std::fmax(p_W_stance.z(), p_W_star.z()));  // fmax drops -inf (no valid point)
  SwingOverHeight s;
  s.h_obstacle = h;
  s.h_stance = h - p_W_stance.z();  // eq. (13)
  s.h_star = h - p_W_star.z();      // eq. (13)
  return s;
}

}  // namespace perceptive
