// Tests of include/perceptive/model/leg_kinematics.hpp: FK against an independent transform chain and the
// published zero-pose foot positions, Jacobian against central differences, analytic IK round trips,
// knee preservation, closest-point behaviour against a brute-force search, joint-limit handling, DLS
// against the closed-form damped inverse, the world-frame rate mapping against finite differences of
// the world foot position, and absence of heap allocation.
#include "perceptive/model/leg_kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/common/legs.hpp"

namespace perceptive {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kThreePi = 9.42478;  // HFE/KFE limits of ANYmal C (anymal_c_parameters.md §3.1)

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

std::string scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3e", value);
  return buffer;
}

/// ANYmal C leg from anymal_c_parameters.md §1.2 (offsets) and §3.1 (limits).
LegGeometry anymalLeg(Leg leg) {
  const double sx = isFront(leg) ? 1.0 : -1.0;
  const double sy = isLeft(leg) ? 1.0 : -1.0;
  LegGeometry g;
  g.p_B_HAA = {sx * 0.2999, sy * 0.104, 0.0};
  g.p_HAA_HFE = {sx * 0.0599, sy * 0.08381, 0.0};
  g.p_HFE_KFE = {0.0, sy * 0.1003, -0.285};
  g.p_KFE_FOOT = {sx * 0.08795, sy * 0.01305, -0.33797};
  if (isLeft(leg)) {
    g.q_min = {-0.72, -kThreePi, -kThreePi};
    g.q_max = {0.49, kThreePi, kThreePi};
  } else {
    g.q_min = {-0.49, -kThreePi, -kThreePi};
    g.q_max = {0.72, kThreePi, kThreePi};
  }
  return g;
}

/// A made-up leg: unequal segments, all offset components non-zero (including a vertical HAA->HFE
/// offset, so the two HAA branches are not mirror images), asymmetric limits.
LegGeometry asymmetricLeg() {
  LegGeometry g;
  g.p_B_HAA = {0.21, -0.07, 0.035};
  g.p_HAA_HFE = {0.045, -0.11, 0.025};
  g.p_HFE_KFE = {0.032, -0.058, -0.26};
  g.p_KFE_FOOT = {-0.061, 0.024, -0.371};
  g.q_min = {-1.05, -4.0, -5.5};
  g.q_max = {0.65, 5.0, 2.5};
  return g;
}

struct NamedLeg {
  std::string name;
  LegGeometry geometry;
};

std::vector<NamedLeg> allLegs() {
  return {{"LF", anymalLeg(Leg::LF)},
          {"RF", anymalLeg(Leg::RF)},
          {"LH", anymalLeg(Leg::LH)},
          {"RH", anymalLeg(Leg::RH)},
          {"asymmetric", asymmetricLeg()}};
}

LegGeometry withoutLimits(LegGeometry g) {
  g.q_min = Eigen::Vector3d::Constant(-kThreePi);
  g.q_max = Eigen::Vector3d::Constant(kThreePi);
  return g;
}

/// Knee angle of the stretched leg, computed differently from the library: R_y(q) c is parallel to b
/// in the x-z plane.
double stretchedKnee(const LegGeometry& g) {
  return std::atan2(g.p_HFE_KFE.x(), g.p_HFE_KFE.z()) - std::atan2(g.p_KFE_FOOT.x(), g.p_KFE_FOOT.z());
}

/// Independent forward kinematics: chain of homogeneous transforms built with Eigen::AngleAxisd.
Eigen::Vector3d referenceFk(const LegGeometry& g, const Eigen::Vector3d& q) {
  using Eigen::AngleAxisd;
  using Eigen::Isometry3d;
  Isometry3d T = Isometry3d::Identity();
  T.translate(g.p_B_HAA).rotate(AngleAxisd(q.x(), Eigen::Vector3d::UnitX()));
  T.translate(g.p_HAA_HFE).rotate(AngleAxisd(q.y(), Eigen::Vector3d::UnitY()));
  T.translate(g.p_HFE_KFE).rotate(AngleAxisd(q.z(), Eigen::Vector3d::UnitY()));
  return T * g.p_KFE_FOOT;
}

