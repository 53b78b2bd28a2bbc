// Terrain plane (Sec. IV-A, V-C), control frame C and the default foot vector of eq. (3).
#include "perceptive/planning/terrain_plane.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace perceptive {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Eigen::Matrix3Xd pointsOnPlane(double a, double b, double c, const Eigen::Matrix2Xd& xy) {
  Eigen::Matrix3Xd p(3, xy.cols());
  for (Eigen::Index k = 0; k < xy.cols(); ++k) {
    p.col(k) << xy(0, k), xy(1, k), a * xy(0, k) + b * xy(1, k) + c;
  }
  return p;
}

// A nominal ANYmal C stance footprint (LF, RF, LH, RH), shifted far from the origin.
Eigen::Matrix2Xd footprint(double x0, double y0) {
  Eigen::Matrix2Xd xy(2, 4);
  xy << 0.35, 0.35, -0.35, -0.35, 0.25, -0.25, 0.25, -0.25;
  xy.row(0).array() += x0;
  xy.row(1).array() += y0;
  return xy;
}

TEST(TerrainPlane, ExactOnCoplanarPoints) {
  for (const double offset : {0.0, 100.0}) {
    TerrainPlane plane;
    const Eigen::Matrix3Xd p = pointsOnPlane(0.1, -0.2, 0.3, footprint(offset, -offset));
    ASSERT_EQ(fitTerrainPlane(p, plane), PlaneFitStatus::kOk);
    EXPECT_NEAR(plane.a, 0.1, 1e-13);
    EXPECT_NEAR(plane.b, -0.2, 1e-13);
    EXPECT_NEAR(plane.c, 0.3, 1e-11);
    // Three points determine the plane too.
    TerrainPlane plane3;
    ASSERT_EQ(fitTerrainPlane(p.leftCols(3), plane3), PlaneFitStatus::kOk);
    EXPECT_NEAR(plane3.a, 0.1, 1e-13);
    EXPECT_NEAR(plane3.b, -0.2, 1e-13);
  }
  TerrainPlane plane{0.1, -0.2, 0.3};
  const Vector3d n = plane.normal();
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.dot(Vector3d(1, 0, 0.1)), 0.0, 1e-15);
  EXPECT_NEAR(n.dot(Vector3d(0, 1, -0.2)), 0.0, 1e-15);
  EXPECT_GT(n.z(), 0.0);
}

// Noisy points: our closed-form centred 2x2 solve against Householder QR of the N x 3 least-squares
// system [x y 1] (a b c)^T = z; the residual is orthogonal to the columns (normal equations).
TEST(TerrainPlane, LeastSquaresOnNoisyPointsMatchesQR) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 4 + trial % 5;
    Eigen::Matrix3Xd p(3, n);
    for (int k = 0; k < n; ++k) {
      const double x = 3.0 + u(rng), y = -2.0 + u(rng);
      p.col(k) << x, y, 0.15 * x - 0.05 * y + 0.4 + noise(rng);
    }
    TerrainPlane plane;
    ASSERT_EQ(fitTerrainPlane(p, plane), PlaneFitStatus::kOk);
    Eigen::MatrixXd A(n, 3);
    A.col(0) = p.row(0).transpose();
    A.col(1) = p.row(1).transpose();
    A.col(2).setOnes();
    const Eigen::VectorXd z = p.row(2).transpose();
    const Eigen::Vector3d ref = A.colPivHouseholderQr().solve(z);
    EXPECT_NEAR(plane.a, ref(0), 1e-11);
    EXPECT_NEAR(plane.b, ref(1), 1e-11);
    EXPECT_NEAR(plane.c, ref(2), 1e-10);
    const Eigen::VectorXd r = A * Eigen::Vector3d(plane.a, plane.b, plane.c) - z;
    EXPECT_LT((A.transpose() * r).norm(), 1e-12);
  }
}

