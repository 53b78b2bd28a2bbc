#include "perceptive/gait/contact_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "perceptive/common/errors.hpp"

namespace perceptive {
namespace {

// Lift-offs this close before a touch-down count as waiting for it (rule 2 of the header):
// periodic event times computed along different sums of cycle_s differ by a few ulps.
constexpr double kEventTol = 1e-9;

bool unitInterval(double x) { return std::isfinite(x) && x >= 0.0 && x < 1.0; }

bool patternValid(const GaitPattern& p) {
  if (!std::isfinite(p.cycle_s) || p.cycle_s <= 0.0) return false;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (!unitInterval(p.liftoff_phase[i]) || !unitInterval(p.swing_fraction[i])) return false;
  }
  return true;
}

// (x mod 1) in [0, 1) for x in (-1, 1).
double wrap01(double x) {
  double r = x - std::floor(x);
  return r >= 1.0 ? 0.0 : r;
}

}  // namespace

void validateGaitPattern(const GaitPattern& pattern, const char* source) {
  auto fail = [&](const std::string& key, const char* expected, double got) {
    std::ostringstream os;
    os << source << ": gait '" << pattern.name << "': key '" << key << "': expected " << expected
       << ", got " << got;
    throw ConfigError(os.str());
  };
  if (!std::isfinite(pattern.cycle_s) || pattern.cycle_s <= 0.0) {
    fail("cycle_s", "a positive finite number [s]", pattern.cycle_s);
  }
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const std::string leg(kLegNames[i]);
    if (!unitInterval(pattern.liftoff_phase[i])) {
      fail("liftoff_phase." + leg, "a number in [0, 1)", pattern.liftoff_phase[i]);
    }
    if (!unitInterval(pattern.swing_fraction[i])) {
      fail("swing_fraction." + leg, "a number in [0, 1)", pattern.swing_fraction[i]);
    }
  }
}

void validateContactScheduleParams(const ContactScheduleParams& params) {
  auto check = [](const char* key, double v) {
    if (!std::isfinite(v) || v < 0.0) {
      std::ostringstream os;
      os << "ContactScheduleParams: key '" << key << "': expected a finite number >= 0, got " << v;
      throw ConfigError(os.str());
    }
  };
  check("obstacle_gain_s_per_m", params.obstacle_gain_s_per_m);
  check("max_extension_s", params.max_extension_s);
  check("start_delay_s", params.start_delay_s);
}

ContactSchedule::ContactSchedule(const ContactScheduleParams& params, double t0_s)
    : params_(params), t_(t0_s) {
  validateContactScheduleParams(params_);
  for (LegState& leg : legs_) leg.t_segment_start = t0_s;
}

ScheduleStatus ContactSchedule::start(const GaitPattern& pattern) {
  if (!patternValid(pattern)) return ScheduleStatus::kInvalidPattern;
  GaitTiming timing;
  timing.cycle_s = pattern.cycle_s;
  bool any_swing = false;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    timing.liftoff_phase[i] = pattern.liftoff_phase[i];
    timing.swing_s[i] = pattern.swing_fraction[i] * pattern.cycle_s;
    any_swing = any_swing || timing.swing_s[i] > 0.0;
  }
  if (!any_swing) {
    stop();
    return ScheduleStatus::kOk;
  }
  if (mode_ == Mode::kStanding) {
    beginGait(timing, t_);
    return ScheduleStatus::kOk;
  }
  stop();
  if (mode_ == Mode::kStanding) {
    beginGait(timing, t_);
  } else {
    pending_gait_ = timing;
    has_pending_ = true;
  }
  return ScheduleStatus::kOk;
}

void ContactSchedule::stop() {
  has_pending_ = false;
  if (mode_ == Mode::kStanding) return;
  mode_ = Mode::kStopping;
  bool all_down = true;
  for (LegState& leg : legs_) {
    leg.t_liftoff = kNever;
    if (leg.in_contact) leg.t_touchdown = kNever;
    all_down = all_down && leg.in_contact;
  }
  if (all_down) mode_ = Mode::kStanding;
}

