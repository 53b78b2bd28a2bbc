#include "controller_node.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <future>
#include <sstream>

#include "channels.hpp"

namespace perceptive::app {

namespace {

std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

}  // namespace

ControllerNode::ControllerNode(lcm::LCM& lcm, Controller& controller, const OperatorCommand& command,
                               double period_s, TimeMode time_mode)
    : lcm_(lcm),
      stats_(time_mode, steadyNowNs),
      tick_(controller, stats_, steadyNowNs),
      sink_(lcm.getUnderlyingLCM()),
      period_us_(period_s * 1e6),
      period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))) {
  tick_.setOperatorCommand(command);
}

ControllerNode::~ControllerNode() { stop(); }

void ControllerNode::startLockstep(LockstepPlanner* planner) {
  lockstep_planner_ = planner;
  subscription_ = lcm_.subscribe(lcm_channels::ROBOT_STATE, &ControllerNode::onStateLockstep, this);
}

void ControllerNode::onStateLockstep(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  if (lockstep_state_.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
    ++decode_errors_;
    return;
  }
  ++states_received_;
  if (lockstep_planner_ != nullptr) lockstep_planner_->beforeTick();  // between ticks: not timed
  const double compute_us = tick_.run(lockstep_state_, sink_);
  stats_.recordTick(compute_us, 0.0, period_us_);
  if (lockstep_planner_ != nullptr) lockstep_planner_->afterTick();
}

void ControllerNode::onStateRealtime(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  perceptive_lcm::robot_state_t& slot = latest_.writeSlot();
  if (slot.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
    ++decode_errors_;
    return;
  }
  ++states_received_;
  latest_.publish();
}

std::string ControllerNode::startRealtime(const RealtimeOptions& options) {
  subscription_ = lcm_.subscribe(lcm_channels::ROBOT_STATE, &ControllerNode::onStateRealtime, this);
  std::promise<std::string> setup;
  std::future<std::string> setup_done = setup.get_future();
  thread_ = std::thread([this, options, &setup] {
    std::ostringstream msg;
    if (options.fifo_priority > 0) {
      sched_param sp{};
      sp.sched_priority = options.fifo_priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
      fifo_ok_ = err == 0;
      if (fifo_ok_) {
        msg << "SCHED_FIFO priority " << options.fifo_priority;
      } else {
        msg << "SCHED_FIFO not permitted (" << std::strerror(err)
            << "; needs root, CAP_SYS_NICE or an rtprio limit), running with the default scheduler";
      }
    } else {
      msg << "default scheduler (SCHED_FIFO not requested)";
    }
    if (options.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(options.cpu, &set);
      const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      pinned_ok_ = err == 0;
      if (pinned_ok_) {
        msg << ", pinned to CPU " << options.cpu;
      } else {
        msg << ", pinning to CPU " << options.cpu << " failed (" << std::strerror(err) << "), not pinned";
      }
    } else {
      msg << ", not pinned (no --cpu)";
    }
    setup.set_value(msg.str());
    realtimeLoop();
  });
  return setup_done.get();
}

void ControllerNode::realtimeLoop() {
  bool have_state = false;
  std::int64_t next = monotonicNs();
  while (!stop_.load(std::memory_order_relaxed)) {
    next += period_ns_;
    const timespec ts = toTimespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t start = monotonicNs();
    const std::int64_t late_ns = start - next;
    have_state = latest_.fetch() || have_state;
    if (!have_state) {
      stats_.recordNoState();
    } else {
      const double compute_us = tick_.run(latest_.read(), sink_);
      stats_.recordTick(compute_us, 1e-3 * static_cast<double>(late_ns), period_us_);
    }
    // More than a period behind: count it (above) and re-phase rather than run a burst of ticks.
    if (late_ns > period_ns_) next = start;
  }
}

void ControllerNode::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (subscription_ != nullptr) {
    lcm_.unsubscribe(subscription_);
    subscription_ = nullptr;
  }
}

}  // namespace perceptive::app
