// Swing trajectory: quintic boundary conditions, conjoined apex knot (C2), derivatives against finite
// differences, obstacle clearance, and continuity when re-planned every tick under a moving foothold.
#include "perceptive/gait/swing_trajectory.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace perceptive {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDt = 0.0025;

SwingTrajectoryParams params() {
  SwingTrajectoryParams p;
  p.apex_height_m = 0.10;
  p.clearance_m = 0.05;
  p.apex_fraction = 0.5;
  p.touchdown_speed = 0.05;
  p.min_replan_time_s = 0.05;
  return p;
}

TEST(QuinticSegment, MeetsRandomBoundaryConditions) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3d p0(n(rng), n(rng), n(rng)), v0(n(rng), n(rng), n(rng)), a0(n(rng), n(rng), n(rng));
    const Vector3d p1(n(rng), n(rng), n(rng)), v1(n(rng), n(rng), n(rng)), a1(n(rng), n(rng), n(rng));
    const double t0 = n(rng), d = 0.2 + std::abs(n(rng));
    QuinticSegment<3> q;
    q.set(t0, d, p0, v0, a0, p1, v1, a1);
    Vector3d p, v, a;
    q.evaluate(t0, p, v, a);
    EXPECT_LT((p - p0).norm(), 1e-13);
    EXPECT_LT((v - v0).norm(), 1e-12);
    EXPECT_LT((a - a0).norm(), 1e-11);
    q.evaluate(t0 + d, p, v, a);
    EXPECT_LT((p - p1).norm(), 1e-11);
    EXPECT_LT((v - v1).norm(), 1e-10);
    EXPECT_LT((a - a1).norm(), 1e-9);
  }
}

TEST(SwingTrajectory, BoundaryConditionsAndApex) {
  SwingTrajectory s(params());
  const Vector3d p_lo(0.1, -0.2, 0.02), p_td(0.4, -0.15, 0.12);
  ASSERT_EQ(s.start(1.0, 1.5, p_lo, p_td, 0.12), SwingStatus::kOk);
  // z_apex = max(h_obstacle + clearance, max(z_lo, z_td) + apex height) = max(0.17, 0.22).
  EXPECT_NEAR(s.apexHeight(), 0.22, 1e-15);
  EXPECT_NEAR(s.apexTime(), 1.25, 1e-15);
  Vector3d p, v, a;
  s.evaluate(1.0, p, v, a);
  EXPECT_LT((p - p_lo).norm(), 1e-15);
  EXPECT_LT(v.norm(), 1e-15);
  EXPECT_LT(a.norm(), 1e-15);
  s.evaluate(1.5, p, v, a);
  EXPECT_LT((p - p_td).norm(), 1e-14);
  EXPECT_LT((v - Vector3d(0, 0, -0.05)).norm(), 1e-13);  // small downward touch-down velocity
  EXPECT_LT(a.norm(), 1e-12);
  s.evaluate(1.25, p, v, a);
  EXPECT_NEAR(p.z(), 0.22, 1e-15);
  EXPECT_NEAR(v.z(), 0.0, 1e-14);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  // The symmetric rest-to-rest xy quintic is at the midpoint at half time.
  EXPECT_LT((p.head<2>() - 0.5 * (p_lo + p_td).head<2>()).norm(), 1e-15);
  // Clamped outside the swing.
  EXPECT_LT((s.position(0.5) - p_lo).norm(), 1e-15);
  EXPECT_LT((s.position(2.0) - p_td).norm(), 1e-14);
  // The apex is the highest point.
  double z_max = -1.0;
  for (double t = 1.0; t <= 1.5; t += 1e-4) z_max = std::max(z_max, s.position(t).z());
  EXPECT_LE(z_max, 0.22 + 1e-15);
  EXPECT_GT(z_max, 0.22 - 1e-9);
}

TEST(SwingTrajectory, DerivativesMatchFiniteDifferencesAndKnotIsC2) {
  SwingTrajectory s(params());
  ASSERT_EQ(s.start(0.0, 0.45, Vector3d(0, 0, 0), Vector3d(0.25, 0.1, -0.08), 0.0), SwingStatus::kOk);
  const double h = 1e-6;
  for (double t = 0.01; t < 0.44; t += 0.0137) {
    Vector3d p, v, a, pp, vp, ap, pm, vm, am;
    s.evaluate(t, p, v, a);
    s.evaluate(t + h, pp, vp, ap);
    s.evaluate(t - h, pm, vm, am);
    EXPECT_LT((v - (pp - pm) / (2 * h)).norm(), 1e-7 * (1.0 + v.norm())) << t;
    EXPECT_LT((a - (vp - vm) / (2 * h)).norm(), 1e-6 * (1.0 + a.norm())) << t;
  }
  // Left and right limits at the apex knot agree in position, velocity and acceleration.
  const double tk = s.apexTime();
  const double e = 1e-9;
  Vector3d pl, vl, al, pr, vr, ar;
  s.evaluate(tk - e, pl, vl, al);
  s.evaluate(tk + e, pr, vr, ar);
  // |delta p| <= 2 e |v|, |delta v| <= 2 e |a|, |delta a| <= 2 e |jerk| for a continuous curve.
  EXPECT_LT((pl - pr).norm(), 1e-8);
  EXPECT_LT((vl - vr).norm(), 1e-7);
  EXPECT_LT((al - ar).norm(), 1e-5);
  EXPECT_NEAR(vl.z(), 0.0, 1e-7);
}

