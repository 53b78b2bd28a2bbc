#pragma once
/// \file
/// The LCM runners of sim_anymal (sim ⇄ controller ⇄ launcher protocol) and the run summary.
///
/// Per control tick k (time t_k = k·T): the trial monitor checks state k (ends the run on goal, fall,
/// stuck or timeout), then ROBOT_STATE (seq k) and IMU are published, POINT_CLOUD when a camera frame is
/// due (t_k >= next capture time; capture times advance by 1 / rate_hz from t = 0), then
///   lockstep   the runner waits (wall clock, at most lockstep_timeout_s) for a JOINT_COMMAND with
///              state_seq == k, applies it and steps; none in time ends the run ("controller_timeout").
///              The camera runs on the same thread, so a run is deterministic for a seed.
///   real time  the runner applies whatever command arrived last (watchdog in SimCore), steps, and sleeps
///              until the absolute deadline t_start + (k+1)·T (clock_nanosleep, CLOCK_MONOTONIC). The
///              camera casts its rays on a worker thread from a snapshot of qpos (its own mjData, running
///              mj_kinematics), so the 400 Hz loop is never delayed by it; a frame still being cast when
///              the next is due is skipped (counted in camera_frames_skipped). The worker runs at nice 19
///              so that on a busy machine it, not the physics thread, waits for the CPU.
/// Map synchronisation (lockstep with map_sync, issue #11): when a cloud is published at t_c, the runner
/// does not publish a state at a time >= t_c + map_latency_s (simulated) before it has received the
/// ELEVATION_MAP with utime t_c (wall-clock wait, at most map_timeout_s; a map that does not come is
/// counted in maps_missed, reported on stderr, and the run goes on without it). From that state on,
/// robot_state_t.map_utime = t_c tells the controller to use that map from that tick on. Otherwise
/// map_utime is -1. map_latency_s must be below the camera period (at most one cloud is in flight).
/// Point clouds carry the sensor pose of the capture state with the same odometry drift in z as the
/// published base position (the sim plays the state estimator for both).
#include <atomic>
#include <cstdint>
#include <array>
#include <optional>
#include <string>

#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/footholds_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>

#include "depth_camera.hpp"
#include "json_file.hpp"
#include "sim_core.hpp"
#include "trial_monitor.hpp"

