#include "sim_runner.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <array>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/imu_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include "channels.hpp"
#include "lcm_bounds.hpp"
#include "perceptive/common/errors.hpp"

namespace perceptive::sim {

bool cloudDropped(std::uint64_t seed, std::int64_t index, double probability) {
  if (!(probability > 0.0)) return false;
  // splitmix64 of (seed, index): a uniform number in [0, 1) per capture.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 < probability;
}

namespace {

namespace ch = perceptive::lcm_channels;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Receives JOINT_COMMAND into a single slot (the LCM thread of the runner is the caller's thread).
struct CommandInbox {
  perceptive_lcm::joint_command_t latest{};
  bool fresh = false;  // set on reception, cleared when taken
  double receive_s = 0.0;
  Clock::time_point t0;
  void onCommand(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::joint_command_t* msg) {
    latest = *msg;
    fresh = true;
    receive_s = secondsSince(t0);
  }
};

// Receives ELEVATION_MAP as raw buffers: only the fingerprint and the utime are read (nothing decoded).
struct MapInbox {
  std::int64_t newest_utime = -1;
  int received = 0;
  void onMap(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    std::int64_t utime = 0;
    if (!app::fingerprintIs(rbuf->data, rbuf->data_size, perceptive_lcm::elevation_map_t::getHash()) ||
        !app::peekInt64(rbuf->data, rbuf->data_size, app::kElevationMapUtimeOffset, utime)) {
      return;
    }
    ++received;
    newest_utime = std::max(newest_utime, utime);
  }
};

// Camera frames cast off the physics thread (real-time mode): the loop hands over a qpos snapshot,
// the worker runs mj_kinematics on its own mjData, casts, and publishes.
class CameraWorker {
 public:
  CameraWorker(const mjModel& m, DepthCamera& camera, lcm::LCM& lcm, double drift_z_mps, std::atomic<int>& published)
      : m_(m), camera_(camera), lcm_(lcm), drift_z_mps_(drift_z_mps), published_(published), d_(mj_makeData(&m)),
        qpos_(static_cast<std::size_t>(m.nq)), thread_([this] { run(); }) {}
  ~CameraWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  /// Returns false (frame skipped) if the previous frame is still being cast.
  bool request(const mjData& d) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || pending_ || busy_) return false;
    for (int i = 0; i < m_.nq; ++i) qpos_[static_cast<std::size_t>(i)] = d.qpos[i];
    time_ = d.time;
    pending_ = true;
    cv_.notify_one();
    return true;
  }
  /// The worker thread runs at nice 19 (setpriority succeeded).
  bool niced() const { return nice_ok_.load(); }

 private:
  void run() {
    // Lowest CFS weight for the ray casting (nice 19 on this thread only; Linux nice is per thread): on a
    // busy machine the physics thread wins the CPU, so a cloud is late rather than a physics period
    // (measured: with the worker at the default priority the overruns clustered in the 20 ms after each
    // capture request; docs/results.md).
    nice_ok_ = setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19) == 0;
    std::vector<double> qpos(qpos_.size());
    for (;;) {
      double t;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return pending_ || quit_; });
        if (quit_) return;
        qpos = qpos_;
        t = time_;
        pending_ = false;
        busy_ = true;
      }
      for (int i = 0; i < m_.nq; ++i) d_->qpos[i] = qpos[static_cast<std::size_t>(i)];
      mj_kinematics(&m_, d_.get());
      camera_.capture(*d_, frame_);
      toPointCloudMsg(frame_, std::llround(t * 1e6), drift_z_mps_ * t, msg_);
      lcm_.publish(ch::POINT_CLOUD, &msg_);
      published_.fetch_add(1);
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
    }
  }

  const mjModel& m_;
  DepthCamera& camera_;
  lcm::LCM& lcm_;
  double drift_z_mps_;
  std::atomic<int>& published_;
  MjDataPtr d_;
  std::vector<double> qpos_;
  double time_ = 0.0;
  bool pending_ = false;
  bool busy_ = false;
  bool quit_ = false;
  std::atomic<bool> nice_ok_{false};
  DepthFrame frame_;
  perceptive_lcm::point_cloud_t msg_{};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;  // last: starts after the other members exist
};