TEST(TerrainPlane, DegenerateInputsKeepThePreviousPlane) {
  const TerrainPlane before{0.05, 0.02, 0.1};
  TerrainPlane plane = before;
  Eigen::Matrix<double, 3, 4> collinear;
  collinear << 0.0, 0.1, 0.2, 0.3, 0.0, 0.05, 0.1, 0.15, 0.0, 0.1, 0.3, 0.2;
  EXPECT_EQ(fitTerrainPlane(collinear, plane), PlaneFitStatus::kDegenerate);
  Eigen::Matrix<double, 3, 4> coincident = Eigen::Matrix<double, 3, 4>::Zero();
  EXPECT_EQ(fitTerrainPlane(coincident, plane), PlaneFitStatus::kDegenerate);
  EXPECT_EQ(fitTerrainPlane(collinear.leftCols(2), plane), PlaneFitStatus::kTooFewPoints);
  Eigen::Matrix<double, 3, 4> nan_point = collinear;
  nan_point(0, 3) = NAN;
  EXPECT_EQ(fitTerrainPlane(nan_point, plane), PlaneFitStatus::kDegenerate);
  EXPECT_EQ(plane.a, before.a);
  EXPECT_EQ(plane.b, before.b);
  EXPECT_EQ(plane.c, before.c);
}

TEST(TorsoPlane, SwingBlendPointSlidesFromLiftoffToTheFoothold) {
  const Eigen::Vector3d lo(1.0, 0.2, 0.3), fh(1.3, 0.1, 0.13);
  EXPECT_EQ(swingTorsoPlanePoint(lo, fh, 0.0), lo);
  EXPECT_EQ(swingTorsoPlanePoint(lo, fh, -0.5), lo);  // clamped
  EXPECT_TRUE(swingTorsoPlanePoint(lo, fh, 1.0).isApprox(fh, 1e-15));
  EXPECT_TRUE(swingTorsoPlanePoint(lo, fh, 2.0).isApprox(fh, 1e-15));
  EXPECT_TRUE(swingTorsoPlanePoint(lo, fh, 0.5).isApprox(0.5 * (lo + fh), 1e-15));  // smoothstep(½) = ½
  // Smoothstep: a quarter of the way in phase is 3/16 − 2/64 = 0.15625 of the way in space, and the
  // point moves monotonically.
  EXPECT_TRUE(swingTorsoPlanePoint(lo, fh, 0.25).isApprox(lo + 0.15625 * (fh - lo), 1e-15));
  double prev = lo.x();
  for (int k = 1; k <= 20; ++k) {
    const double x = swingTorsoPlanePoint(lo, fh, k / 20.0).x();
    EXPECT_GT(x, prev);
    prev = x;
  }
}

