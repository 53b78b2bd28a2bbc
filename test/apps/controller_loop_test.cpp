// Tests of the perceptive_controller loop (apps/common): latency statistics, the control tick (decode →
// Controller::update → encode → publish), the lockstep LCM node on an in-process memq:// LCM (never the
// network), the lock-free state hand-off, and the JSON files the stats go through (nlohmann-json).
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "app_config.hpp"
#include "channels.hpp"
#include "control_tick.hpp"
#include "controller_node.hpp"
#include "json_file.hpp"
#include "latency_stats.hpp"
#include "lcm_convert.hpp"
#include "map_handoff.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/foothold/foothold_optimizer.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using perceptive::ControlStatus;
using perceptive::JointCommand;
using perceptive::kNumJoints;
using perceptive::app::ControlTick;
using perceptive::app::Json;
using perceptive::app::LatencyHistogram;
using perceptive::app::LoopStats;
using perceptive::app::TickFault;
using perceptive::app::TimeMode;
namespace msgs = perceptive_lcm;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

// --- LatencyHistogram --------------------------------------------------------------------------------

TEST(LatencyHistogramTest, NearestRankPercentilesAreExactOnAKnownSeries) {
  // 1, 2, …, 1000 µs in shuffled order: nearest rank p50 = 500, p99 = 990, p100 = max = 1000.
  std::vector<double> xs;
  for (int i = 1; i <= 1000; ++i) xs.push_back(i);
  std::shuffle(xs.begin(), xs.end(), std::mt19937(7));
  LatencyHistogram h(1.0, 5000.0);
  for (double x : xs) h.add(x);
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.percentile(50.0), 500.0);
  EXPECT_EQ(h.percentile(99.0), 990.0);
  EXPECT_EQ(h.percentile(99.9), 999.0);
  EXPECT_EQ(h.percentile(100.0), 1000.0);
  EXPECT_EQ(h.percentile(0.0), 1.0);
  EXPECT_EQ(h.max(), 1000.0);
  EXPECT_DOUBLE_EQ(h.mean(), 500.5);
}

TEST(LatencyHistogramTest, TenthMicrosecondGridAndOverflow) {
  LatencyHistogram h(0.1, 100.0);
  // 0.1, 0.2, …, 1.0 (values that are not exact in binary still land in their bin).
  for (int i = 1; i <= 10; ++i) h.add(0.1 * i);
  EXPECT_DOUBLE_EQ(h.percentile(50.0), 0.5);
  EXPECT_DOUBLE_EQ(h.percentile(90.0), 0.9);
  EXPECT_DOUBLE_EQ(h.percentile(91.0), 1.0);
  // Samples beyond the range: counted, the exact max is reported where the rank falls there.
  h.add(250.0);
  h.add(4000.5);
  EXPECT_EQ(h.overflowCount(), 2u);
  EXPECT_EQ(h.count(), 12u);
  EXPECT_EQ(h.percentile(100.0), 4000.5);
  EXPECT_EQ(h.percentile(99.0), 4000.5);
  EXPECT_DOUBLE_EQ(h.percentile(50.0), 0.6);  // rank 6 of 12
  // Negative and NaN samples count as zero.
  LatencyHistogram z(0.1, 10.0);
  z.add(-3.0);
  z.add(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(z.count(), 2u);
  EXPECT_EQ(z.percentile(50.0), 0.0);
  EXPECT_EQ(z.max(), 0.0);
  LatencyHistogram empty;
  EXPECT_EQ(empty.percentile(50.0), 0.0);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(99.0), 0.0);
}

