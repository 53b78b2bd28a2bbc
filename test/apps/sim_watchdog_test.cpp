// Tests of the simulation core of sim_anymal (apps/sim_anymal/sim_core.hpp), in process, without LCM:
// the actuator law of joint_command_t, the command watchdog driven by a fake command source and a fake
// wall clock, the torque clamp, published state (seq, utime, drift), IMU, pushes, and no allocation; the
// more honest robot and the fault options of issue #15 (command latency, torque lag, torque-speed line,
// friction, payload, dropped clouds).
//
// The core runs with one physics substep per control period here, so the torque applied during a
// step() is a function of the q, q̇ read just before it: the test computes the expected torques from
// those independently of the core.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "sim_core.hpp"
#include "sim_runner.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
using Vec12 = Eigen::Matrix<double, 12, 1>;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;
constexpr double kT = 0.0025;

SimCore makeCore(SimCoreConfig cfg) {
  SceneConfig flat;
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, 0.5406096502978484);
  return SimCore(loadScene(flat, kRepo), start, cfg);
}

SimCoreConfig oneSubstep() {
  SimCoreConfig c;
  c.timestep_s = kT;  // one substep per control period
  c.control_rate_hz = 1.0 / kT;
  return c;
}

// A PD command towards the standing pose with a small feed-forward.
perceptive_lcm::joint_command_t standCommand(const SimCore& core, std::int64_t seq) {
  perceptive_lcm::joint_command_t c{};
  c.state_seq = seq;
  c.mode = perceptive_lcm::joint_command_t::MODE_TORQUE;
  for (int j = 0; j < 12; ++j) {
    c.q_des[j] = core.index().standing_q[static_cast<std::size_t>(j)];
    c.qd_des[j] = 0.01 * j;
    c.tau_ff[j] = 0.5 - 0.1 * j;
    c.kp[j] = 400.0;
    c.kd[j] = 10.0;
  }
  return c;
}

Vec12 lawTorque(const perceptive_lcm::joint_command_t& c, const Vec12& q, const Vec12& qd) {
  Vec12 tau;
  for (int j = 0; j < 12; ++j) {
    tau[j] = std::clamp(c.tau_ff[j] + c.kp[j] * (c.q_des[j] - q[j]) + c.kd[j] * (c.qd_des[j] - qd[j]), -80.0, 80.0);
  }
  return tau;
}

TEST(SimWatchdog, FreshCommandsTorqueModeStaleCommandsDamping) {
  SimCore core = makeCore(oneSubstep());
  ASSERT_EQ(core.substeps(), 1);
  double now = 100.0;  // fake wall clock [s]

  // No command yet: damping with kd_damp, not counted as a trip.
  {
    const Vec12 qd = core.jointVelocities();
    core.step(now);
    EXPECT_EQ(core.lastDriveMode(), DriveMode::kNoCommandDamping);
    EXPECT_LT((core.appliedTorque() - (-5.0 * qd)).norm(), 1e-12);
    EXPECT_EQ(core.watchdogTrips(), 0);
  }
  // Fresh commands every tick (received 1 ms before the step): torque mode, τ = the command's law.
  for (int i = 0; i < 40; ++i) {
    now += kT;
    const auto cmd = standCommand(core, core.tick());
    core.setCommand(cmd, now - 0.001);
    const Vec12 q = core.jointPositions(), qd = core.jointVelocities();
    core.step(now);
    ASSERT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque) << i;
    EXPECT_LT((core.appliedTorque() - lawTorque(cmd, q, qd)).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
  // Commands stop. The last one was received at t_r; up to t_r + 50 ms (and while it answers a state at
  // most 20 ticks old) it is still applied, after that the joints are damped: τ = −5 q̇.
  const double t_r = now - 0.001;
  const std::int64_t seq_r = core.tick() - 1;
  for (int i = 0; i < 60; ++i) {
    now += 0.001;
    const Vec12 qd = core.jointVelocities();
    core.step(now);
    const bool expect_fresh = now - t_r <= 0.05 && core.tick() - 1 - seq_r <= 20;
    if (expect_fresh) {
      EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque) << i;
    } else {
      ASSERT_EQ(core.lastDriveMode(), DriveMode::kWatchdogDamping) << i;
      EXPECT_LT((core.appliedTorque() - (-5.0 * qd)).cwiseAbs().maxCoeff(), 1e-12) << i;
    }
  }
  EXPECT_EQ(core.watchdogTrips(), 1);
  // Fresh commands again: back to torque mode; a second stop is a second trip.
  now += kT;
  core.setCommand(standCommand(core, core.tick()), now);
  core.step(now);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque);
  now += 0.051;
  core.step(now);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kWatchdogDamping);
  EXPECT_EQ(core.watchdogTrips(), 2);
}

