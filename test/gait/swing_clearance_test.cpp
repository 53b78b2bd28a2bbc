// Shaped swings (swing_clearance.hpp, SwingShape in swing_trajectory.hpp): the nominal shape is the old
// trajectory exactly; a riser in front of the lift-off point makes the swing lift first, an edge behind the
// foothold makes it land last, and the executed foot path then keeps its lowest point above the terrain
// near it (checked by dense sampling of the real SwingTrajectory, not of the chooser's own model); shaped
// swings stay C2 when re-planned every tick; nothing allocates.
#include "perceptive/gait/swing_clearance.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace perceptive {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kApexFraction = 0.4;
constexpr double kFootBottom = 0.0075;

SwingTrajectoryParams trajectoryParams() {
  SwingTrajectoryParams p;
  p.apex_height_m = 0.10;
  p.clearance_m = 0.05;
  p.apex_fraction = kApexFraction;
  p.touchdown_speed = 0.05;
  p.min_replan_time_s = 0.05;
  return p;
}

SwingClearanceParams clearanceParams() {
  SwingClearanceParams p;
  p.foot_bottom_m = kFootBottom;
  return p;  // the defaults are config/controller.yaml's swing.path_clearance
}

/// Smallest (foot's lowest point − highest terrain within `window` of the foot centre along x, ±lateral in
/// y) over the samples of the trajectory at which the foot moves horizontally and is farther than `window`
/// from both end points' ground (where the terrain next to it is higher than that ground + tolerance).
double executedMargin(const SwingTrajectory& s, const Terrain& terrain, const SwingClearanceParams& c,
                      double ground_lo, double ground_td) {
  const double t0 = s.liftoffTime(), t1 = s.touchdownTime();
  double margin = std::numeric_limits<double>::infinity();
  Vector3d p_prev = s.position(t0);
  for (int k = 1; k < 2000; ++k) {
    const double t = t0 + (t1 - t0) * k / 2000.0;
    const Vector3d p = s.position(t);
    const bool moving = (p.head<2>() - p_prev.head<2>()).norm() > 1e-9;
    p_prev = p;
    if (!moving) continue;
    double h = -std::numeric_limits<double>::infinity();
    for (double dx = -c.window_m; dx <= c.window_m + 1e-12; dx += 0.005) {
      for (double dy : {-c.lateral_m, 0.0, c.lateral_m}) {
        const Vector2d q = p.head<2>() + Vector2d(dx, dy);
        if (terrain.isValid(q)) h = std::max(h, terrain.height(q));
      }
    }
    const double d_lo = (p.head<2>() - s.liftoffPosition().head<2>()).norm();
    const double d_td = (p.head<2>() - s.target().head<2>()).norm();
    if (d_lo < c.window_m && h <= ground_lo + c.endpoint_tolerance_m) continue;
    if (d_td < c.window_m && h <= ground_td + c.endpoint_tolerance_m) continue;
    margin = std::min(margin, p.z() - kFootBottom - h);
  }
  return margin;
}

struct Swing {
  SwingShapeChoice choice;
  SwingTrajectory trajectory{trajectoryParams()};
};

Swing planSwing(const Terrain& terrain, const Vector3d& p_lo, const Vector3d& p_td, double t_swing = 0.45) {
  const SwingClearanceParams c = clearanceParams();
  Swing s;
  const double h_obs = std::max(terrain.maxHeightAlongSegment(p_lo.head<2>(), p_td.head<2>()), std::max(p_lo.z(), p_td.z()));
  SwingEnvelope env;
  sampleSwingEnvelope(terrain, p_lo.head<2>(), p_td.head<2>(), c, env);
  const double z_apex = s.trajectory.apexHeightFor(p_lo.z(), p_td.z(), h_obs);
  s.choice = chooseSwingShape(env, kApexFraction, p_lo.z(), z_apex, p_td.z(), p_lo.z() - kFootBottom,
                              p_td.z() - kFootBottom, c);
  EXPECT_EQ(s.trajectory.start(0.0, t_swing, p_lo, p_td, h_obs, s.choice.shape), SwingStatus::kOk);
  return s;
}