namespace perceptive::sim {

/// Parameters of a run.
struct RunConfig {
  bool lockstep = true;
  double lockstep_timeout_s = 5.0;  ///< wall-clock wait for the answer to one state [s]
  bool camera_enabled = true;
  DepthCameraConfig camera;
  TrialMonitorConfig monitor;       ///< start/goal/duration; period_s is overwritten with the core's
  StartPose start;                  ///< reported in the summary
  bool map_sync = false;            ///< lockstep + camera: wait for each cloud's map (file comment)
  double map_latency_s = 0.03;      ///< simulated mapping latency [s], in [0, camera period)
  double map_timeout_s = 30.0;      ///< wall-clock wait for one map [s], > 0
  /// Fault injection (issue #15; lockstep only, the real-time camera worker publishes every cloud): each
  /// captured cloud is not published with this probability, in
  /// [0, 1], decided by a hash of (camera seed, capture index): the same clouds drop for a seed. A dropped
  /// cloud is not waited for (map sync).
  double cloud_drop_probability = 0.0;
};

/// Whether capture `index` of a run with camera seed `seed` is dropped (RunConfig::cloud_drop_probability).
bool cloudDropped(std::uint64_t seed, std::int64_t index, double probability);

/// What the run did (written as JSON by summaryJson).
///
/// Walking phase: it starts at the first tick at which a foot is off the ground after a tick at which all
/// four feet were in contact at once (the robot is dropped at the start; the stand-up keeps all four feet
/// down). Its mean velocity excludes the drop and the stand-up.
struct RunSummary {
  bool lockstep = true;             ///< time mode of the run
  bool map_sync = false;            ///< map synchronisation was on (lockstep, camera, RunConfig::map_sync)
  double map_latency_s = 0.0;       ///< its latency [s]
  Outcome outcome = Outcome::kRunning;
  std::string failure_reason;
  double sim_time_s = 0.0;
  double distance_m = 0.0;          ///< straight-line xy distance of the base from its start [m]
  double mean_velocity_overall_mps = 0.0;  ///< distance_m / sim_time_s (includes drop and stand-up)
  std::optional<double> walk_start_s;      ///< start of the walking phase [s]; none if it never walked
  Eigen::Vector2d walk_start_xy = Eigen::Vector2d::Zero();  ///< base xy (ground truth) then [m]
  /// xy distance from walk_start_xy to the final base / (sim_time_s − walk_start_s) [m/s]; none if the
  /// robot never walked (or started on the last tick).
  std::optional<double> mean_velocity_mps;
  StartPose start;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  Eigen::Vector3d final_base = Eigen::Vector3d::Zero();  ///< ground truth (no drift)
  int watchdog_trips = 0;
  double wall_time_s = 0.0;
  int camera_frames = 0;
  int camera_frames_skipped = 0;
  /// POINT_CLOUD messages published (real time: by the camera worker; camera_frames counts the frames
  /// requested, and a frame requested but not yet started when the run ends is dropped, so
  /// camera_frames − 1 <= clouds_published <= camera_frames).
  int clouds_published = 0;
  int clouds_dropped = 0;  ///< fault injection: captured, not published (RunConfig::cloud_drop_probability)
  int maps_received = 0;            ///< ELEVATION_MAP messages received (any mode)
  int maps_synced = 0;              ///< map_sync: maps waited for and received in time
  int maps_missed = 0;              ///< map_sync: maps that did not arrive within map_timeout_s
  double map_wait_max_ms = 0.0;     ///< map_sync: longest wall-clock wait for a map [ms]
  int realtime_overruns = 0;        ///< real time: periods whose work ended after their deadline
  /// Real time, camera on: overruns by the number of ticks since the last capture request (0..7, and
  /// the rest in the last bin), to tell overruns caused by a camera frame from the others.
  std::array<int, 9> overruns_since_capture{};
  /// Real time: longest wall-clock duration of the ROBOT_STATE + IMU publish of one tick [ms], and the
  /// number of ticks where it took more than 1 ms (LCM serialises publishers: a cloud being sent by the
  /// camera worker holds the state publish up).
  double state_publish_max_ms = 0.0;
  int state_publish_over_1ms = 0;
  bool camera_worker_niced = false;  ///< real time, camera on: the worker thread got nice 19
  std::int64_t ticks = 0;
  int mujoco_warnings = 0;
  std::string mujoco_warning_text;  ///< e.g. "mjWARN_CONTACTFULL x3"; "" if none
  /// A fall by body contact: what touched what, where, and where the feet were then (W [m]).
  struct FailureContact {
    std::string robot_geom, other_geom;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, 4> p_W_feet{};
    double depth_m = 0.0;        ///< penetration of the contact [m]
    double foot_depth_m = -1.0;  ///< the same leg's foot into the same geom [m], −1: not touching it
  };
  std::optional<FailureContact> failure_contact;
};

/// What the controller and the mapper published last, for observers that draw it (null: none received
/// yet, or the observers did not ask for it).
struct DebugInputs {
  const perceptive_lcm::footholds_t* footholds = nullptr;   ///< PERCEPTIVE_FOOTHOLDS
  const perceptive_lcm::elevation_map_t* map = nullptr;     ///< PERCEPTIVE_ELEVATION_MAP (decoded)
};

/// Watches the run without changing it (recorders, video): called with every state k, on the runner's
/// thread, after the trial monitor checked it and before it is published (the last call sees the state
/// that ended the run). It must not change the simulation (it gets the core as const).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// The runner decodes FOOTHOLDS / ELEVATION_MAP for DebugInputs only if an observer asks for them.
  virtual bool wantsFootholds() const { return false; }
  virtual bool wantsMap() const { return false; }
  virtual void onState(const SimCore& core, const DebugInputs& debug) = 0;
};

/// Converts a depth frame to the message: utime, p_WS (+ drift_z_m on z), quat_WS, points.
void toPointCloudMsg(const DepthFrame& frame, std::int64_t utime, double drift_z_m,
                     perceptive_lcm::point_cloud_t& msg);

/// Lockstep map-sync parameters are consistent: 0 <= map_latency_s < 1 / camera.rate_hz (one cloud in
/// flight), map_timeout_s > 0. \throws ConfigError naming the parameter otherwise.
void checkMapSync(const RunConfig& config);

/// Runs the simulation until the monitor ends it, `stop` becomes true (if given; outcome "timeout",
/// failure_reason "interrupted"), or in lockstep no command arrives in time. Publishes and subscribes on
/// `lcm` (channels of channels.hpp). Never throws once started (LCM publish errors are ignored like
/// dropped packets).
/// \throws ConfigError from the DepthCamera / TrialMonitor constructors or checkMapSync before the run starts.
/// `observers` (not owned, may be empty) see every state (RunObserver).
RunSummary runSimulation(SimCore& core, lcm::LCM& lcm, const RunConfig& config,
                         const std::atomic<bool>* stop = nullptr, const std::vector<RunObserver*>& observers = {});

/// The summary JSON of the protocol: {"success", "outcome", "failure_reason", "time_mode", "sim_time_s",
/// "distance_m", "duration_s", "mean_velocity_mps" (walking phase; null if the robot never walked),
/// "mean_velocity_overall_mps", "walk_start_s" (null if none), "walk_start_base" ([x, y] or null), "start",
/// "goal", "final_base", "watchdog_trips", "wall_time_s", "camera_frames"} plus "camera_frames_skipped",
/// "realtime_overruns" (null in lockstep: no deadline), "ticks", "mujoco_warnings", "mujoco_warning_text",
/// "clouds_published", "maps_received", "realtime_diagnostics" (null in lockstep: camera_worker_niced,
/// overruns_since_capture, state_publish_max_ms, state_publish_over_1ms), "map_sync" ({"latency_s", "synced", "missed", "wait_max_ms"} or
/// null when off).
app::Json summaryJson(const RunSummary& summary);

}  // namespace perceptive::sim
