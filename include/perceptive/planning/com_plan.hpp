#pragma once
/// \file
/// The COM trajectory produced by the ZMP torso optimizer (paper Sec. II, after Bellicoso et al. [8],
/// [13]) and the lock-free "latest plan" exchange between the planner thread and the 400 Hz loop.
///
/// A ComPlan is fixed-size plain data (no heap memory), so copying, publishing and sampling it never
/// allocates. The horizontal COM position is one quintic polynomial per axis and support phase, in the
/// phase's local time tau in [0, T_k]:  p_xy(tau) = sum_j c_j tau^j,  j = 0..5.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "perceptive/common/latest_value.hpp"

namespace perceptive {

/// COM position, velocity and acceleration in the world frame W at one instant.
struct ComSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< COM position [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   ///< COM velocity [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();   ///< COM acceleration [m/s^2]
};

/// Vertical model of the COM: z = a x + b y + c + h (the COM follows the plane z = a x + b y + c at
/// height h above it, measured along world z). a = b = 0 is the paper's constant-height model.
struct ComHeightModel {
  double a = 0.0;         ///< plane slope dz/dx [-]
  double b = 0.0;         ///< plane slope dz/dy [-]
  double c = 0.0;         ///< plane height at x = y = 0 [m]
  double height_m = 0.5;  ///< COM height above the plane [m]
};

/// Piecewise-quintic COM trajectory over a horizon of support phases (C2 across phase junctions when
/// produced by ZmpPlanner). Times are absolute, on the caller's clock, in seconds.
class ComPlan {
 public:
  /// Maximum number of support phases a plan can hold (fixed capacity so the plan is heap-free).
  static constexpr std::size_t kMaxPhases = 16;
  /// Polynomial coefficients of one phase: column 0 is x, column 1 is y; row j multiplies tau^j.
  using Coefficients = Eigen::Matrix<double, 6, 2>;

  /// Empties the plan and sets its start time [s] and its vertical model. Never allocates.
  void reset(double t_start_s, const ComHeightModel& height) noexcept;
  /// Appends a phase of `duration_s` (> 0) seconds after the last one. Returns false (and changes
  /// nothing) if the plan already holds kMaxPhases phases.
  bool appendPhase(double duration_s, const Coefficients& coefficients) noexcept;

  /// COM position/velocity/acceleration at absolute time t_s [s]. t_s is clamped into
  /// [startTime(), endTime()] (the caller re-plans long before the horizon ends). z follows the
  /// ComHeightModel and its derivatives. Precondition: !empty() (an empty plan returns zeros).
  /// Real-time safe: no allocation, no exceptions.
  ComSample evaluate(double t_s) const noexcept;

  bool empty() const noexcept { return num_phases_ == 0; }
  std::size_t numPhases() const noexcept { return num_phases_; }
  double startTime() const noexcept { return t_start_s_; }
  /// Start time of the horizon plus the sum of the phase durations [s].
  double endTime() const noexcept { return t_end_s_; }
  /// Absolute start time of phase k [s]. Precondition: k < numPhases().
  double phaseStart(std::size_t k) const noexcept { return phases_[k].t_start_s; }
  /// Duration of phase k [s]. Precondition: k < numPhases().
  double phaseDuration(std::size_t k) const noexcept { return phases_[k].duration_s; }
  /// Coefficients of phase k. Precondition: k < numPhases().
  const Coefficients& coefficients(std::size_t k) const noexcept { return phases_[k].coefficients; }
  const ComHeightModel& heightModel() const noexcept { return height_; }
  /// Index of the phase that holds absolute time t_s (clamped to the horizon). Precondition: !empty().
  std::size_t phaseAt(double t_s) const noexcept;

  /// Counter set by the producer (ZmpPlanner sets the number of its accepted solves) so a consumer can
  /// tell plans apart.
  std::uint64_t sequence = 0;

 private:
  struct Phase {
    double t_start_s = 0.0;
    double duration_s = 0.0;
    Coefficients coefficients = Coefficients::Zero();
  };
  std::array<Phase, kMaxPhases> phases_{};
  std::size_t num_phases_ = 0;
  double t_start_s_ = 0.0;
  double t_end_s_ = 0.0;
  ComHeightModel height_{};
};

/// Lock-free single-producer / single-consumer exchange of the latest ComPlan (the project's one triple
/// buffer, common/latest_value.hpp). The producer (the planner thread) calls publish(); the consumer (the
/// 400 Hz loop) calls latest(). Neither call waits for the other, blocks or allocates (ComPlan is
/// fixed-size plain data).
using ComPlanExchange = LatestValue<ComPlan>;

}  // namespace perceptive
