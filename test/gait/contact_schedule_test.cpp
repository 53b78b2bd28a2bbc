// Contact schedule: periodic timings, eq. (1), transitions, eq. (14) and the Fig. 4 adaptation rule.
#include "perceptive/gait/contact_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "gaits_fixture.hpp"
#include "perceptive/common/errors.hpp"

namespace perceptive {
namespace {

using test::paceGait;
using test::standGait;
using test::trotGait;
using test::walkGait;

constexpr double kDt = 0.0025;  // 400 Hz
constexpr Leg kLegs[] = {Leg::LF, Leg::RF, Leg::LH, Leg::RH};

struct Event {
  Leg leg;
  bool liftoff;
  double t;
};

ContactScheduleParams params(double start_delay = 0.0) {
  ContactScheduleParams p;
  p.obstacle_gain_s_per_m = 0.8;
  p.max_extension_s = 0.4;
  p.start_delay_s = start_delay;
  return p;
}

// Advances until time t_end, collecting the events with their exact times.
void runUntil(ContactSchedule& s, double t_end, std::vector<Event>& events) {
  while (s.time() < t_end - 1e-12) {
    s.advance(kDt);
    for (Leg leg : kLegs) {
      if (s.liftedOff(leg)) events.push_back({leg, true, s.lastLiftoffTime(leg)});
      if (s.touchedDown(leg)) events.push_back({leg, false, s.lastTouchdownTime(leg)});
    }
  }
}

// Independent nominal reference: leg swings on [(k + lo) T, (k + lo + sf) T) for k >= 0, gait
// started at t = 0 at phase 0 (every test gait has a leg lifting off at phase 0 with no swing in
// progress).
bool nominalSwinging(const GaitPattern& g, std::size_t i, double t) {
  const double u = t / g.cycle_s - g.liftoff_phase[i];
  if (u < 0.0) return false;
  return u - std::floor(u) < g.swing_fraction[i];
}

class PeriodicGait : public ::testing::TestWithParam<GaitPattern> {};

TEST_P(PeriodicGait, EventTimesOverFourCycles) {
  const GaitPattern g = GetParam();
  ContactSchedule s(params());
  ASSERT_EQ(s.start(g), ScheduleStatus::kOk);
  std::vector<Event> events;
  const int cycles = 4;
  const double horizon = cycles * g.cycle_s - 2.0 * kDt;  // stops short of the next cycle's events
  runUntil(s, horizon, events);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    std::vector<double> lo, td;
    for (const Event& e : events) {
      if (index(e.leg) == i) (e.liftoff ? lo : td).push_back(e.t);
    }
    ASSERT_EQ(lo.size(), static_cast<std::size_t>(cycles)) << kLegNames[i];
    for (int k = 0; k < cycles; ++k) {
      const double t_lo = (k + g.liftoff_phase[i]) * g.cycle_s;
      EXPECT_NEAR(lo[k], t_lo, 1e-12) << kLegNames[i] << " cycle " << k;
      if (static_cast<std::size_t>(k) < td.size()) {
        EXPECT_NEAR(td[k], t_lo + g.swing_fraction[i] * g.cycle_s, 1e-12);
      }
    }
    // Every swing that ends before the horizon has touched down.
    const double last_td = (cycles - 1 + g.liftoff_phase[i] + g.swing_fraction[i]) * g.cycle_s;
    EXPECT_EQ(td.size(), static_cast<std::size_t>(last_td < horizon ? cycles : cycles - 1));
  }
}

TEST_P(PeriodicGait, ContactStateAndEquationOneMatchNominalTimings) {
  const GaitPattern g = GetParam();
  ContactSchedule s(params());
  ASSERT_EQ(s.start(g), ScheduleStatus::kOk);
  int checked = 0;
  // Query between ticks (t = k dt + dt/2 after a half step) so that no event sits on a sample.
  s.advance(0.5 * kDt);
  while (s.time() < 3.0 * g.cycle_s) {
    const double t = s.time();
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      const Leg leg = kLegs[i];
      const double T = g.cycle_s;
      const double swing = g.swing_fraction[i] * T;
      const bool swinging = nominalSwinging(g, i, t);
      ASSERT_EQ(s.inContact(leg), !swinging) << kLegNames[i] << " t=" << t;
      // Next nominal lift-off and touch-down after t.
      const double u = t / T - g.liftoff_phase[i];
      const double k_cur = std::floor(u);  // index of the last lift-off (may be -1)
      const double t_lo_last = (k_cur + g.liftoff_phase[i]) * T;
      const double t_lo_next = t_lo_last + T;
      if (swinging) {
        const double t_td = t_lo_last + swing;
        EXPECT_DOUBLE_EQ(s.timeUntilSwing(leg), 0.0);
        EXPECT_NEAR(s.timeUntilStance(leg), t_td - t, 1e-12);
        EXPECT_NEAR(s.timeToTouchdown(leg), t_td - t, 1e-12);
        EXPECT_NEAR(s.swingDuration(leg), swing, 1e-12);
        EXPECT_NEAR(s.stanceDuration(leg), T - swing, 1e-12);
        EXPECT_NEAR(s.timeToLiftoff(leg), t_lo_next - t, 1e-12);  // eq. (1), swinging
        EXPECT_NEAR(s.swingPhase(leg), (t - t_lo_last) / swing, 1e-9);
        EXPECT_DOUBLE_EQ(s.stancePhase(leg), 0.0);
      } else if (swing > 0.0) {
        const double t_lo = (k_cur + 1 + g.liftoff_phase[i]) * T;  // next lift-off
        EXPECT_NEAR(s.timeUntilSwing(leg), t_lo - t, 1e-12);
        EXPECT_NEAR(s.timeToLiftoff(leg), t_lo - t, 1e-12);  // eq. (1), grounded
        EXPECT_NEAR(s.timeToTouchdown(leg), t_lo + swing - t, 1e-12);
        EXPECT_NEAR(s.swingDuration(leg), swing, 1e-12);
        if (k_cur >= 0.0) {  // after the first touch-down the stance has its nominal length
          EXPECT_NEAR(s.stanceDuration(leg), T - swing, 1e-12);
          EXPECT_NEAR(s.stancePhase(leg), (t - (t_lo_last + swing)) / (T - swing), 1e-9);
        }
        EXPECT_DOUBLE_EQ(s.swingPhase(leg), 0.0);
      }
    }
    ++checked;
    s.advance(kDt);
  }
  EXPECT_EQ(checked, static_cast<int>(std::ceil((3.0 * g.cycle_s - 0.5 * kDt) / kDt)));
}