void addNs(timespec& t, std::int64_t ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

}  // namespace

void toPointCloudMsg(const DepthFrame& frame, std::int64_t utime, double drift_z_m,
                     perceptive_lcm::point_cloud_t& msg) {
  msg.utime = utime;
  msg.p_WS[0] = frame.p_WS.x();
  msg.p_WS[1] = frame.p_WS.y();
  msg.p_WS[2] = frame.p_WS.z() + drift_z_m;
  msg.quat_WS[0] = frame.q_WS.w();
  msg.quat_WS[1] = frame.q_WS.x();
  msg.quat_WS[2] = frame.q_WS.y();
  msg.quat_WS[3] = frame.q_WS.z();
  const std::size_t n = frame.points.size();
  msg.num_values = static_cast<std::int32_t>(3 * n);
  msg.xyz.resize(3 * n);  // flat layout (point_cloud_t.lcm); no allocation once the size was reached
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < 3; ++k) msg.xyz[3 * i + k] = frame.points[i][static_cast<int>(k)];
  }
}

void checkMapSync(const RunConfig& c) {
  if (!c.map_sync) return;
  const double period = 1.0 / c.camera.rate_hz;
  if (!(c.map_latency_s >= 0.0 && c.map_latency_s < period)) {
    throw ConfigError("map sync: map_latency_s: expected a value in [0, " + std::to_string(period) +
                      ") s (below the camera period 1 / rate_hz), got " + std::to_string(c.map_latency_s));
  }
  if (!(c.map_timeout_s > 0.0)) {
    throw ConfigError("map sync: map_timeout_s: expected a value > 0 s, got " + std::to_string(c.map_timeout_s));
  }
}

// The latest FOOTHOLDS and ELEVATION_MAP, decoded, for the observers (RunObserver).
struct DebugInbox {
  perceptive_lcm::footholds_t footholds{};
  perceptive_lcm::elevation_map_t map{};
  bool have_footholds = false;
  bool have_map = false;
  void onFootholds(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (footholds.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) >= 0) have_footholds = true;
  }
  void onMap(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!app::fingerprintIs(rbuf->data, rbuf->data_size, perceptive_lcm::elevation_map_t::getHash())) return;
    have_map = map.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) >= 0;
  }
  DebugInputs inputs() const {
    return DebugInputs{have_footholds ? &footholds : nullptr, have_map ? &map : nullptr};
  }
};

