// Real-time mode of the sim runner (apps/sim_anymal/sim_runner.hpp) in one process over memq:// (never
// the network): a joint-PD responder on the same LCM instance answers states for the first 0.5 s of
// simulated time and then goes silent. While it answers, the robot stands in torque mode with no
// watchdog trip; once it stops, the watchdog trips exactly once and the damped robot sinks until the
// monitor ends the run with a fall. The camera runs on its worker thread (frames counted). No timing
// is asserted (the machine is shared); the run takes about 1 s of wall time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include "channels.hpp"
#include "sim_runner.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
namespace ch = perceptive::lcm_channels;

constexpr double kStandingZ = 0.5406096502978484;

struct SilentAfter {
  lcm::LCM* lcm = nullptr;
  std::array<double, 12> q_ref{};
  std::int64_t last_answered_seq = -1;
  std::int64_t answer_until_utime = 500000;
  double z_min_while_answering = 1.0;
  int clouds = 0;
  void onState(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::robot_state_t* s) {
    if (s->utime > answer_until_utime) return;
    z_min_while_answering = std::min(z_min_while_answering, s->p_WB[2]);
    perceptive_lcm::joint_command_t c{};
    c.utime = s->utime;
    c.state_seq = s->seq;
    c.mode = perceptive_lcm::joint_command_t::MODE_TORQUE;
    for (int j = 0; j < 12; ++j) {
      c.q_des[j] = q_ref[static_cast<std::size_t>(j)];
      c.kp[j] = 400.0;
      c.kd[j] = 10.0;
    }
    lcm->publish(ch::JOINT_COMMAND, &c);
    last_answered_seq = s->seq;
  }
  void onCloud(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::point_cloud_t*) { ++clouds; }
};

TEST(SimRealtime, WatchdogTripsOnceWhenCommandsStopAndTheDampedRobotFalls) {
  SceneConfig flat;
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, kStandingZ);
  SimCoreConfig core_cfg;
  core_cfg.watchdog_enabled = true;
  SimCore core(loadScene(flat, PERCEPTIVE_SOURCE_DIR), start, core_cfg);
  RunConfig run;
  run.lockstep = false;
  run.start = start;
  run.monitor.start_xy = start.p_WB.head<2>();
  run.monitor.goal_xy = Eigen::Vector2d(5.0, 0.0);
  run.monitor.duration_s = 3.0;

  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  SilentAfter responder;
  responder.lcm = &lcm;
  responder.q_ref = core.index().standing_q;
  auto* s1 = lcm.subscribe(ch::ROBOT_STATE, &SilentAfter::onState, &responder);
  auto* s2 = lcm.subscribe(ch::POINT_CLOUD, &SilentAfter::onCloud, &responder);
  const RunSummary s = runSimulation(core, lcm, run);
  while (lcm.handleTimeout(0) > 0) {
  }
  lcm.unsubscribe(s1);
  lcm.unsubscribe(s2);

  EXPECT_EQ(responder.last_answered_seq, 200);  // utime 500 000 µs
  EXPECT_GT(responder.z_min_while_answering, kStandingZ - 0.03);
  EXPECT_EQ(s.watchdog_trips, 1);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kWatchdogDamping);
  EXPECT_EQ(s.outcome, Outcome::kFall) << s.failure_reason;
  EXPECT_LT(s.sim_time_s, 3.0);
  EXPECT_GE(s.camera_frames, 1);
  EXPECT_EQ(s.camera_frames + s.camera_frames_skipped, static_cast<int>(std::floor(s.sim_time_s * 6.0 - 1e-9)) + 1);
  // The runner joins the worker before it returns: every cloud it published arrived. A frame requested but
  // not yet started when the run ends is dropped (the worker runs at nice 19), at most the last one.
  EXPECT_EQ(responder.clouds, s.clouds_published);
  EXPECT_LE(s.clouds_published, s.camera_frames);
  EXPECT_GE(s.clouds_published, s.camera_frames - 1);
  std::printf("[ info ] real time: %s (%s) after %.3f s simulated, %.3f s wall, %d frames (%d skipped)\n",
              outcomeName(s.outcome), s.failure_reason.c_str(), s.sim_time_s, s.wall_time_s, s.camera_frames,
              s.camera_frames_skipped);
}

}  // namespace
