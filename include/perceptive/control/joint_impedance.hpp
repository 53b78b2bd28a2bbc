#pragma once
/// \file
/// Joint impedance around inverse-kinematics references, paper Sec. V-B, eq. (15):
///
///     τ_des = τ_wbc + K_p (q_des − q) + K_d (q̇_des − q̇).
///
/// Sign: the paper prints K_p (q − q_des) + K_d (q̇ − q̇_des); with K_p, K_d "diagonal positive definite"
/// that form would push the joints away from the reference, so the restoring form above is implemented
/// (the same one the actuators apply to a JointCommand, controller_interface.hpp).
///
/// References ("given the desired torso pose, the desired end-effector position and velocity for leg i are
/// transformed into joint space through inverse (differential) kinematics"):
///   q_des,i  = solveLegIk(p_B_foot = R_desᵀ (p_WF_des,i − p_WB_des), branch of the measured q_i)  (analytic,
///              preserves the leg configuration)
///   q̇_des,i = legDifferentialIkWorld(q_des,i, R_des, v_WB_des, ω_des_B, v_WF_des,i, λ)  (damped least squares)
/// The law itself is evaluated by the actuator from the JointCommand written here: tau_ff = τ_wbc, q_des,
/// qd_des, kp, kd per joint; with the impedance disabled kp = kd = 0 (pure WBC torques, Table I "off").
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/common/legs.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/model/leg_kinematics.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive {

/// Gains of the joint impedance (immutable after construction).
struct JointImpedanceParams {
  JointVector kp = JointVector::Constant(40.0);  ///< K_p diagonal [N·m/rad], each > 0
  JointVector kd = JointVector::Constant(1.0);   ///< K_d diagonal [N·m·s/rad], each > 0
  bool enabled = true;                           ///< false: kp = kd = 0 in the command
  double dls_damping_m = 0.02;                   ///< λ of the DLS differential IK [m], >= 0
  /// Joint damping compensated feed-forward: tau_ff = τ_wbc + damping_ff ⊙ q̇_des [N·m·s/rad], each >= 0
  /// (0: none). Applied with the impedance on or off (it belongs to the inverse dynamics, not eq. (15)).
  JointVector damping_ff = JointVector::Zero();
};

/// JointImpedanceParams from config/controller.yaml (impedance.kp/kd per joint type, impedance.enabled).
/// With `damping_ff_per_type` (HAA, HFE, KFE) [N·m·s/rad]: damping_ff of every joint of that type
/// (wbc.joint_damping_feedforward with robot.yaml joint_damping_Nms_per_rad); default none.
JointImpedanceParams makeJointImpedanceParams(const ImpedanceConfig& config,
                                              const std::array<double, kJointsPerLeg>& damping_ff_per_type = {});

/// Desired torso and foot motion from which the joint references are computed (world frame W).
struct JointImpedanceInput {
  Eigen::Vector3d p_WB_des = Eigen::Vector3d::Zero();            ///< desired base position [m]
  Eigen::Quaterniond q_WB_des = Eigen::Quaterniond::Identity();  ///< desired base orientation (unit)
  Eigen::Vector3d v_WB_des = Eigen::Vector3d::Zero();            ///< desired base velocity, world [m/s]
  Eigen::Vector3d w_WB_des_W = Eigen::Vector3d::Zero();          ///< desired angular velocity, world [rad/s]
  /// Desired foot positions, world [m]: swing legs from the swing trajectory, stance legs their contact point.
  std::array<Eigen::Vector3d, kNumLegs> p_WF_des{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  /// Desired foot velocities, world [m/s] (zero for stance legs).
  std::array<Eigen::Vector3d, kNumLegs> v_WF_des{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  JointVector q_j = JointVector::Zero();  ///< measured joint angles (12) [rad]: IK branch selection
};

/// Joint impedance reference generator and command writer (eq. 15). Stateless apart from its gains.
class JointImpedance {
 public:
  /// The model is referenced (leg geometries): it must outlive this object.
  /// \throws ConfigError if a gain is not finite and > 0 or dls_damping_m is not finite and >= 0.
  JointImpedance(const RobotModel& model, const JointImpedanceParams& params);

  /// q_des (12) and q̇_des (12) from the desired torso pose/twist and foot positions/velocities (see the
  /// file comment). Returns the IK status of each leg (kUnreachable / kJointLimit mean q_des is the
  /// closest reachable, limit-respecting configuration). Never throws, never allocates.
  std::array<LegIkStatus, kNumLegs> computeReferences(const JointImpedanceInput& in, JointVector& q_des,
                                                      JointVector& qd_des) const noexcept;

  /// Writes the torque-mode command: tau_ff = tau_wbc + damping_ff_scale · damping_ff ⊙ qd_des (12) [N·m], q_des,
  /// qd_des from computeReferences, kp, kd from the parameters (zero if disabled). Returns the per-leg IK
  /// statuses. damping_ff_scale (clamped to [0, 1]) lets the caller fade the damping feed-forward.
  std::array<LegIkStatus, kNumLegs> writeCommand(const JointImpedanceInput& in, const JointVector& tau_wbc,
                                                 JointCommand& out, double damping_ff_scale = 1.0) const noexcept;

  const JointImpedanceParams& params() const { return params_; }

 private:
  const RobotModel& model_;
  JointImpedanceParams params_;
};

/// Eq. (15) as the actuator applies it: τ = tau_ff + kp ⊙ (q_des − q) + kd ⊙ (qd_des − q̇) (12) [N·m].
/// (Ignores cmd.mode; the damping mode is the actuator's business.)
JointVector jointImpedanceTorque(const JointCommand& cmd, const JointVector& q, const JointVector& qd);

}  // namespace perceptive
