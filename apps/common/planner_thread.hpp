#pragma once
/// \file
/// The real-time side of the one planning path: a thread that runs LocomotionController::planOnce()
/// beside the 400 Hz loop, and a wall-clock deadline for each solve. The library never plans inside a
/// tick (control/locomotion_controller.hpp); in lockstep the same planOnce() runs between ticks through
/// LockstepPlanner instead.
///
/// Deadline: Ipopt 3.11 only knows a CPU-time limit, and counts the whole process's CPU time, so it is
/// kept as a backstop; the deadline is enforced here on the steady clock: a watchdog thread waits until
/// the solve's start + deadline and, if the solve is still running, calls requestPlannerStop() (Ipopt
/// stops at its next iteration, kTimeLimit, the previous plan stays). A stop that fires just as the solve
/// ends is withdrawn (clearPlannerStop) so it cannot cut the next solve short.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "latency_stats.hpp"
#include "perceptive/control/locomotion_controller.hpp"

namespace perceptive::app {

class PlannerThread {
 public:
  /// Starts the planner and watchdog threads. `controller` must outlive this object. deadline_s > 0.
  /// poll_s: how long the planner sleeps when there is no new request (it bounds the hand-off latency).
  PlannerThread(LocomotionController& controller, double deadline_s, double poll_s = 1e-3);
  ~PlannerThread();
  PlannerThread(const PlannerThread&) = delete;
  PlannerThread& operator=(const PlannerThread&) = delete;

  /// Stops both threads (a running solve is asked to stop). Idempotent.
  void stop();

  /// Figures (read after stop()).
  std::uint64_t solves() const { return solves_; }
  std::uint64_t failures() const { return failures_; }
  std::uint64_t deadlineStops() const { return deadline_stops_; }
  /// Wall time of each planOnce() that solved or failed [µs] (a solve cut short by stop() is not counted).
  const LatencyHistogram& solveTimes() const { return solve_us_; }

 private:
  using Clock = std::chrono::steady_clock;
  void plannerLoop();
  void watchdogLoop();

  LocomotionController& controller_;
  const Clock::duration deadline_;
  const Clock::duration poll_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool armed_ = false;            // guarded by mutex_
  bool fired_ = false;            // guarded by mutex_
  Clock::time_point expiry_{};    // guarded by mutex_
  std::uint64_t solves_ = 0, failures_ = 0, deadline_stops_ = 0;
  LatencyHistogram solve_us_{1.0, 200000.0};
  std::thread watchdog_;
  std::thread planner_;
};

}  // namespace perceptive::app
