#include "planner_thread.hpp"

namespace perceptive::app {

PlannerThread::PlannerThread(LocomotionController& controller, double deadline_s, double poll_s)
    : controller_(controller),
      deadline_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s))),
      poll_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(poll_s))) {
  watchdog_ = std::thread([this] { watchdogLoop(); });
  planner_ = std::thread([this] { plannerLoop(); });
}

PlannerThread::~PlannerThread() { stop(); }

void PlannerThread::stop() {
  stop_.store(true);
  controller_.requestPlannerStop();
  cv_.notify_all();
  if (planner_.joinable()) planner_.join();
  cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  controller_.clearPlannerStop();  // the controller may get another planner later
}

void PlannerThread::plannerLoop() {
  while (!stop_.load()) {
    if (!controller_.planRequestPending()) {
      std::this_thread::sleep_for(poll_);
      continue;
    }
    const Clock::time_point start = Clock::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      armed_ = true;
      fired_ = false;
      expiry_ = start + deadline_;
    }
    cv_.notify_all();
    const LocomotionController::PlanOnceResult r = controller_.planOnce();
    bool fired;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      armed_ = false;
      fired = fired_;
    }
    // Ipopt clears a stop it obeyed; one that arrived after the solve had ended is withdrawn here (the
    // watchdog cannot fire any more: it is disarmed under the same lock).
    if (fired && !stop_.load()) controller_.clearPlannerStop();
    if (r == LocomotionController::PlanOnceResult::kNoRequest) continue;
    if (stop_.load()) break;  // stopped by stop(), not by its deadline: not counted
    solve_us_.add(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    if (r == LocomotionController::PlanOnceResult::kSolved) {
      ++solves_;
    } else {
      ++failures_;
    }
  }
}

void PlannerThread::watchdogLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_.load()) {
    if (!armed_) {
      cv_.wait(lock, [this] { return armed_ || stop_.load(); });
      continue;
    }
    const Clock::time_point expiry = expiry_;
    if (cv_.wait_until(lock, expiry, [this, expiry] { return !armed_ || expiry_ != expiry || stop_.load(); })) {
      continue;  // disarmed or re-armed in time
    }
    controller_.requestPlannerStop();  // the solve is still running past its deadline
    fired_ = true;
    armed_ = false;
    ++deadline_stops_;
  }
}

}  // namespace perceptive::app
