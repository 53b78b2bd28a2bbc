#include "perceptive/map/analytic_terrain.hpp"

#include <algorithm>
#include <cmath>

namespace perceptive {

double StepTerrain::height(const Eigen::Vector2d& p_xy) const {
  return p_xy.x() >= x_edge_ ? z_high_ : z_low_;
}

double StepTerrain::maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                                          const Eigen::Vector2d& b_xy) const {
  const bool touches_low = std::min(a_xy.x(), b_xy.x()) < x_edge_;
  const bool touches_high = std::max(a_xy.x(), b_xy.x()) >= x_edge_;
  if (touches_low && touches_high) return std::max(z_low_, z_high_);
  return touches_high ? z_high_ : z_low_;
}

double BoxTerrain::height(const Eigen::Vector2d& p_xy) const {
  return inFootprint(p_xy) ? z_top_ : z_ground_;
}

bool BoxTerrain::segmentHitsFootprint(const Eigen::Vector2d& a_xy,
                                      const Eigen::Vector2d& b_xy) const {
  // Liang–Barsky: clip the parameter interval [0, 1] of a + s (b - a) against each slab.
  const Eigen::Vector2d d = b_xy - a_xy;
  double s_min = 0.0;
  double s_max = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (a_xy[axis] < min_[axis] || a_xy[axis] > max_[axis]) return false;
      continue;
    }
    double s0 = (min_[axis] - a_xy[axis]) / d[axis];
    double s1 = (max_[axis] - a_xy[axis]) / d[axis];
    if (s0 > s1) std::swap(s0, s1);
    s_min = std::max(s_min, s0);
    s_max = std::min(s_max, s1);
    if (s_min > s_max) return false;
  }
  return true;
}

double BoxTerrain::maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                                         const Eigen::Vector2d& b_xy) const {
  const bool touches_ground = !inFootprint(a_xy) || !inFootprint(b_xy);
  const bool touches_top = segmentHitsFootprint(a_xy, b_xy);
  if (touches_ground && touches_top) return std::max(z_ground_, z_top_);
  return touches_top ? z_top_ : z_ground_;
}

SlopeTerrain::SlopeTerrain(double angle_rad, const Eigen::Vector2d& direction_xy, double z0_m)
    : grad_(std::tan(angle_rad) * direction_xy.normalized()), z0_(z0_m) {
  normal_ = Eigen::Vector3d(-grad_.x(), -grad_.y(), 1.0).normalized();
}

double SlopeTerrain::maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                                           const Eigen::Vector2d& b_xy) const {
  return std::max(height(a_xy), height(b_xy));
}

}  // namespace perceptive