INSTANTIATE_TEST_SUITE_P(Gaits, PeriodicGait,
                         ::testing::Values(walkGait(), trotGait(), paceGait()),
                         [](const auto& info) { return info.param.name; });

TEST(ContactSchedule, StandingHasNoEvents) {
  ContactSchedule s(params());
  ASSERT_EQ(s.start(standGait()), ScheduleStatus::kOk);
  std::vector<Event> events;
  runUntil(s, 3.0, events);
  EXPECT_TRUE(events.empty());
  EXPECT_TRUE(s.isStanding());
  EXPECT_EQ(s.numContacts(), 4);
  EXPECT_EQ(s.timeUntilSwing(Leg::LF), ContactSchedule::kNever);
  EXPECT_EQ(s.timeToLiftoff(Leg::RH), ContactSchedule::kNever);
  EXPECT_EQ(s.timeToTouchdown(Leg::RF), ContactSchedule::kNever);
  EXPECT_DOUBLE_EQ(s.swingDuration(Leg::LH), 0.0);
}

TEST(ContactSchedule, StartsAtTheFirstLiftoffPhaseInOrder) {
  // A trot whose pattern phases are rotated: RF+LH lift off at phase 0.2, LF+RH at 0.7. The start
  // picks a lift-off phase with no swing in progress (0.2 here, RF and LH first: the lowest index
  // of a valid start leg) and the first lift-offs follow the gait order.
  GaitPattern g = test::makeGait("trot_rotated", 0.8, {0.7, 0.2, 0.2, 0.7}, {0.5, 0.5, 0.5, 0.5});
  ContactSchedule s(params(0.1));
  ASSERT_EQ(s.start(g), ScheduleStatus::kOk);
  std::vector<Event> events;
  runUntil(s, 1.0, events);
  ASSERT_GE(events.size(), 4u);
  // First the pair of LF (index 0 wins the tie between the two valid start phases).
  EXPECT_EQ(events[0].leg, Leg::LF);
  EXPECT_TRUE(events[0].liftoff);
  EXPECT_NEAR(events[0].t, 0.1, 1e-12);  // start delay
  EXPECT_EQ(events[1].leg, Leg::RH);
  EXPECT_NEAR(events[1].t, 0.1, 1e-12);
  // Then RF, LH lift off half a cycle later, exactly when LF, RH touch down.
  EXPECT_NEAR(s.lastLiftoffTime(Leg::RF), 0.5, 1e-12);
  EXPECT_NEAR(s.lastLiftoffTime(Leg::LH), 0.5, 1e-12);
  EXPECT_NEAR(s.lastTouchdownTime(Leg::LF), 0.5, 1e-12);
}

