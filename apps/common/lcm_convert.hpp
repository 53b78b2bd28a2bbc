#pragma once
/// \file
/// Adapters between the LCM wire types (apps/msgs/perceptive_lcm) and the library's controller structs
/// (include/perceptive/control/controller_interface.hpp). Both directions copy fixed-size arrays only:
/// no allocation, no throw.
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <cstdint>

#include "perceptive/control/controller_interface.hpp"

namespace perceptive::app {

/// robot_state_t → RobotState; t_s = utime · 1e-6 (simulated time in the simulator). The quaternion is
/// copied as (w, x, y, z) without normalising (the controller judges its validity).
inline void decodeState(const perceptive_lcm::robot_state_t& msg, RobotState& out) noexcept {
  out.t_s = static_cast<double>(msg.utime) * 1e-6;
  for (int i = 0; i < 3; ++i) {
    out.p_WB(i) = msg.p_WB[i];
    out.v_WB_W(i) = msg.v_WB_W[i];
    out.w_WB_B(i) = msg.omega_WB_B[i];
  }
  out.q_WB = Eigen::Quaterniond(msg.quat_WB[0], msg.quat_WB[1], msg.quat_WB[2], msg.quat_WB[3]);
  for (int j = 0; j < static_cast<int>(kNumJoints); ++j) {
    out.q_j(j) = msg.q[j];
    out.qd_j(j) = msg.qd[j];
    out.tau_j(j) = msg.tau[j];
  }
  for (int leg = 0; leg < static_cast<int>(kNumLegs); ++leg) out.contact[leg] = msg.contact[leg] != 0;
}

/// JointCommand → joint_command_t answering the state with sequence number `state_seq`, stamped `utime`.
inline void encodeCommand(const JointCommand& cmd, std::int64_t state_seq, std::int64_t utime,
                          perceptive_lcm::joint_command_t& out) noexcept {
  out.utime = utime;
  out.state_seq = state_seq;
  out.mode = cmd.mode == JointCommand::Mode::kTorque ? perceptive_lcm::joint_command_t::MODE_TORQUE
                                                      : perceptive_lcm::joint_command_t::MODE_DAMPING;
  for (int j = 0; j < static_cast<int>(kNumJoints); ++j) {
    out.q_des[j] = cmd.q_des(j);
    out.qd_des[j] = cmd.qd_des(j);
    out.tau_ff[j] = cmd.tau_ff(j);
    out.kp[j] = cmd.kp(j);
    out.kd[j] = cmd.kd(j);
  }
}

}  // namespace perceptive::app