TEST(LoopStatsTest, RealtimeOverrunsCountSlowTicksAndLateStarts) {
  LoopStats s(TimeMode::kRealtime);
  const double period = 2500.0;
  s.recordTick(100.0, 0.0, period);   // fine
  s.recordTick(2600.0, 0.0, period);  // too slow
  s.recordTick(10.0, 2600.0, period); // started more than a period late
  s.recordTick(2500.0, 2500.0, period);  // exactly one period: not an overrun
  s.recordTick(3000.0, 3000.0, period);  // both: one overrun
  EXPECT_EQ(s.ticks(), 5u);
  EXPECT_EQ(s.overruns(), 3u);
  EXPECT_EQ(s.lateStarts(), 2u);
  EXPECT_EQ(s.ticksOverPeriod(), 2u);
  EXPECT_EQ(s.tickHistogram().max(), 3000.0);
  s.recordStatus(ControlStatus::kOk);
  s.recordStatus(ControlStatus::kInvalidState);
  s.recordStatus(ControlStatus::kInvalidState);
  const Json j = Json::parse(s.toJson().dump());
  EXPECT_EQ(j.at("time_mode"), "realtime");
  EXPECT_EQ(j.at("ticks"), 5);
  EXPECT_EQ(j.at("overruns"), 3);
  EXPECT_EQ(j.at("late_starts"), 2);
  EXPECT_EQ(j.at("ticks_over_period"), 2);
  EXPECT_EQ(j.at("control_tick_us").at("max").get<double>(), 3000.0);
  EXPECT_EQ(j.at("control_tick_us").at("p50").get<double>(), 2500.0);
  EXPECT_EQ(j.at("controller_status_counts").at("invalid_state"), 2);
  EXPECT_EQ(j.at("controller_status_counts").at("ok"), 1);
  // No foothold search and no mapper run yet: their figures are null, not 0.
  EXPECT_TRUE(j.at("foothold_search_us").is_null());
  EXPECT_TRUE(j.at("map_update_ms").is_null());
  const Json& stages = j.at("stages_us");
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_EQ(stages.begin().key(), "decode");
  EXPECT_EQ(std::next(stages.begin()).key(), "update");
  EXPECT_EQ(std::next(stages.begin(), 2).key(), "encode_publish");
  EXPECT_NE(s.summaryText().find("overruns 3 (late starts 2)"), std::string::npos) << s.summaryText();
}

// Lockstep has no deadline: no overruns or late starts are reported, only the controller's own
// compute+publish time against the period.
TEST(LoopStatsTest, LockstepReportsTicksOverPeriodInsteadOfOverruns) {
  LoopStats s(TimeMode::kLockstep);
  const double period = 2500.0;
  s.recordTick(100.0, 0.0, period);
  s.recordTick(2600.0, 0.0, period);
  s.recordTick(2500.0, 0.0, period);
  const Json j = Json::parse(s.toJson().dump());
  EXPECT_EQ(j.at("time_mode"), "lockstep");
  EXPECT_EQ(j.at("ticks_over_period"), 1);
  EXPECT_FALSE(j.contains("overruns"));
  EXPECT_FALSE(j.contains("late_starts"));
  EXPECT_EQ(j.at("control_tick_us").at("max").get<double>(), 2600.0);
  EXPECT_TRUE(j.at("foothold_search_us").is_null());
  const std::string text = s.summaryText();
  EXPECT_NE(text.find("ticks over period 1"), std::string::npos) << text;
  EXPECT_EQ(text.find("overruns "), std::string::npos) << text;
}

// A fake clock: each reading advances by 1.5 µs, so every timed stage lasts exactly 1.5 µs.
std::atomic<std::int64_t> g_fake_ns{0};
std::int64_t fakeNow() noexcept { return g_fake_ns.fetch_add(1500); }

// A controller with sub-stages reported through the StageTimer hook.
class TimedEcho final : public perceptive::Controller, public perceptive::app::StageTimedController {
 public:
  void attachStageTimer(perceptive::app::StageTimer& t) override {
    timer_ = &t;
    wbc_ = t.addStage("wbc");
  }
  void reset(const perceptive::RobotState&) noexcept override { ++resets; }
  ControlStatus update(const perceptive::RobotState& s, const perceptive::OperatorCommand& c,
                       JointCommand& out) noexcept override {
    timer_->begin(wbc_);
    out.mode = JointCommand::Mode::kTorque;
    out.q_des = s.q_j;
    out.tau_ff.setConstant(c.vx_mps);
    timer_->end(wbc_);
    return ControlStatus::kOk;
  }
  int resets = 0;

 private:
  perceptive::app::StageTimer* timer_ = nullptr;
  int wbc_ = -1;
};

struct CollectSink final : perceptive::app::CommandSink {
  void publish(const msgs::joint_command_t& m) noexcept override { last = m; ++count; }
  msgs::joint_command_t last{};
  int count = 0;
};

