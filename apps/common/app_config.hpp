#pragma once
/// \file
/// Parameters of the LCM apps (config/apps.yaml): wire bounds of variable-length messages, receive
/// buffer sizes of a trial's private network namespace, and the lockstep map synchronisation (issue #11).
/// Configuration time only (allocates, throws).
#include <cstdint>
#include <string>

namespace perceptive::app {

/// config/apps.yaml, section by section (see the file's comments).
struct AppConfig {
  /// message_bounds.max_point_cloud_points: a point_cloud_t with more points is dropped before decode.
  std::int64_t max_point_cloud_points = 4 * 424 * 240;
  /// receive_buffers.lcm_recv_buf_bytes: recv_buf_size of every trial process's LCM URL [bytes], > 0.
  std::int64_t lcm_recv_buf_bytes = 4 << 20;
  /// receive_buffers.netns_rmem_max_bytes: net.core.rmem_max to set in the trial's namespace [bytes].
  std::int64_t netns_rmem_max_bytes = 8 << 20;
  /// lockstep.map_latency_s: simulated mapping latency [s], >= 0 (the simulator also requires it to be
  /// below the camera period).
  double lockstep_map_latency_s = 0.03;
  /// lockstep.map_wait_timeout_s: the simulator's wall-clock wait for the map of a cloud [s], > 0.
  double lockstep_map_wait_timeout_s = 30.0;
  /// lockstep.controller_map_timeout_s: the controller's wall-clock hold of a state whose map has not
  /// reached it [s], > 0; must stay below the simulator's lockstep timeout (5 s by default).
  double lockstep_controller_map_timeout_s = 2.0;
  /// realtime.stale_state_hold_ticks: ticks on a repeated state that re-send the last command before the
  /// controller damps [ticks], >= 0 (ControlTick::StalePolicy).
  std::int64_t realtime_stale_state_hold_ticks = 20;
};

/// Loads config/apps.yaml (or a file of the same layout).
/// \throws ConfigError "<path>: key '<k>': …" (yaml_reader.hpp format) if the file is missing or
///   malformed, a key is missing, out of range or unknown.
AppConfig loadAppConfig(const std::string& path);

}  // namespace perceptive::app
