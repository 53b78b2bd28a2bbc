// Integration tests of the trot: run_trial starts the simulator and the controller (--controller-kind
// trot, LocomotionController) as LCM processes inside its private network namespace, lockstep. Issue #7's
// CI trial: blind pipeline (--controller blind), flat ground, 0.3 m/s forward for 10 s of simulated time;
// issue #10: two lockstep trials with the same seed give identical reports. Label "integration";
// skipped when the binaries are not built in this build tree. The full 60 s campaign is
// apps/run_trial/campaign_trot.sh (by hand).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "json_file.hpp"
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
  EXPECT_EQ(sim.at("outcome").get<std::string>(), "timeout") << r.err;
  EXPECT_EQ(rep.at("failure_reason").get<std::string>(), "timeout");
  EXPECT_EQ(sim.at("watchdog_trips").get<double>(), 0.0);
  const Json& base = sim.at("final_base");
  ASSERT_EQ(base.size(), 3u);
  EXPECT_NEAR(base[2].get<double>(), 0.52, 0.02);   // walking height (config torso.nominal_height_m)
  EXPECT_NEAR(base[1].get<double>(), 0.0, 0.1);     // kept its heading
  // 1 s stand-up, 0.5 s settle, then 8.5 s at 0.3 m/s: 2.55 m at perfect tracking.
  EXPECT_GT(base[0].get<double>(), 2.0);
  EXPECT_LT(base[0].get<double>(), 2.8);

  // Mean velocity over the walking phase (from the first foot lift-off after the stand-up), within 10 %
  // of the command, and above the overall figure, which includes the drop and the stand-up.
  ASSERT_TRUE(rep.at("walk_start_s").is_number()) << rep.dump(2);
  const double walk_start = rep.at("walk_start_s").get<double>();
  EXPECT_GT(walk_start, 1.0);  // after the 1 s stand-up ramp
  EXPECT_LT(walk_start, 2.0);
  const double v_walk = rep.at("mean_velocity_mps").get<double>();
  const double v_overall = rep.at("mean_velocity_overall_mps").get<double>();
  EXPECT_NEAR(v_walk, 0.3, 0.03);
  EXPECT_GT(v_walk, v_overall);
  EXPECT_NEAR(v_overall, rep.at("distance_m").get<double>() / 10.0, 1e-9);
  EXPECT_EQ(sim.at("mean_velocity_mps"), rep.at("mean_velocity_mps"));
  EXPECT_EQ(sim.at("walk_start_s"), rep.at("walk_start_s"));
  std::printf("[ info ] trot 0.3 m/s: walking from %.4f s, mean velocity %.4f m/s walking, %.4f m/s overall\n",
              walk_start, v_walk, v_overall);

  // Lockstep: no deadline, so no overruns in the report; the compute time against the period instead.
  EXPECT_EQ(rep.at("time_mode").get<std::string>(), "lockstep");
  EXPECT_FALSE(rep.contains("overruns"));
  EXPECT_FALSE(rep.contains("late_starts"));
  EXPECT_TRUE(rep.at("ticks_over_period").is_number());
  EXPECT_TRUE(rep.at("foothold_search_us").is_null());
  EXPECT_TRUE(rep.at("map_update_ms").is_null());

  const Json& cs = rep.at("controller_stats");
  EXPECT_EQ(cs.at("controller_kind").get<std::string>(), "trot");
  EXPECT_EQ(cs.at("controller").get<std::string>(), "blind");
  EXPECT_EQ(cs.at("time_mode").get<std::string>(), "lockstep");
  EXPECT_FALSE(cs.contains("mode"));
  EXPECT_EQ(cs.at("controller_status_counts").at("ok").get<double>(), cs.at("ticks").get<double>());
  const Json& l = cs.at("locomotion");
  // Velocity tracking over the walking ticks (measured base twist in the control frame).
  const Json& meas = l.at("mean_measured_twist");
  EXPECT_NEAR(meas[0].get<double>(), 0.3, 0.05);
  EXPECT_NEAR(meas[1].get<double>(), 0.0, 0.02);
  EXPECT_NEAR(meas[2].get<double>(), 0.0, 0.02);
  EXPECT_EQ(l.at("wbc_failures").get<double>(), 0.0);
  EXPECT_EQ(l.at("invalid_states").get<double>(), 0.0);
  // Every 8th tick plans (50 Hz); nearly all plans are accepted and the tick uses them.
  EXPECT_GT(l.at("plans_solved").get<double>(), 0.95 * l.at("plan_requests").get<double>());
  EXPECT_GT(l.at("plan_ticks").get<double>(), 0.95 * (l.at("ticks").get<double>() - l.at("stand_up_ticks").get<double>()));
  // About 8.5 s / 0.8 s × 4 touch-downs, each within 1 cm of its swing target horizontally.
  EXPECT_GT(l.at("touchdowns").get<double>(), 36.0);
  const Json& td = l.at("mean_touchdown_error_m");
  EXPECT_LT(std::hypot(td[0].get<double>(), td[1].get<double>()), 0.01);
  // The six sub-stages are timed into the stats.
  for (const char* s : {"schedule", "footholds", "plan", "swing", "wbc", "impedance"}) {
    EXPECT_GT(cs.at("stages_us").at(s).at("p50").get<double>(), 0.0) << s;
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
  EXPECT_TRUE(rep.at("success").get<bool>()) << r.out;
  EXPECT_EQ(rep.at("outcome").get<std::string>(), "goal");
  EXPECT_EQ(rep.at("failure_reason").get<std::string>(), "");
  // 1.5 s of stand-up and settling, then 1.2 m (goal radius 0.3 m) at about 0.3 m/s: ~5.5 s.
  EXPECT_GT(rep.at("duration_s").get<double>(), 4.5);
  EXPECT_LT(rep.at("duration_s").get<double>(), 7.0);
  EXPECT_NEAR(rep.at("distance_m").get<double>(), 1.2, 0.1);
}