TEST(LoopStatsTest, StageTimerHookRecordsControllerSubStages) {
  LoopStats stats(TimeMode::kLockstep, fakeNow);
  TimedEcho controller;
  ControlTick tick(controller, stats, fakeNow);
  CollectSink sink;
  msgs::robot_state_t st{};
  st.quat_WB[0] = 1.0;
  for (int k = 0; k < 4; ++k) {
    st.seq = k;
    tick.run(st, sink);
  }
  ASSERT_EQ(stats.numStages(), 4);
  EXPECT_EQ(stats.stageName(3), "wbc");
  EXPECT_EQ(stats.stage(3).count(), 4u);
  EXPECT_DOUBLE_EQ(stats.stage(3).max(), 1.5);
  EXPECT_DOUBLE_EQ(stats.stage(LoopStats::kDecode).max(), 1.5);
  // update spans the controller's own begin/end readings: 3 clock steps.
  EXPECT_DOUBLE_EQ(stats.stage(LoopStats::kUpdate).max(), 4.5);
  EXPECT_EQ(controller.resets, 1);
}

// --- Control tick with the StandController -----------------------------------------------------------

struct StandStack {
  perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf);
  perceptive::StandController controller{model, robot};
};

msgs::robot_state_t fakeState(std::int64_t seq, double t) {
  msgs::robot_state_t s{};
  s.seq = seq;
  s.utime = static_cast<std::int64_t>(std::llround(t * 1e6));
  s.p_WB[2] = 0.5;
  s.quat_WB[0] = 1.0;
  for (int j = 0; j < 12; ++j) {
    s.q[j] = 0.1 * std::sin(0.3 * j + t);
    s.qd[j] = 0.01 * j;
  }
  s.contact[0] = s.contact[3] = 1;
  return s;
}

