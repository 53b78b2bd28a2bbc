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
#include <perceptive_lcm/robot_state_t.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "control_tick.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/common/latest_value.hpp"

namespace perceptive::app {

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

  const LoopStats& stats() const { return stats_; }
  const ControlTick& tick() const { return tick_; }
  /// States that failed to decode (wrong type or truncated).
  std::uint64_t decodeErrors() const { return decode_errors_.load(); }
  std::uint64_t publishErrors() const { return sink_.errors(); }
  std::uint64_t statesReceived() const { return states_received_.load(); }
  bool realtimeFifo() const { return fifo_ok_; }
  bool realtimePinned() const { return pinned_ok_; }

 private:
  void onStateLockstep(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onStateRealtime(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void realtimeLoop();

  lcm::LCM& lcm_;
  LoopStats stats_;
  ControlTick tick_;
  LcmCommandSink sink_;
  double period_us_;
  std::int64_t period_ns_;
  lcm::Subscription* subscription_ = nullptr;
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