void ContactSchedule::beginGait(const GaitTiming& gait, double t_begin) {
  gait_ = gait;
  // Start at the lift-off phase of the leg at which the fewest swings are in progress, so the first
  // lift-offs happen in the gait's order and no leg is thrown into the middle of a swing.
  std::size_t best_leg = 0;
  int best_count = static_cast<int>(kNumLegs) + 1;
  for (std::size_t k = 0; k < kNumLegs; ++k) {
    if (gait.swing_s[k] <= 0.0) continue;
    const double phi0 = gait.liftoff_phase[k];
    int count = 0;
    for (std::size_t j = 0; j < kNumLegs; ++j) {
      const double since = wrap01(phi0 - gait.liftoff_phase[j]) * gait.cycle_s;
      if (since > kEventTol && since < gait.swing_s[j] - kEventTol) ++count;
    }
    if (count < best_count) {
      best_count = count;
      best_leg = k;
    }
  }
  const double phi0 = gait.liftoff_phase[best_leg];
  const double t_first = t_begin + params_.start_delay_s;
  for (std::size_t j = 0; j < kNumLegs; ++j) {
    LegState& leg = legs_[j];
    leg.in_contact = true;
    leg.extension = 0.0;
    leg.t_segment_start = t_begin;
    if (gait.swing_s[j] <= 0.0) {
      leg.t_liftoff = kNever;
      leg.t_touchdown = kNever;
      continue;
    }
    // A leg whose swing would be in progress at phi0 waits in stance for its next lift-off.
    leg.t_liftoff = t_first + wrap01(gait.liftoff_phase[j] - phi0) * gait.cycle_s;
    leg.t_touchdown = leg.t_liftoff + gait.swing_s[j];
  }
  mode_ = Mode::kWalking;
}

double ContactSchedule::nextEventTime() const {
  double t_next = kNever;
  for (const LegState& leg : legs_) {
    t_next = std::min(t_next, leg.in_contact ? leg.t_liftoff : leg.t_touchdown);
  }
  return t_next;
}

void ContactSchedule::advance(double dt_s) {
  for (LegState& leg : legs_) {
    leg.lifted_off = false;
    leg.touched_down = false;
  }
  if (!std::isfinite(dt_s) || dt_s < 0.0) return;
  const double t_end = t_ + dt_s;
  for (;;) {
    const double t_event = nextEventTime();
    if (!(t_event <= t_end)) break;
    for (std::size_t j = 0; j < kNumLegs; ++j) {
      LegState& leg = legs_[j];
      if (leg.in_contact && leg.t_liftoff <= t_event) {
        leg.in_contact = false;
        leg.lifted_off = true;
        leg.t_segment_start = leg.t_liftoff;
        leg.t_last_liftoff = leg.t_liftoff;
        leg.t_liftoff = mode_ == Mode::kWalking ? leg.t_liftoff + gait_.cycle_s : kNever;
      } else if (!leg.in_contact && leg.t_touchdown <= t_event) {
        leg.in_contact = true;
        leg.touched_down = true;
        leg.t_segment_start = leg.t_touchdown;
        leg.t_last_touchdown = leg.t_touchdown;
        leg.extension = 0.0;
        leg.t_touchdown = std::isfinite(leg.t_liftoff) ? leg.t_liftoff + gait_.swing_s[j] : kNever;
      }
    }
    if (mode_ == Mode::kStopping && numContacts() == static_cast<int>(kNumLegs)) {
      mode_ = Mode::kStanding;
      if (has_pending_) {
        has_pending_ = false;
        beginGait(pending_gait_, t_event);
      }
    }
  }
  t_ = t_end;
}

