// Integration test of run_trial (apps/run_trial): the simulator (apps/sim_anymal) and the controller
// (apps/perceptive_controller) as separate LCM processes inside run_trial's private network namespace
// (the only way these tests start several LCM processes), lockstep, StandController on flat ground.
// Label "integration". Skipped when sim_anymal is not built in this build tree.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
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

TEST(RunTrialIntegrationTest, FlatStandLockstepReportsAStandingRobot) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  const std::string report_path = "/tmp/run_trial_test_report_" + std::to_string(getpid()) + ".json";
  // Camera at 212 x 120: the mapper runs (--controller perceptive), a Debug + ASan build at ~1 s a cloud.
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 3 --seed 3 --sim-arg --camera-width "
                            "--sim-arg 212 --sim-arg --camera-height --sim-arg 120 --report " + report_path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  // The file holds the same report as stdout.
  EXPECT_EQ(perceptive::app::readJsonFile(report_path), rep);
  std::remove(report_path.c_str());

  // The robot stood for the 3 s: no fall, no controller timeout; the goal 5 m away is not reached.
  const Json& sim = rep.at("sim");
  EXPECT_EQ(sim.at("outcome").get<std::string>(), "timeout") << r.err;
  EXPECT_EQ(rep.at("failure_reason").get<std::string>(), "timeout");
  EXPECT_FALSE(rep.at("success").get<bool>());
  EXPECT_DOUBLE_EQ(rep.at("duration_s").get<double>(), 3.0);
  const Json& base = sim.at("final_base");
  ASSERT_EQ(base.size(), 3u);
  EXPECT_NEAR(base[2].get<double>(), 0.54, 0.015);  // standing height (config/robot.yaml)
  EXPECT_LT(std::hypot(base[0].get<double>(), base[1].get<double>()), 0.02);
  EXPECT_LT(rep.at("distance_m").get<double>(), 0.02);
  EXPECT_EQ(sim.at("watchdog_trips").get<double>(), 0.0);

  // Lockstep: one tick per control period, every one answered, all kOk.
  const Json& cs = rep.at("controller_stats");
  EXPECT_EQ(cs.at("ticks").get<double>(), 1200.0);
  EXPECT_EQ(cs.at("states_received").get<double>(), 1200.0);
  EXPECT_EQ(cs.at("controller_status_counts").at("ok").get<double>(), 1200.0);
  EXPECT_EQ(cs.at("decode_errors").get<double>(), 0.0);
  EXPECT_EQ(cs.at("time_mode").get<std::string>(), "lockstep");
  const Json& tick = rep.at("control_tick_us");
  EXPECT_GT(tick.at("p50").get<double>(), 0.0);
  EXPECT_GE(tick.at("p99").get<double>(), tick.at("p50").get<double>());
  EXPECT_GE(tick.at("max").get<double>(), tick.at("p99").get<double>());
  // Lockstep has no deadline: no overruns or late starts, the compute time against the period instead.
  EXPECT_FALSE(rep.contains("overruns"));
  EXPECT_FALSE(rep.contains("late_starts"));
  EXPECT_FALSE(cs.contains("overruns"));
  EXPECT_EQ(rep.at("ticks_over_period"), cs.at("ticks_over_period"));
  EXPECT_TRUE(rep.at("ticks_over_period").is_number());
  // Stages that do not run yet have no figures: null, not 0 (the foothold search is issue #12).
  EXPECT_TRUE(rep.at("foothold_search_us").is_null());
  EXPECT_TRUE(cs.at("foothold_search_us").is_null());
  // --controller perceptive (the default) runs the elevation mapper as a third process, whatever the
  // controller kind: 18 clouds in 3 s at 6 Hz, all mapped. The stand controller takes no map.
  ASSERT_TRUE(rep.at("map_update_ms").is_object()) << rep.dump(2);
  EXPECT_GT(rep.at("map_update_ms").at("p50").get<double>(), 0.0);
  EXPECT_EQ(rep.at("clouds").at("published").get<int>(), 18);
  EXPECT_EQ(rep.at("clouds").at("received").get<int>(), 18);
  EXPECT_EQ(rep.at("map_updates").get<int>(), 18);
  EXPECT_EQ(rep.at("maps").at("received_by_sim").get<int>(), 18);
  EXPECT_TRUE(rep.at("map_staleness_s").is_null());
  EXPECT_EQ(rep.at("mapper_exit").get<std::string>(), "exit status 0");
  // The stand controller never lifts a foot: no walking phase, so no walking-phase velocity.
  EXPECT_TRUE(rep.at("walk_start_s").is_null());
  EXPECT_TRUE(rep.at("mean_velocity_mps").is_null());
  EXPECT_NEAR(rep.at("mean_velocity_overall_mps").get<double>(), rep.at("distance_m").get<double>() / 3.0, 1e-9);

  // Options are recorded under one naming (time_mode, controller, controller_kind) in the report and the
  // controller's stats; the scenario's command is passed to the controller.
  EXPECT_EQ(rep.at("time_mode").get<std::string>(), "lockstep");
  EXPECT_FALSE(rep.contains("mode"));
  EXPECT_FALSE(cs.contains("mode"));
  EXPECT_EQ(rep.at("controller").get<std::string>(), "perceptive");
  EXPECT_EQ(cs.at("controller").get<std::string>(), "perceptive");
  EXPECT_EQ(rep.at("controller_kind").get<std::string>(), "stand");
  EXPECT_EQ(cs.at("controller_kind").get<std::string>(), "stand");
  EXPECT_EQ(rep.at("sim").at("time_mode").get<std::string>(), "lockstep");
  EXPECT_EQ(rep.at("impedance").get<std::string>(), "on");
  EXPECT_EQ(rep.at("scenario").get<std::string>(), "flat");
  EXPECT_EQ(rep.at("seed").get<double>(), 3.0);
  ASSERT_EQ(rep.at("velocity_command").size(), 3u);
  EXPECT_EQ(rep.at("velocity_command")[0].get<double>(), 0.3);
  EXPECT_EQ(cs.at("velocity_command")[0].get<double>(), 0.3);

  // Lockstep is deterministic for a seed: a second run ends in the same state, bit for bit.
  const Result r2 = runTrial("--scenario flat --controller-kind stand --duration 3 --seed 3 --impedance off "
                             "--controller blind");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const Json rep2 = Json::parse(r2.out);
  EXPECT_EQ(rep2.at("sim").at("final_base").dump(), sim.at("final_base").dump());
  EXPECT_EQ(rep2.at("controller").get<std::string>(), "blind");
  EXPECT_EQ(rep2.at("controller_stats").at("controller").get<std::string>(), "blind");
  EXPECT_EQ(rep2.at("impedance").get<std::string>(), "off");
}

