#pragma once
/// \file
/// One control tick of the perceptive_controller app and its statistics, shared by the lockstep and the
/// real-time drivers and by the tests:
///   robot_state_t --decode--> RobotState --Controller::update--> JointCommand --encode--> joint_command_t
///   --CommandSink::publish--> (LCM)
/// Each stage is timed into a fixed-capacity histogram; after construction nothing here allocates.
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "json_file.hpp"
#include "latency_stats.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/control/stage_timer.hpp"

struct _lcm_t;  // lcm_t of the LCM C API

namespace perceptive::app {

/// Monotonic clock reading [ns] (std::chrono::steady_clock, i.e. CLOCK_MONOTONIC).
std::int64_t steadyNowNs() noexcept;
/// Clock used for stage timing; tests may substitute a fake one.
using NowFn = std::int64_t (*)() noexcept;

/// The sub-stage timing hook lives in the library (perceptive/control/stage_timer.hpp) so that library
/// controllers can implement StageTimedController; these aliases keep the app-side names.
using StageTimer = perceptive::StageTimer;
using StageTimedController = perceptive::StageTimedController;

/// The protocol's two time modes (controller_node.hpp). JSON / command line: "lockstep", "realtime".
enum class TimeMode { kLockstep, kRealtime };
/// "lockstep" or "realtime".
const char* timeModeName(TimeMode mode) noexcept;

/// Receives the command message of each tick.
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  /// Delivers `msg` (e.g. publishes it on JOINT_COMMAND). Must not throw.
  virtual void publish(const perceptive_lcm::joint_command_t& msg) noexcept = 0;
};

/// Publishes on lcm_channels::JOINT_COMMAND through the LCM C API with an encode buffer sized once
/// (lcm::LCM::publish(msg) would allocate a buffer and a std::string per call).
class LcmCommandSink final : public CommandSink {
 public:
  /// `lcm` is the underlying lcm_t of an lcm::LCM (getUnderlyingLCM()); it must outlive the sink.
  explicit LcmCommandSink(_lcm_t* lcm);
  void publish(const perceptive_lcm::joint_command_t& msg) noexcept override;
  /// Number of failed encodes or publishes.
  std::uint64_t errors() const { return errors_; }

 private:
  _lcm_t* lcm_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t errors_ = 0;
};

/// Faults the tick handles safely (issue #15); each is counted, and logged once (ControllerNode::poll
/// prints the first of each kind from outside the tick: the tick itself never writes to a stream).
enum class TickFault : std::uint8_t {
  kInvalidState = 0,    ///< the controller refused the state (non-finite or implausible): damping
  kNonFiniteCommand,    ///< the controller's command held NaN/Inf: replaced by damping
  kStaleStateDamped,    ///< no fresh state for longer than the hold: damping until one arrives
  kCount
};
const char* tickFaultName(TickFault f);

/// Timing and outcome statistics of the loop: per-stage histograms, whole-tick histogram, ticks over the
/// period, real-time overruns, controller status counts. Implements StageTimer for controller sub-stages.
/// Lockstep has no deadline (the simulator waits for every answer), so it has no overruns: its figure is
/// the controller's own compute time against the period (ticks_over_period).
class LoopStats final : public StageTimer {
 public:
  static constexpr int kMaxStages = 16;
  /// Ids of the loop's own stages.
  static constexpr int kDecode = 0;         ///< robot_state_t → RobotState
  static constexpr int kUpdate = 1;         ///< Controller::update
  static constexpr int kEncodePublish = 2;  ///< JointCommand → joint_command_t → CommandSink

  /// Registers the loop's own stages "decode", "update", "encode_publish". `mode` decides which figures
  /// toJson()/summaryText() report; `now` times begin()/end().
  explicit LoopStats(TimeMode mode, NowFn now = steadyNowNs);

  int addStage(const std::string& name) override;
  void begin(int id) noexcept override;
  void end(int id) noexcept override;

  /// Records a duration [µs] for stage `id` (ignored if unknown).
  void recordStage(int id, double us) noexcept;
  /// Records one whole tick: compute+publish time and how late the tick started (0 in lockstep), both
  /// [µs]. A tick over the period is one whose compute+publish exceeded `period_us`; an overrun (real
  /// time) is a tick over the period or one that started more than one period late.
  void recordTick(double compute_us, double late_us, double period_us) noexcept;
  /// Counts one controller outcome.
  void recordStatus(ControlStatus status) noexcept;
  /// Counts a tick that reused the state of the previous tick (real time: no fresh state arrived).
  void recordStaleState() noexcept { ++stale_state_ticks_; }
  /// Counts a real-time tick skipped because no state had arrived yet.
  void recordNoState() noexcept { ++no_state_ticks_; }
  /// Counts one fault at tick `tick` (the loop's tick count); the first of each kind is left for
  /// takeUnreportedFaults(). Never allocates, blocks or throws (an atomic bit per kind).
  void recordFault(TickFault f, std::uint64_t tick) noexcept;
  /// Bits (1 << kind) of the faults seen for the first time since the last call; clears them. Any thread.
  std::uint32_t takeUnreportedFaults() noexcept { return unreported_faults_.exchange(0u, std::memory_order_acq_rel); }
  std::uint64_t faultCount(TickFault f) const { return faults_[static_cast<std::size_t>(f)].count; }
  std::uint64_t faultFirstTick(TickFault f) const { return faults_[static_cast<std::size_t>(f)].first_tick; }

