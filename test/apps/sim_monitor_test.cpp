// Tests of the trial monitor of sim_anymal (apps/sim_anymal/trial_monitor.hpp) on scripted base
// trajectories (no physics): goal radius, passing the goal along the heading, fall by base height,
// roll, pitch and body contact, stuck after the 10 s window, timeout, each at its exact threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "perceptive/common/errors.hpp"
#include "trial_monitor.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kT = 0.0025;  // 400 Hz
const Matrix3d kLevel = Matrix3d::Identity();

TrialMonitorConfig config() {
  TrialMonitorConfig c;
  c.start_xy = Eigen::Vector2d(0.0, 0.0);
  c.goal_xy = Eigen::Vector2d(5.0, 0.0);
  c.period_s = kT;
  c.duration_s = 30.0;
  return c;
}

Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(SimMonitor, GoalWithinRadius) {
  TrialMonitor m(config());
  EXPECT_EQ(m.update(0, Vector3d(0, 0, 0.54), kLevel, 0.54, nullptr), Outcome::kRunning);
  // 0.3 m + 1 µm from the goal, off the heading line (so "passing" does not apply): still running.
  EXPECT_EQ(m.update(1, Vector3d(5.0 - 0.3 * std::cos(0.5) - 1e-6, 0.3 * std::sin(0.5), 0.54), kLevel, 0.54, nullptr),
            Outcome::kRunning);
  EXPECT_EQ(m.update(2, Vector3d(5.0 - 0.3 * std::cos(0.5) + 1e-6, 0.3 * std::sin(0.5), 0.54), kLevel, 0.54, nullptr),
            Outcome::kGoal);
  EXPECT_EQ(m.failureReason(), "");
  // Latched.
  EXPECT_EQ(m.update(3, Vector3d(0, 0, 0.1), kLevel, 0.1, nullptr), Outcome::kGoal);
  EXPECT_STREQ(outcomeName(m.outcome()), "goal");
}

TEST(SimMonitor, GoalPassedAlongHeadingOutsideRadius) {
  TrialMonitorConfig c = config();
  c.goal_xy = Eigen::Vector2d(3.0, 4.0);  // heading (0.6, 0.8), distance 5
  TrialMonitor m(c);
  // 1 m to the side of the line, just before / at the goal's along-track distance.
  const Eigen::Vector2d h(0.6, 0.8), n(-0.8, 0.6);
  const Eigen::Vector2d before = (5.0 - 1e-6) * h + 1.0 * n, after = (5.0 + 1e-6) * h + 1.0 * n;
  EXPECT_EQ(m.update(0, Vector3d(before.x(), before.y(), 0.5), kLevel, 0.5, nullptr), Outcome::kRunning);
  EXPECT_EQ(m.update(1, Vector3d(after.x(), after.y(), 0.5), kLevel, 0.5, nullptr), Outcome::kGoal);
}

TEST(SimMonitor, FallByBaseHeightOrientationAndBodyContact) {
  {
    TrialMonitor m(config());
    EXPECT_EQ(m.update(0, Vector3d(1, 0, 0.3), kLevel, 0.25 + 1e-9, nullptr), Outcome::kRunning);
    EXPECT_EQ(m.update(1, Vector3d(1, 0, 0.3), kLevel, 0.25 - 1e-9, nullptr), Outcome::kFall);
    EXPECT_EQ(m.failureReason(), "base_height");
  }
  const double lim = 60.0 * M_PI / 180.0;
  for (const int axis : {0, 1}) {
    TrialMonitor m(config());
    const auto R = [&](double a) { return axis == 0 ? rpy(a, 0.0, 1.0) : rpy(0.0, a, -2.0); };
    EXPECT_EQ(m.update(0, Vector3d(1, 0, 0.5), R(lim - 1e-6), 0.5, nullptr), Outcome::kRunning);
    EXPECT_EQ(m.update(1, Vector3d(1, 0, 0.5), R(-(lim - 1e-6)), 0.5, nullptr), Outcome::kRunning);
    EXPECT_EQ(m.update(2, Vector3d(1, 0, 0.5), R(-(lim + 1e-6)), 0.5, nullptr), Outcome::kFall) << axis;
    EXPECT_EQ(m.failureReason(), "orientation");
  }
  {
    TrialMonitor m(config());
    EXPECT_EQ(m.update(0, Vector3d(1, 0, 0.5), kLevel, 0.5, "LF_shank_adapter"), Outcome::kFall);
    EXPECT_EQ(m.failureReason(), "body_contact:LF_shank_adapter");
    EXPECT_STREQ(outcomeName(m.outcome()), "fall");
  }
  {
    // A fall on the goal tick counts as a fall.
    TrialMonitor m(config());
    EXPECT_EQ(m.update(0, Vector3d(5, 0, 0.2), kLevel, 0.2, nullptr), Outcome::kFall);
  }
}

