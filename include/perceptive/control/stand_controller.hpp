#pragma once
/// \file
/// StandController: brings the robot from whatever joint angles it has at reset() to the standing pose of
/// config/robot.yaml (RobotConfig::q_j_stand) along a quintic ramp, then holds it, with a joint PD plus a
/// gravity-compensating feed-forward computed once from the RobotModel for the standing configuration.
///
/// Command law (the actuator applies τ = τ_ff + kp (q_des − q) + kd (q̇_des − q̇), eq. (15) form):
///   s(σ) = 10σ³ − 15σ⁴ + 6σ⁵,  σ = clamp((t − t_reset) / T_ramp, 0, 1)      (quintic: s, ṡ, s̈ continuous,
///   q_des  = q_0 + s(σ) (q_stand − q_0)                                     zero ṡ, s̈ at both ends)
///   q̇_des = ṡ(σ) / T_ramp · (q_stand − q_0)
///   τ_ff   = s(σ) · τ_stand,
/// with q_0 the joint angles at reset(). τ_stand balances gravity in the standing configuration (base
/// level at RobotConfig::nominal_base_height_m) with the four feet carrying the weight by vertical forces
/// only (no reliance on friction): from the static equilibrium M v̇ + h = Sᵀτ + Σ_i J_iᵀ f_i at rest,
///   base rows (6):  g_base = Σ_i J_i,baseᵀ f_i,   f_i = α_i e_z   → α (4) = min-norm solution
///   joint rows(12): τ_stand = g_joints − Σ_i J_i,jointsᵀ f_i.
/// It is exact for any COM position inside the support polygon; the minimum-norm choice fixes the one
/// statically indeterminate (diagonal) component of the four vertical forces.
#include <array>

#include "perceptive/common/legs.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive {

/// Parameters of StandController. Per-joint-type arrays are indexed HAA = 0, HFE = 1, KFE = 2.
/// Defaults: the joint PD under which the MJCF robot stands on flat ground (test/model/model_files_test).
struct StandControllerParams {
  std::array<double, kJointsPerLeg> kp{400.0, 400.0, 400.0};  ///< [N·m/rad], each >= 0 and finite
  std::array<double, kJointsPerLeg> kd{10.0, 10.0, 10.0};     ///< [N·m·s/rad], each >= 0 and finite
  double ramp_duration_s = 1.5;                               ///< T_ramp [s], > 0
  bool gravity_feedforward = true;                            ///< add s(σ)·τ_stand as τ_ff
  double kd_damping = 5.0;  ///< damping gain of the safe command on invalid input [N·m·s/rad], >= 0
};

/// Joint PD stand controller with a quintic ramp and gravity feed-forward (see file comment).
/// reset() and update() never allocate; update() never throws.
class StandController final : public Controller {
 public:
  /// Computes τ_stand from `model` for the standing configuration of `robot`.
  /// \throws ConfigError if a parameter is out of range (message names the parameter, expected vs found)
  ///   or if the standing pose cannot carry the weight on four feet (some α_i <= 0: COM outside the
  ///   support polygon). The model is only read during construction; no reference is kept.
  StandController(const RobotModel& model, const RobotConfig& robot, const StandControllerParams& params = {});

  /// Starts the ramp at state.t_s from state.q_j. If state.q_j or state.t_s is not finite, the ramp is
  /// (re)started by the first update() whose state is valid.
  void reset(const RobotState& state) noexcept override;

  /// Writes the ramp/hold command (kTorque, returns kOk). On a non-finite or implausible state (any
  /// non-finite field, a quaternion norm outside [0.5, 2]) writes the damping command
  /// (kDamping, kd = kd_damping, everything else zero) and returns kInvalidState.
  /// An update() without a preceding reset() resets from its own state first.
  ControlStatus update(const RobotState& state, const OperatorCommand& command, JointCommand& out) noexcept override;

  /// Standing joint angles (12) [rad].
  const JointVector& standingPose() const { return q_stand_; }
  /// Gravity-compensating joint torques in the standing configuration, τ_stand (12) [N·m] (computed
  /// whether or not params().gravity_feedforward applies them).
  const JointVector& standingTorques() const { return tau_stand_; }
  /// Vertical foot forces α (4) [N] of the static split, legs LF, RF, LH, RH.
  const Eigen::Vector4d& standingFootForces() const { return f_stand_; }
  /// Ramp phase σ ∈ [0, 1] of the last update (0 before the first).
  double rampPhase() const { return sigma_; }
  /// Parameters in use.
  const StandControllerParams& params() const { return params_; }

  /// Quintic s(σ) = 10σ³ − 15σ⁴ + 6σ⁵ for σ clamped to [0, 1].
  static double quintic(double sigma);
  /// ds/dσ = 30σ² − 60σ³ + 30σ⁴ for σ clamped to [0, 1] (zero outside).
  static double quinticDerivative(double sigma);

 private:
  static bool isValid(const RobotState& state);

  StandControllerParams params_;
  JointVector q_stand_ = JointVector::Zero();
  JointVector tau_stand_ = JointVector::Zero();
  JointVector kp_ = JointVector::Zero();
  JointVector kd_ = JointVector::Zero();
  Eigen::Vector4d f_stand_ = Eigen::Vector4d::Zero();
  double torque_limit_ = 0.0;

  JointVector q_start_ = JointVector::Zero();
  double t_start_ = 0.0;
  double sigma_ = 0.0;
  bool started_ = false;
};

}  // namespace perceptive