Eigen::Vector3d randomQ(const LegGeometry& g, std::mt19937_64& rng) {
  Eigen::Vector3d q;
  for (int i = 0; i < 3; ++i) q[i] = std::uniform_real_distribution<double>(g.q_min[i], g.q_max[i])(rng);
  return q;
}

Eigen::Vector3d uniformVector(double lo, double hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

TEST(LegKinematics, ZeroPoseMatchesPublishedFootPositionsAndStretchedKnee) {
  // anymal_c_parameters.md §1.4 and §4.2/§4.3.
  const Eigen::Vector3d p_LF = legForwardKinematics(anymalLeg(Leg::LF), Eigen::Vector3d::Zero());
  EXPECT_NEAR(p_LF.x(), 0.44775, 1e-12);
  EXPECT_NEAR(p_LF.y(), 0.30116, 1e-12);
  EXPECT_NEAR(p_LF.z(), -0.62297, 1e-12);
  const Eigen::Vector3d p_RH = legForwardKinematics(anymalLeg(Leg::RH), Eigen::Vector3d::Zero());
  EXPECT_NEAR(p_RH.x(), -0.44775, 1e-12);
  EXPECT_NEAR(p_RH.y(), -0.30116, 1e-12);
  EXPECT_NEAR(p_RH.z(), -0.62297, 1e-12);
  EXPECT_NEAR(stretchedKnee(anymalLeg(Leg::LF)), 0.25458, 5e-6);
  EXPECT_NEAR(wrap(stretchedKnee(anymalLeg(Leg::LH))), -0.25458, 5e-6);
  // Stretched knee with HFE = 0: foot straight below the HFE, 0.63423 in-plane (§4.3).
  const LegGeometry lf = anymalLeg(Leg::LF);
  const Eigen::Vector3d p = legForwardKinematics(lf, Eigen::Vector3d(0.0, 0.0, 0.25458));
  EXPECT_NEAR(p.x(), 0.3598, 2e-5);
  EXPECT_NEAR(p.z(), -0.63423, 1e-5);
}

TEST(LegKinematics, ForwardKinematicsMatchesTransformChain) {
  std::mt19937_64 rng(1);
  for (const NamedLeg& leg : allLegs()) {
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d q = uniformVector(-kPi, kPi, rng);
      const Eigen::Vector3d error = legForwardKinematics(leg.geometry, q) - referenceFk(leg.geometry, q);
      ASSERT_LT(error.norm(), 1e-14) << leg.name << " q = " << q.transpose();
    }
  }
}

