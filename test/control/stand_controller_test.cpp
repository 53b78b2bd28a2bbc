// Tests of perceptive::StandController (src/control/stand_controller.cpp).
//
// Independent references: MuJoCo's qfrc_bias and mj_jacSite on the MJCF (a second reading of the robot,
// compiled by MuJoCo) for the gravity feed-forward; finite differences for the ramp's derivative; and a
// closed-loop MuJoCo simulation of the flat scene at 400 Hz with the protocol's actuator law
// (τ = τ_ff + kp (q_des − q) + kd (q̇_des − q̇), clamped to ±80 N·m) for "stands up and stands still".
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/model/leg_kinematics.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using perceptive::ControlStatus;
using perceptive::JointCommand;
using perceptive::JointVector;
using perceptive::kNumJoints;
using perceptive::kNumLegs;
using perceptive::OperatorCommand;
using perceptive::RobotConfig;
using perceptive::RobotModel;
using perceptive::RobotModelOptions;
using perceptive::RobotState;
using perceptive::StandController;
using perceptive::StandControllerParams;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

struct Fixture {
  RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  RobotModel model = RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, [this] {
    RobotModelOptions o;
    o.armature = perceptive::JointArmature::fromPerType(robot.armature_kgm2);
    return o;
  }());
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// A crouch: every foot at the base-frame (x, y) of the standing pose but 0.2 m higher (knees on the
// same side as standing), so standing up needs no foot to slide.
RobotState crouchedState(double t) {
  const Fixture& f = fixture();
  RobotState s;
  s.t_s = t;
  s.p_WB = Eigen::Vector3d(0.0, 0.0, 0.34);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const auto& geometry = f.model.legGeometry(static_cast<perceptive::Leg>(leg));
    const Eigen::Vector3d q_stand = f.robot.q_j_stand.segment<3>(3 * leg);
    const Eigen::Vector3d p = perceptive::legForwardKinematics(geometry, q_stand) + Eigen::Vector3d(0, 0, 0.2);
    const perceptive::LegIkResult ik = perceptive::solveLegIk(geometry, p, q_stand);
    EXPECT_EQ(ik.status, perceptive::LegIkStatus::kOk);
    s.q_j.segment<3>(3 * leg) = ik.q;
  }
  return s;
}

// --- Quintic and ramp -------------------------------------------------------------------------------

TEST(StandControllerTest, QuinticHasUnitRangeAndFlatEnds) {
  EXPECT_EQ(StandController::quintic(0.0), 0.0);
  EXPECT_EQ(StandController::quintic(1.0), 1.0);
  EXPECT_EQ(StandController::quintic(-0.3), 0.0);
  EXPECT_EQ(StandController::quintic(1.7), 1.0);
  EXPECT_DOUBLE_EQ(StandController::quintic(0.5), 0.5);
  EXPECT_NEAR(StandController::quintic(0.25), 10 * std::pow(0.25, 3) - 15 * std::pow(0.25, 4) + 6 * std::pow(0.25, 5),
              1e-15);
  EXPECT_EQ(StandController::quinticDerivative(0.0), 0.0);
  EXPECT_EQ(StandController::quinticDerivative(1.0), 0.0);
  EXPECT_DOUBLE_EQ(StandController::quinticDerivative(0.5), 1.875);
  const double h = 1e-6;
  for (double s = 0.01; s < 1.0; s += 0.049) {
    const double fd = (StandController::quintic(s + h) - StandController::quintic(s - h)) / (2 * h);
    EXPECT_NEAR(StandController::quinticDerivative(s), fd, 1e-8) << "sigma " << s;
  }
}