RunSummary runSimulation(SimCore& core, lcm::LCM& lcm, const RunConfig& config, const std::atomic<bool>* stop,
                         const std::vector<RunObserver*>& observers) {
  checkMapSync(config);
  TrialMonitorConfig monitor_config = config.monitor;
  monitor_config.period_s = core.controlPeriod();
  TrialMonitor monitor(monitor_config);
  std::unique_ptr<DepthCamera> camera;
  if (config.camera_enabled) camera = std::make_unique<DepthCamera>(core.model(), core.index(), config.camera);

  const Clock::time_point wall0 = Clock::now();
  CommandInbox inbox;
  inbox.t0 = wall0;
  lcm::Subscription* sub = lcm.subscribe(ch::JOINT_COMMAND, &CommandInbox::onCommand, &inbox);
  MapInbox maps;
  lcm::Subscription* map_sub = lcm.subscribe(ch::ELEVATION_MAP, &MapInbox::onMap, &maps);
  const bool map_sync = config.map_sync && config.lockstep && camera != nullptr;
  DebugInbox debug;
  bool want_footholds = false, want_map = false;
  for (const RunObserver* o : observers) {
    want_footholds = want_footholds || o->wantsFootholds();
    want_map = want_map || o->wantsMap();
  }
  lcm::Subscription* footholds_sub =
      want_footholds ? lcm.subscribe(ch::FOOTHOLDS, &DebugInbox::onFootholds, &debug) : nullptr;
  lcm::Subscription* debug_map_sub = want_map ? lcm.subscribe(ch::ELEVATION_MAP, &DebugInbox::onMap, &debug) : nullptr;
  std::int64_t pending_cloud_utime = -1;  // map_sync: the cloud whose map is awaited
  double pending_release_s = 0.0;         // its capture time + map_latency_s
  std::int64_t map_utime = -1;            // robot_state_t.map_utime of the states published

  RunSummary summary;
  summary.lockstep = config.lockstep;
  summary.map_sync = map_sync;
  summary.map_latency_s = config.map_latency_s;
  std::atomic<int> worker_published{0};
  std::unique_ptr<CameraWorker> worker;
  if (camera && !config.lockstep) {
    worker = std::make_unique<CameraWorker>(core.model(), *camera, lcm, core.config().drift_z_mps, worker_published);
  }
  DepthFrame frame;
  perceptive_lcm::point_cloud_t cloud_msg{};
  perceptive_lcm::robot_state_t state_msg{};
  perceptive_lcm::imu_t imu_msg{};
  const double camera_period = 1.0 / config.camera.rate_hz;
  std::int64_t next_capture = 0;  // index of the next capture time next_capture · camera_period

  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  const std::int64_t period_ns = std::llround(core.controlPeriod() * 1e9);
  bool interrupted = false;
  bool all_feet_down_seen = false;
  std::int64_t last_capture_tick = -1;

  for (;;) {
    const std::int64_t k = core.tick();
    if (!summary.walk_start_s) {  // the walking phase starts at the first lift-off after all four were down
      const std::array<bool, 4> feet = core.footContacts();
      const bool all_down = feet[0] && feet[1] && feet[2] && feet[3];
      if (all_down) {
        all_feet_down_seen = true;
      } else if (all_feet_down_seen) {
        summary.walk_start_s = core.time();
        summary.walk_start_xy = core.basePosition().head<2>();
      }
    }
    for (RunObserver* o : observers) o->onState(core, debug.inputs());
    const SimCore::BodyContact contact = core.bodyContact();
    const auto geomName = [&](int g) {
      const char* n = g >= 0 ? mj_id2name(&core.model(), mjOBJ_GEOM, g) : nullptr;
      return n != nullptr ? n : "unnamed";
    };
    const char* contact_name = contact.robot_geom >= 0 ? geomName(contact.robot_geom) : nullptr;
    if (monitor.update(k, core.basePosition(), core.baseRotation(), core.heightAboveTerrain(), contact_name) !=
        Outcome::kRunning) {
      if (contact.robot_geom >= 0 && monitor.outcome() == Outcome::kFall) {
        summary.failure_contact = RunSummary::FailureContact{geomName(contact.robot_geom),
                                                             geomName(contact.other_geom), contact.p_W,
                                                             core.footPositions(), contact.depth_m,
                                                             contact.foot_depth_m};
      }
      break;
    }
    if (stop != nullptr && stop->load()) {
      interrupted = true;
      break;
    }
    if (map_sync && pending_cloud_utime >= 0 && core.time() + 1e-9 >= pending_release_s) {
      // Do not advance past capture time + latency before the map of that cloud is here.
      const Clock::time_point wait0 = Clock::now();
      const Clock::time_point give_up =
          wait0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.map_timeout_s));
      while (maps.newest_utime < pending_cloud_utime && !(stop != nullptr && stop->load())) {
        const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - Clock::now()).count();
        if (remaining <= 0) break;
        if (lcm.handleTimeout(static_cast<int>(std::min<long long>(remaining, 100))) < 0) break;
      }
      summary.map_wait_max_ms = std::max(summary.map_wait_max_ms, 1e3 * secondsSince(wait0));
      if (maps.newest_utime >= pending_cloud_utime) {
        ++summary.maps_synced;
        map_utime = pending_cloud_utime;
      } else if (!(stop != nullptr && stop->load())) {
        ++summary.maps_missed;
        std::fprintf(stderr, "sim_anymal: no elevation map for the cloud of t = %.4f s within %.3f s (wall); "
                             "going on without it\n", 1e-6 * static_cast<double>(pending_cloud_utime),
                     config.map_timeout_s);
      }
      pending_cloud_utime = -1;
    }
    core.fillRobotState(state_msg);
    state_msg.map_utime = map_utime;
    core.fillImu(imu_msg);
    const Clock::time_point publish0 = Clock::now();
    lcm.publish(ch::ROBOT_STATE, &state_msg);
    lcm.publish(ch::IMU, &imu_msg);
    if (!config.lockstep) {
      const double publish_ms = 1e3 * std::chrono::duration<double>(Clock::now() - publish0).count();
      summary.state_publish_max_ms = std::max(summary.state_publish_max_ms, publish_ms);
      if (publish_ms > 1.0) ++summary.state_publish_over_1ms;
    }
    if (camera && core.time() + 1e-9 >= static_cast<double>(next_capture) * camera_period) {
      ++next_capture;
      last_capture_tick = k;
      if (worker) {
        if (worker->request(core.data())) {
          ++summary.camera_frames;
        } else {
          ++summary.camera_frames_skipped;
        }
      } else {
        camera->capture(core.data(), frame);
        ++summary.camera_frames;
        const bool dropped = cloudDropped(config.camera.seed, next_capture - 1, config.cloud_drop_probability);
        if (dropped) {
          ++summary.clouds_dropped;  // not published, and so not waited for
        } else {
          toPointCloudMsg(frame, state_msg.utime, core.config().drift_z_mps * core.time(), cloud_msg);
          lcm.publish(ch::POINT_CLOUD, &cloud_msg);
          ++summary.clouds_published;
        }
        if (map_sync && !dropped) {
          pending_cloud_utime = cloud_msg.utime;
          pending_release_s = core.time() + config.map_latency_s;
        }
      }
    }

    if (config.lockstep) {
      const Clock::time_point give_up =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.lockstep_timeout_s));
      bool answered = false;
      while (!answered) {
        const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - Clock::now()).count();
        if (remaining <= 0) break;
        if (lcm.handleTimeout(static_cast<int>(std::min<long long>(remaining, 100))) < 0) break;
        if (inbox.fresh) {
          inbox.fresh = false;
          answered = inbox.latest.state_seq == k;
        }
        if (stop != nullptr && stop->load()) break;
      }
      if (!answered) {
        if (stop != nullptr && stop->load()) {
          interrupted = true;
        } else {
          monitor.setControllerTimeout();
        }
        break;
      }
      core.setCommand(inbox.latest, inbox.receive_s);
      core.step(secondsSince(wall0));
    } else {
      while (lcm.handleTimeout(0) > 0) {
      }
      if (inbox.fresh) {
        inbox.fresh = false;
        core.setCommand(inbox.latest, inbox.receive_s);
      }
      core.step(secondsSince(wall0));
      addNs(deadline, period_ns);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > deadline.tv_sec || (now.tv_sec == deadline.tv_sec && now.tv_nsec > deadline.tv_nsec)) {
        ++summary.realtime_overruns;  // this period's work ended after its deadline
        if (last_capture_tick >= 0) {
          const std::int64_t since = std::min<std::int64_t>(k - last_capture_tick, 8);
          ++summary.overruns_since_capture[static_cast<std::size_t>(since)];
        }
      }
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
      }
    }
  }
  if (worker) summary.camera_worker_niced = worker->niced();
  worker.reset();  // joins: a frame being cast is still published
  if (camera && !config.lockstep) summary.clouds_published = worker_published.load();
  while (lcm.handleTimeout(0) > 0) {  // maps still queued
  }
  summary.maps_received = maps.received;
  lcm.unsubscribe(map_sub);
  lcm.unsubscribe(sub);
  if (footholds_sub != nullptr) lcm.unsubscribe(footholds_sub);
  if (debug_map_sub != nullptr) lcm.unsubscribe(debug_map_sub);

  summary.outcome = monitor.outcome();
  summary.failure_reason = monitor.failureReason();
  if (interrupted) {
    summary.outcome = Outcome::kTimeout;
    summary.failure_reason = "interrupted";
  }
  summary.sim_time_s = core.time();
  summary.final_base = core.basePosition();
  summary.distance_m = (summary.final_base.head<2>() - config.start.p_WB.head<2>()).norm();
  summary.mean_velocity_overall_mps = summary.sim_time_s > 0.0 ? summary.distance_m / summary.sim_time_s : 0.0;
  if (summary.walk_start_s && summary.sim_time_s > *summary.walk_start_s) {
    summary.mean_velocity_mps = (summary.final_base.head<2>() - summary.walk_start_xy).norm() /
                                (summary.sim_time_s - *summary.walk_start_s);
  }
  summary.start = config.start;
  summary.goal = config.monitor.goal_xy;
  summary.watchdog_trips = core.watchdogTrips();
  summary.wall_time_s = secondsSince(wall0);
  summary.ticks = core.tick();
  summary.mujoco_warnings = core.warningCount();
  summary.mujoco_warning_text = core.warningText();
  return summary;
}