TEST(ContactSchedule, LegWithSwingInProgressWaitsAtStart) {
  // Walk with overlapping swings (0.4 each): at every lift-off phase another leg is mid-swing.
  // The start phase minimises that count; the leg mid-swing waits in stance for its next lift-off.
  GaitPattern g = test::makeGait("overlap_walk", 1.0, {0.0, 0.5, 0.75, 0.25}, {0.4, 0.4, 0.4, 0.4});
  ContactSchedule s(params());
  ASSERT_EQ(s.start(g), ScheduleStatus::kOk);
  // At phase 0 (LF) LH (0.75 + 0.4 = 1.15) is mid-swing, so LH first lifts off at 0.75.
  EXPECT_TRUE(s.inContact(Leg::LH));
  EXPECT_NEAR(s.nextLiftoffTime(Leg::LH), 0.75, 1e-12);
  EXPECT_NEAR(s.nextLiftoffTime(Leg::LF), 0.0, 1e-12);
  EXPECT_NEAR(s.nextLiftoffTime(Leg::RH), 0.25, 1e-12);
}

TEST(ContactSchedule, StopEndsWithAllLegsDown) {
  ContactSchedule s(params());
  ASSERT_EQ(s.start(trotGait()), ScheduleStatus::kOk);
  std::vector<Event> events;
  runUntil(s, 1.0, events);  // LF, RH swinging since 0.8, touch down at 1.2
  ASSERT_FALSE(s.inContact(Leg::LF));
  s.stop();
  EXPECT_FALSE(s.isStanding());
  EXPECT_EQ(s.timeUntilSwing(Leg::RF), ContactSchedule::kNever);
  EXPECT_NEAR(s.timeUntilStance(Leg::LF), 0.2, 1e-12);  // the swing is not cut short
  events.clear();
  runUntil(s, 3.0, events);
  ASSERT_EQ(events.size(), 2u);
  for (const Event& e : events) {
    EXPECT_FALSE(e.liftoff);
    EXPECT_NEAR(e.t, 1.2, 1e-12);
  }
  EXPECT_TRUE(s.isStanding());
  EXPECT_EQ(s.numContacts(), 4);
}

TEST(ContactSchedule, TrotToWalkGoesThroughStanding) {
  ContactSchedule s(params(0.1));
  ASSERT_EQ(s.start(trotGait()), ScheduleStatus::kOk);
  std::vector<Event> events;
  runUntil(s, 1.0, events);  // trot from 0.1: LF, RH swing [0.9, 1.3)
  ASSERT_FALSE(s.inContact(Leg::LF));
  ASSERT_EQ(s.start(walkGait()), ScheduleStatus::kOk);
  events.clear();
  runUntil(s, 1.3 + 0.1 + 1.2, events);
  // LF, RH land at 1.3; the walk starts 0.1 later with LF, then RH, RF, LH a quarter cycle apart.
  ASSERT_GE(events.size(), 6u);
  EXPECT_FALSE(events[0].liftoff);
  EXPECT_NEAR(events[0].t, 1.3, 1e-12);
  EXPECT_FALSE(events[1].liftoff);
  std::vector<Event> lifts;
  for (const Event& e : events) {
    if (e.liftoff) lifts.push_back(e);
  }
  ASSERT_GE(lifts.size(), 4u);
  const Leg order[] = {Leg::LF, Leg::RH, Leg::RF, Leg::LH};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(lifts[k].leg, order[k]);
    EXPECT_NEAR(lifts[k].t, 1.4 + 0.3 * k, 1e-12);
  }
  // Never fewer than three legs on the ground during the walk.
  int min_contacts = 4;
  while (s.time() < 5.0) {
    s.advance(kDt);
    min_contacts = std::min(min_contacts, s.numContacts());
  }
  EXPECT_EQ(min_contacts, 3);
}