TEST(StandControllerTest, RampIsC1AndReachesStandingPose) {
  const Fixture& f = fixture();
  StandControllerParams p;
  p.ramp_duration_s = 1.2;
  StandController c(f.model, f.robot, p);
  const double t0 = 3.7;
  RobotState s = crouchedState(t0);
  const JointVector q0 = s.q_j;
  c.reset(s);
  OperatorCommand cmd;
  JointCommand out;

  // q̇_des equals the time derivative of q_des (central differences), q_des is continuous.
  const double dt = 1e-5;
  JointVector qPrev = q0;
  double maxStep = 0.0;
  for (double tau = 0.0; tau <= 1.3; tau += 0.0025) {
    JointCommand a, b;
    s.t_s = t0 + tau - dt;
    ASSERT_EQ(c.update(s, cmd, a), ControlStatus::kOk);
    s.t_s = t0 + tau + dt;
    ASSERT_EQ(c.update(s, cmd, b), ControlStatus::kOk);
    s.t_s = t0 + tau;
    ASSERT_EQ(c.update(s, cmd, out), ControlStatus::kOk);
    const JointVector fd = (b.q_des - a.q_des) / (2 * dt);
    EXPECT_LT((out.qd_des - fd).cwiseAbs().maxCoeff(), 1e-6) << "t " << tau;
    maxStep = std::max(maxStep, (out.q_des - qPrev).cwiseAbs().maxCoeff());
    qPrev = out.q_des;
  }
  // Largest step over 2.5 ms: at most peak speed (1.875 / T · |Δq|) × dt.
  const double dqMax = (f.robot.q_j_stand - q0).cwiseAbs().maxCoeff();
  EXPECT_LE(maxStep, 1.875 / p.ramp_duration_s * dqMax * 0.0025 * 1.0001);

  // Start: the command holds the reset pose with zero velocity; end: exactly the standing pose.
  s.t_s = t0;
  c.update(s, cmd, out);
  EXPECT_EQ(out.q_des, q0);
  EXPECT_EQ(out.qd_des, JointVector::Zero());
  EXPECT_EQ(out.tau_ff, JointVector::Zero());
  EXPECT_EQ(c.rampPhase(), 0.0);
  s.t_s = t0 + p.ramp_duration_s;
  c.update(s, cmd, out);
  EXPECT_LT((out.q_des - f.robot.q_j_stand).cwiseAbs().maxCoeff(), 1e-15);
  s.t_s = t0 + 10.0;
  c.update(s, cmd, out);
  EXPECT_EQ(out.mode, JointCommand::Mode::kTorque);
  EXPECT_LT((out.q_des - f.robot.q_j_stand).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(out.qd_des, JointVector::Zero());
  EXPECT_LT((out.tau_ff - c.standingTorques()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(out.kp, JointVector::Constant(400.0));
  EXPECT_EQ(out.kd, JointVector::Constant(10.0));
  EXPECT_EQ(c.rampPhase(), 1.0);

  // Halfway: s = 1/2, peak speed 1.875/T.
  s.t_s = t0 + 0.5 * p.ramp_duration_s;
  c.update(s, cmd, out);
  EXPECT_LT((out.q_des - 0.5 * (q0 + f.robot.q_j_stand)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((out.qd_des - 1.875 / p.ramp_duration_s * (f.robot.q_j_stand - q0)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((out.tau_ff - 0.5 * c.standingTorques()).cwiseAbs().maxCoeff(), 1e-13);
}

// --- Gravity feed-forward against MuJoCo -------------------------------------------------------------

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

MjModelPtr loadScene() {
  char err[1000] = "";
  MjModelPtr m(mj_loadXML((kRoot + "/models/anymal_c/scene_flat.xml").c_str(), nullptr, err, sizeof err));
  EXPECT_NE(m, nullptr) << err;
  return m;
}

TEST(StandControllerTest, FeedForwardBalancesGravityLikeMuJoCo) {
  const Fixture& f = fixture();
  StandController c(f.model, f.robot);
  const Eigen::Vector4d alpha = c.standingFootForces();
  // Four vertical forces carry the whole weight, each a plausible share (COM near the centre).
  EXPECT_NEAR(alpha.sum(), f.model.totalMass() * 9.81, 1e-9);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(alpha(i), 0.15 * alpha.sum());
    EXPECT_LT(alpha(i), 0.35 * alpha.sum());
  }

  MjModelPtr m = loadScene();
  ASSERT_NE(m, nullptr);
  MjDataPtr d(mj_makeData(m.get()));
  d->qpos[2] = f.robot.nominal_base_height_m;
  d->qpos[3] = 1.0;
  for (std::size_t j = 0; j < kNumJoints; ++j) d->qpos[7 + j] = f.robot.q_j_stand(j);
  mj_forward(m.get(), d.get());  // qvel = 0: qfrc_bias = g(q)
  Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv);
  std::vector<mjtNum> jacp(3 * m->nv);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const std::string site = std::string(perceptive::kLegNames[leg]) + "_FOOT";
    const int id = mj_name2id(m.get(), mjOBJ_SITE, site.c_str());
    ASSERT_GE(id, 0) << site;
    mj_jacSite(m.get(), d.get(), jacp.data(), nullptr, id);
    for (int k = 0; k < m->nv; ++k) r(k) -= jacp[2 * m->nv + k] * alpha(static_cast<Eigen::Index>(leg));
  }
  // Base rows: in equilibrium. Joint rows: MuJoCo's residual is the joint torque that holds the pose.
  EXPECT_LT(r.head<6>().cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.tail<12>() - c.standingTorques()).cwiseAbs().maxCoeff(), 1e-9);
  // Every knee carries load (tens of N·m); the HAA torques of left and right legs oppose each other.
  const JointVector& tau = c.standingTorques();
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) EXPECT_GT(std::abs(tau(3 * leg + 2)), 10.0) << leg;
  EXPECT_LT(tau(0) * tau(3), 0.0);
  EXPECT_LT(tau(6) * tau(9), 0.0);
}

// --- Closed loop in MuJoCo ---------------------------------------------------------------------------

struct StandResult {
  double maxJointError = 0.0;   // |q − q_stand|∞ at the end
  double baseHeight = 0.0;      // at the end
  double tilt = 0.0;            // rotation angle of the base at the end [rad]
  double drift = 0.0;           // xy displacement of the base [m]
  double maxSpeed = 0.0;        // |v|∞ at the end
  int nonFootContacts = 0;
  int mujocoWarnings = 0;       // any simulator warning fails the test
  double maxTorque = 0.0;
  double maxTorqueFfDeviation = 0.0;  // |τ_applied − τ_stand|∞ at the end
};

// Runs the controller at 400 Hz (5 physics substeps of 0.5 ms) for `duration` seconds from the given
// joint angles, with the base placed so that the lowest foot sphere is `clearance` above the floor.
StandResult simulateStand(const StandControllerParams& p, const JointVector& qj0, double clearance,
                          double duration) {
  const Fixture& f = fixture();
  StandController c(f.model, f.robot, p);
  MjModelPtr m = loadScene();
  if (!m) return {};
  m->opt.timestep = 0.0005;
  MjDataPtr d(mj_makeData(m.get()));
  d->qpos[3] = 1.0;
  for (std::size_t j = 0; j < kNumJoints; ++j) d->qpos[7 + j] = qj0(j);
  mj_kinematics(m.get(), d.get());
  std::vector<int> feet;
  for (const auto& n : perceptive::kLegNames) {
    feet.push_back(mj_name2id(m.get(), mjOBJ_GEOM, (std::string(n) + "_foot").c_str()));
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (int g : feet) lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - m->geom_size[3 * g]);
  d->qpos[2] += clearance - lowest;
  mj_forward(m.get(), d.get());
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");

  RobotState s;
  OperatorCommand cmd;
  JointCommand out;
  StandResult res;
  const int ticks = static_cast<int>(std::lround(duration * 400.0));
  for (int k = 0; k < ticks; ++k) {
    s.t_s = d->time;
    s.p_WB = Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]);
    s.q_WB = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
    s.v_WB_W = Eigen::Vector3d(d->qvel[0], d->qvel[1], d->qvel[2]);
    s.w_WB_B = Eigen::Vector3d(d->qvel[3], d->qvel[4], d->qvel[5]);
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      s.q_j(j) = d->qpos[7 + j];
      s.qd_j(j) = d->qvel[6 + j];
    }
    if (k == 0) c.reset(s);
    EXPECT_EQ(c.update(s, cmd, out), ControlStatus::kOk);
    for (int sub = 0; sub < 5; ++sub) {
      for (std::size_t j = 0; j < kNumJoints; ++j) {
        const double tau = out.tau_ff(j) + out.kp(j) * (out.q_des(j) - d->qpos[7 + j]) +
                           out.kd(j) * (out.qd_des(j) - d->qvel[6 + j]);
        d->ctrl[j] = std::clamp(tau, -80.0, 80.0);
        res.maxTorque = std::max(res.maxTorque, std::abs(tau));
      }
      mj_step(m.get(), d.get());
      for (int i = 0; i < d->ncon; ++i) {
        const mjContact& con = d->contact[i];
        const int other = con.geom1 == floor ? con.geom2 : con.geom1;
        if (std::find(feet.begin(), feet.end(), other) == feet.end()) ++res.nonFootContacts;
      }
    }
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    res.maxJointError = std::max(res.maxJointError, std::abs(d->qpos[7 + j] - f.robot.q_j_stand(j)));
    res.maxTorqueFfDeviation = std::max(res.maxTorqueFfDeviation, std::abs(d->ctrl[j] - c.standingTorques()(j)));
  }
  for (int w = 0; w < mjNWARNING; ++w) res.mujocoWarnings += d->warning[w].number;
  res.baseHeight = d->qpos[2];
  res.tilt = Eigen::AngleAxisd(Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6])).angle();
  res.drift = std::hypot(d->qpos[0], d->qpos[1]);
  res.maxSpeed = Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv).cwiseAbs().maxCoeff();
  return res;
}

