// Closed loop on the paper's scenes (issue #13): the perceptive trot (mapper + foothold search + shaped
// swings + leg reach, lockstep, three processes) climbs `stairs_steep_up` (15 of 18 start poses in
// docs/results.md), walks down the 0.17 m `step_down` (5/5 sim seeds) and crosses `stair_gap_up` (since
// the map's free-space bound and the pit and drop checks, fifth round: from the default start sim seeds
// 0, 1, 3, 4 reach the goal and seed 2 falls; 4 of 6 campaign trials); the blind trot (footnote 4) fails
// on `stair_gap_up`. Label closed_loop: run by `./run.sh test` (Release), not under the sanitizers
// (8-11 s simulated each; under ASan that would take most of the CI budget).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "json_file.hpp"
#include "run_trial_process.hpp"

namespace {

using perceptive::app::Json;
using perceptive::test::runTrial;

Json trial(const std::string& scenario, const std::string& controller) {
  const perceptive::test::TrialResult r =
      runTrial("--scenario " + scenario + " --controller " + controller + " --seed 1 --velocity 0.3");
  EXPECT_EQ(r.exit_code, 0) << r.err.substr(r.err.size() > 3000 ? r.err.size() - 3000 : 0);
  return Json::parse(r.out, nullptr, false);
}

TEST(PaperScenesClosedLoop, PerceptiveTrotWalksDownTheStep) {
  const Json rep = trial("step_down", "perceptive");
  ASSERT_TRUE(rep.is_object());
  EXPECT_EQ(rep.at("outcome"), "goal") << rep.dump().substr(0, 2000);
  EXPECT_GT(rep.at("distance_m").get<double>(), 1.8);
  // The pipeline really ran: maps in the loop, footholds from the search.
  EXPECT_GT(rep.at("maps").at("received_by_controller").get<double>(), 20);
  EXPECT_GT(rep.at("controller_stats").at("locomotion").at("foothold_provider_calls").get<double>(), 1000);
}

TEST(PaperScenesClosedLoop, PerceptiveTrotClimbsTheSteepStairs) {
  const Json rep = trial("stairs_steep_up", "perceptive");
  ASSERT_TRUE(rep.is_object());
  EXPECT_EQ(rep.at("outcome"), "goal") << rep.dump().substr(0, 2000);
  EXPECT_GT(rep.at("distance_m").get<double>(), 4.0);  // the 12 steps (3.48 m) and onto the top floor
  // The map was not shifted by a bad drift estimate (fourth round: 8 cm at the top before the gates).
  EXPECT_LT(std::abs(rep.at("mapper").at("drift").at("correction_sum_m").get<double>()), 0.01);
}

TEST(PaperScenesClosedLoop, PerceptiveTrotCrossesTheStairGap) {
  const Json rep = trial("stair_gap_up", "perceptive");
  ASSERT_TRUE(rep.is_object());
  EXPECT_EQ(rep.at("outcome"), "goal") << rep.dump().substr(0, 2000);
  EXPECT_GT(rep.at("distance_m").get<double>(), 2.5);  // the four beams (x 1.00-1.84) and onto the platform
}

TEST(PaperScenesClosedLoop, BlindTrotFailsOnTheStairGap) {
  const Json rep = trial("stair_gap_up", "blind");
  ASSERT_TRUE(rep.is_object());
  EXPECT_EQ(rep.at("outcome"), "fall") << rep.dump().substr(0, 2000);
  EXPECT_NE(rep.at("failure_reason").get<std::string>().find("body_contact:"), std::string::npos);
}

}  // namespace
