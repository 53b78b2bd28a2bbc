#include "perceptive/control/stand_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "perceptive/common/errors.hpp"

namespace perceptive {

namespace {

[[noreturn]] void throwParam(const std::string& name, const std::string& expected, double found) {
  std::ostringstream os;
  os << "StandControllerParams." << name << ": expected " << expected << ", got " << found;
  throw ConfigError(os.str());
}

void checkGains(const std::array<double, kJointsPerLeg>& gains, const char* name) {
  for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
    if (!(std::isfinite(gains[k]) && gains[k] >= 0.0)) {
      throwParam(std::string(name) + "[" + std::string(kJointSuffixes[k]) + "]", "a finite number >= 0",
                 gains[k]);
    }
  }
}

}  // namespace

StandController::StandController(const RobotModel& model, const RobotConfig& robot,
                                 const StandControllerParams& params)
    : params_(params), q_stand_(robot.q_j_stand), torque_limit_(robot.torque_limit_Nm) {
  checkGains(params.kp, "kp");
  checkGains(params.kd, "kd");
  if (!(std::isfinite(params.ramp_duration_s) && params.ramp_duration_s > 0.0)) {
    throwParam("ramp_duration_s", "a finite number > 0", params.ramp_duration_s);
  }
  if (!(std::isfinite(params.kd_damping) && params.kd_damping >= 0.0)) {
    throwParam("kd_damping", "a finite number >= 0", params.kd_damping);
  }
  if (!(std::isfinite(robot.torque_limit_Nm) && robot.torque_limit_Nm > 0.0)) {
    throwParam("(RobotConfig) torque_limit_Nm", "a finite number > 0", robot.torque_limit_Nm);
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    kp_(j) = params.kp[j % kJointsPerLeg];
    kd_(j) = params.kd[j % kJointsPerLeg];
  }

  // Standing configuration: base level at the nominal height, joints at the standing pose.
  Vector19d q = model.neutralConfiguration();
  q(2) = robot.nominal_base_height_m;
  q.tail<kNumJoints>() = q_stand_;
  RobotData data(model);
  computeGeneralizedGravity(model, data, q);
  const Vector18d g = data.g;
  forwardKinematics(model, data, q);
  computeFootJacobians(model, data);

  // Base rows of the static equilibrium g = Sᵀτ + Σ J_iᵀ f_i with f_i = α_i e_z: B α = g_base, where
  // column i of B is the base part of J_iᵀ e_z (the foot's linear z row, base columns).
  Eigen::Matrix<double, 6, 4> B;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    B.col(static_cast<Eigen::Index>(leg)) = data.J_WF[leg].row(2).head<6>().transpose();
  }
  f_stand_ = B.completeOrthogonalDecomposition().solve(g.head<6>());
  const double residual = (B * f_stand_ - g.head<6>()).norm();
  if (!(residual <= 1e-6 * std::max(1.0, g.head<6>().norm()))) {
    throwParam("(static force split) base equilibrium residual", "<= 1e-6 relative (gravity along -z)",
               residual);
  }
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    if (!(f_stand_(static_cast<Eigen::Index>(leg)) > 0.0)) {
      throwParam(std::string("(static force split) vertical force of ") + std::string(kLegNames[leg]),
                 "> 0 (centre of mass inside the support polygon of the standing pose)",
                 f_stand_(static_cast<Eigen::Index>(leg)));
    }
  }
  // Joint rows: τ = g_joints − Σ_i J_i,jointsᵀ α_i e_z.
  JointVector tau = g.tail<kNumJoints>();
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    tau -= data.J_WF[leg].row(2).tail<kNumJoints>().transpose() * f_stand_(static_cast<Eigen::Index>(leg));
  }
  tau_stand_ = tau;
}

double StandController::quintic(double sigma) {
  const double s = std::clamp(sigma, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double StandController::quinticDerivative(double sigma) {
  if (!(sigma > 0.0 && sigma < 1.0)) return 0.0;
  const double s = sigma;
  return 30.0 * s * s * (1.0 + s * (-2.0 + s));
}

bool StandController::isValid(const RobotState& state) {
  if (!std::isfinite(state.t_s)) return false;
  if (!state.p_WB.allFinite() || !state.v_WB_W.allFinite() || !state.w_WB_B.allFinite()) return false;
  if (!state.q_WB.coeffs().allFinite()) return false;
  const double n = state.q_WB.norm();
  if (!(n >= 0.5 && n <= 2.0)) return false;
  return state.q_j.allFinite() && state.qd_j.allFinite();
}

void StandController::reset(const RobotState& state) noexcept {
  sigma_ = 0.0;
  if (std::isfinite(state.t_s) && state.q_j.allFinite()) {
    q_start_ = state.q_j;
    t_start_ = state.t_s;
    started_ = true;
  } else {
    started_ = false;
  }
}

ControlStatus StandController::update(const RobotState& state, const OperatorCommand& /*command*/,
                                      JointCommand& out) noexcept {
  if (!isValid(state)) {
    out.mode = JointCommand::Mode::kDamping;
    out.q_des.setZero();
    out.qd_des.setZero();
    out.tau_ff.setZero();
    out.kp.setZero();
    out.kd.setConstant(params_.kd_damping);
    return ControlStatus::kInvalidState;
  }
  if (!started_) reset(state);

  const double T = params_.ramp_duration_s;
  sigma_ = std::clamp((state.t_s - t_start_) / T, 0.0, 1.0);
  const double s = quintic(sigma_);
  const double sd = quinticDerivative(sigma_) / T;
  out.mode = JointCommand::Mode::kTorque;
  out.q_des = q_start_ + s * (q_stand_ - q_start_);
  out.qd_des = sd * (q_stand_ - q_start_);
  if (params_.gravity_feedforward) {
    out.tau_ff = (s * tau_stand_).cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
  } else {
    out.tau_ff.setZero();
  }
  out.kp = kp_;
  out.kd = kd_;
  return ControlStatus::kOk;
}

}  // namespace perceptive