TEST(LegKinematics, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(2);
  const double h = 1e-6;
  double worst = 0.0;
  for (const NamedLeg& leg : allLegs()) {
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector3d q = uniformVector(-kPi, kPi, rng);
      const Eigen::Matrix3d J = legJacobian(leg.geometry, q);
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d dq = Eigen::Vector3d::Zero();
        dq[i] = h;
        const Eigen::Vector3d fd =
            (referenceFk(leg.geometry, q + dq) - referenceFk(leg.geometry, q - dq)) / (2.0 * h);
        worst = std::max(worst, (J.col(i) - fd).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 1e-8);
  RecordProperty("worst_jacobian_error", scientific(worst));
}

TEST(LegKinematics, IkRoundTripReturnsOriginalConfiguration) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> perturbation(-0.2, 0.2);
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry& g = leg.geometry;
    const double phi = stretchedKnee(g);
    const double d = g.p_HAA_HFE.y() + g.p_HFE_KFE.y() + g.p_KFE_FOOT.y();
    const int samples = 10000;
    int unique = 0;
    double worst_position = 0.0, worst_angle = 0.0;
    for (int k = 0; k < samples; ++k) {
      const Eigen::Vector3d q_true = randomQ(g, rng);
      const Eigen::Vector3d p = legForwardKinematics(g, q_true);
      const Eigen::Vector3d q_current =
          q_true + Eigen::Vector3d(perturbation(rng), perturbation(rng), perturbation(rng));
      const LegIkResult result = solveLegIk(g, p, q_current);
      ASSERT_FALSE(hasFlag(result.status, LegIkStatus::kUnreachable)) << leg.name << " sample " << k;
      EXPECT_TRUE((result.q.array() >= g.q_min.array()).all() && (result.q.array() <= g.q_max.array()).all());
      EXPECT_LT((legForwardKinematics(g, result.q) - result.p_B_foot_reached).norm(), 1e-15);
      if (result.status == LegIkStatus::kOk) {
        worst_position = std::max(worst_position, (result.p_B_foot_reached - p).norm());
      }
      // The solution is unique given q_current when q_current's knee is on q_true's side of the
      // stretched/folded knee and q_true's HAA branch is strictly the nearer one. The other HAA branch
      // has the opposite hip-frame foot height r_z, i.e. HAA differs by 2·atan2(r_z, d).
      const double side_true = wrap(q_true.z() - phi);
      const double side_current = wrap(q_current.z() - phi);
      const Eigen::Vector3d r_hip =
          Eigen::AngleAxisd(-q_true.x(), Eigen::Vector3d::UnitX()) * (p - g.p_B_HAA);
      const double haa_other = q_true.x() + 2.0 * std::atan2(r_hip.z(), d);
      const bool knee_unique = (side_true > 0.0) == (side_current > 0.0) && std::abs(side_true) > 1e-6 &&
                               std::abs(std::abs(side_true) - kPi) > 1e-6;
      const bool haa_unique =
          std::abs(wrap(haa_other - q_current.x())) > std::abs(q_true.x() - q_current.x()) + 1e-9;
      if (knee_unique && haa_unique) {
        ++unique;
        ASSERT_EQ(result.status, LegIkStatus::kOk) << leg.name << " q_true " << q_true.transpose();
        for (int i = 0; i < 3; ++i) worst_angle = std::max(worst_angle, std::abs(wrap(result.q[i] - q_true[i])));
      }
    }
    EXPECT_LT(worst_position, 1e-10) << leg.name;
    EXPECT_LT(worst_angle, 1e-9) << leg.name;
    EXPECT_GT(unique, 9 * samples / 10) << leg.name;
    RecordProperty(leg.name + "_worst_position_m", scientific(worst_position));
    RecordProperty(leg.name + "_worst_angle_rad", scientific(worst_angle));
    RecordProperty(leg.name + "_unique_samples", std::to_string(unique));
  }
}

TEST(LegKinematics, KneeBranchFollowsCurrentConfiguration) {
  std::mt19937_64 rng(4);
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry g = withoutLimits(leg.geometry);
    const double phi = stretchedKnee(g);
    int tested = 0;
    while (tested < 300) {
      const Eigen::Vector3d q_true = randomQ(leg.geometry, rng);
      const double side = wrap(q_true.z() - phi);
      if (std::abs(side) < 0.3 || std::abs(side) > kPi - 0.3) continue;
      ++tested;
      const Eigen::Vector3d p = legForwardKinematics(g, q_true);
      // Same target, current knee mirrored about the stretched angle: the other knee branch.
      Eigen::Vector3d q_other_side = q_true;
      q_other_side.z() = phi - side;
      const LegIkResult same = solveLegIk(g, p, q_true);
      const LegIkResult other = solveLegIk(g, p, q_other_side);
      ASSERT_EQ(same.status, LegIkStatus::kOk);
      ASSERT_EQ(other.status, LegIkStatus::kOk);
      EXPECT_LT((same.p_B_foot_reached - p).norm(), 1e-10);
      EXPECT_LT((other.p_B_foot_reached - p).norm(), 1e-10);
      EXPECT_LT((same.q - q_true).cwiseAbs().maxCoeff(), 1e-9);
      // Knee flips sign about φ (|q_KFE − φ| is fixed by the HFE–foot distance), HAA is unchanged.
      EXPECT_NEAR(wrap(other.q.z() - (2.0 * phi - q_true.z())), 0.0, 1e-9);
      EXPECT_LT(wrap(other.q.z() - phi) * side, 0.0);  // the knee is on the other side of φ
      EXPECT_NEAR(other.q.x(), q_true.x(), 1e-9);
      EXPECT_GT(std::abs(wrap(other.q.y() - q_true.y())), 1e-3);
    }
  }
}

