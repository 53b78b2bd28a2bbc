#pragma once
/// \file
/// Read-only terrain interface used by gait adaptation, swing trajectories and foothold search.
/// The elevation grid map implements it; the analytic terrains of analytic_terrain.hpp implement it
/// exactly for tests. All queries are real-time safe: implementations must not allocate or throw.
#include <Eigen/Core>

namespace perceptive {

/// Height field z = h(x, y) in the world frame W, possibly with holes (cells without data).
class Terrain {
 public:
  virtual ~Terrain() = default;

  /// True if the terrain holds a height at the horizontal position p_xy = (x, y) of W [m].
  virtual bool isValid(const Eigen::Vector2d& p_xy) const = 0;

  /// Terrain height z [m] in W at p_xy (dim 2, [m]). Precondition: isValid(p_xy); at an invalid
  /// position the result is a quiet NaN.
  virtual double height(const Eigen::Vector2d& p_xy) const = 0;

  /// h_obstacle(a, b) of eqs. (10) and (13): the highest terrain height [m] on the closed straight
  /// segment from a_xy to b_xy (dim 2 each, [m]), over the valid points of the segment. Returns
  /// -infinity if no point of the segment is valid. a_xy == b_xy is allowed (height at that point).
  virtual double maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                                       const Eigen::Vector2d& b_xy) const = 0;

  /// Upward unit surface normal in W at p_xy (dim 2, [m]); (0, 0, 1) on flat parts and, by
  /// convention, on vertical faces (measure-zero edges of step and box terrains).
  /// Precondition: isValid(p_xy); otherwise NaN.
  virtual Eigen::Vector3d normal(const Eigen::Vector2d& p_xy) const = 0;
};

}  // namespace perceptive