// config/apps.yaml (apps/common/app_config.hpp): the shipped values, and errors that name file and key.
TEST(AppConfigTest, ShippedValuesAndErrorsNameFileAndKey) {
  const perceptive::app::AppConfig c = perceptive::app::loadAppConfig(kRoot + "/config/apps.yaml");
  EXPECT_EQ(c.max_point_cloud_points, 407040);
  EXPECT_EQ(c.lockstep_map_latency_s, 0.03);
  EXPECT_EQ(c.lockstep_controller_map_timeout_s, 2.0);
  EXPECT_EQ(c.realtime_stale_state_hold_ticks, 20);
  std::ifstream in(kRoot + "/config/apps.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = "/tmp/perceptive_app_config_test_" + std::to_string(::getpid()) + ".yaml";
  const auto expectError = [&](const std::string& body, const std::string& what) {
    std::ofstream(path) << body;
    try {
      (void)perceptive::app::loadAppConfig(path);
      ADD_FAILURE() << "no error for " << what;
    } catch (const perceptive::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::size_t at = text.find("stale_state_hold_ticks: 20");
  ASSERT_NE(at, std::string::npos);
  std::string negative = text;
  negative.replace(at, std::string("stale_state_hold_ticks: 20").size(), "stale_state_hold_ticks: -1");
  expectError(negative, "realtime.stale_state_hold_ticks");
  expectError(text.substr(0, text.find("realtime:")), "realtime");
  std::remove(path.c_str());
}

TEST(ControlTickTest, DecodeEncodeRoundTripTheProtocolFields) {
  const msgs::robot_state_t s = fakeState(42, 1.25);
  perceptive::RobotState rs;
  perceptive::app::decodeState(s, rs);
  EXPECT_EQ(rs.t_s, 1.25);
  EXPECT_EQ(rs.q_WB.w(), 1.0);
  EXPECT_EQ(rs.p_WB.z(), 0.5);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(rs.q_j(j), s.q[j]);
    EXPECT_EQ(rs.qd_j(j), s.qd[j]);
  }
  EXPECT_TRUE(rs.contact[0]);
  EXPECT_FALSE(rs.contact[1]);
  JointCommand c;
  c.mode = JointCommand::Mode::kTorque;
  for (int j = 0; j < 12; ++j) {
    c.q_des(j) = j;
    c.qd_des(j) = -j;
    c.tau_ff(j) = 2 * j;
    c.kp(j) = 3 * j;
    c.kd(j) = 4 * j;
  }
  msgs::joint_command_t m{};
  perceptive::app::encodeCommand(c, 42, 1250000, m);
  EXPECT_EQ(m.state_seq, 42);
  EXPECT_EQ(m.utime, 1250000);
  EXPECT_EQ(m.mode, msgs::joint_command_t::MODE_TORQUE);
  EXPECT_EQ(m.tau_ff[5], 10.0);
  EXPECT_EQ(m.kd[11], 44.0);
  c.mode = JointCommand::Mode::kDamping;
  perceptive::app::encodeCommand(c, 43, 0, m);
  EXPECT_EQ(m.mode, msgs::joint_command_t::MODE_DAMPING);
}

TEST(ControlTickTest, NonFiniteStateIsAnsweredWithDamping) {
  StandStack stack;
  LoopStats stats(TimeMode::kLockstep);
  ControlTick tick(stack.controller, stats);
  CollectSink sink;
  tick.run(fakeState(0, 0.0), sink);
  EXPECT_EQ(sink.last.mode, msgs::joint_command_t::MODE_TORQUE);
  msgs::robot_state_t bad = fakeState(1, 0.0025);
  bad.q[7] = std::numeric_limits<double>::quiet_NaN();
  tick.run(bad, sink);
  EXPECT_EQ(tick.lastStatus(), ControlStatus::kInvalidState);
  EXPECT_EQ(sink.last.state_seq, 1);
  EXPECT_EQ(sink.last.mode, msgs::joint_command_t::MODE_DAMPING);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(sink.last.kd[j], 5.0);
    EXPECT_EQ(sink.last.kp[j], 0.0);
    EXPECT_EQ(sink.last.tau_ff[j], 0.0);
  }
  EXPECT_EQ(stats.statusCount(ControlStatus::kInvalidState), 1u);
  EXPECT_EQ(stats.statusCount(ControlStatus::kOk), 1u);
}

// Issue #15, stale state and bad output. A repeated state (same seq: no fresh state arrived in real time)
// re-sends the last command unchanged for hold_ticks ticks without running the controller, then damps
// until a fresh state arrives; a command with NaN/Inf is never sent (damping instead). Each fault is
// counted, its first tick kept, and reported once (takeUnreportedFaults); none of this allocates.
class NanController final : public perceptive::Controller {
 public:
  int updates = 0;
  bool poison = false;
  void reset(const perceptive::RobotState&) noexcept override {}
  ControlStatus update(const perceptive::RobotState&, const perceptive::OperatorCommand&, JointCommand& out) noexcept override {
    ++updates;
    out.mode = JointCommand::Mode::kTorque;
    out.q_des.setConstant(0.1 * updates);
    out.qd_des.setZero();
    out.tau_ff.setConstant(1.0);
    out.kp.setConstant(40.0);
    out.kd.setConstant(2.0);
    if (poison) out.tau_ff(7) = std::numeric_limits<double>::quiet_NaN();
    return ControlStatus::kOk;
  }
};

TEST(ControlTickTest, RepeatedStateHoldsThenDampsAndNonFiniteCommandsAreNeverSent) {
  NanController controller;
  LoopStats stats(TimeMode::kRealtime);
  ControlTick tick(controller, stats);
  tick.setStalePolicy({3, 7.0});
  CollectSink sink;
  std::size_t allocations = 0;
  {
    perceptive::test::AllocationCounter counter;
    tick.run(fakeState(5, 0.0), sink);
    EXPECT_EQ(controller.updates, 1);
    const msgs::joint_command_t first = sink.last;
    EXPECT_EQ(first.mode, msgs::joint_command_t::MODE_TORQUE);
    // Three repeats: the same command (seq and all), the controller not run.
    for (int k = 0; k < 3; ++k) {
      tick.run(fakeState(5, 0.0), sink);
      EXPECT_EQ(controller.updates, 1);
      EXPECT_EQ(sink.last.mode, first.mode);
      EXPECT_EQ(sink.last.state_seq, 5);
      EXPECT_EQ(sink.last.q_des[0], first.q_des[0]);
      EXPECT_EQ(sink.last.kp[3], 40.0);
    }
    EXPECT_EQ(stats.faultCount(TickFault::kStaleStateDamped), 0u);
    // The fourth and later: damping.
    for (int k = 0; k < 5; ++k) {
      tick.run(fakeState(5, 0.0), sink);
      EXPECT_EQ(sink.last.mode, msgs::joint_command_t::MODE_DAMPING);
      for (int j = 0; j < 12; ++j) {
        EXPECT_EQ(sink.last.kd[j], 7.0);
        EXPECT_EQ(sink.last.kp[j], 0.0);
        EXPECT_EQ(sink.last.tau_ff[j], 0.0);
      }
    }
    EXPECT_EQ(stats.faultCount(TickFault::kStaleStateDamped), 5u);
    EXPECT_EQ(stats.faultFirstTick(TickFault::kStaleStateDamped), 5u);  // ticks 1 (fresh) + 3 held, then 5
    EXPECT_EQ(stats.staleStateTicks(), 8u);
    // A fresh state: the controller runs again.
    tick.run(fakeState(6, 0.0025), sink);
    EXPECT_EQ(controller.updates, 2);
    EXPECT_EQ(sink.last.mode, msgs::joint_command_t::MODE_TORQUE);
    // A non-finite command: damping sent, counted.
    controller.poison = true;
    tick.run(fakeState(7, 0.005), sink);
    tick.run(fakeState(8, 0.0075), sink);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(sink.last.mode, msgs::joint_command_t::MODE_DAMPING);
  for (int j = 0; j < 12; ++j) EXPECT_TRUE(std::isfinite(sink.last.tau_ff[j]) && std::isfinite(sink.last.q_des[j]));
  EXPECT_EQ(stats.faultCount(TickFault::kNonFiniteCommand), 2u);
  EXPECT_EQ(stats.faultFirstTick(TickFault::kNonFiniteCommand), 11u);
  // Reported once each: both bits the first time, nothing the second.
  const std::uint32_t bits = stats.takeUnreportedFaults();
  EXPECT_EQ(bits, (1u << static_cast<unsigned>(TickFault::kStaleStateDamped)) |
                      (1u << static_cast<unsigned>(TickFault::kNonFiniteCommand)));
  EXPECT_EQ(stats.takeUnreportedFaults(), 0u);
  const auto j = stats.toJson();
  EXPECT_EQ(j.at("faults").at("nonfinite_command").at("count").get<int>(), 2);
  EXPECT_EQ(j.at("faults").at("stale_state_damped").at("first_tick").get<int>(), 5);
  EXPECT_TRUE(j.at("faults").at("invalid_state").at("first_tick").is_null());
}

TEST(ControlTickTest, TickDoesNotAllocateAfterWarmUp) {
  StandStack stack;
  LoopStats stats(TimeMode::kLockstep);
  ControlTick tick(stack.controller, stats);
  CollectSink sink;
  msgs::robot_state_t s = fakeState(0, 0.0);
  tick.run(s, sink);  // warm-up (first tick resets the controller)
  msgs::robot_state_t bad = fakeState(0, 0.0);
  bad.qd[0] = std::numeric_limits<double>::infinity();
  {
    perceptive::test::AllocationCounter counter;
    for (int k = 1; k <= 2000; ++k) {
      s = fakeState(k, 0.0025 * k);
      const double us = tick.run(s, sink);
      stats.recordTick(us, 0.0, 2500.0);
    }
    bad.seq = 2001;
    tick.run(bad, sink);
    // Restart (lower seq) resets the controller inside the tick: still no allocation.
    tick.run(fakeState(0, 0.0), sink);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(tick.resets(), 2u);
  EXPECT_EQ(sink.count, 2003);
  EXPECT_EQ(stats.ticks(), 2000u);
}

// The lockstep node, LCM in-process: every state published is answered by exactly one command that
// echoes its seq and utime, in order.
TEST(ControllerNodeTest, LockstepAnswersEveryStateWithItsSeq) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  StandStack stack;
  perceptive::OperatorCommand cmd;
  perceptive::app::ControllerNode node(lcm, stack.controller, cmd, 0.0025, TimeMode::kLockstep);
  node.startLockstep();

  struct Recorder {
    std::vector<msgs::joint_command_t> got;
    void on(const lcm::ReceiveBuffer*, const std::string&, const msgs::joint_command_t* m) { got.push_back(*m); }
  } rec;
  lcm.subscribe(perceptive::lcm_channels::JOINT_COMMAND, &Recorder::on, &rec);

  // Seqs with a gap (dropped states are fine: each command answers the state it used).
  const std::vector<std::int64_t> seqs = {0, 1, 2, 3, 7, 8, 9, 10, 11, 12};
  for (const std::int64_t seq : seqs) {
    const msgs::robot_state_t s = fakeState(seq, 0.0025 * static_cast<double>(seq));
    ASSERT_EQ(lcm.publish(perceptive::lcm_channels::ROBOT_STATE, &s), 0);
    ASSERT_EQ(lcm.handleTimeout(1000), 1);  // the state → tick → command published
    ASSERT_EQ(lcm.handleTimeout(1000), 1);  // the command → recorder
  }
  // Garbage on the state channel is counted, not answered.
  const char junk[5] = {1, 2, 3, 4, 5};
  lcm.publish(perceptive::lcm_channels::ROBOT_STATE, junk, sizeof junk);
  EXPECT_EQ(lcm.handleTimeout(1000), 1);
  EXPECT_EQ(lcm.handleTimeout(20), 0);
  node.stop();

  ASSERT_EQ(rec.got.size(), seqs.size());
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    EXPECT_EQ(rec.got[i].state_seq, seqs[i]);
    EXPECT_EQ(rec.got[i].utime, std::llround(0.0025 * static_cast<double>(seqs[i]) * 1e6));
    EXPECT_EQ(rec.got[i].mode, msgs::joint_command_t::MODE_TORQUE);
  }
  // The first command holds the first state's joint angles (start of the stand ramp).
  const msgs::robot_state_t s0 = fakeState(0, 0.0);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(rec.got[0].q_des[j], s0.q[j]);
  EXPECT_EQ(node.decodeErrors(), 1u);
  EXPECT_EQ(node.statesReceived(), seqs.size());
  EXPECT_EQ(node.stats().ticks(), seqs.size());
  EXPECT_EQ(node.stats().statusCount(ControlStatus::kOk), seqs.size());
  EXPECT_EQ(node.tick().resets(), 1u);
  EXPECT_GT(node.stats().tickHistogram().max(), 0.0);
  EXPECT_EQ(node.stats().toJson().at("time_mode"), "lockstep");
}

// Real-time node: ticks on its own thread at 400 Hz from the latest state; commands answer the
// latest seq it had. No timing assertions (those are for benchmarks), only the hand-off semantics.
TEST(ControllerNodeTest, RealtimeTicksOnTheLatestState) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  StandStack stack;
  perceptive::app::ControllerNode node(lcm, stack.controller, perceptive::OperatorCommand{}, 0.0025,
                                      TimeMode::kRealtime);
  perceptive::app::RealtimeOptions ro;
  ro.fifo_priority = 0;
  const std::string sched = node.startRealtime(ro);
  EXPECT_NE(sched.find("default scheduler"), std::string::npos) << sched;
  std::vector<std::int64_t> answered;
  struct Recorder {
    std::vector<std::int64_t>* out;
    void on(const lcm::ReceiveBuffer*, const std::string&, const msgs::joint_command_t* m) {
      out->push_back(m->state_seq);
    }
  } rec{&answered};
  lcm.subscribe(perceptive::lcm_channels::JOINT_COMMAND, &Recorder::on, &rec);
  for (std::int64_t seq = 0; seq < 20; ++seq) {
    const msgs::robot_state_t s = fakeState(seq, 0.0025 * static_cast<double>(seq));
    lcm.publish(perceptive::lcm_channels::ROBOT_STATE, &s);
    lcm.handleTimeout(100);  // delivers the state to the node's LCM-side handler
  }
  // Drain commands for a while; the last ones must answer seq 19 (the latest state).
  for (int k = 0; k < 200 && (answered.empty() || answered.back() != 19); ++k) lcm.handleTimeout(20);
  node.stop();
  while (lcm.handleTimeout(0) > 0) {
  }
  ASSERT_FALSE(answered.empty());
  EXPECT_EQ(answered.back(), 19);
  EXPECT_TRUE(std::is_sorted(answered.begin(), answered.end()));
  EXPECT_EQ(node.statesReceived(), 20u);
  EXPECT_GT(node.stats().ticks(), 0u);
  EXPECT_EQ(node.stats().toJson().at("time_mode"), "realtime");
  EXPECT_TRUE(node.stats().toJson().contains("overruns"));
}


