#pragma once
/// \file
/// Plan hand-off pieces of the LocomotionController: the support-phase sequence the ZMP planner needs,
/// built from the contact schedule and the footholds, and a lock-free latest-value exchange that carries
/// plan requests from the 400 Hz tick to the planner thread (the reverse direction uses ComPlanExchange).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"
#include "perceptive/gait/contact_schedule.hpp"
#include "perceptive/planning/com_plan.hpp"
#include "perceptive/planning/support_region.hpp"

namespace perceptive {

/// Fixed-capacity list of support phases (no heap memory).
struct SupportPhaseSequence {
  std::array<SupportPhase, ComPlan::kMaxPhases> phases{};
  std::size_t size = 0;
};

/// Builds the support phases over [now, now + horizon_s] from the schedule's current state:
///  - per leg, the upcoming events come from the schedule (grounded: next lift-off, touch-down; swinging:
///    touch-down, next lift-off); later ones are extrapolated periodically with cycle_s (every event of a
///    leg repeats one cycle later) until the horizon;
///  - a stance foot is at p_W_stance[i] (dim 3) until its next lift-off, at p_W_foothold[i] during the
///    stance after its next touch-down, and at p_W_foothold[i] + k · step_W (dim 3) during the k-th stance
///    after that (step_W: the displacement of one gait cycle, e.g. R_WC v_des · cycle_s);
///  - event times closer than merge_s to each other (e.g. the two legs of a trot pair) form one
///    boundary; a boundary closer than merge_s to now or to the horizon end is dropped;
///  - the contact set of each phase is sampled at its midpoint.
/// At most ComPlan::kMaxPhases phases (a longer sequence is cut, shortening the horizon). Standing (no
/// events) gives a single phase of horizon_s with all four feet. Preconditions: horizon_s > merge_s > 0,
/// cycle_s > 0. Allocation free, never throws.
void buildSupportPhases(const ContactSchedule& schedule, double cycle_s,
                        const std::array<Eigen::Vector3d, kNumLegs>& p_W_stance,
                        const std::array<Eigen::Vector3d, kNumLegs>& p_W_foothold, const Eigen::Vector3d& step_W,
                        double horizon_s, double merge_s, SupportPhaseSequence& out);

/// Lock-free single-producer / single-consumer exchange of the latest value of a trivially copyable,
/// fixed-size T (triple buffer, as ComPlanExchange). publish() and latest() never block or allocate.
template <typename T>
class LatestExchange {
 public:
  LatestExchange() = default;
  LatestExchange(const LatestExchange&) = delete;
  LatestExchange& operator=(const LatestExchange&) = delete;

  /// Producer: makes `value` the latest value.
  void publish(const T& value) noexcept {
    slots_[back_] = value;
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kMask);
  }
  /// Consumer: the latest published value (nullptr before the first publish); valid until the next call.
  /// `fresh` (optional) tells whether the value was published since the previous call.
  const T* latest(bool* fresh = nullptr) noexcept {
    bool is_fresh = false;
    if (middle_.load(std::memory_order_acquire) & kFresh) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = static_cast<std::uint8_t>(old & kMask);
      has_ = true;
      is_fresh = true;
    }
    if (fresh != nullptr) *fresh = is_fresh;
    return has_ ? &slots_[front_] : nullptr;
  }

 private:
  static constexpr std::uint8_t kMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;
  std::uint8_t front_ = 2;
  bool has_ = false;
};

}  // namespace perceptive