TEST(ContactSchedule, CycleAndNominalSwingAccessors) {
  ContactSchedule s(params());
  EXPECT_DOUBLE_EQ(s.cycleDuration(), 0.0);
  ASSERT_EQ(s.start(walkGait()), ScheduleStatus::kOk);
  EXPECT_DOUBLE_EQ(s.cycleDuration(), 1.2);
  EXPECT_NEAR(s.nominalSwingDuration(Leg::RH), 0.3, 1e-15);
  s.advance(0.1);
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.1, 0.0), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.38, 1e-12);
  EXPECT_NEAR(s.nominalSwingDuration(Leg::LF), 0.3, 1e-15);  // excludes eq. (14)
  // The swing after the current one: its lift-off plus the nominal duration.
  EXPECT_NEAR(s.nextLiftoffTime(Leg::LF) + s.nominalSwingDuration(Leg::LF), 1.2 + 0.08 + 0.3, 1e-12);
  s.stop();
  std::vector<Event> events;
  runUntil(s, 1.0, events);
  ASSERT_EQ(events.size(), 1u);  // LF lands at 0.38, nothing lifts off
  EXPECT_NEAR(events[0].t, 0.38, 1e-12);
  EXPECT_TRUE(s.isStanding());
  EXPECT_DOUBLE_EQ(s.cycleDuration(), 0.0);
}

TEST(ContactSchedule, EquationFourteenExtendsTheSwingExactly) {
  ContactSchedule s(params());
  ASSERT_EQ(s.start(trotGait()), ScheduleStatus::kOk);
  s.advance(0.1);  // LF swings [0, 0.4)
  EXPECT_EQ(s.adaptSwing(Leg::RF, 0.1, 0.1), ScheduleStatus::kNotSwinging);
  EXPECT_EQ(s.adaptSwing(Leg::LF, NAN, 0.1), ScheduleStatus::kInvalidInput);
  // eq. (14): t~ = t_swing + k_o (h_stance + h*) = 0.4 + 0.8 * (0.12 + 0.08) = 0.56.
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.12, 0.08), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.56, 1e-12);
  EXPECT_NEAR(s.swingExtension(Leg::LF), 0.16, 1e-12);
  EXPECT_NEAR(s.timeUntilStance(Leg::LF), 0.46, 1e-12);
  // Repeated calls set the extension, they do not accumulate.
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.12, 0.08), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.56, 1e-12);
  // A lower foothold does not shorten the swing (ratchet).
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.05, 0.0), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.56, 1e-12);
  // A higher one lengthens it to its own value: 0.4 + 0.8 * 0.3.
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.2, 0.1), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.64, 1e-12);
  // Capped at max_extension_s = 0.4.
  ASSERT_EQ(s.adaptSwing(Leg::LF, 2.0, 2.0), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::LF), 0.8, 1e-12);
  // Negative swing-over height (inconsistent input) gives no extension on another swing.
  ASSERT_EQ(s.adaptSwing(Leg::RH, -0.3, 0.1), ScheduleStatus::kOk);
  EXPECT_NEAR(s.swingDuration(Leg::RH), 0.4, 1e-12);
}