app::Json summaryJson(const RunSummary& s) {
  using app::Json;
  const auto optional = [](const std::optional<double>& x) { return x ? Json(*x) : Json(nullptr); };
  Json j = Json::object();
  j["success"] = s.outcome == Outcome::kGoal;
  j["outcome"] = outcomeName(s.outcome);
  j["failure_reason"] = s.failure_reason;
  j["time_mode"] = s.lockstep ? "lockstep" : "realtime";
  j["sim_time_s"] = s.sim_time_s;
  j["distance_m"] = s.distance_m;
  j["duration_s"] = s.sim_time_s;
  j["mean_velocity_mps"] = optional(s.mean_velocity_mps);
  j["mean_velocity_overall_mps"] = s.mean_velocity_overall_mps;
  j["walk_start_s"] = optional(s.walk_start_s);
  j["walk_start_base"] = s.walk_start_s ? Json::array({s.walk_start_xy.x(), s.walk_start_xy.y()}) : Json(nullptr);
  j["start"] = Json::array({s.start.p_WB.x(), s.start.p_WB.y(), s.start.p_WB.z(), s.start.yaw});
  j["goal"] = Json::array({s.goal.x(), s.goal.y()});
  j["final_base"] = Json::array({s.final_base.x(), s.final_base.y(), s.final_base.z()});
  j["watchdog_trips"] = s.watchdog_trips;
  j["wall_time_s"] = s.wall_time_s;
  j["camera_frames"] = s.camera_frames;
  j["camera_frames_skipped"] = s.camera_frames_skipped;
  j["realtime_overruns"] = s.lockstep ? Json(nullptr) : Json(s.realtime_overruns);  // lockstep: no deadline
  j["ticks"] = s.ticks;
  j["mujoco_warnings"] = s.mujoco_warnings;
  j["mujoco_warning_text"] = s.mujoco_warning_text;
  j["clouds_published"] = s.clouds_published;
  j["clouds_dropped"] = s.clouds_dropped;
  if (s.lockstep) {
    j["realtime_diagnostics"] = nullptr;
  } else {
    j["realtime_diagnostics"] = {{"camera_worker_niced", s.camera_worker_niced},
                                 {"overruns_since_capture", s.overruns_since_capture},
                                 {"state_publish_max_ms", s.state_publish_max_ms},
                                 {"state_publish_over_1ms", s.state_publish_over_1ms}};
  }
  j["maps_received"] = s.maps_received;
  if (s.map_sync) {
    j["map_sync"] = {{"latency_s", s.map_latency_s},
                     {"synced", s.maps_synced},
                     {"missed", s.maps_missed},
                     {"wait_max_ms", s.map_wait_max_ms}};
  } else {
    j["map_sync"] = nullptr;
  }
  if (s.failure_contact) {
    const auto& c = *s.failure_contact;
    Json feet = Json::array();
    for (const auto& p : c.p_W_feet) feet.push_back(Json::array({p.x(), p.y(), p.z()}));
    j["failure_contact"] = {{"robot_geom", c.robot_geom},
                            {"other_geom", c.other_geom},
                            {"p_W", Json::array({c.p_W.x(), c.p_W.y(), c.p_W.z()})},
                            {"p_W_feet", feet},
                            {"depth_m", c.depth_m},
                            {"foot_depth_m", c.foot_depth_m >= 0.0 ? Json(c.foot_depth_m) : Json(nullptr)}};
  } else {
    j["failure_contact"] = nullptr;
  }
  return j;
}

}  // namespace perceptive::sim