TEST(SimWatchdog, ExactAgeAndStateSeqThresholds) {
  SimCore core = makeCore(oneSubstep());
  // Received at 0, stepped at exactly 0.05 s: still fresh; 0.05 s + 1 µs: stale.
  core.setCommand(standCommand(core, 0), 0.0);
  core.step(0.05);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque);
  core.step(0.050001);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kWatchdogDamping);
  // A command that answers state k - 20 is fresh, k - 21 is stale (wall-clock age 0).
  for (int i = 0; i < 30; ++i) core.step(1.0);
  const std::int64_t k = core.tick();
  core.setCommand(standCommand(core, k - 20), 2.0);
  core.step(2.0);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque);
  core.setCommand(standCommand(core, core.tick() - 21), 2.0);
  core.step(2.0);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kWatchdogDamping);
}

TEST(SimWatchdog, DisabledInLockstepAndDampingModeUsesCommandKd) {
  SimCoreConfig cfg = oneSubstep();
  cfg.watchdog_enabled = false;
  SimCore core = makeCore(cfg);
  core.setCommand(standCommand(core, 0), 0.0);
  for (int i = 0; i < 50; ++i) core.step(1000.0);  // old by wall clock and by seq: still applied
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandTorque);
  EXPECT_EQ(core.watchdogTrips(), 0);

  auto damp = standCommand(core, core.tick());
  damp.mode = perceptive_lcm::joint_command_t::MODE_DAMPING;
  for (int j = 0; j < 12; ++j) damp.kd[j] = 2.0 + j;
  core.setCommand(damp, 0.0);
  const Vec12 qd = core.jointVelocities();
  core.step(0.0);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kCommandDamping);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(core.appliedTorque()[j], -(2.0 + j) * qd[j], 1e-12) << j;
}

TEST(SimWatchdog, TorquesClampAtEightyNewtonMetres) {
  SimCore core = makeCore(oneSubstep());
  auto cmd = standCommand(core, 0);
  for (int j = 0; j < 12; ++j) cmd.tau_ff[j] = (j % 2 == 0 ? 1.0 : -1.0) * (100.0 + j);
  core.setCommand(cmd, 0.0);
  core.step(0.0);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(std::abs(core.appliedTorque()[j]), 80.0) << j;
  perceptive_lcm::robot_state_t s{};
  core.fillRobotState(s);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(s.tau[j], core.appliedTorque()[j]);
}