TEST(SwingTrajectory, ApexClearsABoxOnThePath) {
  // 0.15 m box between lift-off and foothold on flat ground.
  const BoxTerrain box(0.0, Vector2d(0.12, -0.1), Vector2d(0.18, 0.1), 0.15);
  SwingTrajectory s(params());
  const Vector3d p_lo(0, 0, 0), p_td(0.3, 0.0, 0.0);
  ASSERT_EQ(s.start(0.0, 0.5, p_lo, p_td, box), SwingStatus::kOk);
  EXPECT_NEAR(s.apexHeight(), 0.15 + 0.05, 1e-15);  // h_obstacle + clearance > nominal 0.10
  double min_clearance = std::numeric_limits<double>::infinity();
  int over_box = 0;
  for (double t = 0.0; t <= 0.5; t += 1e-4) {
    const Vector3d p = s.position(t);
    EXPECT_GE(p.z(), box.height(p.head<2>()) - 1e-15) << t;  // never below the terrain
    if (box.inFootprint(p.head<2>())) {
      min_clearance = std::min(min_clearance, p.z() - 0.15);
      ++over_box;
    }
  }
  EXPECT_GT(over_box, 100);
  // Over the whole box top the foot stays above 0.9 of the clearance margin (apex is exactly it;
  // measured 47.9 mm at the box's edges).
  EXPECT_GT(min_clearance, 0.9 * 0.05);
  EXPECT_LT(min_clearance, 0.05);
  RecordProperty("min_clearance_mm", std::to_string(1e3 * min_clearance));
  // On flat ground the nominal apex above the higher endpoint applies.
  const FlatTerrain flat(0.02);
  ASSERT_EQ(s.start(0.0, 0.5, Vector3d(0, 0, 0.02), Vector3d(0.3, 0, 0.02), flat), SwingStatus::kOk);
  EXPECT_NEAR(s.apexHeight(), 0.12, 1e-15);
}

// The foothold moves every tick (as the foothold search updates past the apex), with one jump;
// state before and after each replan is identical; the foot lands on the last accepted target.
TEST(SwingTrajectory, ReplanEveryTickUnderMovingTargetIsContinuous) {
  const BoxTerrain box(0.0, Vector2d(0.12, -0.1), Vector2d(0.18, 0.1), 0.12);
  SwingTrajectoryParams prm = params();
  prm.min_replan_time_s = 0.0501;  // keeps the freeze instant off the 400 Hz grid
  SwingTrajectory s(prm);
  const double t_lo = 2.0, t_td = 2.5;
  Vector3d target(0.3, 0.0, 0.0);
  ASSERT_EQ(s.start(t_lo, t_td, Vector3d(0, 0, 0), target, box), SwingStatus::kOk);
  Vector3d last_accepted = target;
  int replans = 0, frozen = 0;
  double max_jump_p = 0.0, max_jump_v = 0.0, max_jump_a = 0.0, max_acc = 0.0;
  Vector3d p_prev = s.position(t_lo);
  double max_step = 0.0;
  for (int k = 1; k < 200; ++k) {
    const double t = t_lo + k * kDt;
    target = Vector3d(0.3 + 0.05 * std::sin(20.0 * (t - t_lo)), 0.03 * (t - t_lo), 0.02 * (t - t_lo));
    if (t > 2.3) target.x() += 0.04;  // a foothold jump after the apex
    Vector3d p0, v0, a0, p1, v1, a1;
    s.evaluate(t, p0, v0, a0);
    const SwingStatus st = s.replan(t, t_td, target, box);
    s.evaluate(t, p1, v1, a1);
    if (st == SwingStatus::kOk) {
      ++replans;
      last_accepted = target;
    } else {
      ASSERT_EQ(st, SwingStatus::kTargetFrozen);
      ++frozen;
    }
    max_jump_p = std::max(max_jump_p, (p1 - p0).norm());
    max_jump_v = std::max(max_jump_v, (v1 - v0).norm());
    max_jump_a = std::max(max_jump_a, (a1 - a0).norm());
    max_acc = std::max(max_acc, a1.norm());
    max_step = std::max(max_step, (p1 - p_prev).norm());
    p_prev = p1;
  }
  EXPECT_EQ(replans, 179);  // ticks k dt <= 0.5 - 0.0501
  EXPECT_EQ(frozen, 20);
  EXPECT_LT(max_jump_p, 1e-14);
  EXPECT_LT(max_jump_v, 1e-12);
  EXPECT_LT(max_jump_a, 1e-9);
  EXPECT_LT(max_step, 0.01);  // < 4 m/s foot speed between ticks
  EXPECT_LT(max_acc, 60.0);  // bounded accelerations despite the jump (measured 52.2 m/s^2)
  RecordProperty("max_acc", std::to_string(max_acc));
  Vector3d p, v, a;
  s.evaluate(t_td, p, v, a);
  EXPECT_LT((p - last_accepted).norm(), 1e-12);
  EXPECT_LT((v - Vector3d(0, 0, -0.05)).norm(), 1e-10);
}