TEST(LegKinematics, ArbitraryCurrentConfigurationKeepsKneeSideAndReachesTarget) {
  // q_current anywhere (not near the solution): the knee stays on q_current's side of the stretched
  // angle, and whenever no limit is hit the target is reproduced.
  std::mt19937_64 rng(9);
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry& g = leg.geometry;
    const double phi = stretchedKnee(g);
    int reached = 0;
    for (int k = 0; k < 5000; ++k) {
      const Eigen::Vector3d p = legForwardKinematics(g, randomQ(g, rng));
      const Eigen::Vector3d q_current = randomQ(g, rng);
      const LegIkResult result = solveLegIk(g, p, q_current);
      ASSERT_FALSE(hasFlag(result.status, LegIkStatus::kUnreachable));
      const double side_current = wrap(q_current.z() - phi);
      const double side_result = wrap(result.q.z() - phi);
      if (std::abs(side_result) > 1e-9 && std::abs(std::abs(side_result) - kPi) > 1e-9) {
        EXPECT_EQ(side_result > 0.0, side_current >= 0.0) << leg.name;
      }
      if (result.status == LegIkStatus::kOk) {
        ++reached;
        EXPECT_LT((result.p_B_foot_reached - p).norm(), 1e-10) << leg.name;
      } else {
        EXPECT_EQ(result.status, LegIkStatus::kJointLimit);
      }
    }
    // The rest are targets whose HAA branch nearest q_current lies outside the HAA limits (clamped,
    // kJointLimit): a few percent for q_current drawn independently of the target.
    EXPECT_GT(reached, 4500) << leg.name;
    RecordProperty(leg.name + "_reached_of_5000", std::to_string(reached));
  }
}

