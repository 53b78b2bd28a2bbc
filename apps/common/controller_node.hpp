#pragma once
/// \file
/// The perceptive_controller's LCM node: subscribes ROBOT_STATE and answers with JOINT_COMMAND, in one
/// of the protocol's two time modes.
///  * Lockstep: event driven — each received state runs one tick in the LCM handler and publishes the
///    command at once (state_seq = that state's seq). No deadline, so no overruns: the stats count the
///    ticks whose compute+publish exceeded a period (ticks_over_period). A LockstepPlanner, if given,
///    solves the ZMP plan between ticks (before and after each tick, untimed).
///  * Real time: a dedicated thread ticks at 1/period with absolute-time sleeps (clock_nanosleep,
///    TIMER_ABSTIME, CLOCK_MONOTONIC) on the latest state handed over lock-free by the LCM thread; it
///    never blocks on LCM. SCHED_FIFO and CPU pinning when permitted. Overrun = compute+publish longer
///    than a period or a start later than one period (the schedule then re-phases instead of bursting).
/// The caller pumps LCM (lcm::LCM::handleTimeout) on its own thread in both modes.
///
/// Elevation map (setMapHandoff, perceptive pipeline; issue #11): ELEVATION_MAP is received as a raw
/// buffer on the LCM thread, size-checked before decoding and staged in the MapHandoff (map_handoff.hpp).
///  * Real time: each staged map is handed over at once; the loop's tick takes the latest.
///  * Lockstep: a map is handed over exactly at the first state whose map_utime equals its utime (the
///    simulator sets map_utime once the cloud's capture time plus the mapping latency has passed and it
///    has received the map itself), so the controller starts using it at the same tick in every run. A
///    state whose map_utime is newer than the map handed over, while that map has not arrived here yet,
///    is held: its tick runs inside the map handler when the map arrives, or from poll() after
///    map_timeout_s of wall-clock time without it (counted in mapsMissing(); the tick then uses the older
///    map). The handler never calls LCM recursively.
/// Staleness: after every tick that acquired a map, tick time − map utime is recorded (simulated time in
/// lockstep).
#include <perceptive_lcm/robot_state_t.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "control_tick.hpp"
#include "latency_stats.hpp"
#include "map_handoff.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/common/latest_value.hpp"

namespace perceptive::app {

/// Called after every control tick (lockstep and real time) on the tick's thread, with the tick's state;
/// e.g. debug publishers (footholds_publisher.hpp). Must not allocate, block or throw.
class TickListener {
 public:
  virtual ~TickListener() = default;
  virtual void afterTick(const perceptive_lcm::robot_state_t& state) noexcept = 0;
};

/// Scheduling wishes of the real-time thread.
struct RealtimeOptions {
  int cpu = -1;           ///< CPU to pin the thread to, -1: no pinning
  int fifo_priority = 80; ///< SCHED_FIFO priority (1..99), 0: keep the default scheduler
};

class ControllerNode {
 public:
  /// `lcm`, `controller` must outlive the node. period_s > 0 (1 / control_rate). `time_mode` is the mode
  /// the caller starts (startLockstep / startRealtime); the statistics report by it.
  ControllerNode(lcm::LCM& lcm, Controller& controller, const OperatorCommand& command, double period_s,
                 TimeMode time_mode);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  /// Subscribes ROBOT_STATE; each state runs a tick inside lcm.handle*(). Call once. `planner` (may be
  /// null: a controller without a ZMP plan) runs its beforeTick()/afterTick() around every tick, so the
  /// plan requested at tick k is solved between ticks and usable at tick k + L (LockstepPlanner); it must
  /// outlive the node.
  void startLockstep(LockstepPlanner* planner = nullptr);
  /// Subscribes ROBOT_STATE (the handler only stores the latest state) and starts the tick thread.
  /// Returns a human-readable line about the scheduling obtained (SCHED_FIFO / pinning or why not).
  std::string startRealtime(const RealtimeOptions& options);
  /// Stops the tick thread (if any) and unsubscribes. Idempotent.
  void stop();
  /// Map input: ELEVATION_MAP is subscribed by startLockstep/startRealtime (call this before them).
  /// `handoff` must outlive the node and be the controller's TerrainSource. map_timeout_s > 0: lockstep
  /// wall-clock wait for a map a state asks for.
  void setMapHandoff(MapHandoff* handoff, double map_timeout_s);
  /// Runs `listener` (may be null; must outlive the node) after every tick. Call before startLockstep /
  /// startRealtime.
  void setTickListener(TickListener* listener) { listener_ = listener; }
  /// Lockstep: call after every lcm.handle*(); runs a held tick once its map is map_timeout_s overdue.
  /// Both modes: prints the first fault of each kind the tick handled (reportFaults).
  void poll();
  /// Prints (stderr, one line each) the faults of the tick seen for the first time since the last call,
  /// and the first bad map of each kind (corrupt cells repaired, wrong size, undecodable; the map's LCM
  /// handler runs on the caller's thread). Never call it from the tick's thread in real time.
  void reportFaults();
  /// The tick's policy on repeated states (before start*).
  void setStalePolicy(const ControlTick::StalePolicy& policy) { tick_.setStalePolicy(policy); }