// --- JSON files (nlohmann-json) -------------------------------------------------------------------------

TEST(JsonFileTest, WritesAndReadsBackInOrderWithNonFiniteAsNull) {
  Json j = Json::object();
  j["success"] = true;
  j["failure_reason"] = "";
  j["distance_m"] = 0.1;
  j["ticks"] = std::uint64_t{1200};
  j["start"] = Json::array({0.0, -1.5, 0.56, 3.141592653589793});
  j["nested"]["text"] = "quote \" backslash \\ tab \t newline \n é";
  j["nested"]["nothing"] = nullptr;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = -std::numeric_limits<double>::infinity();
  const std::string path = "/tmp/controller_loop_test_" + std::to_string(getpid()) + ".json";
  perceptive::app::writeJsonFile(path, j);
  const Json r = perceptive::app::readJsonFile(path);
  std::remove(path.c_str());
  EXPECT_TRUE(r.at("success").get<bool>());
  EXPECT_EQ(r.at("failure_reason"), "");
  EXPECT_EQ(r.at("distance_m").get<double>(), 0.1);  // shortest round-trip form
  EXPECT_EQ(r.at("ticks"), 1200);
  ASSERT_EQ(r.at("start").size(), 4u);
  EXPECT_EQ(r.at("start")[3].get<double>(), 3.141592653589793);
  EXPECT_EQ(r.at("nested").at("text"), "quote \" backslash \\ tab \t newline \n é");
  EXPECT_TRUE(r.at("nested").at("nothing").is_null());
  // Non-finite numbers are written as null.
  EXPECT_TRUE(r.at("nan").is_null());
  EXPECT_TRUE(r.at("inf").is_null());
  EXPECT_NE(j.dump(-1).find(R"("nan":null,"inf":null)"), std::string::npos) << j.dump(-1);
  EXPECT_EQ(r.begin().key(), "success");  // insertion order kept
  EXPECT_EQ(r.dump(), j.dump());
}