TEST(SwingTrajectory, LongerSwingFromEquationFourteenKeepsContinuity) {
  SwingTrajectory s(params());
  const Vector3d target(0.3, 0.0, 0.2);
  ASSERT_EQ(s.start(0.0, 0.4, Vector3d(0, 0, 0), target, 0.2), SwingStatus::kOk);
  // Before the apex: touch-down grows by 0.2 s; the apex moves to 0.5 * 0.6.
  Vector3d p0, v0, a0, p1, v1, a1;
  s.evaluate(0.1, p0, v0, a0);
  ASSERT_EQ(s.replan(0.1, 0.6, target, 0.2), SwingStatus::kOk);
  s.evaluate(0.1, p1, v1, a1);
  EXPECT_LT((p1 - p0).norm(), 1e-15);
  EXPECT_LT((v1 - v0).norm(), 1e-13);
  EXPECT_LT((a1 - a0).norm(), 1e-11);
  EXPECT_NEAR(s.apexTime(), 0.3, 1e-15);
  EXPECT_NEAR(s.touchdownTime(), 0.6, 1e-15);
  Vector3d p, v, a;
  s.evaluate(0.3, p, v, a);
  EXPECT_NEAR(p.z(), 0.3, 1e-14);  // z_apex = 0.2 + 0.10
  EXPECT_NEAR(v.z(), 0.0, 1e-13);
  // After the apex: grows again; descent re-planned from the current state.
  s.evaluate(0.45, p0, v0, a0);
  ASSERT_EQ(s.replan(0.45, 0.7, target, 0.2), SwingStatus::kOk);
  s.evaluate(0.45, p1, v1, a1);
  EXPECT_LT((p1 - p0).norm(), 1e-15);
  EXPECT_LT((v1 - v0).norm(), 1e-13);
  EXPECT_LT((a1 - a0).norm(), 1e-11);
  s.evaluate(0.7, p, v, a);
  EXPECT_LT((p - target).norm(), 1e-13);
  EXPECT_NEAR(v.z(), -0.05, 1e-12);
}

TEST(SwingTrajectory, StatusesAndValidation) {
  SwingTrajectory s(params());
  EXPECT_EQ(s.start(0.0, 0.0, Vector3d::Zero(), Vector3d::Zero(), 0.0), SwingStatus::kInvalidInput);
  EXPECT_EQ(s.start(0.0, 0.4, Vector3d(NAN, 0, 0), Vector3d::Zero(), 0.0), SwingStatus::kInvalidInput);
  ASSERT_EQ(s.start(0.0, 0.4, Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.0), SwingStatus::kOk);
  EXPECT_EQ(s.replan(0.36, 0.4, Vector3d(0.3, 0, 0), 0.0), SwingStatus::kTargetFrozen);
  EXPECT_NEAR(s.target().x(), 0.2, 1e-15);
  EXPECT_EQ(s.replan(0.2, 0.4, Vector3d(0.3, 0, 0), NAN), SwingStatus::kInvalidInput);
  SwingTrajectoryParams bad = params();
  bad.apex_fraction = 1.0;
  EXPECT_THROW(SwingTrajectory{bad}, ConfigError);
  bad = params();
  bad.min_replan_time_s = 0.0;
  EXPECT_THROW(SwingTrajectory{bad}, ConfigError);
}

TEST(SwingTrajectory, ReplanAndEvaluateDoNotAllocate) {
  const BoxTerrain box(0.0, Vector2d(0.12, -0.1), Vector2d(0.18, 0.1), 0.12);
  SwingTrajectory s(params());
  s.start(0.0, 0.5, Vector3d::Zero(), Vector3d(0.3, 0, 0), box);
  std::size_t allocations = 1;
  double sum = 0.0;
  {
    perceptive::test::AllocationCounter c;
    s.start(0.0, 0.5, Vector3d::Zero(), Vector3d(0.3, 0, 0), box);
    for (int k = 1; k < 200; ++k) {
      const double t = k * kDt;
      s.replan(t, 0.5 + 0.1 * t, Vector3d(0.3 + 0.01 * t, 0, 0), box);
      Vector3d p, v, a;
      s.evaluate(t, p, v, a);
      sum += p.sum() + v.sum() + a.sum();
    }
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace perceptive