ScheduleStatus ContactSchedule::adaptSwing(Leg leg, double h_stance_m, double h_star_m) {
  if (!std::isfinite(h_stance_m) || !std::isfinite(h_star_m)) return ScheduleStatus::kInvalidInput;
  LegState& li = legs_[index(leg)];
  if (li.in_contact) return ScheduleStatus::kNotSwinging;
  const double h_max = std::max(0.0, h_stance_m + h_star_m);  // swing-over step height, eq. (14)
  const double e_new = std::min(params_.obstacle_gain_s_per_m * h_max, params_.max_extension_s);
  if (!(e_new > li.extension)) return ScheduleStatus::kOk;  // ratchet: never shorten a swing
  // Unextended touch-down T and the gait-clock pause P(T) it already causes (max over the legs
  // landing at T), see the header.
  const double t_nominal = li.t_touchdown - li.extension;
  double pause_old = 0.0;
  for (const LegState& lk : legs_) {
    if (!lk.in_contact && std::abs(lk.t_touchdown - lk.extension - t_nominal) <= kEventTol) {
      pause_old = std::max(pause_old, lk.extension);
    }
  }
  li.extension = e_new;
  li.t_touchdown = t_nominal + e_new;  // eq. (14): t~_swing = t_swing + k_o * h_max
  const double delta = std::max(pause_old, e_new) - pause_old;
  if (delta <= 0.0) return ScheduleStatus::kOk;
  // Lift-offs waiting for T (and everything generated after them) run delta later; swinging legs
  // still land on time (three-leg support preferred, Fig. 4).
  for (LegState& lj : legs_) {
    if (std::isfinite(lj.t_liftoff) && lj.t_liftoff >= t_nominal - kEventTol) {
      lj.t_liftoff += delta;
      if (lj.in_contact) lj.t_touchdown += delta;
    }
  }
  return ScheduleStatus::kOk;
}

double ContactSchedule::swingPhase(Leg leg) const {
  const LegState& l = legs_[index(leg)];
  if (l.in_contact) return 0.0;
  const double d = l.t_touchdown - l.t_segment_start;
  return d > 0.0 ? std::clamp((t_ - l.t_segment_start) / d, 0.0, 1.0) : 1.0;
}

double ContactSchedule::stancePhase(Leg leg) const {
  const LegState& l = legs_[index(leg)];
  if (!l.in_contact || !std::isfinite(l.t_liftoff)) return 0.0;
  const double d = l.t_liftoff - l.t_segment_start;
  return d > 0.0 ? std::clamp((t_ - l.t_segment_start) / d, 0.0, 1.0) : 1.0;
}

double ContactSchedule::timeUntilSwing(Leg leg) const {
  const LegState& l = legs_[index(leg)];
  return l.in_contact ? l.t_liftoff - t_ : 0.0;
}

double ContactSchedule::timeUntilStance(Leg leg) const { return legs_[index(leg)].t_touchdown - t_; }

double ContactSchedule::swingDuration(Leg leg) const {
  const LegState& l = legs_[index(leg)];
  if (!l.in_contact) return l.t_touchdown - l.t_segment_start;
  return std::isfinite(l.t_liftoff) ? l.t_touchdown - l.t_liftoff : 0.0;
}

double ContactSchedule::stanceDuration(Leg leg) const {
  const LegState& l = legs_[index(leg)];
  if (l.in_contact) return l.t_liftoff - l.t_segment_start;
  return std::isfinite(l.t_liftoff) ? l.t_liftoff - l.t_touchdown : kNever;
}

double ContactSchedule::timeToLiftoff(Leg leg) const {
  // eq. (1): grounded -> t until swing; swinging -> t until stance + stance duration.
  return inContact(leg) ? timeUntilSwing(leg) : timeUntilStance(leg) + stanceDuration(leg);
}

int ContactSchedule::numContacts() const {
  int n = 0;
  for (const LegState& l : legs_) n += l.in_contact ? 1 : 0;
  return n;
}

}  // namespace perceptive