// A trial that ends in a fall still ran: exit 0, the simulator's reason in the report.
TEST(RunTrialIntegrationTest, FallIsReportedWithExitZero) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  // 3 kN sideways on the base for 0.3 s from t = 1 s (sim option passed through).
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 3 --sim-arg --push --sim-arg 1.0,0.3,0,3000,0 "
                            "--sim-arg --camera --sim-arg off");  // no camera: no mapping to wait for
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_FALSE(rep.at("success").get<bool>());
  EXPECT_EQ(rep.at("outcome").get<std::string>(), "fall");
  const std::string reason = rep.at("failure_reason").get<std::string>();
  EXPECT_TRUE(reason == "orientation" || reason == "base_height" || reason.rfind("body_contact:", 0) == 0) << reason;
  EXPECT_EQ(reason, rep.at("sim").at("failure_reason").get<std::string>());
  // A body-contact fall names both geoms and where they touched, with the feet at that instant.
  const Json& fc = rep.at("sim").at("failure_contact");
  if (reason.rfind("body_contact:", 0) == 0) {
    ASSERT_TRUE(fc.is_object());
    EXPECT_EQ("body_contact:" + fc.at("robot_geom").get<std::string>(), reason);
    EXPECT_FALSE(fc.at("other_geom").get<std::string>().empty());
    EXPECT_EQ(fc.at("p_W_feet").size(), 4u);
    EXPECT_GE(fc.at("depth_m").get<double>(), 0.0);
    EXPECT_TRUE(fc.at("foot_depth_m").is_null() || fc.at("foot_depth_m").get<double>() >= 0.0);
    EXPECT_LT(std::abs(fc.at("p_W").at(2).get<double>()), 0.6);  // on or near the ground
  } else {
    EXPECT_TRUE(fc.is_null());
  }
  EXPECT_GT(rep.at("duration_s").get<double>(), 1.0);  // not before the push
  EXPECT_LT(rep.at("duration_s").get<double>(), 3.0);
  // The controller answered every state up to the fall.
  EXPECT_EQ(rep.at("controller_stats").at("ticks").get<double>(), rep.at("sim").at("ticks").get<double>());
}