TEST(JsonFileTest, ErrorsNameTheFile) {
  const auto error = [](const std::string& path) {
    try {
      perceptive::app::readJsonFile(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("/nonexistent/stats.json"), "/nonexistent/stats.json: cannot open the file");
  const std::string path = "/tmp/controller_loop_test_bad_" + std::to_string(getpid()) + ".json";
  std::ofstream(path) << "{\"a\": 1,}";
  const std::string e = error(path);
  std::remove(path.c_str());
  EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("parse error"), std::string::npos) << e;
  EXPECT_THROW(perceptive::app::writeJsonFile("/nonexistent/dir/x.json", Json::object()), std::runtime_error);
}

}  // namespace

// --- The whole perceptive 400 Hz path (issue #15) ------------------------------------------------------

namespace {

// The app's perceptive pipeline as perceptive_controller builds it from config/: LocomotionController
// with the MapHandoff as its terrain and the batch foothold search as its provider, driven by ControlTick
// (decode → update → encode → sink). Over 10 000 counted ticks (25 s of trot) the LCM side receives and
// hands over a fresh elevation_map_t every 66 ticks (the mapper's 6 Hz) and the tick runs the schedule, the
// footholds on the live map, the plan hand-off, the WBC with terrain normals and the impedance: not one
// heap allocation. The plans themselves are solved between ticks (LockstepPlanner; the real-time planner
// thread's Ipopt is not on the 400 Hz path).
TEST(ControlTickTest, WholePerceptivePipelineDoesNotAllocateOver10000Ticks) {
  const perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  const perceptive::ControllerConfig ccfg = perceptive::loadControllerConfig(kRoot + "/config/controller.yaml");
  const auto gaits = perceptive::loadGaits(kRoot + "/config/gaits.yaml");
  const perceptive::FootholdConfig fcfg = perceptive::loadFootholdConfig(kRoot + "/config/foothold.yaml");
  const perceptive::MappingConfig mapping = perceptive::loadMappingConfig(kRoot + "/config/mapping.yaml");
  perceptive::RobotModelOptions mopt;
  mopt.armature = perceptive::JointArmature::fromPerType(robot.armature_kgm2);
  const perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, mopt);
  perceptive::LocomotionControllerParams lp = ccfg.locomotion;
  lp.reach_limit_m = 0.0;  // the state below stands still while the gait runs (see locomotion_controller_test)
  perceptive::LocomotionController loco(model, robot, ccfg, gaits, fcfg, lp);
  perceptive::app::MapHandoff handoff(mapping.grid);
  loco.setTerrainSource(&handoff);
  perceptive::FootholdOptimizerParams fp = perceptive::makeFootholdOptimizerParams(fcfg, ccfg.torso);
  for (std::size_t i = 0; i < perceptive::kNumLegs; ++i) fp.legs[i] = model.legGeometry(static_cast<perceptive::Leg>(i));
  perceptive::FootholdSearchProvider provider(fp, mapping.grid.resolution_m, lp.foot_point_height_m);
  loco.setFootholdProvider(&provider);
  perceptive::LockstepPlanner planner(loco, ccfg.zmp.lockstep_latency_ticks);
  LoopStats stats(TimeMode::kLockstep);
  ControlTick tick(loco, stats);
  perceptive::OperatorCommand walk;
  walk.vx_mps = 0.3;
  tick.setOperatorCommand(walk);
  CollectSink sink;

