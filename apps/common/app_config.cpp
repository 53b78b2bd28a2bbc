#include "app_config.hpp"

#include "perceptive/config/yaml_reader.hpp"

namespace perceptive::app {

AppConfig loadAppConfig(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  AppConfig c;
  const YamlSection bounds = root.section("message_bounds");
  c.max_point_cloud_points = bounds.integer("max_point_cloud_points", ValueRange::closed(1.0, 715827882.0));
  const YamlSection buffers = root.section("receive_buffers");
  // int32 socket option values (SO_RCVBUF, rmem_max): at most 2^31 - 1.
  c.lcm_recv_buf_bytes = buffers.integer("lcm_recv_buf_bytes", ValueRange::closed(1.0, 2147483647.0));
  c.netns_rmem_max_bytes = buffers.integer("netns_rmem_max_bytes", ValueRange::closed(1.0, 2147483647.0));
  const YamlSection lockstep = root.section("lockstep");
  c.lockstep_map_latency_s = lockstep.number("map_latency_s", ValueRange::nonNegative());
  c.lockstep_map_wait_timeout_s = lockstep.number("map_wait_timeout_s", ValueRange::positive());
  c.lockstep_controller_map_timeout_s = lockstep.number("controller_map_timeout_s", ValueRange::positive());
  const YamlSection realtime = root.section("realtime");
  c.realtime_stale_state_hold_ticks = realtime.integer("stale_state_hold_ticks", ValueRange::closed(0.0, 1e6));
  file.checkNoUnknownKeys();
  return c;
}

}  // namespace perceptive::app
