#include "perceptive/planning/terrain_plane.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace perceptive {

PlaneFitStatus fitTerrainPlane(const Eigen::Ref<const Eigen::Matrix3Xd>& p_W, TerrainPlane& plane,
                               double rel_tol) {
  const Eigen::Index n = p_W.cols();
  if (n < 3) return PlaneFitStatus::kTooFewPoints;
  // Centring decouples c from (a, b) and keeps the 2x2 system well conditioned far from the origin.
  const Eigen::Vector3d mean = p_W.rowwise().mean();
  double sxx = 0.0, sxy = 0.0, syy = 0.0, sxz = 0.0, syz = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double dx = p_W(0, k) - mean.x();
    const double dy = p_W(1, k) - mean.y();
    const double dz = p_W(2, k) - mean.z();
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    sxz += dx * dz;
    syz += dy * dz;
  }
  const double trace = sxx + syy;
  const double det = sxx * syy - sxy * sxy;
  if (!(trace > 1e-12) || !(det > rel_tol * trace * trace)) return PlaneFitStatus::kDegenerate;
  // Normal equations [sxx sxy; sxy syy] (a, b) = (sxz, syz), solved by Cramer's rule.
  plane.a = (syy * sxz - sxy * syz) / det;
  plane.b = (sxx * syz - sxy * sxz) / det;
  plane.c = mean.z() - plane.a * mean.x() - plane.b * mean.y();
  return PlaneFitStatus::kOk;
}

Eigen::Matrix3d controlFrameRotation(const TerrainPlane& plane, double yaw_rad) {
  const double cy = std::cos(yaw_rad);
  const double sy = std::sin(yaw_rad);
  // Heading lifted vertically onto the plane: stays in the plane and keeps its yaw.
  const Eigen::Vector3d x_C = Eigen::Vector3d(cy, sy, plane.a * cy + plane.b * sy).normalized();
  const Eigen::Vector3d z_C = plane.normal();
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = x_C;
  R_WC.col(1) = z_C.cross(x_C);
  R_WC.col(2) = z_C;
  return R_WC;
}

TerrainPlaneEstimator::TerrainPlaneEstimator(
    const std::array<Eigen::Vector3d, kNumLegs>& p_WF_initial)
    : p_WF_stance_(p_WF_initial) {}

PlaneFitStatus TerrainPlaneEstimator::updateControlPlane(
    const std::array<bool, kNumLegs>& in_contact,
    const std::array<Eigen::Vector3d, kNumLegs>& p_WF) {
  Eigen::Matrix<double, 3, kNumLegs> points;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (in_contact[i]) p_WF_stance_[i] = p_WF[i];
    points.col(static_cast<Eigen::Index>(i)) = p_WF_stance_[i];
  }
  return fitTerrainPlane(points, control_plane_);
}

PlaneFitStatus TerrainPlaneEstimator::updateTorsoPlane(
    const std::array<bool, kNumLegs>& in_contact, const std::array<Eigen::Vector3d, kNumLegs>& p_WF,
    const std::array<Eigen::Vector3d, kNumLegs>& p_WF_desired) {
  Eigen::Matrix<double, 3, kNumLegs> points;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    points.col(static_cast<Eigen::Index>(i)) = in_contact[i] ? p_WF[i] : p_WF_desired[i];
  }
  return fitTerrainPlane(points, torso_plane_);
}

}  // namespace perceptive