// Paper Fig. 4: a large LF step in a trot delays LF's touch-down; the lift-offs of RF and LH, which
// wait for LF, are delayed by the same amount; RH lands on time (three-leg support), and the whole
// gait afterwards runs late by the same amount.
TEST(ContactSchedule, FigureFourLargeStepOfLF) {
  const GaitPattern g = trotGait();
  ContactSchedule nominal(params());
  ContactSchedule adapted(params());
  ASSERT_EQ(nominal.start(g), ScheduleStatus::kOk);
  ASSERT_EQ(adapted.start(g), ScheduleStatus::kOk);
  std::vector<Event> ev_nom, ev_ad;
  runUntil(nominal, 0.1, ev_nom);
  runUntil(adapted, 0.1, ev_ad);
  const double h_stance = 0.25, h_star = 0.05;  // a 0.25 m step up onto a 0.05 m lower landing
  const double delta = 0.8 * (h_stance + h_star);  // 0.24 s
  ASSERT_EQ(adapted.adaptSwing(Leg::LF, h_stance, h_star), ScheduleStatus::kOk);
  EXPECT_NEAR(adapted.nextTouchdownTime(Leg::LF), 0.4 + delta, 1e-12);
  EXPECT_NEAR(adapted.nextTouchdownTime(Leg::RH), 0.4, 1e-12);
  EXPECT_NEAR(adapted.nextLiftoffTime(Leg::RF), 0.4 + delta, 1e-12);
  EXPECT_NEAR(adapted.nextLiftoffTime(Leg::LH), 0.4 + delta, 1e-12);
  // eq. (1) of the grounded RF now reports the later lift-off, the foothold search uses it.
  EXPECT_NEAR(adapted.timeToLiftoff(Leg::RF), 0.3 + delta, 1e-12);

  // Three legs support the robot while LF finishes its long swing.
  int min_contacts = 4;
  while (adapted.time() < 0.4 + delta - 1e-6) {
    adapted.advance(kDt);
    for (Leg leg : kLegs) {
      if (adapted.liftedOff(leg)) ev_ad.push_back({leg, true, adapted.lastLiftoffTime(leg)});
      if (adapted.touchedDown(leg)) ev_ad.push_back({leg, false, adapted.lastTouchdownTime(leg)});
    }
    if (adapted.time() > 0.4 + 1e-6) min_contacts = std::min(min_contacts, adapted.numContacts());
  }
  EXPECT_EQ(min_contacts, 3);
  runUntil(adapted, 4.0, ev_ad);
  runUntil(nominal, 4.0 - delta, ev_nom);
  // Every event after LF's nominal touch-down is the nominal one shifted by delta, except RH's
  // touch-down at 0.4 which happens on time.
  std::vector<Event> expected;
  for (const Event& e : ev_nom) {
    const bool before = e.t < 0.4 - 1e-9 || (e.t < 0.4 + 1e-9 && !e.liftoff && e.leg == Leg::RH);
    expected.push_back({e.leg, e.liftoff, before ? e.t : e.t + delta});
  }
  auto by_time = [](const Event& a, const Event& b) {
    return a.t < b.t - 1e-9 || (std::abs(a.t - b.t) <= 1e-9 && index(a.leg) < index(b.leg));
  };
  std::sort(expected.begin(), expected.end(), by_time);
  std::sort(ev_ad.begin(), ev_ad.end(), by_time);
  ASSERT_EQ(ev_ad.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(ev_ad[k].leg, expected[k].leg) << k;
    EXPECT_EQ(ev_ad[k].liftoff, expected[k].liftoff) << k;
    EXPECT_NEAR(ev_ad[k].t, expected[k].t, 1e-9) << k;
  }
  EXPECT_GT(expected.size(), 30u);
}

TEST(ContactSchedule, BothDiagonalLegsExtendedWaitForTheLaterNotTheSum) {
  ContactSchedule s(params());
  ASSERT_EQ(s.start(trotGait()), ScheduleStatus::kOk);
  s.advance(0.1);
  ASSERT_EQ(s.adaptSwing(Leg::LF, 0.2, 0.0), ScheduleStatus::kOk);  // e = 0.16
  ASSERT_EQ(s.adaptSwing(Leg::RH, 0.1, 0.0), ScheduleStatus::kOk);  // e = 0.08 < 0.16
  EXPECT_NEAR(s.nextTouchdownTime(Leg::LF), 0.56, 1e-12);
  EXPECT_NEAR(s.nextTouchdownTime(Leg::RH), 0.48, 1e-12);
  EXPECT_NEAR(s.nextLiftoffTime(Leg::RF), 0.56, 1e-12);
  ASSERT_EQ(s.adaptSwing(Leg::RH, 0.25, 0.0), ScheduleStatus::kOk);  // e = 0.20 > 0.16
  EXPECT_NEAR(s.nextLiftoffTime(Leg::RF), 0.60, 1e-12);
  EXPECT_NEAR(s.nextLiftoffTime(Leg::LH), 0.60, 1e-12);
  EXPECT_NEAR(s.nextLiftoffTime(Leg::LF), 1.00, 1e-12);  // next cycle also 0.2 late
  EXPECT_NEAR(s.nextLiftoffTime(Leg::RH), 1.00, 1e-12);
}

