#pragma once
/// \file
/// Closed-form terrains (flat, step, box, slope) implementing perceptive::Terrain. They serve as exact
/// references in tests of the gait adaptation (eqs. (13)-(14)), the swing trajectory and, later, the
/// elevation map. Every query is closed form (no sampling), valid everywhere, allocation free.
#include <Eigen/Core>

#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// Horizontal ground z = z_m everywhere.
class FlatTerrain final : public Terrain {
 public:
  explicit FlatTerrain(double z_m = 0.0) : z_(z_m) {}
  bool isValid(const Eigen::Vector2d&) const override { return true; }
  double height(const Eigen::Vector2d&) const override { return z_; }
  double maxHeightAlongSegment(const Eigen::Vector2d&, const Eigen::Vector2d&) const override {
    return z_;
  }
  Eigen::Vector3d normal(const Eigen::Vector2d&) const override { return Eigen::Vector3d::UnitZ(); }

 private:
  double z_;
};

/// A straight step edge along y at x = x_edge: height z_low for x < x_edge and z_high for
/// x >= x_edge (the edge itself belongs to the high side). z_high < z_low describes a step down.
class StepTerrain final : public Terrain {
 public:
  StepTerrain(double x_edge_m, double z_low_m, double z_high_m)
      : x_edge_(x_edge_m), z_low_(z_low_m), z_high_(z_high_m) {}
  bool isValid(const Eigen::Vector2d&) const override { return true; }
  double height(const Eigen::Vector2d& p_xy) const override;
  /// Exact: the maximum over the sides of the edge that the segment touches.
  double maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                               const Eigen::Vector2d& b_xy) const override;
  Eigen::Vector3d normal(const Eigen::Vector2d&) const override { return Eigen::Vector3d::UnitZ(); }

 private:
  double x_edge_, z_low_, z_high_;
};

/// An axis-aligned box with horizontal top at z_top standing on horizontal ground z_ground. The
/// footprint is the closed rectangle [min_xy, max_xy] (which belongs to the box).
class BoxTerrain final : public Terrain {
 public:
  /// \param min_xy, max_xy footprint corners (dim 2, [m]); precondition min_xy <= max_xy per axis.
  BoxTerrain(double z_ground_m, const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy,
             double z_top_m)
      : z_ground_(z_ground_m), min_(min_xy), max_(max_xy), z_top_(z_top_m) {}
  bool isValid(const Eigen::Vector2d&) const override { return true; }
  double height(const Eigen::Vector2d& p_xy) const override;
  /// Exact: Liang–Barsky clip of the segment against the footprint decides whether the box top is
  /// touched; the ground is touched iff an endpoint lies outside the (convex) footprint.
  double maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                               const Eigen::Vector2d& b_xy) const override;
  Eigen::Vector3d normal(const Eigen::Vector2d&) const override { return Eigen::Vector3d::UnitZ(); }

  /// True if the closed segment a_xy–b_xy (dim 2 each) intersects the closed footprint.
  bool segmentHitsFootprint(const Eigen::Vector2d& a_xy, const Eigen::Vector2d& b_xy) const;
  bool inFootprint(const Eigen::Vector2d& p_xy) const {
    return (p_xy.array() >= min_.array()).all() && (p_xy.array() <= max_.array()).all();
  }

 private:
  double z_ground_;
  Eigen::Vector2d min_, max_;
  double z_top_;
};

/// An inclined plane through (0, 0, z0) rising with angle `angle_rad` along the horizontal direction
/// `direction_xy`: z = z0 + tan(angle) * (d . p_xy) with d = direction_xy / |direction_xy|.
class SlopeTerrain final : public Terrain {
 public:
  /// \param angle_rad inclination in (-pi/2, pi/2); \param direction_xy uphill direction (dim 2),
  /// nonzero (precondition; Eigen normalises a zero vector to zero, giving a flat plane).
  SlopeTerrain(double angle_rad, const Eigen::Vector2d& direction_xy, double z0_m = 0.0);
  bool isValid(const Eigen::Vector2d&) const override { return true; }
  double height(const Eigen::Vector2d& p_xy) const override { return z0_ + grad_.dot(p_xy); }
  /// Exact: a linear function attains its maximum over a segment at an endpoint.
  double maxHeightAlongSegment(const Eigen::Vector2d& a_xy,
                               const Eigen::Vector2d& b_xy) const override;
  /// (-grad_x, -grad_y, 1) / |.| with grad = tan(angle) * d.
  Eigen::Vector3d normal(const Eigen::Vector2d&) const override { return normal_; }

 private:
  Eigen::Vector2d grad_;
  double z0_;
  Eigen::Vector3d normal_;
};

}  // namespace perceptive