/// Brute-force closest workspace point (joint limits ignored): full grid over q ∈ [−π, π)³, then a
/// shrinking local grid around the best distinct coarse cells. Returns the minimum distance [m]. Uses
/// legForwardKinematics (checked against the transform chain above) for speed; the search itself
/// shares nothing with the solver.
double bruteForceDistance(const LegGeometry& g, const Eigen::Vector3d& target) {
  constexpr int n = 48;
  const double step = 2.0 * kPi / n;
  std::vector<std::pair<double, Eigen::Vector3d>> coarse;
  coarse.reserve(n * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d q(-kPi + i * step, -kPi + j * step, -kPi + k * step);
        coarse.emplace_back((legForwardKinematics(g, q) - target).norm(), q);
      }
  std::partial_sort(coarse.begin(), coarse.begin() + 200, coarse.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> seeds;
  for (int c = 0; c < 200 && seeds.size() < 6; ++c) {
    bool distinct = true;
    for (const Eigen::Vector3d& s : seeds) {
      Eigen::Vector3d diff = coarse[c].second - s;
      for (int i = 0; i < 3; ++i) diff[i] = wrap(diff[i]);
      if (diff.cwiseAbs().maxCoeff() < 2.5 * step) distinct = false;
    }
    if (distinct) seeds.push_back(coarse[c].second);
  }
  double best = coarse.front().first;
  for (Eigen::Vector3d centre : seeds) {
    double half_width = step;
    double centre_value = (referenceFk(g, centre) - target).norm();
    // Pattern search: shrink the local grid only when its centre is the best point.
    for (int iteration = 0; iteration < 2000 && half_width > 1e-12; ++iteration) {
      Eigen::Vector3d level_best = centre;
      for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
          for (int k = -2; k <= 2; ++k) {
            const Eigen::Vector3d q = centre + half_width / 2.0 * Eigen::Vector3d(i, j, k);
            const double value = (legForwardKinematics(g, q) - target).norm();
            if (value < centre_value) {
              centre_value = value;
              level_best = q;
            }
          }
      if (level_best == centre) half_width /= 2.0;
      centre = level_best;
    }
    best = std::min(best, centre_value);
  }
  return best;
}

TEST(LegKinematics, UnreachableTargetsGiveClosestWorkspacePoint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_gap = 0.0, worst_gradient = 0.0;
  int far_count = 0, axis_count = 0, hole_count = 0;
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry g = withoutLimits(leg.geometry);
    const double phi = stretchedKnee(g);
    const double d = g.p_HAA_HFE.y() + g.p_HFE_KFE.y() + g.p_KFE_FOOT.y();
    const double lb = std::hypot(g.p_HFE_KFE.x(), g.p_HFE_KFE.z());
    const double lc = std::hypot(g.p_KFE_FOOT.x(), g.p_KFE_FOOT.z());
    for (int kind = 0; kind < 3; ++kind) {
      for (int k = 0; k < 6; ++k) {
        Eigen::Vector3d target;
        const double angle = 2.0 * kPi * unit(rng);
        if (kind == 0) {
          // Beyond full extension: random direction from the HAA, 0.8–1.6 m away.
          Eigen::Vector3d dir = uniformVector(-1.0, 1.0, rng).normalized();
          target = g.p_B_HAA + (0.8 + 0.8 * unit(rng)) * dir;
        } else if (kind == 1) {
          // Closer to the HAA axis than the lateral offset |d|.
          const double r = 0.9 * std::abs(d) * unit(rng);
          target = g.p_B_HAA + Eigen::Vector3d(0.3 * (unit(rng) - 0.5), r * std::cos(angle), r * std::sin(angle));
        } else {
          // Inside the inner hole of the leg plane (HFE–foot distance < |lb − lc|), far enough inside
          // that the other HAA branch (hip-frame height mirrored, HFE offset a_z) is not reachable either.
          const double r = 0.9 * (std::abs(lb - lc) - 2.0 * std::abs(g.p_HAA_HFE.z())) * unit(rng);
          const Eigen::Vector3d r_hip(g.p_HAA_HFE.x() + r * std::sin(angle), d, g.p_HAA_HFE.z() + r * std::cos(angle));
          target = g.p_B_HAA + Eigen::AngleAxisd(2.0 * kPi * unit(rng), Eigen::Vector3d::UnitX()) * r_hip;
        }
        const Eigen::Vector3d q_current = randomQ(leg.geometry, rng);
        const LegIkResult result = solveLegIk(g, target, q_current);
        ASSERT_EQ(result.status, LegIkStatus::kUnreachable) << leg.name << " kind " << kind;
        const double distance = (result.p_B_foot_reached - target).norm();
        const double reference = bruteForceDistance(g, target);
        // Our point is a workspace point, so distance ≥ true minimum; it must not exceed the reference.
        EXPECT_LE(distance, reference + 1e-11) << leg.name << " kind " << kind;
        EXPECT_GE(distance, reference - 1e-11) << leg.name << " kind " << kind;
        worst_gap = std::max(worst_gap, std::abs(distance - reference));
        // First-order optimality in HAA and HFE (the knee sits on its stretched/folded bound).
        const Eigen::Matrix3d J = legJacobian(g, result.q);
        const Eigen::Vector3d e = target - result.p_B_foot_reached;
        const double gradient = std::max(std::abs(J.col(0).dot(e)), std::abs(J.col(1).dot(e)));
        EXPECT_LT(gradient, 1e-12) << leg.name << " kind " << kind << std::setprecision(17)
                                   << " target " << target.transpose() << " q_current "
                                   << q_current.transpose();
        worst_gradient = std::max(worst_gradient, gradient);
        if (kind == 0) {
          ++far_count;
          EXPECT_NEAR(wrap(result.q.z() - phi), 0.0, 1e-12);  // stretched toward the target
        } else if (kind == 1) {
          ++axis_count;
        } else {
          ++hole_count;
          if (std::abs(lb - lc) > 1e-3) {
            // Foot level with the HAA axis is impossible there, so the leg is fully folded.
            EXPECT_NEAR(std::abs(wrap(result.q.z() - phi)), kPi, 1e-12);
          }
        }
      }
    }
  }
  EXPECT_EQ(far_count + axis_count + hole_count, 90);
  RecordProperty("worst_closest_point_gap_m", scientific(worst_gap));
  RecordProperty("worst_closest_point_gradient", scientific(worst_gradient));
}

