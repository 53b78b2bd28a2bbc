#include "control_tick.hpp"

#include <lcm/lcm.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "channels.hpp"
#include "lcm_convert.hpp"

namespace perceptive::app {

std::int64_t steadyNowNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

const char* timeModeName(TimeMode mode) noexcept { return mode == TimeMode::kLockstep ? "lockstep" : "realtime"; }

// ---------------------------------------------------------------------------------------------------

LcmCommandSink::LcmCommandSink(lcm_t* lcm)
    : lcm_(lcm), buffer_(static_cast<std::size_t>(perceptive_lcm::joint_command_t().getEncodedSize())) {}

void LcmCommandSink::publish(const perceptive_lcm::joint_command_t& msg) noexcept {
  const int n = msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  if (n < 0 || lcm_publish(lcm_, lcm_channels::JOINT_COMMAND, buffer_.data(), static_cast<unsigned>(n)) != 0) {
    ++errors_;
  }
}

// ---------------------------------------------------------------------------------------------------

LoopStats::LoopStats(TimeMode mode, NowFn now) : mode_(mode), now_(now) {
  names_.reserve(kMaxStages);
  stages_.reserve(kMaxStages);
  addStage("decode");
  addStage("update");
  addStage("encode_publish");
}

int LoopStats::addStage(const std::string& name) {
  if (static_cast<int>(stages_.size()) >= kMaxStages) {
    throw std::length_error("LoopStats::addStage('" + name + "'): at most " + std::to_string(kMaxStages) +
                            " stages");
  }
  names_.push_back(name);
  stages_.emplace_back();
  return static_cast<int>(stages_.size()) - 1;
}

void LoopStats::begin(int id) noexcept {
  if (id >= 0 && id < static_cast<int>(stages_.size())) begin_ns_[static_cast<std::size_t>(id)] = now_();
}

void LoopStats::end(int id) noexcept {
  if (id >= 0 && id < static_cast<int>(stages_.size())) {
    recordStage(id, 1e-3 * static_cast<double>(now_() - begin_ns_[static_cast<std::size_t>(id)]));
  }
}

void LoopStats::recordStage(int id, double us) noexcept {
  if (id >= 0 && id < static_cast<int>(stages_.size())) stages_[static_cast<std::size_t>(id)].add(us);
}

void LoopStats::recordTick(double compute_us, double late_us, double period_us) noexcept {
  tick_.add(compute_us);
  const bool over = compute_us > period_us;
  const bool late = late_us > period_us;
  if (over) ++ticks_over_period_;
  if (late) ++late_starts_;
  if (over || late) ++overruns_;
}

void LoopStats::recordStatus(ControlStatus status) noexcept {
  const auto i = static_cast<std::size_t>(status);
  if (i < status_counts_.size()) ++status_counts_[i];
}

namespace {
Json percentiles(const LatencyHistogram& h, bool with_p99) {
  Json j = Json::object();
  j["p50"] = h.percentile(50.0);
  if (with_p99) j["p99"] = h.percentile(99.0);
  j["max"] = h.max();
  return j;
}
}  // namespace

Json LoopStats::toJson() const {
  Json j = Json::object();
  j["time_mode"] = timeModeName(mode_);
  j["ticks"] = ticks();
  j["control_tick_us"] = percentiles(tick_, true);
  j["ticks_over_period"] = ticks_over_period_;
  if (mode_ == TimeMode::kRealtime) {  // lockstep has no deadline to overrun
    j["overruns"] = overruns_;
    j["late_starts"] = late_starts_;
  }
  j["stale_state_ticks"] = stale_state_ticks_;
  j["no_state_ticks"] = no_state_ticks_;
  Json faults = Json::object();  // issue #15: {kind: {count, first_tick}}, first_tick null if none
  for (std::size_t f = 0; f < faults_.size(); ++f) {
    faults[tickFaultName(static_cast<TickFault>(f))] = {
        {"count", faults_[f].count}, {"first_tick", faults_[f].count > 0 ? Json(faults_[f].first_tick) : Json(nullptr)}};
  }
  j["faults"] = std::move(faults);
  Json stages = Json::object();
  j["foothold_search_us"] = nullptr;  // no foothold search ran (blind, or no provider): no figure, not 0
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    stages[names_[i]] = percentiles(stages_[i], true);
    if (names_[i] == "foothold_search" && stages_[i].count() > 0) j["foothold_search_us"] = stages[names_[i]];
  }
  j["stages_us"] = std::move(stages);
  j["map_update_ms"] = nullptr;  // the mapper's figure (run_trial takes it from the mapper)
  Json counts = Json::object();
  counts["ok"] = statusCount(ControlStatus::kOk);
  counts["solver_failed"] = statusCount(ControlStatus::kSolverFailed);
  counts["invalid_state"] = statusCount(ControlStatus::kInvalidState);
  j["controller_status_counts"] = std::move(counts);
  return j;
}

