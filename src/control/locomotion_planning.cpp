#include "perceptive/control/locomotion_planning.hpp"

#include <cmath>

namespace perceptive {

namespace {

constexpr std::size_t kMaxEventsPerLeg = 16;

struct LegEvents {
  std::array<double, kMaxEventsPerLeg> t{};        // relative to now [s], increasing
  std::array<bool, kMaxEventsPerLeg> contact{};    // contact state after the event
  std::array<int, kMaxEventsPerLeg> stance{};      // index of the stance that begins (touch-downs)
  std::size_t n = 0;
  bool contact_now = true;

  void push(double time, bool c, int s) {
    if (n < kMaxEventsPerLeg) {
      t[n] = time;
      contact[n] = c;
      stance[n] = s;
      ++n;
    }
  }
  // Contact state and stance index at relative time tau.
  void stateAt(double tau, bool& c, int& s) const {
    c = contact_now;
    s = 0;
    for (std::size_t k = 0; k < n && t[k] <= tau; ++k) {
      c = contact[k];
      if (c) s = stance[k];
    }
  }
};

LegEvents legEvents(const ContactSchedule& schedule, Leg leg, double cycle_s, double horizon_s) {
  LegEvents ev;
  ev.contact_now = schedule.inContact(leg);
  if (ev.contact_now) {
    const double t_lo = schedule.timeUntilSwing(leg);
    const double t_td = schedule.timeUntilStance(leg);
    if (!std::isfinite(t_lo) || !std::isfinite(t_td)) return ev;
    for (int k = 0; ev.n + 2 <= kMaxEventsPerLeg; ++k) {
      const double lo = t_lo + k * cycle_s, td = t_td + k * cycle_s;
      if (lo >= horizon_s) break;
      ev.push(lo, false, 0);
      if (td >= horizon_s) break;
      ev.push(td, true, k + 1);
    }
  } else {
    const double t_td = schedule.timeUntilStance(leg);
    const double t_lo = schedule.timeToLiftoff(leg);
    if (!std::isfinite(t_td)) return ev;
    ev.push(t_td, true, 1);
    if (!std::isfinite(t_lo)) return ev;  // stopping: the leg stays down after this swing
    for (int k = 0; ev.n + 2 <= kMaxEventsPerLeg; ++k) {
      const double lo = t_lo + k * cycle_s, td = t_td + (k + 1) * cycle_s;
      if (lo >= horizon_s) break;
      ev.push(lo, false, 0);
      if (td >= horizon_s) break;
      ev.push(td, true, k + 2);
    }
  }
  return ev;
}

}  // namespace

void buildSupportPhases(const ContactSchedule& schedule, double cycle_s,
                        const std::array<Eigen::Vector3d, kNumLegs>& p_W_stance,
                        const std::array<Eigen::Vector3d, kNumLegs>& p_W_foothold, const Eigen::Vector3d& step_W,
                        double horizon_s, double merge_s, SupportPhaseSequence& out) {
  std::array<LegEvents, kNumLegs> events;
  for (std::size_t i = 0; i < kNumLegs; ++i) events[i] = legEvents(schedule, static_cast<Leg>(i), cycle_s, horizon_s);

  // Phase boundaries: sorted, merged event times strictly inside (merge, horizon - merge).
  std::array<double, kNumLegs * kMaxEventsPerLeg> b{};
  std::size_t nb = 0;
  for (const LegEvents& ev : events) {
    for (std::size_t k = 0; k < ev.n; ++k) {
      const double t = ev.t[k];
      if (t <= merge_s || t >= horizon_s - merge_s) continue;
      // Insertion into the sorted list unless within merge_s of an existing boundary.
      bool merged = false;
      for (std::size_t j = 0; j < nb; ++j) {
        if (std::abs(b[j] - t) < merge_s) {
          merged = true;
          break;
        }
      }
      if (merged) continue;
      std::size_t j = nb++;
      while (j > 0 && b[j - 1] > t) {
        b[j] = b[j - 1];
        --j;
      }
      b[j] = t;
    }
  }

  out.size = 0;
  double t0 = 0.0;
  for (std::size_t k = 0; k <= nb && out.size < ComPlan::kMaxPhases; ++k) {
    const double t1 = k < nb ? b[k] : horizon_s;
    SupportPhase& ph = out.phases[out.size++];
    ph.duration_s = t1 - t0;
    const double mid = 0.5 * (t0 + t1);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      bool c = true;
      int s = 0;
      events[i].stateAt(mid, c, s);
      ph.in_contact[i] = c;
      if (s == 0) {
        ph.p_W_foot[i] = p_W_stance[i];
      } else {
        ph.p_W_foot[i] = p_W_foothold[i] + static_cast<double>(s - 1) * step_W;
      }
    }
    t0 = t1;
  }
}

}  // namespace perceptive