TEST(SimMonitor, StuckAfterTenSecondsWithLessThanTenCentimetresProgress) {
  const int W = 4000;  // 10 s at 400 Hz
  // Creeping at 0.0099 m/s: 0.099 m per 10 s -> stuck exactly at tick W, not before.
  {
    TrialMonitor m(config());
    for (int k = 0; k < W; ++k) {
      ASSERT_EQ(m.update(k, Vector3d(0.0099 * k * kT, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kRunning) << k;
    }
    EXPECT_EQ(m.update(W, Vector3d(0.0099 * W * kT, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kStuck);
    EXPECT_EQ(m.failureReason(), "stuck");
  }
  // 0.0101 m/s: 0.101 m per window -> never stuck; 20 s later still running.
  {
    TrialMonitor m(config());
    for (int k = 0; k < 3 * W; ++k) {  // 30 s: the duration ends it at 3 W
      ASSERT_EQ(m.update(k, Vector3d(0.0101 * k * kT, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kRunning) << k;
    }
  }
  // Walks 1 m at 0.21 m/s (4.76 s), then stops: stuck once the last window holds < 0.1 m of progress.
  {
    TrialMonitor m(config());
    int k = 0;
    Outcome o = Outcome::kRunning;
    for (; k < 20000 && o == Outcome::kRunning; ++k) {
      const double x = std::min(1.0, 0.21 * k * kT);
      o = m.update(k, Vector3d(x, 0, 0.5), kLevel, 0.5, nullptr);
    }
    EXPECT_EQ(o, Outcome::kStuck);
    // progress over [k-W, k] < 0.1 first when x(k-W) > 0.9, i.e. k - W > 0.9 / (0.21 T) = 1714.3.
    EXPECT_EQ(k - 1, W + 1715);
  }
}

TEST(SimMonitor, StuckWindowZeroTurnsStuckDetectionOff) {
  TrialMonitorConfig c = config();
  c.stuck_window_s = 0.0;
  TrialMonitor m(c);
  // Standing still (turning in place) for the whole 30 s duration: never stuck, ends by timeout.
  const int duration_ticks = static_cast<int>(std::llround(c.duration_s / kT));
  for (int k = 0; k < duration_ticks; ++k) {
    ASSERT_EQ(m.update(k, Vector3d(0, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kRunning) << k;
  }
  EXPECT_EQ(m.update(duration_ticks, Vector3d(0, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kTimeout);
  // A window shorter than one control period is still rejected.
  c.stuck_window_s = 0.5 * kT;
  EXPECT_THROW(TrialMonitor{c}, ConfigError);
}

TEST(SimMonitor, TimeoutAtDuration) {
  TrialMonitorConfig c = config();
  c.duration_s = 2.0;
  TrialMonitor m(c);
  for (int k = 0; k < 800; ++k) {
    ASSERT_EQ(m.update(k, Vector3d(0.5 * k * kT, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kRunning) << k;
  }
  EXPECT_EQ(m.update(800, Vector3d(0.5 * 800 * kT, 0, 0.5), kLevel, 0.5, nullptr), Outcome::kTimeout);
  EXPECT_EQ(m.failureReason(), "timeout");
}

TEST(SimMonitor, ControllerTimeoutAndConfigErrors) {
  TrialMonitor m(config());
  m.setControllerTimeout();
  EXPECT_EQ(m.outcome(), Outcome::kControllerTimeout);
  EXPECT_EQ(m.failureReason(), "controller_timeout");
  EXPECT_STREQ(outcomeName(m.outcome()), "controller_timeout");
  TrialMonitorConfig c = config();
  c.period_s = 0.0;
  EXPECT_THROW(TrialMonitor{c}, ConfigError);
  c = config();
  c.duration_s = -1.0;
  EXPECT_THROW(TrialMonitor{c}, ConfigError);
}

}  // namespace