TEST(SwingClearance, FlatGroundKeepsTheNominalShape) {
  const FlatTerrain flat(0.0);
  for (double length : {0.05, 0.15, 0.25, 0.4}) {
    const Swing s = planSwing(flat, Vector3d(0, 0, kFootBottom), Vector3d(length, 0.02, kFootBottom));
    EXPECT_TRUE(s.choice.clear) << length;
    EXPECT_EQ(s.choice.lift_level, 0) << length;
    EXPECT_EQ(s.choice.land_level, 0) << length;
    EXPECT_EQ(s.choice.shape.xy_begin, 0.0);
    EXPECT_EQ(s.choice.shape.xy_end, 1.0);
    EXPECT_EQ(s.choice.shape.apex_begin, kApexFraction);
    EXPECT_EQ(s.choice.shape.apex_end, kApexFraction);
  }
  // A 2 cm block in the middle of the path is cleared by the apex of eq. (13) alone; a 5 cm one 10 cm
  // ahead needs the foot up before it gets there (a shaped swing), and is cleared.
  const BoxTerrain low(0.0, Vector2d(0.10, -0.1), Vector2d(0.15, 0.1), 0.02);
  const Swing s = planSwing(low, Vector3d(0, 0, kFootBottom), Vector3d(0.25, 0, kFootBottom));
  EXPECT_EQ(s.choice.lift_level + s.choice.land_level, 0);
  EXPECT_GT(executedMargin(s.trajectory, low, clearanceParams(), 0.0, 0.0), clearanceParams().path_clearance_m - 1e-3);
  const BoxTerrain block(0.0, Vector2d(0.10, -0.1), Vector2d(0.15, 0.1), 0.05);
  const Swing b = planSwing(block, Vector3d(0, 0, kFootBottom), Vector3d(0.25, 0, kFootBottom));
  EXPECT_TRUE(b.choice.clear);
  EXPECT_GT(b.choice.lift_level + b.choice.land_level, 0);
  EXPECT_GT(executedMargin(b.trajectory, block, clearanceParams(), 0.0, 0.0), clearanceParams().path_clearance_m - 5e-3);
}

TEST(SwingClearance, NominalShapeIsTheConjoinedSplineTrajectoryBitForBit) {
  SwingTrajectory a(trajectoryParams()), b(trajectoryParams());
  const Vector3d p_lo(0.1, -0.2, 0.02), p_td(0.4, -0.15, 0.12);
  ASSERT_EQ(a.start(1.0, 1.5, p_lo, p_td, 0.12), SwingStatus::kOk);
  ASSERT_EQ(b.start(1.0, 1.5, p_lo, p_td, 0.12, SwingShape::nominal(kApexFraction)), SwingStatus::kOk);
  for (int k = 1; k < 200; ++k) {
    const double t = 1.0 + k * 0.0025;
    const Vector3d target = p_td + Vector3d(0.02 * std::sin(30 * t), 0.0, 0.0);
    if (t < 1.44) {
      ASSERT_EQ(a.replan(t, 1.5 + 0.1 * (t - 1.0), target, 0.12), b.replan(t, 1.5 + 0.1 * (t - 1.0), target, 0.12,
                                                                             SwingShape::nominal(kApexFraction)));
    }
    Vector3d pa, va, aa, pb, vb, ab;
    a.evaluate(t, pa, va, aa);
    b.evaluate(t, pb, vb, ab);
    ASSERT_EQ(pa, pb) << t;
    ASSERT_EQ(va, vb) << t;
    ASSERT_EQ(aa, ab) << t;
  }
}

TEST(SwingClearance, ARiserInFrontOfTheLiftOffMakesTheSwingLiftFirstAndClearIt) {
  // 0.17 m step up (the paper's), the lift-off foot 5-10 cm in front of the riser, the foothold on top.
  for (double gap : {0.05, 0.07, 0.10}) {
    const StepTerrain step(gap, 0.0, 0.17);
    const Vector3d p_lo(0, 0, kFootBottom), p_td(gap + 0.2, 0, 0.17 + kFootBottom);
    const Swing s = planSwing(step, p_lo, p_td);
    EXPECT_TRUE(s.choice.clear) << gap;
    EXPECT_GT(s.choice.lift_level, 0) << gap;
    const double m = executedMargin(s.trajectory, step, clearanceParams(), 0.0, 0.17);
    // The chooser's model (rest-to-rest profiles sampled at 40 instants) and the trajectory agree to mm.
    EXPECT_GT(m, clearanceParams().path_clearance_m - 0.005) << gap;
    std::printf("riser %.2f m ahead: lift level %d, land level %d, executed margin %.4f m\n", gap,
                s.choice.lift_level, s.choice.land_level, m);
    // With the riser 5 or 7 cm ahead the nominal shape would slide the foot up its face.
    SwingTrajectory nominal(trajectoryParams());
    ASSERT_EQ(nominal.start(0.0, 0.45, p_lo, p_td, 0.17), SwingStatus::kOk);
    if (gap < 0.08) {
      EXPECT_LT(executedMargin(nominal, step, clearanceParams(), 0.0, 0.17), 0.0) << gap;
    }
  }
}

TEST(SwingClearance, AnEdgeBehindTheFootholdMakesTheSwingLandLast) {
  // 0.17 m step down: lift-off on top, the foothold 5-8 cm past the edge (the front shank leans back over it).
  for (double past : {0.05, 0.08}) {
    const StepTerrain step(0.2, 0.17, 0.0);  // x < 0.2: 0.17 high
    const Vector3d p_lo(0.0, 0, 0.17 + kFootBottom), p_td(0.2 + past, 0, kFootBottom);
    const Swing s = planSwing(step, p_lo, p_td);
    EXPECT_TRUE(s.choice.clear) << past;
    EXPECT_GT(s.choice.land_level, 0) << past;
    EXPECT_EQ(s.choice.lift_level, 0) << past;
    EXPECT_GT(executedMargin(s.trajectory, step, clearanceParams(), 0.17, 0.0),
              clearanceParams().path_clearance_m - 0.005) << past;
  }
}