TEST(SimWatchdog, StateImuDriftPushAndNoAllocation) {
  SimCoreConfig cfg;  // default 0.5 ms x 5
  cfg.drift_z_mps = 0.01;
  cfg.pushes.push_back(ForcePush{0.5, 0.1, Eigen::Vector3d(0.0, 300.0, 0.0)});
  cfg.watchdog_enabled = false;
  SimCore core = makeCore(cfg);
  EXPECT_EQ(core.substeps(), 5);
  EXPECT_DOUBLE_EQ(core.model().opt.timestep, 0.0005);
  perceptive_lcm::robot_state_t s{};
  perceptive_lcm::imu_t imu{};
  const auto hold = [&](int ticks) {
    for (int i = 0; i < ticks; ++i) {
      core.setCommand(standCommand(core, core.tick()), 0.0);
      core.step(0.0);
    }
  };
  hold(200);  // 0.5 s, standing still
  core.fillRobotState(s);
  core.fillImu(imu);
  EXPECT_EQ(s.seq, 200);
  EXPECT_EQ(s.utime, 500000);
  EXPECT_DOUBLE_EQ(s.p_WB[2], core.data().qpos[2] + 0.01 * 0.5);
  EXPECT_EQ(s.p_WB[0], core.data().qpos[0]);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(s.contact[leg]) << leg;
  // Standing still: specific force (0, 0, +g) in the level IMU frame, no rotation.
  EXPECT_NEAR(imu.a_I[2], 9.81, 0.05);
  EXPECT_NEAR(std::hypot(imu.a_I[0], imu.a_I[1]), 0.0, 0.05);
  EXPECT_NEAR(std::abs(imu.quat_WI[0]), 1.0, 1e-3);
  EXPECT_LT(Eigen::Vector3d(imu.omega_WI_I[0], imu.omega_WI_I[1], imu.omega_WI_I[2]).norm(), 0.01);
  EXPECT_EQ(core.bodyContactGeom(), -1);
  // Push of 300 N along +y for 0.1 s (30 N s on 52 kg): the base moves sideways (+y).
  const double y0 = core.data().qpos[1];
  hold(40);
  EXPECT_GT(core.data().qvel[1], 0.1);
  EXPECT_GT(core.data().qpos[1], y0 + 0.01);
  hold(10);
  EXPECT_EQ(core.data().xfrc_applied[6 * core.index().base_body + 1], 0.0);  // push over
  // The control tick does not allocate.
  const auto cmd = standCommand(core, core.tick());
  core.setCommand(cmd, 0.0);
  core.step(0.0);
  {
    perceptive::test::AllocationCounter counter;
    core.setCommand(cmd, 0.0);
    core.step(0.0);
    core.fillRobotState(s);
    core.fillImu(imu);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(core.warningCount(), 0) << core.warningText();
}

TEST(SimWatchdog, TimestepMustDivideTheControlPeriod) {
  SimCoreConfig cfg;
  cfg.timestep_s = 0.0007;
  EXPECT_THROW(makeCore(cfg), ConfigError);
  cfg.timestep_s = 0.0;
  EXPECT_THROW(makeCore(cfg), ConfigError);
  cfg.timestep_s = 0.00025;  // 10 substeps
  EXPECT_EQ(makeCore(cfg).substeps(), 10);
}

// A MuJoCo warning (here a NaN velocity: MuJoCo resets the state and raises mjWARN_BADQVEL) is counted
// and named, so the run summary can say so.
TEST(SimWatchdog, MujocoWarningsAreCountedAndNamed) {
  SimCore core = makeCore(oneSubstep());
  EXPECT_EQ(core.warningCount(), 0);
  EXPECT_EQ(core.warningText(), "");
  const auto previous = mju_user_warning;
  mju_user_warning = [](const char*) {};  // keep the test output clean (default: MUJOCO_LOG.TXT)
  core.data().qvel[0] = std::nan("");
  core.step(0.0);
  mju_user_warning = previous;
  EXPECT_EQ(core.warningCount(), 1);
  EXPECT_EQ(core.warningText(), "mjWARN_BADQVEL x1");
}

}  // namespace

