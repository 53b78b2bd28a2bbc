// Integration of the gait pieces on an analytic terrain: a trot whose LF leg steps up a 0.2 m step.
// Every 400 Hz tick: eq. (13) from the terrain, eq. (14) in the schedule, the swing trajectory
// re-planned to the schedule's (growing) touch-down time. Checks Fig. 4's timing, continuity of the
// foot, clearance of the step edge and the landing instant.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "perceptive/gait/contact_schedule.hpp"
#include "perceptive/gait/swing_over_height.hpp"
#include "perceptive/gait/swing_trajectory.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace perceptive {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDt = 0.0025;

GaitPattern trot() {
  GaitPattern g;
  g.name = "trot";
  g.cycle_s = 0.8;
  g.liftoff_phase = {0.0, 0.5, 0.5, 0.0};
  g.swing_fraction = {0.5, 0.5, 0.5, 0.5};
  return g;
}

TEST(SwingOverHeight, EquationThirteen) {
  const StepTerrain step(0.2, 0.0, 0.2);
  // Up the step: obstacle = the top, h_stance = 0.2, h* = 0.
  SwingOverHeight s = swingOverHeight(step, Vector3d(0.0, 0.0, 0.0), Vector3d(0.3, 0.0, 0.2));
  EXPECT_DOUBLE_EQ(s.h_obstacle, 0.2);
  EXPECT_DOUBLE_EQ(s.h_stance, 0.2);
  EXPECT_DOUBLE_EQ(s.h_star, 0.0);
  // Over a box onto a lower landing: both terms positive.
  const BoxTerrain box(0.0, Vector2d(0.1, -0.1), Vector2d(0.2, 0.1), 0.15);
  s = swingOverHeight(box, Vector3d(0.0, 0.0, 0.05), Vector3d(0.3, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(s.h_obstacle, 0.15);
  EXPECT_DOUBLE_EQ(s.h_stance, 0.10);
  EXPECT_DOUBLE_EQ(s.h_star, 0.15);
  // Flat ground: nothing to swing over.
  s = swingOverHeight(FlatTerrain(0.0), Vector3d(0, 0, 0), Vector3d(0.3, 0, 0));
  EXPECT_DOUBLE_EQ(s.h_stance + s.h_star, 0.0);
}

// A terrain with no data at all (a map hole covering the whole swing): h_obstacle is -infinity.
class NoDataTerrain final : public Terrain {
 public:
  bool isValid(const Vector2d&) const override { return false; }
  double height(const Vector2d&) const override { return std::nan(""); }
  double maxHeightAlongSegment(const Vector2d&, const Vector2d&) const override {
    return -std::numeric_limits<double>::infinity();
  }
  Vector3d normal(const Vector2d&) const override { return Vector3d::Constant(std::nan("")); }
};

TEST(SwingOverHeight, MapHoleFallsBackToTheEndpoints) {
  const NoDataTerrain hole;
  const SwingOverHeight s = swingOverHeight(hole, Vector3d(0, 0, 0.05), Vector3d(0.3, 0, 0.12));
  EXPECT_DOUBLE_EQ(s.h_obstacle, 0.12);
  EXPECT_DOUBLE_EQ(s.h_stance, 0.12 - 0.05);
  EXPECT_DOUBLE_EQ(s.h_star, 0.0);
  SwingTrajectory swing;
  ASSERT_EQ(swing.start(0.0, 0.4, Vector3d(0, 0, 0.05), Vector3d(0.3, 0, 0.12), hole),
            SwingStatus::kOk);
  EXPECT_NEAR(swing.apexHeight(), 0.12 + 0.10, 1e-15);  // nominal apex above the higher endpoint
  ASSERT_EQ(swing.replan(0.1, 0.4, Vector3d(0.3, 0, 0.2), hole), SwingStatus::kOk);
  EXPECT_NEAR(swing.apexHeight(), 0.2 + 0.10, 1e-15);
}

TEST(TerrainAdaptation, TrotStepUpDelaysTouchdownAndDependentLiftoffs) {
  const StepTerrain step(0.2, 0.0, 0.2);  // edge 0.2 m ahead of LF's stance foot
  ContactScheduleParams sp;
  sp.obstacle_gain_s_per_m = 0.8;
  sp.start_delay_s = 0.0;
  ContactSchedule schedule(sp);
  SwingTrajectory swing;
  const Vector3d p_stance(0.0, 0.25, 0.0);
  const Vector3d p_star(0.3, 0.25, 0.2);  // foothold on the step
  ASSERT_EQ(schedule.start(trot()), ScheduleStatus::kOk);

  const double delta = 0.8 * (0.2 + 0.0);  // eq. (14): k_o (h_stance + h*)
  bool swinging = false, landed = false;
  Vector3d p_prev = p_stance;
  double max_dp = 0.0, max_dv = 0.0, min_edge_clearance = 1.0;
  double t_land = -1.0;
  Vector3d p_land = Vector3d::Zero();
  for (int k = 0; k < 400 && !landed; ++k) {
    schedule.advance(kDt);
    const double t = schedule.time();
    if (schedule.liftedOff(Leg::LF)) {
      ASSERT_EQ(swing.start(schedule.lastLiftoffTime(Leg::LF), schedule.nextTouchdownTime(Leg::LF),
                            p_stance, p_star, step),
                SwingStatus::kOk);
      swinging = true;
    }
    if (swinging && !schedule.inContact(Leg::LF)) {
      const SwingOverHeight h = swingOverHeight(step, p_stance, p_star);  // eq. (13)
      ASSERT_EQ(schedule.adaptSwing(Leg::LF, h.h_stance, h.h_star), ScheduleStatus::kOk);
      Vector3d p0, v0, a0;
      swing.evaluate(t, p0, v0, a0);
      const SwingStatus st = swing.replan(t, schedule.nextTouchdownTime(Leg::LF), p_star, h.h_obstacle);
      ASSERT_TRUE(st == SwingStatus::kOk || st == SwingStatus::kTargetFrozen);
      Vector3d p, v, a;
      swing.evaluate(t, p, v, a);
      max_dp = std::max(max_dp, (p - p0).norm());
      max_dv = std::max(max_dv, (v - v0).norm());
      // Foot above the terrain at every tick; distance to the edge's top corner when above it.
      EXPECT_GE(p.z(), step.height(p.head<2>()) - 1e-12) << t;
      if (std::abs(p.x() - 0.2) < 0.01) min_edge_clearance = std::min(min_edge_clearance, p.z() - 0.2);
      // Between ticks the foot moves less than 1.5 cm (< 6 m/s).
      EXPECT_LT((p - p_prev).norm(), 0.015);
      p_prev = p;
    }
    if (swinging && schedule.touchedDown(Leg::LF)) {
      t_land = schedule.lastTouchdownTime(Leg::LF);
      p_land = swing.position(t_land);
      landed = true;
    }
  }
  ASSERT_TRUE(landed);
  // Fig. 4: LF lands delta late, exactly where the trajectory arrives; RF and LH wait for it.
  EXPECT_NEAR(t_land, 0.4 + delta, 1e-12);
  EXPECT_NEAR(swing.touchdownTime(), 0.4 + delta, 1e-12);
  EXPECT_LT((p_land - p_star).norm(), 1e-12);
  EXPECT_NEAR(schedule.lastLiftoffTime(Leg::RF), 0.4 + delta, 1e-12);
  EXPECT_NEAR(schedule.lastLiftoffTime(Leg::LH), 0.4 + delta, 1e-12);
  EXPECT_NEAR(schedule.lastTouchdownTime(Leg::RH), 0.4, 1e-12);
  EXPECT_NEAR(swing.apexHeight(), 0.3, 1e-15);  // max(0.2 + 0.05, 0.2 + 0.10)
  EXPECT_LT(max_dp, 1e-14);
  EXPECT_LT(max_dv, 1e-12);
  EXPECT_GT(min_edge_clearance, 0.09);  // measured 94.1 mm within 1 cm of the edge
  RecordProperty("min_edge_clearance_mm", std::to_string(1e3 * min_edge_clearance));
}

}  // namespace
}  // namespace perceptive
