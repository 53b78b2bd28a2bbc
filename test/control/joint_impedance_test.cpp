// Tests of perceptive::JointImpedance (src/control/joint_impedance.cpp), paper eq. (15).
//
// References: RobotModel forward kinematics (whole-robot FK with a floating base, independent of the
// per-leg IK) for the position and velocity round trips; eq. (15) evaluated by hand for the sign.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <string>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/joint_impedance.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using perceptive::JointCommand;
using perceptive::JointImpedance;
using perceptive::JointImpedanceInput;
using perceptive::JointImpedanceParams;
using perceptive::JointVector;
using perceptive::kNumLegs;
using perceptive::LegIkStatus;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

struct Fixture {
  perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  perceptive::ControllerConfig controller = perceptive::loadControllerConfig(kRoot + "/config/controller.yaml");
  perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// A moving robot: base pose (p, R), twist (v_W, ω_B) and joint angles/rates near the standing pose.
struct Motion {
  perceptive::Vector19d q;
  perceptive::Vector18d v;
  Eigen::Quaterniond q_WB;
};

Motion sampleMotion() {
  const Fixture& f = fixture();
  Motion m;
  m.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()));
  m.q.head<3>() = Eigen::Vector3d(0.4, -0.3, 0.52);
  m.q.segment<4>(3) << m.q_WB.w(), m.q_WB.x(), m.q_WB.y(), m.q_WB.z();
  JointVector dq;
  dq << 0.05, -0.1, 0.15, -0.04, 0.12, -0.2, 0.03, 0.08, -0.1, -0.06, -0.05, 0.12;
  m.q.tail<12>() = f.robot.q_j_stand + dq;
  m.v << 0.3, -0.1, 0.05, 0.2, -0.3, 0.4, 0.5, -0.4, 0.8, -0.6, 0.3, -0.7, 0.2, -0.5, 0.4, 0.6, 0.1, -0.3;
  return m;
}

JointImpedanceInput inputFrom(const Motion& m) {
  const Fixture& f = fixture();
  perceptive::RobotData d(f.model);
  perceptive::forwardKinematics(f.model, d, m.q, m.v);
  JointImpedanceInput in;
  in.p_WB_des = m.q.head<3>();
  in.q_WB_des = m.q_WB;
  in.v_WB_des = m.v.head<3>();
  in.w_WB_des_W = d.R_WB * m.v.segment<3>(3);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    in.p_WF_des[i] = d.p_WF[i];
    in.v_WF_des[i] = d.v_WF[i];
  }
  in.q_j = fixture().robot.q_j_stand;  // measured joints: near, not at, the reference (branch choice)
  return in;
}

TEST(JointImpedanceTest, ParamsFromConfig) {
  const Fixture& f = fixture();
  const JointImpedanceParams p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  EXPECT_EQ(p.kp, JointVector::Constant(40.0));
  EXPECT_EQ(p.kd, JointVector::Constant(1.0));
  EXPECT_TRUE(p.enabled);
  perceptive::ImpedanceConfig c = f.controller.impedance;
  c.kp = {10.0, 20.0, 30.0};
  c.enabled = false;
  const JointImpedanceParams q = perceptive::makeJointImpedanceParams(c);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(q.kp.segment<3>(3 * leg), Eigen::Vector3d(10.0, 20.0, 30.0));
  }
  EXPECT_FALSE(q.enabled);
}

TEST(JointImpedanceTest, PositionReferenceReproducesTheJointAnglesOfTheFootTargets) {
  const Fixture& f = fixture();
  const Motion m = sampleMotion();
  const JointImpedance imp(f.model, perceptive::makeJointImpedanceParams(f.controller.impedance));
  JointVector q_des, qd_des;
  const auto status = imp.computeReferences(inputFrom(m), q_des, qd_des);
  for (std::size_t i = 0; i < kNumLegs; ++i) EXPECT_EQ(status[i], LegIkStatus::kOk) << i;
  EXPECT_LT((q_des - m.q.tail<12>()).cwiseAbs().maxCoeff(), 1e-9) << (q_des - m.q.tail<12>()).transpose();
}