TEST(SwingClearance, ShapedSwingReplannedEveryTickStaysContinuous) {
  const StepTerrain step(0.06, 0.0, 0.17);
  const SwingClearanceParams c = clearanceParams();
  SwingTrajectoryParams tp = trajectoryParams();
  tp.min_replan_time_s = 0.0501;
  SwingTrajectory s(tp);
  const Vector3d p_lo(0, 0, kFootBottom);
  Vector3d target(0.3, 0, 0.17 + kFootBottom);
  SwingEnvelope env;
  auto shapeFor = [&](const Vector3d& tgt) {
    sampleSwingEnvelope(step, p_lo.head<2>(), tgt.head<2>(), c, env);
    return chooseSwingShape(env, kApexFraction, p_lo.z(), s.apexHeightFor(p_lo.z(), tgt.z(), 0.17), tgt.z(),
                            0.0, 0.17, c);
  };
  ASSERT_EQ(s.start(0.0, 0.45, p_lo, target, 0.17, shapeFor(target).shape), SwingStatus::kOk);
  double max_jump_p = 0, max_jump_v = 0, max_jump_a = 0, max_acc = 0;
  int shaped = 0;
  for (int k = 1; k < 200; ++k) {
    const double t = k * 0.0025;
    target.x() = 0.3 + 0.04 * std::sin(15.0 * t);  // the foothold moves during the swing
    const double t_td = 0.45 + 0.1 * std::min(t, 0.2);  // eq. (14) stretches it
    Vector3d p0, v0, a0, p1, v1, a1;
    s.evaluate(t, p0, v0, a0);
    const SwingShapeChoice ch = shapeFor(target);
    shaped += ch.lift_level > 0 ? 1 : 0;
    const SwingStatus st = s.replan(t, t_td, target, 0.17, ch.shape);
    ASSERT_NE(st, SwingStatus::kInvalidInput);
    s.evaluate(t, p1, v1, a1);
    max_jump_p = std::max(max_jump_p, (p1 - p0).norm());
    max_jump_v = std::max(max_jump_v, (v1 - v0).norm());
    max_jump_a = std::max(max_jump_a, (a1 - a0).norm());
    max_acc = std::max(max_acc, a1.norm());
  }
  EXPECT_GT(shaped, 100);
  EXPECT_LT(max_jump_p, 1e-12);
  EXPECT_LT(max_jump_v, 1e-10);
  EXPECT_LT(max_jump_a, 1e-7);
  EXPECT_LT(max_acc, 200.0);
  std::printf("shaped swing re-planned every tick: max |a| %.1f m/s^2\n", max_acc);
  EXPECT_GT(executedMargin(s, step, c, 0.0, 0.17), -0.01);
}

TEST(SwingClearance, ValidationAndNoAllocation) {
  SwingClearanceParams c = clearanceParams();
  EXPECT_NO_THROW(validateSwingClearanceParams(c, kApexFraction));
  c.window_m = 0.0;
  EXPECT_THROW(validateSwingClearanceParams(c, kApexFraction), ConfigError);
  c = clearanceParams();
  c.apex_begin_min = 0.5;  // after the nominal apex
  EXPECT_THROW(validateSwingClearanceParams(c, kApexFraction), ConfigError);
  c = clearanceParams();
  c.xy_begin_max = 0.9;
  EXPECT_THROW(validateSwingClearanceParams(c, kApexFraction), ConfigError);
  SwingShape bad;
  bad.xy_begin = 0.6;
  bad.xy_end = 0.5;
  SwingTrajectory s(trajectoryParams());
  EXPECT_EQ(s.start(0.0, 0.4, Vector3d::Zero(), Vector3d(0.2, 0, 0), 0.0, bad), SwingStatus::kInvalidInput);

  const StepTerrain step(0.06, 0.0, 0.17);
  SwingEnvelope env;
  c = clearanceParams();
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    sampleSwingEnvelope(step, Vector2d(0, 0), Vector2d(0.3, 0.01 * k), c, env);
    const SwingShapeChoice ch = chooseSwingShape(env, kApexFraction, 0.0, 0.27, 0.17, 0.0, 0.17, c);
    s.start(0.0, 0.45, Vector3d(0, 0, 0), Vector3d(0.3, 0.01 * k, 0.17), 0.17, ch.shape);
    s.replan(0.1, 0.5, Vector3d(0.31, 0.01 * k, 0.17), 0.17, ch.shape);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace perceptive