TEST(StandControllerTest, StandsUpFromCrouchInMuJoCoAndHoldsThePose) {
  const JointVector crouch = crouchedState(0.0).q_j;
  const StandResult r = simulateStand(StandControllerParams{}, crouch, 0.005, 3.0);
  EXPECT_EQ(r.nonFootContacts, 0);
  EXPECT_EQ(r.mujocoWarnings, 0);
  EXPECT_LT(r.maxJointError, 0.01);
  // Stance height of the pose (0.5406 m, feet touching) minus the rubber feet's compression.
  EXPECT_NEAR(r.baseHeight, 0.5406, 0.01);
  EXPECT_LT(r.tilt, 0.01);
  EXPECT_LT(r.drift, 0.02);
  EXPECT_LT(r.maxSpeed, 0.01);
  // At rest the actuators apply close to the feed-forward (PD corrections of a few N·m).
  EXPECT_LT(r.maxTorqueFfDeviation, 5.0);
  RecordProperty("joint_error_rad", std::to_string(r.maxJointError));
  RecordProperty("base_height_m", std::to_string(r.baseHeight));
  RecordProperty("tau_minus_ff_Nm", std::to_string(r.maxTorqueFfDeviation));
  RecordProperty("max_torque_Nm", std::to_string(r.maxTorque));
  RecordProperty("tilt_rad", std::to_string(r.tilt));
  RecordProperty("drift_m", std::to_string(r.drift));
}