TEST(JointImpedanceTest, VelocityReferenceInvertsTheFootVelocities) {
  const Fixture& f = fixture();
  const Motion m = sampleMotion();
  JointImpedanceParams p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  p.dls_damping_m = 0.0;  // exact inverse away from singularities
  JointVector q_des, qd_des;
  JointImpedance(f.model, p).computeReferences(inputFrom(m), q_des, qd_des);
  EXPECT_LT((qd_des - m.v.tail<12>()).cwiseAbs().maxCoeff(), 1e-9) << (qd_des - m.v.tail<12>()).transpose();
  // With damping the reference is slightly shortened but still close (σ_min of the leg Jacobians ≫ λ).
  p.dls_damping_m = 0.02;
  JointVector qd_damped;
  JointImpedance(f.model, p).computeReferences(inputFrom(m), q_des, qd_damped);
  const double err = (qd_damped - m.v.tail<12>()).norm() / m.v.tail<12>().norm();
  EXPECT_GT(err, 1e-6);
  EXPECT_LT(err, 0.05);
}

TEST(JointImpedanceTest, OverExtendedTargetGivesBoundedReferences) {
  const Fixture& f = fixture();
  const Motion m = sampleMotion();
  JointImpedanceInput in = inputFrom(m);
  const Eigen::Vector3d down = m.q_WB * Eigen::Vector3d(0, 0, -1);
  in.p_WF_des[0] = in.p_WB_des + m.q_WB * f.model.legGeometry(perceptive::Leg::LF).p_B_HAA + 2.0 * down;  // far out of reach
  in.v_WF_des[0] = 3.0 * down;
  const JointImpedance imp(f.model, perceptive::makeJointImpedanceParams(f.controller.impedance));
  JointVector q_des, qd_des;
  const auto status = imp.computeReferences(in, q_des, qd_des);
  EXPECT_TRUE(perceptive::hasFlag(status[0], LegIkStatus::kUnreachable));
  EXPECT_TRUE(q_des.allFinite());
  // DLS bound: ‖q̇‖ ≤ ‖v_rel‖ / (2λ), v_rel the foot velocity relative to the (moving) base.
  const Eigen::Matrix3d R = m.q_WB.toRotationMatrix();
  const perceptive::LegGeometry& g = f.model.legGeometry(perceptive::Leg::LF);
  const Eigen::Vector3d v_rel = perceptive::footVelocityRelativeToBase(
      R, in.v_WB_des, R.transpose() * in.w_WB_des_W, perceptive::legForwardKinematics(g, q_des.head<3>()), in.v_WF_des[0]);
  EXPECT_LE(qd_des.head<3>().norm(), v_rel.norm() / (2.0 * imp.params().dls_damping_m) + 1e-12);
  for (std::size_t i = 1; i < kNumLegs; ++i) EXPECT_EQ(status[i], LegIkStatus::kOk);
}

TEST(JointImpedanceTest, CommandHasRestoringSignAndSwitchesOff) {
  const Fixture& f = fixture();
  const Motion m = sampleMotion();
  const JointImpedanceInput in = inputFrom(m);
  JointVector tau_wbc;
  tau_wbc << 1, -2, 3, -4, 5, -6, 7, -8, 9, -10, 11, -12;
  JointImpedanceParams p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  JointCommand on, off;
  JointImpedance(f.model, p).writeCommand(in, tau_wbc, on);
  EXPECT_EQ(on.mode, JointCommand::Mode::kTorque);
  EXPECT_EQ(on.tau_ff, tau_wbc);
  EXPECT_EQ(on.kp, JointVector::Constant(40.0));
  EXPECT_EQ(on.kd, JointVector::Constant(1.0));

  // Joints 0.01 rad below and 0.1 rad/s slower than the reference: eq. (15) pushes them up, by
  // exactly kp·0.01 + kd·0.1 = 0.5 N·m per joint.
  const JointVector q = on.q_des.array() - 0.01;
  const JointVector qd = on.qd_des.array() - 0.1;
  const JointVector tau = perceptive::jointImpedanceTorque(on, q, qd);
  EXPECT_LT((tau - tau_wbc - JointVector::Constant(0.5)).cwiseAbs().maxCoeff(), 1e-12);

  p.enabled = false;
  JointImpedance(f.model, p).writeCommand(in, tau_wbc, off);
  EXPECT_EQ(off.kp, JointVector::Zero());
  EXPECT_EQ(off.kd, JointVector::Zero());
  EXPECT_EQ(off.q_des, on.q_des);  // references still computed (for logging / switching back)
  EXPECT_EQ(perceptive::jointImpedanceTorque(off, q, qd), tau_wbc);
}