TEST(LegKinematics, MirrorClosestPointsTieBreakTowardCurrentHaa) {
  // ANYmal: a far target straight ahead of the HAA is equally close to a foot below and above the hip;
  // the solver takes the HAA branch of q_current.
  const LegGeometry g = withoutLimits(anymalLeg(Leg::LF));
  const Eigen::Vector3d target = g.p_B_HAA + Eigen::Vector3d(1.5, 0.0, 0.0);
  const LegIkResult below = solveLegIk(g, target, Eigen::Vector3d(0.0, 0.5, -1.0));
  const LegIkResult above = solveLegIk(g, target, Eigen::Vector3d(kPi, 0.5, -1.0));
  ASSERT_EQ(below.status, LegIkStatus::kUnreachable);
  ASSERT_EQ(above.status, LegIkStatus::kUnreachable);
  EXPECT_NEAR((below.p_B_foot_reached - target).norm(), (above.p_B_foot_reached - target).norm(), 1e-12);
  EXPECT_LT(std::abs(below.q.x()), 1.6);
  EXPECT_GT(std::abs(wrap(above.q.x())), 1.6);
}

TEST(LegKinematics, JointLimitViolationsAreFlaggedAndClamped) {
  // LF HAA beyond its upper limit 0.49 (no 2π-equivalent lies within [-0.72, 0.49]).
  const LegGeometry lf = anymalLeg(Leg::LF);
  const Eigen::Vector3d q_true(0.7, 0.6, -1.0);
  const Eigen::Vector3d p = legForwardKinematics(lf, q_true);
  const LegIkResult r = solveLegIk(lf, p, Eigen::Vector3d(0.45, 0.55, -0.9));
  EXPECT_EQ(r.status, LegIkStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(r.q.x(), 0.49);
  EXPECT_NEAR(r.q.y(), q_true.y(), 1e-12);
  EXPECT_NEAR(r.q.z(), q_true.z(), 1e-12);
  EXPECT_GT((r.p_B_foot_reached - p).norm(), 0.05);
  EXPECT_LT((r.p_B_foot_reached - legForwardKinematics(lf, r.q)).norm(), 1e-15);

  // RF HAA below its lower limit −0.49.
  const LegGeometry rf = anymalLeg(Leg::RF);
  const LegIkResult r2 = solveLegIk(rf, legForwardKinematics(rf, Eigen::Vector3d(-0.6, 0.4, -0.8)),
                                    Eigen::Vector3d(-0.4, 0.4, -0.8));
  EXPECT_EQ(r2.status, LegIkStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(r2.q.x(), -0.49);

  // Asymmetric leg, HFE 5.6 > 5.0 and its equivalent 5.6 − 2π = −0.683 is within limits: wrapped, not
  // clamped, even though q_current is near 5.6.
  const LegGeometry asym = asymmetricLeg();
  const Eigen::Vector3d q_wrapped(0.1, 5.6, -1.2);
  const LegIkResult r3 = solveLegIk(asym, legForwardKinematics(asym, q_wrapped), Eigen::Vector3d(0.1, 5.5, -1.1));
  EXPECT_EQ(r3.status, LegIkStatus::kOk);
  EXPECT_NEAR(r3.q.y(), 5.6 - 2.0 * kPi, 1e-9);
  EXPECT_NEAR(r3.q.z(), -1.2, 1e-9);

  // Knee limited to [−2.0, −0.3]: KFE −2.3 has no 2π-equivalent inside, so it is clamped.
  LegGeometry tight = asym;
  tight.q_min.z() = -2.0;
  tight.q_max.z() = -0.3;
  const LegIkResult r4 = solveLegIk(tight, legForwardKinematics(tight, Eigen::Vector3d(0.1, 0.5, -2.3)),
                                    Eigen::Vector3d(0.1, 0.5, -2.2));
  EXPECT_EQ(r4.status, LegIkStatus::kJointLimit);
  EXPECT_DOUBLE_EQ(r4.q.z(), -2.0);

  // Unreachable and out of limits at once: far out to the left needs HAA ≈ 1.15 > 0.49.
  const LegIkResult r5 = solveLegIk(lf, lf.p_B_HAA + Eigen::Vector3d(0.0, 2.0, -0.2), Eigen::Vector3d(0.3, 0.6, -1.0));
  EXPECT_TRUE(hasFlag(r5.status, LegIkStatus::kUnreachable));
  EXPECT_TRUE(hasFlag(r5.status, LegIkStatus::kJointLimit));
  EXPECT_FALSE(hasFlag(r5.status, LegIkStatus::kOk));
  EXPECT_DOUBLE_EQ(r5.q.x(), 0.49);
}

TEST(LegKinematics, DampedLeastSquaresMatchesClosedForm) {
  std::mt19937_64 rng(6);
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry& g = leg.geometry;
    const double phi = stretchedKnee(g);
    for (int k = 0; k < 500; ++k) {
      Eigen::Vector3d q = randomQ(g, rng);
      if (std::abs(std::sin(q.z() - phi)) < 0.3) continue;
      const Eigen::Vector3d v = uniformVector(-1.0, 1.0, rng);
      const Eigen::Matrix3d J = legJacobian(g, q);
      // λ = 0: the exact inverse.
      const Eigen::Vector3d exact = J.inverse() * v;
      EXPECT_LT((legDifferentialIk(g, q, v, 0.0) - exact).norm(), 1e-10 * (1.0 + exact.norm()));
      // λ > 0: Jᵀ(JJᵀ + λ²I)⁻¹v.
      for (const double lambda : {0.01, 0.05, 0.3}) {
        const Eigen::Vector3d dls =
            J.transpose() * (J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity()).inverse() * v;
        EXPECT_LT((legDifferentialIk(g, q, v, lambda) - dls).norm(), 1e-11 * (1.0 + dls.norm()));
      }
    }
  }
}

TEST(LegKinematics, DampedLeastSquaresStaysBoundedAtStretchedLeg) {
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry& g = leg.geometry;
    const double phi = stretchedKnee(g);
    const double lambda = 0.02;
    const Eigen::Vector3d q_stretched(0.1, 0.3, phi);
    const Eigen::Matrix3d J = legJacobian(g, q_stretched);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU);
    EXPECT_LT(svd.singularValues()(2), 1e-12);  // singular
    // Foot velocity along the leg (the lost direction), 1 m/s.
    const Eigen::Vector3d v_lost = svd.matrixU().col(2);
    const Eigen::Vector3d qd = legDifferentialIk(g, q_stretched, v_lost, lambda);
    EXPECT_TRUE(qd.allFinite());
    EXPECT_LT(qd.norm(), 1e-6);  // no motion toward the unreachable direction
    // λ = 0 at the singularity: the pseudo-inverse, which reproduces the feasible part of v exactly.
    const Eigen::Vector3d v_mixed = 0.3 * svd.matrixU().col(0) + 0.2 * svd.matrixU().col(1) + 0.5 * v_lost;
    const Eigen::Vector3d qd_pinv = legDifferentialIk(g, q_stretched, v_mixed, 0.0);
    EXPECT_TRUE(qd_pinv.allFinite());
    EXPECT_LT((J * qd_pinv - (v_mixed - 0.5 * v_lost)).norm(), 1e-9);
    // Approaching the singularity: the exact inverse grows like 1/ε, DLS stays below ‖v‖/(2λ).
    for (const double eps : {1e-2, 1e-4, 1e-6, 1e-8}) {
      const Eigen::Vector3d q(0.1, 0.3, phi + eps);
      const Eigen::Matrix3d Je = legJacobian(g, q);
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd_e(Je, Eigen::ComputeFullU);
      const Eigen::Vector3d v = svd_e.matrixU().col(2);
      const double bound = v.norm() / (2.0 * lambda);
      EXPECT_LE(legDifferentialIk(g, q, v, lambda).norm(), bound * (1.0 + 1e-12));
      if (eps <= 1e-4) {
        EXPECT_GT((Je.inverse() * v).norm(), 100.0 * bound);
      }
    }
  }
  // The bound ‖q̇‖ ≤ ‖v‖/(2λ) holds everywhere.
  std::mt19937_64 rng(7);
  const LegGeometry g = asymmetricLeg();
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d q = randomQ(g, rng);
    const Eigen::Vector3d v = uniformVector(-1.0, 1.0, rng);
    EXPECT_LE(legDifferentialIk(g, q, v, 0.05).norm(), v.norm() / 0.1 * (1.0 + 1e-12));
  }
}