TEST(StandControllerTest, FeedForwardShrinksTheSteadyStateJointError) {
  const JointVector stand = fixture().robot.q_j_stand;
  StandControllerParams withFf;
  StandControllerParams without;
  without.gravity_feedforward = false;
  const StandResult a = simulateStand(withFf, stand, 0.02, 2.0);
  const StandResult b = simulateStand(without, stand, 0.02, 2.0);
  EXPECT_EQ(a.nonFootContacts, 0);
  EXPECT_EQ(b.nonFootContacts, 0);
  EXPECT_EQ(a.mujocoWarnings + b.mujocoWarnings, 0);
  // Without feed-forward the knees sag by about τ_stand / kp; with it the pose is held far closer.
  const double sag =
      StandController(fixture().model, fixture().robot).standingTorques().cwiseAbs().maxCoeff() / 400.0;
  EXPECT_GT(b.maxJointError, 0.5 * sag);
  EXPECT_LT(a.maxJointError, 0.25 * b.maxJointError);
  EXPECT_GT(a.baseHeight, b.baseHeight);
  RecordProperty("joint_error_ff_rad", std::to_string(a.maxJointError));
  RecordProperty("joint_error_no_ff_rad", std::to_string(b.maxJointError));
}

// --- Invalid input, reset rules, allocation ----------------------------------------------------------

void expectDamping(const JointCommand& out, double kd) {
  EXPECT_EQ(out.mode, JointCommand::Mode::kDamping);
  EXPECT_EQ(out.kd, JointVector::Constant(kd));
  EXPECT_EQ(out.kp, JointVector::Zero());
  EXPECT_EQ(out.tau_ff, JointVector::Zero());
  EXPECT_EQ(out.q_des, JointVector::Zero());
  EXPECT_EQ(out.qd_des, JointVector::Zero());
}

