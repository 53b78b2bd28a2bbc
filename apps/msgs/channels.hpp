#pragma once
/// \file
/// LCM channel names of the perceptive apps, defined once. Every publisher and subscriber takes its
/// channel from here, either by name (`lcm_channels::ROBOT_STATE`) or from the message type
/// (`lcm_channels::channelFor<perceptive_lcm::robot_state_t>()`), so a type can only be published on
/// its own channel. Rates are those of the paper's setup (control at 400 Hz, depth camera at 6 Hz).
///
/// Provided by the CMake target `perceptive_lcm_msgs` (apps/msgs/CMakeLists.txt): `#include "channels.hpp"`.
/// This header does not include the generated message headers; it only forward-declares the types.

namespace perceptive_lcm {
class robot_state_t;
class joint_command_t;
class imu_t;
class point_cloud_t;
class elevation_map_t;
class footholds_t;
class gait_debug_t;
}  // namespace perceptive_lcm

namespace perceptive::lcm_channels {

/// perceptive_lcm::robot_state_t, simulator/estimator -> controller, 400 Hz.
inline constexpr const char* ROBOT_STATE = "PERCEPTIVE_ROBOT_STATE";
/// perceptive_lcm::joint_command_t, controller -> simulator/actuators, 400 Hz.
inline constexpr const char* JOINT_COMMAND = "PERCEPTIVE_JOINT_COMMAND";
/// perceptive_lcm::imu_t, simulator/robot -> estimator, 400 Hz.
inline constexpr const char* IMU = "PERCEPTIVE_IMU";
/// perceptive_lcm::point_cloud_t, simulator/depth camera -> mapper, 6 Hz.
inline constexpr const char* POINT_CLOUD = "PERCEPTIVE_POINT_CLOUD";
/// perceptive_lcm::elevation_map_t, mapper -> controller, at the point-cloud rate.
inline constexpr const char* ELEVATION_MAP = "PERCEPTIVE_ELEVATION_MAP";
/// perceptive_lcm::footholds_t, controller -> logging/visualisation, 400 Hz.
inline constexpr const char* FOOTHOLDS = "PERCEPTIVE_FOOTHOLDS";
/// perceptive_lcm::gait_debug_t, controller -> logging/visualisation, 400 Hz.
inline constexpr const char* GAIT_DEBUG = "PERCEPTIVE_GAIT_DEBUG";

/// Number of channels (one per message type).
inline constexpr int kNumChannels = 7;
/// All channel names, e.g. for a logger that subscribes to every channel.
inline constexpr const char* kAllChannels[kNumChannels] = {
    ROBOT_STATE, JOINT_COMMAND, IMU, POINT_CLOUD, ELEVATION_MAP, FOOTHOLDS, GAIT_DEBUG};

/// Maps a message type to its channel: `ChannelOf<Msg>::value`. Only the perceptive_lcm types have a
/// specialisation, so asking for any other type fails to compile.
template <class Msg>
struct ChannelOf;

template <> struct ChannelOf<perceptive_lcm::robot_state_t> {
  static constexpr const char* value = ROBOT_STATE;
};
template <> struct ChannelOf<perceptive_lcm::joint_command_t> {
  static constexpr const char* value = JOINT_COMMAND;
};
template <> struct ChannelOf<perceptive_lcm::imu_t> {
  static constexpr const char* value = IMU;
};
template <> struct ChannelOf<perceptive_lcm::point_cloud_t> {
  static constexpr const char* value = POINT_CLOUD;
};
template <> struct ChannelOf<perceptive_lcm::elevation_map_t> {
  static constexpr const char* value = ELEVATION_MAP;
};
template <> struct ChannelOf<perceptive_lcm::footholds_t> {
  static constexpr const char* value = FOOTHOLDS;
};
template <> struct ChannelOf<perceptive_lcm::gait_debug_t> {
  static constexpr const char* value = GAIT_DEBUG;
};

/// Channel of message type Msg, e.g. `lcm.publish(channelFor<robot_state_t>(), &msg)`.
template <class Msg>
constexpr const char* channelFor() {
  return ChannelOf<Msg>::value;
}

}  // namespace perceptive::lcm_channels