namespace {

// --- The more honest robot and the fault options (issue #15) ------------------------------------------

perceptive_lcm::joint_command_t feedForward(std::int64_t seq, double tau) {
  perceptive_lcm::joint_command_t c{};
  c.state_seq = seq;
  c.mode = perceptive_lcm::joint_command_t::MODE_TORQUE;
  for (int j = 0; j < 12; ++j) c.tau_ff[j] = tau;  // kp = kd = 0: the torque is the feed-forward
  return c;
}

// One period of command latency: the torque of step k is the command that answered state k − 1.
TEST(SimHonestRobot, CommandLatencyAppliesThePreviousPeriodsCommand) {
  SimCoreConfig cfg = oneSubstep();
  cfg.watchdog_enabled = false;
  cfg.command_latency_ticks = 1;
  SimCore core = makeCore(cfg);
  core.setCommand(feedForward(0, 10.0), 0.0);
  core.step(0.0);
  EXPECT_EQ(core.lastDriveMode(), DriveMode::kNoCommandDamping);  // nothing one period old yet
  core.setCommand(feedForward(1, -20.0), 0.0);
  core.step(0.0);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(core.appliedTorque()[j], 10.0) << j;
  core.setCommand(feedForward(2, 30.0), 0.0);
  core.step(0.0);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(core.appliedTorque()[j], -20.0) << j;
  cfg.command_latency_ticks = SimCoreConfig::kMaxCommandLatency + 1;
  EXPECT_THROW(makeCore(cfg), ConfigError);
}

// The drive's torque follows the demand with a first-order lag: 1 − e^(−t/T) of a step after t.
TEST(SimHonestRobot, TorqueLagIsFirstOrder) {
  SimCoreConfig cfg = oneSubstep();
  cfg.watchdog_enabled = false;
  cfg.actuator_time_constant_s = kT;  // one period: 63.2 % after the first step
  SimCore core = makeCore(cfg);
  for (int k = 1; k <= 3; ++k) {
    core.setCommand(feedForward(k, 50.0), 0.0);
    core.step(0.0);
    EXPECT_NEAR(core.appliedTorque()[4], 50.0 * (1.0 - std::exp(-k)), 1e-9) << "step " << k;
  }
}

// The torque-speed line: full torque up to the corner speed, falling linearly to 0 at the no-load speed,
// while motoring only; braking keeps the full torque; off: no limit.
TEST(SimHonestRobot, TorqueSpeedLineCapsMotoringTorqueOnly) {
  SimCoreConfig cfg;
  cfg.torque_speed_limit = true;
  ASSERT_EQ(cfg.corner_speed_radps, 7.5);
  ASSERT_EQ(cfg.no_load_speed_radps, 12.0);
  EXPECT_EQ(speedLimitedTorque(80.0, 5.0, cfg), 80.0);
  EXPECT_EQ(speedLimitedTorque(80.0, 7.5, cfg), 80.0);
  EXPECT_NEAR(speedLimitedTorque(80.0, 10.0, cfg), 80.0 * 2.0 / 4.5, 1e-12);
  EXPECT_NEAR(speedLimitedTorque(-80.0, -10.0, cfg), -80.0 * 2.0 / 4.5, 1e-12);
  EXPECT_EQ(speedLimitedTorque(20.0, 10.0, cfg), 20.0);   // below the line
  EXPECT_EQ(speedLimitedTorque(-80.0, 10.0, cfg), -80.0); // braking
  EXPECT_EQ(speedLimitedTorque(80.0, 13.0, cfg), 0.0);    // beyond the no-load speed
  cfg.torque_speed_limit = false;
  EXPECT_EQ(speedLimitedTorque(80.0, 13.0, cfg), 80.0);
}

// --friction sets every geom's sliding friction; --payload adds a body of that mass to the base.
TEST(SimHonestRobot, FrictionOverrideAndPayload) {
  SimCoreConfig cfg;
  cfg.friction = 0.4;
  const SimCore core = makeCore(cfg);
  for (int g = 0; g < core.model().ngeom; ++g) EXPECT_EQ(core.model().geom_friction[3 * g], 0.4) << g;
  const auto totalMass = [](const mjModel& m) {
    double sum = 0.0;
    for (int b = 0; b < m.nbody; ++b) sum += m.body_mass[b];
    return sum;
  };
  SceneConfig flat;
  const SimScene plain = loadScene(flat, kRepo);
  Payload payload;
  payload.mass_kg = 10.0;
  payload.p_B = Eigen::Vector3d(0.15, 0.05, 0.10);
  const SimScene loaded = loadScene(flat, kRepo, payload);
  EXPECT_NEAR(totalMass(*loaded.model) - totalMass(*plain.model), 10.0, 1e-9);
  const int id = mj_name2id(loaded.model.get(), mjOBJ_BODY, "payload");
  ASSERT_GE(id, 0);
  EXPECT_EQ(loaded.model->body_parentid[id], loaded.index.base_body);
  EXPECT_NEAR(loaded.model->body_pos[3 * id], 0.15, 1e-12);
  payload.mass_kg = std::numeric_limits<double>::infinity();
  EXPECT_THROW(loadScene(flat, kRepo, payload), ConfigError);
}

// Dropped clouds: the same captures drop for a seed, at the configured rate; 0 and 1 are exact.
TEST(SimHonestRobot, CloudDropIsDeterministicPerSeedAtItsRate) {
  int dropped = 0, same = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool d = cloudDropped(7, k, 0.3);
    dropped += d ? 1 : 0;
    same += d == cloudDropped(7, k, 0.3) ? 1 : 0;
    EXPECT_FALSE(cloudDropped(7, k, 0.0));
    EXPECT_TRUE(cloudDropped(7, k, 1.0));
  }
  EXPECT_EQ(same, 20000);
  EXPECT_NEAR(dropped / 20000.0, 0.3, 0.015);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) differ += cloudDropped(7, k, 0.5) != cloudDropped(8, k, 0.5) ? 1 : 0;
  EXPECT_GT(differ, 400);  // another seed drops other clouds
}

}  // namespace