TEST(StandControllerTest, NonFiniteOrImplausibleStateGivesDamping) {
  const Fixture& f = fixture();
  StandControllerParams p;
  p.kd_damping = 3.5;
  StandController c(f.model, f.robot, p);
  const RobotState good = crouchedState(0.0);
  c.reset(good);
  OperatorCommand cmd;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<RobotState> bad(8, good);
  bad[0].q_j(4) = nan;
  bad[1].qd_j(11) = inf;
  bad[2].t_s = nan;
  bad[3].p_WB.z() = -inf;
  bad[4].q_WB = Eigen::Quaterniond(0, 0, 0, 0);
  bad[5].q_WB.coeffs()(1) = nan;
  bad[6].v_WB_W.x() = nan;
  bad[7].w_WB_B.y() = inf;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    JointCommand out;
    out.mode = JointCommand::Mode::kTorque;
    out.kp.setOnes();
    out.tau_ff.setOnes();
    EXPECT_EQ(c.update(bad[i], cmd, out), ControlStatus::kInvalidState) << "case " << i;
    expectDamping(out, 3.5);
  }
  // A valid state afterwards is served normally, on the ramp started at reset.
  JointCommand out;
  EXPECT_EQ(c.update(good, cmd, out), ControlStatus::kOk);
  EXPECT_EQ(out.q_des, good.q_j);
}

TEST(StandControllerTest, InvalidResetIsRestartedByFirstValidUpdate) {
  const Fixture& f = fixture();
  StandController c(f.model, f.robot);
  RobotState s = crouchedState(2.0);
  RobotState broken = s;
  broken.q_j(0) = std::numeric_limits<double>::quiet_NaN();
  c.reset(broken);
  OperatorCommand cmd;
  JointCommand out;
  EXPECT_EQ(c.update(s, cmd, out), ControlStatus::kOk);
  EXPECT_EQ(out.q_des, s.q_j);  // ramp starts here, not at the stand pose
  EXPECT_EQ(c.rampPhase(), 0.0);
  s.t_s += 0.75;
  c.update(s, cmd, out);
  EXPECT_DOUBLE_EQ(c.rampPhase(), 0.5);
  // No reset at all: the first update resets.
  StandController c2(f.model, f.robot);
  RobotState s2 = crouchedState(5.0);
  EXPECT_EQ(c2.update(s2, cmd, out), ControlStatus::kOk);
  EXPECT_EQ(out.q_des, s2.q_j);
}

TEST(StandControllerTest, UpdateDoesNotAllocate) {
  const Fixture& f = fixture();
  StandController c(f.model, f.robot);
  RobotState s = crouchedState(0.0);
  c.reset(s);
  OperatorCommand cmd;
  JointCommand out;
  c.update(s, cmd, out);
  RobotState bad = s;
  bad.q_j(0) = std::numeric_limits<double>::quiet_NaN();
  perceptive::Controller& base = c;
  {
    perceptive::test::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      s.t_s = 0.0025 * k;
      base.update(s, cmd, out);
    }
    base.update(bad, cmd, out);
    base.reset(s);
    EXPECT_EQ(counter.count(), 0u);
  }
}

TEST(StandControllerTest, RejectsBadParameters) {
  const Fixture& f = fixture();
  StandControllerParams p;
  p.ramp_duration_s = 0.0;
  try {
    StandController c(f.model, f.robot, p);
    FAIL() << "expected ConfigError";
  } catch (const perceptive::ConfigError& e) {
    EXPECT_STREQ(e.what(), "StandControllerParams.ramp_duration_s: expected a finite number > 0, got 0");
  }
  p = {};
  p.kd[2] = -1.0;
  try {
    StandController c(f.model, f.robot, p);
    FAIL() << "expected ConfigError";
  } catch (const perceptive::ConfigError& e) {
    EXPECT_STREQ(e.what(), "StandControllerParams.kd[KFE]: expected a finite number >= 0, got -1");
  }
  p = {};
  p.kd_damping = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StandController(f.model, f.robot, p), perceptive::ConfigError);
  // A pose whose feet cannot carry the weight: straight legs swung back by 1 rad put all feet behind
  // the COM.
  RobotConfig leaning = f.robot;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    leaning.q_j_stand(3 * leg + 1) = 1.0;
    leaning.q_j_stand(3 * leg + 2) = 0.0;
  }
  EXPECT_THROW(StandController(f.model, leaning), perceptive::ConfigError);
}

}  // namespace
