#include "perceptive/control/joint_impedance.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "perceptive/common/errors.hpp"

namespace perceptive {

namespace {

[[noreturn]] void throwParam(const std::string& name, const std::string& expected, double found) {
  std::ostringstream os;
  os << "JointImpedanceParams." << name << ": expected " << expected << ", got " << found;
  throw ConfigError(os.str());
}

}  // namespace

JointImpedanceParams makeJointImpedanceParams(const ImpedanceConfig& config,
                                              const std::array<double, kJointsPerLeg>& damping_ff_per_type) {
  JointImpedanceParams p;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    p.kp(j) = config.kp[j % kJointsPerLeg];
    p.kd(j) = config.kd[j % kJointsPerLeg];
    p.damping_ff(j) = damping_ff_per_type[j % kJointsPerLeg];
  }
  p.enabled = config.enabled;
  return p;
}

JointImpedance::JointImpedance(const RobotModel& model, const JointImpedanceParams& params)
    : model_(model), params_(params) {
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (!(std::isfinite(params.kp(j)) && params.kp(j) > 0.0)) {
      throwParam("kp[" + std::to_string(j) + "]", "a finite number > 0", params.kp(j));
    }
    if (!(std::isfinite(params.kd(j)) && params.kd(j) > 0.0)) {
      throwParam("kd[" + std::to_string(j) + "]", "a finite number > 0", params.kd(j));
    }
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (!(std::isfinite(params.damping_ff(j)) && params.damping_ff(j) >= 0.0)) {
      throwParam("damping_ff[" + std::to_string(j) + "]", "a finite number >= 0", params.damping_ff(j));
    }
  }
  if (!(std::isfinite(params.dls_damping_m) && params.dls_damping_m >= 0.0)) {
    throwParam("dls_damping_m", "a finite number >= 0", params.dls_damping_m);
  }
}

std::array<LegIkStatus, kNumLegs> JointImpedance::computeReferences(const JointImpedanceInput& in,
                                                                   JointVector& q_des,
                                                                   JointVector& qd_des) const noexcept {
  std::array<LegIkStatus, kNumLegs> status{};
  const Eigen::Matrix3d R_WB = in.q_WB_des.normalized().toRotationMatrix();
  const Eigen::Vector3d w_B = R_WB.transpose() * in.w_WB_des_W;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const LegGeometry& geometry = model_.legGeometry(static_cast<Leg>(leg));
    // Analytic IK of the foot relative to the desired torso pose, on the branch of the measured leg.
    const Eigen::Vector3d p_B_foot = R_WB.transpose() * (in.p_WF_des[leg] - in.p_WB_des);
    const Eigen::Vector3d q_now = in.q_j.segment<3>(3 * leg);
    const LegIkResult ik = solveLegIk(geometry, p_B_foot, q_now);
    status[leg] = ik.status;
    q_des.segment<3>(3 * leg) = ik.q;
    // DLS differential IK of the desired foot velocity relative to the desired torso twist.
    qd_des.segment<3>(3 * leg) = legDifferentialIkWorld(geometry, ik.q, R_WB, in.v_WB_des, w_B,
                                                         in.v_WF_des[leg], params_.dls_damping_m);
  }
  return status;
}

std::array<LegIkStatus, kNumLegs> JointImpedance::writeCommand(const JointImpedanceInput& in,
                                                              const JointVector& tau_wbc,
                                                              JointCommand& out,
                                                              double damping_ff_scale) const noexcept {
  const auto status = computeReferences(in, out.q_des, out.qd_des);
  out.mode = JointCommand::Mode::kTorque;
  const double k = damping_ff_scale > 0.0 ? (damping_ff_scale < 1.0 ? damping_ff_scale : 1.0) : 0.0;  // NaN -> 0
  out.tau_ff = tau_wbc + k * params_.damping_ff.cwiseProduct(out.qd_des);
  if (params_.enabled) {
    out.kp = params_.kp;
    out.kd = params_.kd;
  } else {
    out.kp.setZero();
    out.kd.setZero();
  }
  return status;
}

JointVector jointImpedanceTorque(const JointCommand& cmd, const JointVector& q, const JointVector& qd) {
  // eq. (15), restoring sign (see joint_impedance.hpp)
  return cmd.tau_ff + cmd.kp.cwiseProduct(cmd.q_des - q) + cmd.kd.cwiseProduct(cmd.qd_des - qd);
}

}  // namespace perceptive