  // Maps of the shipped grid around the robot: flat ground with 2 cm waves, a band of bad cells.
  std::vector<std::vector<std::uint8_t>> maps;
  for (int m = 0; m < 3; ++m) {
    perceptive::GridMap g(mapping.grid, perceptive::app::messageMapLayers(), Eigen::Vector2d(0.0, 0.0));
    const auto src = perceptive::app::MapMessageSource::ofMessageLayers(g);
    for (int ix = 0; ix < g.sizeX(); ++ix)
      for (int iy = 0; iy < g.sizeY(); ++iy) {
        const perceptive::GridIndex i{ix, iy};
        const Eigen::Vector2d p = g.position(i);
        g.at(src.elevation, i) = static_cast<float>(0.01 * std::sin(20.0 * p.x() + m));
        g.at(src.variance, i) = 1e-4f;
        g.at(src.score, i) = std::abs(p.x()) > 0.30 && std::abs(p.x()) < 0.40 ? 0.8f : 0.0f;
        g.at(src.normal_x, i) = g.at(src.normal_y, i) = 0.0f;
        g.at(src.normal_z, i) = 1.0f;
      }
    msgs::elevation_map_t msg{};
    perceptive::app::gridMapToMessage(g, src, 0, msg);
    std::vector<std::uint8_t> b(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_EQ(msg.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
    maps.push_back(std::move(b));
  }
  // The state message of a robot standing on the nominal pose (seq = tick, utime = tick period).
  msgs::robot_state_t state{};
  state.p_WB[2] = robot.nominal_base_height_m;
  state.quat_WB[0] = 1.0;
  for (int j = 0; j < 12; ++j) state.q[j] = robot.q_j_stand(j);
  for (int l = 0; l < 4; ++l) state.contact[l] = true;
  const auto stamp = [](std::vector<std::uint8_t>& b, std::int64_t utime) {
    for (int k = 0; k < 8; ++k) b[8 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(utime >> (56 - 8 * k));
  };
  const auto runTick = [&](int k) {
    if (k % 66 == 0) {
      std::vector<std::uint8_t>& b = maps[static_cast<std::size_t>(k / 66) % maps.size()];
      stamp(b, 2500LL * k);  // the map's capture time: fresh (max_map_age_s)
      handoff.receive(b.data(), b.size());
      handoff.handOver();
    }
    state.seq = k;
    state.utime = 2500LL * k;
    tick.run(state, sink);
  };
  int k = 0;
  for (; k < 600; ++k) {  // stand-up, settle, first steps and plans
    planner.beforeTick();
    runTick(k);
    planner.afterTick();
  }
  std::size_t allocations = 0;
  for (const int end = k + 10000; k < end; ++k) {
    planner.beforeTick();  // Ipopt (allocates): between ticks, as LockstepPlanner does in the app
    {
      perceptive::test::AllocationCounter counter;
      runTick(k);
      allocations += counter.count();
    }
    planner.afterTick();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(stats.statusCount(ControlStatus::kOk), static_cast<std::uint64_t>(k));
  const perceptive::LocomotionCounters& n = loco.counters();
  EXPECT_GT(n.terrain_ticks, 10000u);  // every counted tick had the map
  EXPECT_EQ(n.map_stale_ticks, 0u);
  EXPECT_GT(n.touchdowns, 80u);
  EXPECT_GT(n.foothold_status_counts[static_cast<std::size_t>(perceptive::FootholdStatus::kOk)], 10000u);
  EXPECT_GT(handoff.counters().handed_over, 150u);
  EXPECT_EQ(stats.faultCount(perceptive::app::TickFault::kNonFiniteCommand), 0u);
}

}  // namespace
