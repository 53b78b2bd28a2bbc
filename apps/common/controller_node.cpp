#include "controller_node.hpp"

#include <cstdio>

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <future>
#include <sstream>

#include "app_util.hpp"
#include "channels.hpp"

namespace perceptive::app {

namespace {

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

void ControllerNode::setMapHandoff(MapHandoff* handoff, double map_timeout_s) {
  map_ = handoff;
  map_timeout_s_ = map_timeout_s;
}

void ControllerNode::startLockstep(LockstepPlanner* planner) {
  lockstep_planner_ = planner;
  lockstep_ = true;
  subscription_ = lcm_.subscribe(lcm_channels::ROBOT_STATE, &ControllerNode::onStateLockstep, this);
  if (map_ != nullptr) map_subscription_ = lcm_.subscribe(lcm_channels::ELEVATION_MAP, &ControllerNode::onMap, this);
}

void ControllerNode::recordStaleness(std::int64_t state_utime, std::uint64_t acquires_before) noexcept {
  if (map_ == nullptr || map_->acquires() == acquires_before || map_->acquiredUtime() < 0) return;
  ++ticks_with_map_;
  staleness_.add(static_cast<double>(state_utime - map_->acquiredUtime()));
}

void ControllerNode::runLockstepTick(const perceptive_lcm::robot_state_t& state) {
  if (lockstep_planner_ != nullptr) lockstep_planner_->beforeTick();  // between ticks: not timed
  const std::uint64_t acquires = map_ != nullptr ? map_->acquires() : 0;
  const double compute_us = tick_.run(state, sink_);
  stats_.recordTick(compute_us, 0.0, period_us_);
  recordStaleness(state.utime, acquires);
  if (listener_ != nullptr) listener_->afterTick(state);
  if (lockstep_planner_ != nullptr) lockstep_planner_->afterTick();
}

void ControllerNode::onStateLockstep(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  if (lockstep_state_.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
    ++decode_errors_;
    return;
  }
  ++states_received_;
  if (map_ != nullptr && held_) {
    // The simulator waits for our answer, so a new state while one is held means the held one was
    // given up by the simulator (it restarted or timed out): forget it.
    held_ = false;
  }
  const std::int64_t wanted = lockstep_state_.map_utime;
  if (map_ != nullptr && wanted > map_->handedUtime() && wanted != given_up_utime_) {
    if (map_->stagedUtime() == wanted) {
      map_->handOver();
    } else {
      held_ = true;  // the tick runs when the map arrives (onMap) or from poll() after the timeout
      held_state_ = lockstep_state_;
      held_since_ns_ = steadyNowNs();
      return;
    }
  }
  runLockstepTick(lockstep_state_);
}

void ControllerNode::onMap(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  if (!map_->receive(rbuf->data, rbuf->data_size)) return;
  if (!lockstep_) {
    map_->handOver();  // real time: the latest map, at once
    return;
  }
  if (held_ && map_->stagedUtime() == held_state_.map_utime) {
    map_->handOver();
    held_ = false;
    ++map_waits_;
    map_wait_max_ms_ = std::max(map_wait_max_ms_, 1e-6 * static_cast<double>(steadyNowNs() - held_since_ns_));
    runLockstepTick(held_state_);
  }
}

void ControllerNode::reportFaults() {
  const std::uint32_t bits = stats_.takeUnreportedFaults();
  for (std::size_t f = 0; f < static_cast<std::size_t>(TickFault::kCount); ++f) {
    if ((bits & (1u << f)) == 0) continue;
    const auto kind = static_cast<TickFault>(f);
    std::fprintf(stderr, "controller: %s at tick %llu (handled safely; further ones are only counted)\n",
                 tickFaultName(kind), static_cast<unsigned long long>(stats_.faultFirstTick(kind)));
  }
  if (map_ == nullptr) return;
  const MapHandoffCounters& c = map_->counters();
  const auto once = [](bool& done, std::uint64_t count, const char* what) {
    reportFirst(done, count,
                std::string("controller: ELEVATION_MAP: ") + what + " (handled safely; further ones are only counted)");
  };
  once(reported_cells_, c.cells_sanitized, "corrupt cells made unknown or repaired (map.cells_sanitized)");
  once(reported_size_, c.rejected_size, "a map not of the configured grid, dropped before decoding (map.rejected_size)");
  once(reported_decode_, c.decode_errors, "a truncated or foreign message, dropped (map.decode_errors)");
}

void ControllerNode::poll() {
  reportFaults();
  if (!held_) return;
  if (1e-9 * static_cast<double>(steadyNowNs() - held_since_ns_) < map_timeout_s_) return;
  held_ = false;
  ++maps_missing_;
  given_up_utime_ = held_state_.map_utime;
  runLockstepTick(held_state_);  // without the map it asked for: the previous one stays in use
}

Json ControllerNode::mapJson() const {
  Json j = Json::object();
  if (map_ == nullptr) return j;
  const MapHandoffCounters& c = map_->counters();
  j["received"] = c.received;
  j["rejected_size"] = c.rejected_size;
  j["decode_errors"] = c.decode_errors;
  j["rejected_geometry"] = c.rejected_geometry;
  j["handed_over"] = c.handed_over;
  j["cells_sanitized"] = c.cells_sanitized;  // issue #15: corrupt cells made unknown or repaired
  j["missing"] = maps_missing_;
  j["ticks_with_map"] = ticks_with_map_;
  const bool any = staleness_.count() > 0;
  j["staleness_s"] = {{"p50", any ? Json(1e-6 * staleness_.percentile(50.0)) : Json(nullptr)},
                      {"max", any ? Json(1e-6 * staleness_.max()) : Json(nullptr)}};
  j["wait_ms"] = {{"waits", map_waits_}, {"max", map_wait_max_ms_}};
  return j;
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
  if (map_ != nullptr) map_subscription_ = lcm_.subscribe(lcm_channels::ELEVATION_MAP, &ControllerNode::onMap, this);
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
      const std::uint64_t acquires = map_ != nullptr ? map_->acquires() : 0;
      const double compute_us = tick_.run(latest_.read(), sink_);
      stats_.recordTick(compute_us, 1e-3 * static_cast<double>(late_ns), period_us_);
      recordStaleness(latest_.read().utime, acquires);
      if (listener_ != nullptr) listener_->afterTick(latest_.read());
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
  if (map_subscription_ != nullptr) {
    lcm_.unsubscribe(map_subscription_);
    map_subscription_ = nullptr;
  }
}

}  // namespace perceptive::app