std::string LoopStats::summaryText() const {
  std::ostringstream os;
  char line[160];
  std::snprintf(line, sizeof line, "%-16s %10s %10s %10s %10s\n", "stage [us]", "p50", "p99", "max", "count");
  os << line;
  const auto row = [&](const std::string& name, const LatencyHistogram& h) {
    std::snprintf(line, sizeof line, "%-16s %10.1f %10.1f %10.1f %10llu\n", name.c_str(), h.percentile(50.0),
                  h.percentile(99.0), h.max(), static_cast<unsigned long long>(h.count()));
    os << line;
  };
  for (std::size_t i = 0; i < stages_.size(); ++i) row(names_[i], stages_[i]);
  row("control_tick", tick_);
  os << timeModeName(mode_) << ": ticks " << ticks() << ", ticks over period " << ticks_over_period_;
  if (mode_ == TimeMode::kRealtime) {
    os << ", overruns " << overruns_ << " (late starts " << late_starts_ << ")";
  } else {
    os << " (compute+publish > one period; lockstep has no deadline, so no overruns)";
  }
  os << ", stale " << stale_state_ticks_ << ", status ok/solver_failed/invalid_state "
     << statusCount(ControlStatus::kOk) << "/" << statusCount(ControlStatus::kSolverFailed) << "/"
     << statusCount(ControlStatus::kInvalidState) << "\n";
  return os.str();
}

// ---------------------------------------------------------------------------------------------------

const char* tickFaultName(TickFault f) {
  switch (f) {
    case TickFault::kInvalidState: return "invalid_state";
    case TickFault::kNonFiniteCommand: return "nonfinite_command";
    case TickFault::kStaleStateDamped: return "stale_state_damped";
    case TickFault::kCount: break;
  }
  return "unknown";
}

void LoopStats::recordFault(TickFault f, std::uint64_t tick) noexcept {
  FaultRecord& r = faults_[static_cast<std::size_t>(f)];
  if (r.count++ == 0) {
    r.first_tick = tick;
    unreported_faults_.fetch_or(1u << static_cast<unsigned>(f), std::memory_order_acq_rel);
  }
}

namespace {

bool finiteCommand(const JointCommand& c) {
  return c.q_des.allFinite() && c.qd_des.allFinite() && c.tau_ff.allFinite() && c.kp.allFinite() && c.kd.allFinite();
}

void dampingCommand(double kd, JointCommand& c) {
  c.mode = JointCommand::Mode::kDamping;
  c.q_des.setZero();
  c.qd_des.setZero();
  c.tau_ff.setZero();
  c.kp.setZero();
  c.kd.setConstant(kd);
}

}  // namespace

ControlTick::ControlTick(Controller& controller, LoopStats& stats, NowFn now)
    : controller_(controller), stats_(stats), now_(now) {
  if (auto* timed = dynamic_cast<StageTimedController*>(&controller)) timed->attachStageTimer(stats);
}

double ControlTick::run(const perceptive_lcm::robot_state_t& state, CommandSink& sink) noexcept {
  const std::int64_t t0 = now_();
  ++count_;
  decodeState(state, state_);
  const std::int64_t t1 = now_();
  const bool repeated = started_ && state.seq == last_seq_;
  if (!started_ || state.seq < last_seq_) {
    controller_.reset(state_);
    started_ = true;
    ++resets_;
  }
  last_seq_ = state.seq;
  if (repeated) {
    // No fresh state: hold the last command, then damp (StalePolicy). The controller does not run.
    stats_.recordStaleState();
    if (++repeats_ > stale_policy_.hold_ticks) {
      dampingCommand(stale_policy_.damping_kd, command_);
      stats_.recordFault(TickFault::kStaleStateDamped, count_);
    }
  } else {
    repeats_ = 0;
    status_ = controller_.update(state_, operator_command_, command_);
    stats_.recordStatus(status_);
    if (status_ == ControlStatus::kInvalidState) stats_.recordFault(TickFault::kInvalidState, count_);
    if (!finiteCommand(command_)) {
      dampingCommand(stale_policy_.damping_kd, command_);
      stats_.recordFault(TickFault::kNonFiniteCommand, count_);
    }
  }
  const std::int64_t t2 = now_();
  encodeCommand(command_, state.seq, state.utime, message_);
  sink.publish(message_);
  const std::int64_t t3 = now_();
  stats_.recordStage(LoopStats::kDecode, 1e-3 * static_cast<double>(t1 - t0));
  stats_.recordStage(LoopStats::kUpdate, 1e-3 * static_cast<double>(t2 - t1));
  stats_.recordStage(LoopStats::kEncodePublish, 1e-3 * static_cast<double>(t3 - t2));
  return 1e-3 * static_cast<double>(t3 - t0);
}

}  // namespace perceptive::app
