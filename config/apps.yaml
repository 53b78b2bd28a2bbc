# Parameters of the LCM apps (sim_anymal, elevation_mapper, perceptive_controller, run_trial), loaded by
# perceptive::app::loadAppConfig (apps/common/app_config.hpp). The library's parameters live in the other
# files of this folder. SI units unless the key names one.

# Bounds checked on the wire before a variable-length message is decoded (issue #11); a message over its
# bound is dropped and counted. (elevation_map_t needs no entry: a receiver accepts only the grid of
# mapping.yaml, rows x cols exactly.)
message_bounds:
  # point_cloud_t: 4 x the pixel count of the simulated camera's default 424 x 240 image. The D435's
  # full 848 x 480 image (at most 345 136 points with the 0.3-3 m range) fits as well.
  max_point_cloud_points: 407040

# Kernel UDP receive buffers in the private network namespace of a trial (run_trial). A 424 x 240 cloud
# is ~1 MB on the wire (~86 000 points x 12 bytes, in 64 kB LCM fragments).
receive_buffers:
  # LCM URL option recv_buf_size of every process of the trial, bytes (the kernel doubles it for
  # bookkeeping and caps the request at net.core.rmem_max). All of them: every socket on the multicast
  # group receives every cloud, and with the default 208 KiB a cloud burst made the controller lose maps.
  lcm_recv_buf_bytes: 4194304
  # net.core.rmem_max that run_trial writes inside its namespace after unshare, bytes, where the kernel
  # lets it (see apps/run_trial/README.md: on the kernels measured it is a global, read-only setting there).
  netns_rmem_max_bytes: 8388608

# Map synchronisation of a lockstep trial with the elevation mapper in the loop (issue #11,
# docs/architecture.md). The simulator does not advance past a cloud's capture time + map_latency_s
# (simulated) until it has received the map built from that cloud; from that tick on the controller uses
# that map (robot_state_t.map_utime).
lockstep:
  map_latency_s: 0.03   # the paper's 28.9 ms end to end (GPU pipeline), rounded; < the camera period
  # Simulator: wall-clock wait for the map of a cloud before it is counted lost (the trial goes on without
  # it). Long: a slow mapper (a Debug + ASan build maps a 424 x 240 cloud in ~4 s) must slow the trial
  # down, not break its determinism; only a lost message should run into it.
  map_wait_timeout_s: 30.0
  # Controller: wall-clock hold of a state whose map the simulator already has but the controller not
  # (a map lost on the way to the controller). Below the simulator's --lockstep-timeout (5 s), inside
  # whose wait for the answer it runs.
  controller_map_timeout_s: 2.0

# The controller's real-time loop when no fresh state arrives (issue #15): a tick on the same state as the
# previous one re-sends the last command for up to this many ticks (20 = 50 ms at 400 Hz, as the
# simulator's watchdog), then damps (controller.yaml kd_damping) until a fresh state arrives.
realtime:
  stale_state_hold_ticks: 20