// The joint damping feed-forward (wbc.joint_damping_feedforward): tau_ff = τ_wbc + b ⊙ q̇_des, with the
// impedance on and off; a negative b is rejected.
TEST(JointImpedanceTest, DampingFeedForwardAddsDampingTimesTheReferenceVelocity) {
  const Fixture& f = fixture();
  const JointImpedanceInput in = inputFrom(sampleMotion());
  JointVector tau_wbc;
  tau_wbc << 1, -2, 3, -4, 5, -6, 7, -8, 9, -10, 11, -12;
  JointImpedanceParams p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  p.damping_ff = JointVector::Constant(1.0);
  p.damping_ff(4) = 0.5;
  for (const bool enabled : {true, false}) {
    p.enabled = enabled;
    JointCommand cmd;
    JointImpedance(f.model, p).writeCommand(in, tau_wbc, cmd);
    ASSERT_GT(cmd.qd_des.cwiseAbs().maxCoeff(), 0.1);  // the sample motion moves the joints
    EXPECT_LT((cmd.tau_ff - tau_wbc - p.damping_ff.cwiseProduct(cmd.qd_des)).cwiseAbs().maxCoeff(), 1e-12);
  }
  // The caller's scale (wbc.joint_damping_feedforward_downhill_only): 0.5 halves it, 0 and NaN drop it, above 1
  // it is clamped to 1.
  {
    p.enabled = true;
    JointCommand cmd;
    const JointImpedance imp(f.model, p);
    imp.writeCommand(in, tau_wbc, cmd, 0.5);
    EXPECT_LT((cmd.tau_ff - tau_wbc - 0.5 * p.damping_ff.cwiseProduct(cmd.qd_des)).cwiseAbs().maxCoeff(), 1e-12);
    for (const double off : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
      imp.writeCommand(in, tau_wbc, cmd, off);
      EXPECT_EQ(cmd.tau_ff, tau_wbc);
    }
    imp.writeCommand(in, tau_wbc, cmd, 3.0);
    EXPECT_LT((cmd.tau_ff - tau_wbc - p.damping_ff.cwiseProduct(cmd.qd_des)).cwiseAbs().maxCoeff(), 1e-12);
  }
  p.damping_ff(7) = -0.1;
  EXPECT_THROW(JointImpedance(f.model, p), perceptive::ConfigError);
}

TEST(JointImpedanceTest, InvalidGainsThrowAndWriteCommandDoesNotAllocate) {
  const Fixture& f = fixture();
  JointImpedanceParams p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  p.kp(4) = 0.0;
  try {
    JointImpedance imp(f.model, p);
    FAIL() << "expected ConfigError";
  } catch (const perceptive::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("JointImpedanceParams.kp[4]: expected a finite number > 0, got 0"),
              std::string::npos)
        << e.what();
  }
  p = perceptive::makeJointImpedanceParams(f.controller.impedance);
  p.dls_damping_m = -1.0;
  EXPECT_THROW(JointImpedance(f.model, p), perceptive::ConfigError);

  const JointImpedance imp(f.model, perceptive::makeJointImpedanceParams(f.controller.impedance));
  const JointImpedanceInput in = inputFrom(sampleMotion());
  const JointVector tau_wbc = JointVector::Constant(3.0);
  JointCommand out;
  imp.writeCommand(in, tau_wbc, out);  // warm-up
  {
    perceptive::test::AllocationCounter counter;
    for (int k = 0; k < 10; ++k) imp.writeCommand(in, tau_wbc, out);
    EXPECT_EQ(counter.count(), 0u);
  }
}

}  // namespace
