#pragma once
/// \file
/// Plan hand-off pieces of the LocomotionController: the support-phase sequence the ZMP planner needs,
/// built from the contact schedule and the footholds. (Requests travel from the tick to the planner, and
/// plans back, through LatestValue, common/latest_value.hpp.)
#include <array>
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

}  // namespace perceptive
