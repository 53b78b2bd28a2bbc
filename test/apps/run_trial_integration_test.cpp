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

#include "json.hpp"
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
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 3 --seed 3 --report " + report_path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  // The file holds the same report as stdout.
  EXPECT_EQ(perceptive::app::readJsonFile(report_path).dump(), rep.dump());
  std::remove(report_path.c_str());

  // The robot stood for the 3 s: no fall, no controller timeout; the goal 5 m away is not reached.
  const Json& sim = rep.at("sim");
  EXPECT_EQ(sim.at("outcome").asString(), "timeout") << r.err;
  EXPECT_EQ(rep.at("failure_reason").asString(), "timeout");
  EXPECT_FALSE(rep.at("success").asBool());
  EXPECT_DOUBLE_EQ(rep.at("duration_s").asNumber(), 3.0);
  const auto& base = sim.at("final_base").items();
  ASSERT_EQ(base.size(), 3u);
  EXPECT_NEAR(base[2].asNumber(), 0.54, 0.015);  // standing height (config/robot.yaml)
  EXPECT_LT(std::hypot(base[0].asNumber(), base[1].asNumber()), 0.02);
  EXPECT_LT(rep.at("distance_m").asNumber(), 0.02);
  EXPECT_EQ(sim.at("watchdog_trips").asNumber(), 0.0);

  // Lockstep: one tick per control period, every one answered, all kOk.
  const Json& cs = rep.at("controller_stats");
  EXPECT_EQ(cs.at("ticks").asNumber(), 1200.0);
  EXPECT_EQ(cs.at("states_received").asNumber(), 1200.0);
  EXPECT_EQ(cs.at("controller_status_counts").at("ok").asNumber(), 1200.0);
  EXPECT_EQ(cs.at("decode_errors").asNumber(), 0.0);
  EXPECT_EQ(cs.at("time_mode").asString(), "lockstep");
  const Json& tick = rep.at("control_tick_us");
  EXPECT_GT(tick.at("p50").asNumber(), 0.0);
  EXPECT_GE(tick.at("p99").asNumber(), tick.at("p50").asNumber());
  EXPECT_GE(tick.at("max").asNumber(), tick.at("p99").asNumber());
  EXPECT_TRUE(rep.at("overruns").isNumber());
  EXPECT_EQ(rep.at("foothold_search_us").at("max").asNumber(), 0.0);
  EXPECT_EQ(rep.at("map_update_ms").at("max").asNumber(), 0.0);

  // Options are recorded; the scenario's command is passed to the controller.
  EXPECT_EQ(rep.at("mode").asString(), "lockstep");
  EXPECT_EQ(rep.at("controller").asString(), "perceptive");
  EXPECT_EQ(rep.at("impedance").asString(), "on");
  EXPECT_EQ(rep.at("scenario").asString(), "flat");
  EXPECT_EQ(rep.at("seed").asNumber(), 3.0);
  ASSERT_EQ(rep.at("velocity_command").items().size(), 3u);
  EXPECT_EQ(rep.at("velocity_command").items()[0].asNumber(), 0.3);
  EXPECT_EQ(cs.at("velocity_command").items()[0].asNumber(), 0.3);

  // Lockstep is deterministic for a seed: a second run ends in the same state, bit for bit.
  const Result r2 = runTrial("--scenario flat --controller-kind stand --duration 3 --seed 3 --impedance off "
                             "--controller blind");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const Json rep2 = Json::parse(r2.out);
  EXPECT_EQ(rep2.at("sim").at("final_base").dump(), sim.at("final_base").dump());
  EXPECT_EQ(rep2.at("controller").asString(), "blind");
  EXPECT_EQ(rep2.at("impedance").asString(), "off");
}

// A trial that ends in a fall still ran: exit 0, the simulator's reason in the report.
TEST(RunTrialIntegrationTest, FallIsReportedWithExitZero) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  // 3 kN sideways on the base for 0.3 s from t = 1 s (sim option passed through).
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 3 --sim-arg --push --sim-arg 1.0,0.3,0,3000,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_FALSE(rep.at("success").asBool());
  EXPECT_EQ(rep.at("outcome").asString(), "fall");
  const std::string reason = rep.at("failure_reason").asString();
  EXPECT_TRUE(reason == "orientation" || reason == "base_height" || reason.rfind("body_contact:", 0) == 0) << reason;
  EXPECT_EQ(reason, rep.at("sim").at("failure_reason").asString());
  EXPECT_GT(rep.at("duration_s").asNumber(), 1.0);  // not before the push
  EXPECT_LT(rep.at("duration_s").asNumber(), 3.0);
  // The controller answered every state up to the fall.
  EXPECT_EQ(rep.at("controller_stats").at("ticks").asNumber(), rep.at("sim").at("ticks").asNumber());
}

// Real-time mode: both processes run against the wall clock; only the plumbing is asserted (timing
// figures belong to benchmarks and reports, not to unit tests).
TEST(RunTrialIntegrationTest, RealtimeTrialRunsAndRecordsItsMode) {
  if (!haveBinaries()) GTEST_SKIP() << "needs " << kRunTrial << " and " << kSim;
  const Result r = runTrial("--scenario flat --controller-kind stand --duration 1 --realtime --sim-arg --camera --sim-arg off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_EQ(rep.at("mode").asString(), "realtime");
  EXPECT_EQ(rep.at("controller_stats").at("time_mode").asString(), "realtime");
  EXPECT_NE(rep.at("outcome").asString(), "controller_timeout");
  EXPECT_GT(rep.at("controller_stats").at("ticks").asNumber(), 0.0);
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
  EXPECT_NE(r.err.find("--velocity expects VX[,VY,WZ]"), std::string::npos) << r.err;
}

}  // namespace