// torsoPlaneWithDownhillScale() (torso.downhill_pitch_scale): the slope along the heading is scaled where the
// plane falls along it and kept where it rises; the slope across the heading and c are kept.
TEST(TorsoPlane, DownhillScaleScalesOnlyTheDownhillSlopeAlongTheHeading) {
  perceptive::TerrainPlane p;
  p.a = -0.5;  // falls along +x
  p.b = 0.2;   // rises along +y
  p.c = 1.0;
  const perceptive::TerrainPlane s = perceptive::torsoPlaneWithDownhillScale(p, 0.0, 0.75);  // heading +x
  EXPECT_DOUBLE_EQ(s.a, -0.375);
  EXPECT_DOUBLE_EQ(s.b, 0.2);
  EXPECT_DOUBLE_EQ(s.c, 1.0);
  // heading -x: the plane rises along it, nothing changes; scale 1 changes nothing
  const perceptive::TerrainPlane up = perceptive::torsoPlaneWithDownhillScale(p, M_PI, 0.75);
  EXPECT_DOUBLE_EQ(up.a, p.a);
  EXPECT_DOUBLE_EQ(up.b, p.b);
  EXPECT_DOUBLE_EQ(perceptive::torsoPlaneWithDownhillScale(p, 0.0, 1.0).a, p.a);
  // a heading 30° off +x: the slope along it becomes 0.25 of itself, the slope across it is unchanged
  const double yaw = M_PI / 6.0;
  const Vector3d h(std::cos(yaw), std::sin(yaw), 0.0), l(-std::sin(yaw), std::cos(yaw), 0.0);
  const perceptive::TerrainPlane q = perceptive::torsoPlaneWithDownhillScale(p, yaw, 0.25);
  const double along = p.a * h.x() + p.b * h.y(), across = p.a * l.x() + p.b * l.y();
  ASSERT_LT(along, 0.0);
  EXPECT_NEAR(q.a * h.x() + q.b * h.y(), 0.25 * along, 1e-15);
  EXPECT_NEAR(q.a * l.x() + q.b * l.y(), across, 1e-15);
  // scale 0: level along the heading
  const perceptive::TerrainPlane z = perceptive::torsoPlaneWithDownhillScale(p, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(z.a, 0.0);
}

TEST(ControlFrame, FlatGroundIsPureYaw) {
  const TerrainPlane flat{0.0, 0.0, 0.2};
  for (const double yaw : {0.0, 0.7, -2.5, 3.1}) {
    const Matrix3d R = controlFrameRotation(flat, yaw);
    const Matrix3d Rz = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((R - Rz).norm(), 1e-15) << yaw;
  }
}

TEST(ControlFrame, SlopeGivesRollPitchFromPlaneAndExactHeading) {
  const TerrainPlane plane{0.3, -0.15, 0.05};
  for (const double yaw : {0.0, 0.4, 1.9, -1.2}) {
    const Matrix3d R = controlFrameRotation(plane, yaw);
    EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    EXPECT_LT((R.col(2) - plane.normal()).norm(), 1e-15);
    // Independent construction of x_C: the chord of the plane from (0, 0) along the heading.
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const Vector3d chord = Vector3d(cy, sy, plane.height(cy, sy)) - Vector3d(0, 0, plane.height(0, 0));
    EXPECT_LT((R.col(0) - chord.normalized()).norm(), 1e-15);
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yaw, 1e-15);  // heading kept exactly
    // y_C lies in the plane and points to the robot's left.
    EXPECT_NEAR(R.col(1).dot(plane.normal()), 0.0, 1e-15);
    EXPECT_GT(R.col(1).dot(Vector3d(-sy, cy, 0.0)), 0.9);
  }
  // Pure pitch: a slope rising along x, heading +x, pitches the frame nose-up by atan(a).
  const TerrainPlane ramp{std::tan(0.3), 0.0, 0.0};
  const Matrix3d R = controlFrameRotation(ramp, 0.0);
  const Matrix3d Ry = Eigen::AngleAxisd(-0.3, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((R - Ry).norm(), 1e-15);
}

TEST(DefaultFootVector, EquationThree) {
  const double l_nom = 0.5;
  const double slope = 20.0 * M_PI / 180.0;
  const Vector3d n = TerrainPlane{std::tan(slope), 0.0, 0.0}.normal();  // (-sin, 0, cos)
  EXPECT_LT((n - Vector3d(-std::sin(slope), 0.0, std::cos(slope))).norm(), 1e-15);
  EXPECT_LT((defaultFootVector(l_nom, 1.0, n) - Vector3d(0, 0, -0.5)).norm(), 1e-15);
  EXPECT_LT((defaultFootVector(l_nom, 0.0, n) - 0.5 * Vector3d(std::sin(slope), 0, -std::cos(slope)))
                .norm(),
            1e-15);
  // kappa = 0.5 uphill: the foot sits 0.5 * 0.5 * sin(20 deg) = 0.0855 m ahead of the thigh, so the
  // torso leans back relative to the slope.
  const Vector3d p = defaultFootVector(l_nom, 0.5, n);
  EXPECT_NEAR(p.x(), 0.25 * std::sin(slope), 1e-15);
  EXPECT_NEAR(p.x(), 0.0855050358, 1e-10);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
  EXPECT_NEAR(p.z(), -0.25 * (1.0 + std::cos(slope)), 1e-15);
}

std::array<Vector3d, kNumLegs> feet(double zLF, double zRF, double zLH, double zRH) {
  return {Vector3d(0.35, 0.25, zLF), Vector3d(0.35, -0.25, zRF), Vector3d(-0.35, 0.25, zLH),
          Vector3d(-0.35, -0.25, zRH)};
}

TEST(TerrainPlaneEstimator, SwingingLegsUsePreviousStanceAndTorsoUsesDesiredFootholds) {
  TerrainPlaneEstimator est(feet(0, 0, 0, 0));
  // LF and RH swing 0.15 m high; the control plane ignores the airborne feet.
  const std::array<bool, kNumLegs> trot_a = {false, true, true, false};
  const auto measured = feet(0.15, 0.0, 0.0, 0.15);
  ASSERT_EQ(est.updateControlPlane(trot_a, measured), PlaneFitStatus::kOk);
  EXPECT_NEAR(est.controlPlane().a, 0.0, 1e-15);
  EXPECT_NEAR(est.controlPlane().b, 0.0, 1e-15);
  EXPECT_NEAR(est.controlPlane().c, 0.0, 1e-15);
  EXPECT_NEAR(est.stanceFoot(Leg::LF).z(), 0.0, 1e-15);
  // Desired footholds on the plane z = 0.1 x + 0.14 y (through the grounded RF and LH).
  std::array<Vector3d, kNumLegs> desired = measured;
  desired[index(Leg::LF)] = Vector3d(0.45, 0.25, 0.1 * 0.45 + 0.14 * 0.25);
  desired[index(Leg::RH)] = Vector3d(-0.25, -0.25, 0.1 * -0.25 + 0.14 * -0.25);
  ASSERT_EQ(est.updateTorsoPlane(trot_a, measured, desired), PlaneFitStatus::kOk);
  EXPECT_NEAR(est.torsoPlane().a, 0.1, 1e-14);
  EXPECT_NEAR(est.torsoPlane().b, 0.14, 1e-14);
  EXPECT_NEAR(est.torsoPlane().c, 0.0, 1e-15);
  EXPECT_LT((est.torsoOrientationTarget(0.3) - controlFrameRotation(TerrainPlane{0.1, 0.14, 0.0}, 0.3))
                .norm(),
            1e-13);
  // LF and RH land on those footholds; the other pair lifts off: the control plane now follows.
  const std::array<bool, kNumLegs> trot_b = {true, false, false, true};
  auto landed = desired;
  landed[index(Leg::RF)].z() = 0.2;  // airborne, ignored
  landed[index(Leg::LH)].z() = 0.2;
  ASSERT_EQ(est.updateControlPlane(trot_b, landed), PlaneFitStatus::kOk);
  EXPECT_NEAR(est.controlPlane().a, 0.1, 1e-14);
  EXPECT_NEAR(est.controlPlane().b, 0.14, 1e-14);
  EXPECT_LT((est.controlFrame(0.0).col(2) - est.controlPlane().normal()).norm(), 1e-15);
}

TEST(TerrainPlaneEstimator, UpdatesDoNotAllocate) {
  TerrainPlaneEstimator est(feet(0, 0, 0, 0));
  const std::array<bool, kNumLegs> c = {true, false, false, true};
  const auto p = feet(0.01, 0.1, 0.1, 0.02);
  est.updateControlPlane(c, p);  // warm-up
  std::size_t allocations = 1;
  double sum = 0.0;
  {
    perceptive::test::AllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      est.updateControlPlane(c, p);
      est.updateTorsoPlane(c, p, p);
      sum += est.controlFrame(0.01 * k).sum() + est.torsoOrientationTarget(0.0).sum() +
             defaultFootVector(0.5, 0.8, est.controlPlane().normal()).z();
    }
    Eigen::Matrix<double, 3, 4> pts;
    for (std::size_t i = 0; i < kNumLegs; ++i) pts.col(static_cast<Eigen::Index>(i)) = p[i];
    TerrainPlane plane;
    fitTerrainPlane(pts, plane);
    sum += plane.c;
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace perceptive