TEST(LegKinematics, WorldFrameRatesMatchFiniteDifferencesOfFootMotion) {
  std::mt19937_64 rng(8);
  double worst = 0.0;
  int tested = 0;
  for (const NamedLeg& leg : allLegs()) {
    const LegGeometry& g = leg.geometry;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d q0 = randomQ(g, rng);
      // Well-conditioned J only, so the finite-difference error is not amplified by J⁻¹.
      if (Eigen::JacobiSVD<Eigen::Matrix3d>(legJacobian(g, q0)).singularValues()(2) < 0.05) continue;
      ++tested;
      const Eigen::Vector3d qd = uniformVector(-3.0, 3.0, rng);
      std::normal_distribution<double> normal;
      const Eigen::Matrix3d R0 =
          Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
      const Eigen::Vector3d p0 = uniformVector(-2.0, 2.0, rng);
      const Eigen::Vector3d v_WB_W = uniformVector(-1.0, 1.0, rng);
      const Eigen::Vector3d w_WB_B = uniformVector(-2.0, 2.0, rng);
      // Base motion: p_WB(t) = p0 + v t, R_WB(t) = R0 exp([ω_B]× t) (ω in the base frame).
      auto footWorld = [&](double t) {
        const Eigen::Matrix3d R = R0 * Eigen::AngleAxisd(w_WB_B.norm() * t, w_WB_B.normalized()).toRotationMatrix();
        return Eigen::Vector3d(p0 + v_WB_W * t + R * referenceFk(g, q0 + qd * t));
      };
      const double h = 1e-5;
      const Eigen::Vector3d v_W_foot = (footWorld(h) - footWorld(-h)) / (2.0 * h);
      const Eigen::Vector3d qd_ik = legDifferentialIkWorld(g, q0, R0, v_WB_W, w_WB_B, v_W_foot, 0.0);
      worst = std::max(worst, (qd_ik - qd).norm() / (1.0 + qd.norm()));
      // The intermediate relative velocity equals J q̇.
      const Eigen::Vector3d v_rel =
          footVelocityRelativeToBase(R0, v_WB_W, w_WB_B, legForwardKinematics(g, q0), v_W_foot);
      EXPECT_LT((v_rel - legJacobian(g, q0) * qd).norm(), 1e-7);
    }
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_GT(tested, 500);
  RecordProperty("worst_relative_rate_error", scientific(worst));
}