  TimeMode timeMode() const { return mode_; }
  std::uint64_t ticks() const { return tick_.count(); }
  std::uint64_t ticksOverPeriod() const { return ticks_over_period_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t lateStarts() const { return late_starts_; }
  std::uint64_t staleStateTicks() const { return stale_state_ticks_; }
  std::uint64_t noStateTicks() const { return no_state_ticks_; }
  std::uint64_t statusCount(ControlStatus s) const { return status_counts_[static_cast<std::size_t>(s)]; }
  const LatencyHistogram& tickHistogram() const { return tick_; }
  int numStages() const { return static_cast<int>(stages_.size()); }
  const std::string& stageName(int id) const { return names_[static_cast<std::size_t>(id)]; }
  const LatencyHistogram& stage(int id) const { return stages_[static_cast<std::size_t>(id)]; }

  /// The stats JSON of the protocol: time_mode, ticks, control_tick_us {p50, p99, max},
  /// ticks_over_period, (real time only) overruns and late_starts, stale_state_ticks, no_state_ticks,
  /// stages_us {name: {p50, p99, max}}, foothold_search_us and map_update_ms (null: those stages do not
  /// run yet), controller_status_counts {ok, solver_failed, invalid_state}.
  Json toJson() const;
  /// Human-readable table of the same figures (for stderr at exit), overruns in real time only.
  std::string summaryText() const;

 private:
  TimeMode mode_;
  NowFn now_;
  std::vector<std::string> names_;
  std::vector<LatencyHistogram> stages_;
  std::array<std::int64_t, kMaxStages> begin_ns_{};
  LatencyHistogram tick_;
  std::uint64_t ticks_over_period_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t late_starts_ = 0;
  std::uint64_t stale_state_ticks_ = 0;
  std::uint64_t no_state_ticks_ = 0;
  std::array<std::uint64_t, 3> status_counts_{};
  struct FaultRecord {
    std::uint64_t count = 0;
    std::uint64_t first_tick = 0;
  };
  std::array<FaultRecord, static_cast<std::size_t>(TickFault::kCount)> faults_{};
  std::atomic<std::uint32_t> unreported_faults_{0u};
};

/// decode → Controller::update → encode → publish, timed into a LoopStats. The first state, and any
/// state whose seq is lower than the previous one (the simulator restarted), resets the controller.
class ControlTick {
 public:
  /// References must outlive the tick. If `controller` also implements StageTimedController, it is
  /// attached to `stats` here.
  ControlTick(Controller& controller, LoopStats& stats, NowFn now = steadyNowNs);

  /// Operator command used from the next tick on.
  void setOperatorCommand(const OperatorCommand& command) { operator_command_ = command; }

  /// What the tick does when no fresh state arrives (real time; issue #15). A tick on the same state as the
  /// last one (same seq) re-sends the last command unchanged for up to `hold_ticks` ticks, then sends
  /// damping (kd = `damping_kd` on every joint) until a fresh state arrives; the controller is not run on
  /// a repeated state. The simulator's watchdog does the same on its side when commands stop.
  struct StalePolicy {
    std::int64_t hold_ticks = 20;  ///< config/apps.yaml realtime.stale_state_hold_ticks, >= 0
    double damping_kd = 5.0;       ///< [N·m·s/rad] (controller.yaml kd_damping)
  };
  void setStalePolicy(const StalePolicy& policy) { stale_policy_ = policy; }

  /// Runs one tick on `state` and hands the command, with state_seq = state.seq and utime = state.utime,
  /// to `sink` (a repeated state: see StalePolicy; a non-finite command is replaced by damping). Returns the compute+publish duration [µs] (also recorded as stages). The caller records
  /// the tick (LoopStats::recordTick), since only it knows the period and the start lateness.
  /// Never allocates (given a controller and a sink that do not), never throws.
  double run(const perceptive_lcm::robot_state_t& state, CommandSink& sink) noexcept;

  const JointCommand& lastCommand() const { return command_; }
  const perceptive_lcm::joint_command_t& lastMessage() const { return message_; }
  ControlStatus lastStatus() const { return status_; }
  std::int64_t lastSeq() const { return last_seq_; }
  std::uint64_t resets() const { return resets_; }

 private:
  Controller& controller_;
  LoopStats& stats_;
  NowFn now_;
  OperatorCommand operator_command_;
  RobotState state_;
  JointCommand command_;
  perceptive_lcm::joint_command_t message_{};
  ControlStatus status_ = ControlStatus::kOk;
  StalePolicy stale_policy_;
  std::int64_t repeats_ = 0;  // consecutive ticks on the same state
  std::uint64_t count_ = 0;   // ticks run
  std::int64_t last_seq_ = -1;
  bool started_ = false;
  std::uint64_t resets_ = 0;
};

}  // namespace perceptive::app
