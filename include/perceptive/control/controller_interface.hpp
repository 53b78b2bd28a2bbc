#pragma once
/// \file
/// The seam between a locomotion controller and whatever runs it (the 400 Hz loop against the MuJoCo
/// simulator over LCM, or another robot's driver). The runner owns the clock, the transport and the
/// threads; it adapts its messages to these structs and calls Controller::update once per tick.
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/common/legs.hpp"

namespace perceptive {

using JointVector = Eigen::Matrix<double, kNumJoints, 1>;  ///< 12 joints, LF,RF,LH,RH × HAA,HFE,KFE

/// Estimated robot state at time t (frames: W world, B base).
struct RobotState {
  double t_s = 0.0;                                          ///< time of the measurement [s]
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();            ///< base origin in world [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< base orientation (unit)
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();          ///< base linear velocity in world [m/s]
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();          ///< base angular velocity in base [rad/s]
  JointVector q_j = JointVector::Zero();                     ///< joint angles [rad]
  JointVector qd_j = JointVector::Zero();                    ///< joint rates [rad/s]
  JointVector tau_j = JointVector::Zero();                   ///< measured joint torques [N·m]
  std::array<bool, kNumLegs> contact{};                      ///< foot contact flags (estimator / sensor)
};

/// High-level command: desired twist of the control frame C (x along the heading).
struct OperatorCommand {
  double vx_mps = 0.0;    ///< forward velocity in C [m/s]
  double vy_mps = 0.0;    ///< lateral velocity in C [m/s]
  double wz_radps = 0.0;  ///< yaw rate [rad/s]
};

/// Joint-level command, applied by the actuators as
///   τ = τ_ff + kp (q_des − q) + kd (q̇_des − q̇)   (paper eq. 15 written with restoring signs).
/// In kDamping mode the actuators apply τ = −kd_damping · q̇ and ignore the rest (safe state).
struct JointCommand {
  enum class Mode : std::uint8_t { kDamping = 0, kTorque = 1 };
  Mode mode = Mode::kDamping;
  JointVector q_des = JointVector::Zero();   ///< [rad]
  JointVector qd_des = JointVector::Zero();  ///< [rad/s]
  JointVector tau_ff = JointVector::Zero();  ///< [N·m]
  JointVector kp = JointVector::Zero();      ///< [N·m/rad], >= 0
  JointVector kd = JointVector::Zero();      ///< [N·m·s/rad], >= 0
};

/// Outcome of one controller tick. Anything but kOk means the command written is the controller's safe
/// fallback (e.g. damping), and the runner should count and report it.
enum class ControlStatus : std::uint8_t {
  kOk = 0,
  kSolverFailed,   ///< an optimisation failed; a fallback command was written
  kInvalidState,   ///< non-finite or implausible input state; damping command written
};

/// A locomotion controller. update() is called once per control tick from the real-time thread: it must
/// not allocate, block, throw or print (all buffers are sized at construction).
class Controller {
 public:
  virtual ~Controller() = default;
  /// Called once before the first update (and after a restart) with the current state.
  virtual void reset(const RobotState& state) noexcept = 0;
  /// Computes the joint command for `state` (measured at state.t_s) under `command`.
  virtual ControlStatus update(const RobotState& state, const OperatorCommand& command,
                               JointCommand& out) noexcept = 0;
};

}  // namespace perceptive