// Random step heights at random times during every swing: the lift-off sequence stays that of the
// nominal gait, each swing lasts t_swing + k_o * (largest h_max seen during it), and the support
// never drops below the gait's nominal minimum.
void checkRandomHeights(const GaitPattern& g, const std::vector<std::vector<Leg>>& groups,
                        int nominal_min_contacts, unsigned seed) {
  ContactSchedule s(params());
  ASSERT_EQ(s.start(g), ScheduleStatus::kOk);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> height(0.0, 0.2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<double, kNumLegs> max_h{};
  std::vector<std::vector<Leg>> sequence;  // groups of simultaneous lift-offs
  double last_lift_t = -1.0;
  int swings_checked = 0;
  int extended_swings = 0;
  int min_contacts = 4;
  while (sequence.size() < 61 && s.time() < 100.0) {
    s.advance(kDt);
    for (Leg leg : kLegs) {
      const std::size_t i = index(leg);
      if (s.touchedDown(leg)) {
        const double swing = s.lastTouchdownTime(leg) - s.lastLiftoffTime(leg);
        const double expected = g.swing_fraction[i] * g.cycle_s + std::min(0.8 * max_h[i], 0.4);
        EXPECT_NEAR(swing, expected, 1e-9) << kLegNames[i];
        ++swings_checked;
        extended_swings += expected - g.swing_fraction[i] * g.cycle_s > 0.05 ? 1 : 0;
      }
      if (s.liftedOff(leg)) {
        max_h[i] = 0.0;
        const double t = s.lastLiftoffTime(leg);
        if (sequence.empty() || t > last_lift_t + 1e-9) sequence.emplace_back();
        sequence.back().push_back(leg);
        last_lift_t = t;
      }
      if (!s.inContact(leg) && unit(rng) < 0.05) {
        const double hs = height(rng), hstar = height(rng);
        max_h[i] = std::max(max_h[i], hs + hstar);
        ASSERT_EQ(s.adaptSwing(leg, hs, hstar), ScheduleStatus::kOk);
      }
    }
    min_contacts = std::min(min_contacts, s.numContacts());
  }
  ASSERT_EQ(sequence.size(), 61u);
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    std::vector<Leg> got = sequence[k];
    std::vector<Leg> want = groups[k % groups.size()];
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << "lift-off group " << k;
  }
  EXPECT_GE(swings_checked, 60 * static_cast<int>(groups[0].size()));
  EXPECT_GT(extended_swings, swings_checked * 3 / 4);  // the adaptation is really exercised
  EXPECT_GE(min_contacts, nominal_min_contacts);
}

TEST(ContactSchedule, LiftoffOrderPreservedUnderRandomStepHeightsWalk) {
  checkRandomHeights(walkGait(), {{Leg::LF}, {Leg::RH}, {Leg::RF}, {Leg::LH}}, 3, 11);
}

TEST(ContactSchedule, LiftoffOrderPreservedUnderRandomStepHeightsTrot) {
  checkRandomHeights(trotGait(), {{Leg::LF, Leg::RH}, {Leg::RF, Leg::LH}}, 2, 12);
}

TEST(ContactSchedule, LiftoffOrderPreservedUnderRandomStepHeightsPace) {
  checkRandomHeights(paceGait(), {{Leg::LF, Leg::LH}, {Leg::RF, Leg::RH}}, 2, 13);
}

TEST(ContactSchedule, RealTimeCallsDoNotAllocate) {
  ContactSchedule s(params());
  const GaitPattern trot = trotGait();
  const GaitPattern walk = walkGait();
  s.advance(kDt);  // warm-up
  std::size_t allocations = 1;
  double sum = 0.0;
  {
    perceptive::test::AllocationCounter c;
    s.start(trot);
    for (int k = 0; k < 2000; ++k) {
      s.advance(kDt);
      if (k == 1000) s.start(walk);
      for (Leg leg : kLegs) {
        s.adaptSwing(leg, 0.05, 0.02);
        sum += s.timeToLiftoff(leg) + s.timeToTouchdown(leg) + s.swingPhase(leg) +
               s.stancePhase(leg) + s.stanceDuration(leg) + s.swingDuration(leg);
      }
    }
    s.stop();
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_FALSE(std::isnan(sum));
}

TEST(ContactSchedule, InvalidInputsAreRejected) {
  ContactSchedule s(params());
  GaitPattern bad = trotGait();
  bad.swing_fraction[2] = 1.0;
  EXPECT_EQ(s.start(bad), ScheduleStatus::kInvalidPattern);
  EXPECT_TRUE(s.isStanding());
  try {
    validateGaitPattern(bad, "config/gaits.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "config/gaits.yaml: gait 'trot': key 'swing_fraction.LH': expected a number in "
                 "[0, 1), got 1");
  }
  GaitPattern bad_cycle = trotGait();
  bad_cycle.cycle_s = 0.0;
  EXPECT_THROW(validateGaitPattern(bad_cycle), ConfigError);
  EXPECT_NO_THROW(validateGaitPattern(trotGait()));
  ContactScheduleParams p;
  p.obstacle_gain_s_per_m = -1.0;
  EXPECT_THROW(ContactSchedule{p}, ConfigError);
  // Negative or NaN dt leaves the clock alone.
  s.advance(-1.0);
  s.advance(NAN);
  EXPECT_DOUBLE_EQ(s.time(), 0.0);
}

}  // namespace
}  // namespace perceptive
