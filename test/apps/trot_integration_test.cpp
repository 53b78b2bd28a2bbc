// Integration test of the trot (issue #7's CI trial): run_trial starts the simulator and the controller
// (--controller trot, LocomotionController) as LCM processes inside its private network namespace,
// lockstep, blind mode, flat ground, 0.3 m/s forward for 10 s of simulated time. Label "integration";
// skipped when the binaries are not built in this build tree. The full 60 s campaign is
// apps/run_trial/campaign_issue7.sh (by hand).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "json.hpp"
#include "run_trial_process.hpp"

namespace {

using perceptive::app::Json;

using perceptive::test::kRunTrial;
using perceptive::test::kSim;
using perceptive::test::runTrial;
using Result = perceptive::test::TrialResult;
bool haveBinaries() { return perceptive::test::haveTrialBinaries(); }

TEST(TrotIntegrationTest, BlindFlatTrotAt03MpsWalksTenSecondsWithoutFalling) {
  if (!haveBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal and perceptive_controller";
  const Result r = runTrial(
      "--scenario flat --controller blind --controller-kind trot --velocity 0.3 --duration 10 --seed 1 "
      "--sim-arg --camera --sim-arg off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  const Json& sim = rep.at("sim");
  // Ten seconds without a fall: the 5 m goal is out of reach in 10 s, so the trial ends by time.
  EXPECT_EQ(sim.at("outcome").asString(), "timeout") << r.err;
  EXPECT_EQ(rep.at("failure_reason").asString(), "timeout");
  EXPECT_EQ(sim.at("watchdog_trips").asNumber(), 0.0);
  const auto& base = sim.at("final_base").items();
  ASSERT_EQ(base.size(), 3u);
  EXPECT_NEAR(base[2].asNumber(), 0.52, 0.02);   // walking height (config torso.nominal_height_m)
  EXPECT_NEAR(base[1].asNumber(), 0.0, 0.1);     // kept its heading
  // 1 s stand-up, 0.5 s settle, then 8.5 s at 0.3 m/s: 2.55 m at perfect tracking.
  EXPECT_GT(base[0].asNumber(), 2.0);
  EXPECT_LT(base[0].asNumber(), 2.8);

  const Json& cs = rep.at("controller_stats");
  EXPECT_EQ(cs.at("controller").asString(), "trot");
  EXPECT_EQ(cs.at("mode").asString(), "blind");
  EXPECT_EQ(cs.at("controller_status_counts").at("ok").asNumber(), cs.at("ticks").asNumber());
  const Json& l = cs.at("locomotion");
  // Velocity tracking over the walking ticks (measured base twist in the control frame).
  const auto& meas = l.at("mean_measured_twist").items();
  EXPECT_NEAR(meas[0].asNumber(), 0.3, 0.05);
  EXPECT_NEAR(meas[1].asNumber(), 0.0, 0.02);
  EXPECT_NEAR(meas[2].asNumber(), 0.0, 0.02);
  EXPECT_EQ(l.at("wbc_failures").asNumber(), 0.0);
  EXPECT_EQ(l.at("invalid_states").asNumber(), 0.0);
  // Every 8th tick plans (50 Hz); nearly all plans are accepted and the tick uses them.
  EXPECT_GT(l.at("plans_solved").asNumber(), 0.95 * l.at("plan_requests").asNumber());
  EXPECT_GT(l.at("plan_ticks").asNumber(), 0.95 * (l.at("ticks").asNumber() - l.at("stand_up_ticks").asNumber()));
  // About 8.5 s / 0.8 s × 4 touch-downs, each within 1 cm of its swing target horizontally.
  EXPECT_GT(l.at("touchdowns").asNumber(), 36.0);
  const auto& td = l.at("mean_touchdown_error_m").items();
  EXPECT_LT(std::hypot(td[0].asNumber(), td[1].asNumber()), 0.01);
  // The six sub-stages are timed into the stats.
  for (const char* s : {"schedule", "footholds", "plan", "swing", "wbc", "impedance"}) {
    EXPECT_GT(cs.at("stages_us").at(s).at("p50").asNumber(), 0.0) << s;
  }
}

// The CI trial in the report's own terms: the blind trot reaches a goal 1.5 m ahead (success = base within
// 0.3 m of the goal, no fall) well before the time limit.
TEST(TrotIntegrationTest, BlindFlatTrotReachesAGoalAndTheReportSaysSuccess) {
  if (!haveBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal and perceptive_controller";
  const Result r = runTrial(
      "--scenario flat --controller blind --controller-kind trot --velocity 0.3 --goal 1.5,0 --duration 10 "
      "--seed 2 --sim-arg --camera --sim-arg off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_TRUE(rep.at("success").asBool()) << r.out;
  EXPECT_EQ(rep.at("outcome").asString(), "goal");
  EXPECT_EQ(rep.at("failure_reason").asString(), "");
  // 1.5 s of stand-up and settling, then 1.2 m (goal radius 0.3 m) at about 0.3 m/s: ~5.5 s.
  EXPECT_GT(rep.at("duration_s").asNumber(), 4.5);
  EXPECT_LT(rep.at("duration_s").asNumber(), 7.0);
  EXPECT_NEAR(rep.at("distance_m").asNumber(), 1.2, 0.1);
}

}  // namespace