// Real-time mode: both processes run against the wall clock; only the plumbing is asserted (timing
// figures belong to benchmarks and reports, not to unit tests).
TEST(RunTrialIntegrationTest, RealtimeTrialRunsAndRecordsItsMode) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 1 --realtime --sim-arg --camera --sim-arg off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_EQ(rep.at("time_mode").get<std::string>(), "realtime");
  EXPECT_EQ(rep.at("controller_stats").at("time_mode").get<std::string>(), "realtime");
  EXPECT_EQ(rep.at("sim").at("time_mode").get<std::string>(), "realtime");
  // Real time has a deadline: overruns and late starts are reported (their values are timing figures).
  EXPECT_TRUE(rep.at("overruns").is_number());
  EXPECT_TRUE(rep.at("late_starts").is_number());
  EXPECT_EQ(rep.at("overruns"), rep.at("controller_stats").at("overruns"));
  EXPECT_NE(rep.at("outcome").get<std::string>(), "controller_timeout");
  EXPECT_GT(rep.at("controller_stats").at("ticks").get<double>(), 0.0);
  EXPECT_NE(r.err.find("perceptive_controller: real-time loop at 400 Hz: "), std::string::npos) << r.err;
}

TEST(RunTrialIntegrationTest, AControllerThatCannotStartMeansTheTrialDoesNotRun) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  // The controller cannot load its configuration, exits before subscribing: no trial, exit status 4.
  const Result r = runTrial("--scenario flat --duration 1 --controller-arg --config-dir --controller-arg /nonexistent");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("the controller did not come up"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(RunTrialIntegrationTest, UsageErrorsExitWithTwo) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  Result r = runTrial("--scenario no_such_scenario");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--scenario 'no_such_scenario' is not in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("flat"), std::string::npos) << r.err;
  r = runTrial("--scenario flat --scene x.xml");
  EXPECT_EQ(r.exit_code, 2);
  r = runTrial("--scenario flat --velocity 1,2,3,4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--velocity: expected VX[,VY,WZ] (1 to 3 comma-separated numbers), got '1,2,3,4'"),
            std::string::npos)
      << r.err;
  r = runTrial("--scenario flat --controller stand");  // the pipeline is perceptive|blind
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--controller: stand not in {perceptive,blind}"), std::string::npos) << r.err;
  r = runTrial("--scenario flat --duration 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--duration: expected a number > 0, got '0'"), std::string::npos) << r.err;
  r = runTrial("--scenario flat --no-such-option");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
}

// Every app lists every option with its default on --help (exit 0). No LCM is started.
TEST(RunTrialIntegrationTest, EveryAppListsItsOptionsWithDefaultsOnHelp) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  const auto help = [](const std::string& exe) { return perceptive::test::runCommand(exe + " --help"); };
  const Result t = help(kRunTrial);
  EXPECT_EQ(t.exit_code, 0);
  for (const char* o : {"--controller TEXT:{perceptive,blind}=perceptive", "--controller-kind TEXT:{trot,stand}=trot",
                        "--lockstep", "--realtime", "--seed INT:>= 0=0", "--impedance TEXT:{on,off}=on"}) {
    EXPECT_NE(t.out.find(o), std::string::npos) << o << "\n" << t.out;
  }
  const Result c = help(perceptive::test::kController);
  EXPECT_EQ(c.exit_code, 0);
  for (const char* o : {"--controller TEXT:{perceptive,blind}=perceptive", "--controller-kind TEXT:{trot,stand}=trot",
                        "--lockstep", "--realtime", "--velocity VX[,VY,WZ]=0", "--stand-ramp FLOAT:> 0=1.5"}) {
    EXPECT_NE(c.out.find(o), std::string::npos) << o << "\n" << c.out;
  }
  EXPECT_EQ(c.out.find("--mode"), std::string::npos) << c.out;
  const Result s = help(kSim);
  EXPECT_EQ(s.exit_code, 0);
  for (const char* o : {"--lockstep", "--realtime", "--camera TEXT:{on,off}=on", "--timestep FLOAT:> 0=0.0005"}) {
    EXPECT_NE(s.out.find(o), std::string::npos) << o << "\n" << s.out;
  }
}

}  // namespace