  const LoopStats& stats() const { return stats_; }
  const ControlTick& tick() const { return tick_; }
  /// States that failed to decode (wrong type or truncated).
  std::uint64_t decodeErrors() const { return decode_errors_.load(); }
  std::uint64_t publishErrors() const { return sink_.errors(); }
  std::uint64_t statesReceived() const { return states_received_.load(); }
  bool realtimeFifo() const { return fifo_ok_; }
  /// Lockstep: maps a state asked for that did not arrive within map_timeout_s.
  std::uint64_t mapsMissing() const { return maps_missing_; }
  /// Lockstep: states held until their map arrived, and the longest hold [ms of wall-clock time].
  std::uint64_t mapWaits() const { return map_waits_; }
  double mapWaitMaxMs() const { return map_wait_max_ms_; }
  /// Map age at each tick that had a map: tick utime − map utime, recorded in µs.
  const LatencyHistogram& mapStaleness() const { return staleness_; }
  /// The map statistics as JSON: received, rejected_size, decode_errors, rejected_geometry,
  /// handed_over, missing, ticks_with_map, staleness_s {p50, max} (null without samples),
  /// wait_ms {waits, max} (lockstep, wall clock).
  Json mapJson() const;
  bool realtimePinned() const { return pinned_ok_; }

 private:
  void onStateLockstep(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onStateRealtime(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void realtimeLoop();
  void onMap(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void runLockstepTick(const perceptive_lcm::robot_state_t& state);
  void recordStaleness(std::int64_t state_utime, std::uint64_t acquires_before) noexcept;

  lcm::LCM& lcm_;
  LoopStats stats_;
  ControlTick tick_;
  LcmCommandSink sink_;
  double period_us_;
  std::int64_t period_ns_;
  lcm::Subscription* subscription_ = nullptr;
  lcm::Subscription* map_subscription_ = nullptr;
  MapHandoff* map_ = nullptr;
  TickListener* listener_ = nullptr;
  double map_timeout_s_ = 5.0;
  bool lockstep_ = false;
  bool held_ = false;                              // lockstep: held_state_ waits for its map
  perceptive_lcm::robot_state_t held_state_{};
  std::int64_t held_since_ns_ = 0;
  std::int64_t given_up_utime_ = -1;               // a map_utime whose map was declared missing
  std::uint64_t maps_missing_ = 0;
  // reportFaults: bad maps already reported (once each: corrupt cells, wrong size, undecodable).
  bool reported_cells_ = false, reported_size_ = false, reported_decode_ = false;
  std::uint64_t map_waits_ = 0;
  double map_wait_max_ms_ = 0.0;
  std::uint64_t ticks_with_map_ = 0;
  LatencyHistogram staleness_{100.0, 2.0e6};       // 0.1 ms bins up to 2 s
  LockstepPlanner* lockstep_planner_ = nullptr;
  perceptive_lcm::robot_state_t lockstep_state_{};
  LatestValue<perceptive_lcm::robot_state_t> latest_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> decode_errors_{0};
  std::atomic<std::uint64_t> states_received_{0};
  std::thread thread_;
  bool fifo_ok_ = false;
  bool pinned_ok_ = false;
};

}  // namespace perceptive::app