TEST(LegKinematics, RealTimeCallsDoNotAllocate) {
  const LegGeometry g = anymalLeg(Leg::LF);
  const Eigen::Vector3d q(0.1, 0.6, -1.0);
  const Eigen::Vector3d q_current(0.05, 0.5, -0.9);
  const Eigen::Vector3d reachable = legForwardKinematics(g, q);
  const Eigen::Vector3d far = g.p_B_HAA + Eigen::Vector3d(0.9, 0.3, -0.6);
  const Eigen::Vector3d near_axis = g.p_B_HAA + Eigen::Vector3d(0.05, 0.01, 0.02);
  const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d v(0.2, -0.1, 0.3);
  double sink = 0.0;
  auto run = [&]() {
    sink += legForwardKinematics(g, q).sum();
    sink += legJacobian(g, q).sum();
    sink += solveLegIk(g, reachable, q_current).q.sum();
    sink += solveLegIk(g, far, q_current).q.sum();
    sink += solveLegIk(g, near_axis, q_current).q.sum();
    sink += legDifferentialIk(g, q, v, 0.02).sum();
    sink += legDifferentialIkWorld(g, q, R_WB, v, v, v, 0.02).sum();
    sink += footVelocityRelativeToBase(R_WB, v, v, reachable, v).sum();
  };
  run();  // warm-up
  {
    test::AllocationCounter counter;
    run();
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace perceptive