// Removes every figure that measures wall-clock time (it differs between any two runs), recursively.
void dropWallClockFigures(Json& j) {
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end();) {
    const std::string& k = it.key();
    const bool wall = k == "wall_time_s" || k == "ticks_over_period" || k == "scheduling" ||
                      (k.size() > 3 && (k.compare(k.size() - 3, 3, "_us") == 0 || k.compare(k.size() - 3, 3, "_ms") == 0));
    if (wall) {
      it = j.erase(it);
    } else {
      dropWallClockFigures(it.value());
      ++it;
    }
  }
}

// First path at which two JSON values differ ("" if equal), for the failure message.
std::string firstDifference(const Json& a, const Json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return path + "/" + it.key() + " (missing in the second)";
      const std::string d = firstDifference(it.value(), b.at(it.key()), path + "/" + it.key());
      if (!d.empty()) return d;
    }
    return a.size() == b.size() ? "" : path + " (extra keys in the second)";
  }
  return a == b ? "" : path + ": " + a.dump() + " vs " + b.dump();
}

// Lockstep is deterministic for a seed with the planner and the elevation mapper in the loop (the plan
// of tick k usable at tick k + L, solved between ticks; each map used from exactly its cloud's capture
// time + the configured latency, issue #11): two trials on the blocks scene, camera on (its noise is
// seeded), three processes, give the same report up to the wall-clock figures: same distance to the last
// bit, same plan and touch-down counts, same map counts and staleness.
TEST(TrotIntegrationTest, TwoLockstepTrialsWithTheSameSeedGiveIdenticalReports) {
  if (!haveBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal, perceptive_controller and elevation_mapper";
  // The camera at a quarter of its pixels (212 x 120): the map plumbing and its determinism are under
  // test, and a Debug + ASan mapper takes ~4 s per full 424 x 240 cloud (~1 s at this size).
  const std::string args =
      "--scenario blocks --controller perceptive --controller-kind trot --velocity 0.3 --duration 6 --seed 7 "
      "--sim-arg --camera-width --sim-arg 212 --sim-arg --camera-height --sim-arg 120";
  Json rep[2];
  for (int run = 0; run < 2; ++run) {
    const Result r = runTrial(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    rep[run] = Json::parse(r.out);
    // The map figures, before the wall-clock ones are dropped: the mapper ran as a third process and
    // mapped every cloud the simulator published; none was lost on the way (enlarged receive buffer).
    const Json& q = rep[run];
    EXPECT_EQ(q.at("mapper_exit").get<std::string>(), "exit status 0") << r.err;
    ASSERT_TRUE(q.at("map_update_ms").is_object()) << q.dump(2);
    EXPECT_GT(q.at("map_update_ms").at("p50").get<double>(), 0.0);
    EXPECT_GE(q.at("map_update_ms").at("max").get<double>(), q.at("map_update_ms").at("p50").get<double>());
    const Json& clouds = q.at("clouds");
    EXPECT_EQ(clouds.at("published").get<int>(), 36);  // 6 Hz from t = 0 for 6 s
    EXPECT_EQ(clouds.at("received").get<int>(), clouds.at("published").get<int>());
    EXPECT_EQ(clouds.at("lost").get<int>(), 0);
    EXPECT_EQ(clouds.at("over_bound").get<int>(), 0);
    EXPECT_EQ(clouds.at("superseded").get<int>(), 0);  // lockstep: one cloud in flight at a time
    EXPECT_EQ(q.at("map_updates").get<int>(), 36);
    const Json& maps = q.at("maps");
    for (const char* k : {"published", "received_by_sim", "received_by_controller", "handed_over"}) {
      EXPECT_EQ(maps.at(k).get<int>(), 36) << k;
    }
    EXPECT_EQ(maps.at("missed_by_sim").get<int>(), 0);
    EXPECT_EQ(maps.at("missing_in_controller").get<int>(), 0);
    // Staleness in simulated time: at least the 30 ms latency, at most latency + one camera period
    // (1/6 s, rounded up to the 2.5 ms tick).
    const Json& st = q.at("map_staleness_s");
    EXPECT_GE(st.at("p50").get<double>(), 0.03);
    EXPECT_LE(st.at("max").get<double>(), 0.03 + 1.0 / 6.0 + 0.0025 + 1e-9);
    // Every balance tick (after the 1 s stand-up) had a map: the first one is used from t = 30 ms.
    const Json& loco = q.at("controller_stats").at("locomotion");
    EXPECT_EQ(loco.at("terrain_ticks").get<double>(), loco.at("ticks").get<double>() - loco.at("stand_up_ticks").get<double>());
    dropWallClockFigures(rep[run]);
  }
  EXPECT_EQ(firstDifference(rep[0], rep[1]), "");
  // Not vacuous: the trial walked, planned with the modelled latency and the camera ran.
  EXPECT_GT(rep[0].at("distance_m").get<double>(), 1.0);
  const Json& loco = rep[0].at("controller_stats").at("locomotion");
  EXPECT_GT(loco.at("plans_solved").get<double>(), 50.0);
  EXPECT_EQ(rep[0].at("controller_stats").at("planner").at("kind").get<std::string>(), "lockstep");
  EXPECT_EQ(loco.at("plan_latency_ticks").at("max").get<double>(),
            rep[0].at("controller_stats").at("planner").at("latency_ticks").get<double>());
  EXPECT_GT(rep[0].at("sim").at("camera_frames").get<double>(), 30.0);
}

}  // namespace
