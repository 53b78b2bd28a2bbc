// Integration tests of issue #14 with the real run_trial (label integration): run_trial --start-offset
// moves the scenario's start in its frame (also a random family's drawn start), and the ci campaign
// (config/experiments/ci.yaml: four short lockstep trials; 1.5 s each under AddressSanitizer) run as two
// shards through GNU parallel and merged gives the same table and the same trial figures as the
// single-process run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "json_file.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "run_experiments_util.hpp"
#include "run_trial_process.hpp"

namespace {

using perceptive::app::Json;
using namespace perceptive::test;

const std::string kSource = PERCEPTIVE_SOURCE_DIR;

// A standing blind robot for 0.3 s without the camera: the trial only has to start where it is told.
const std::string kShort = " --controller blind --controller-kind stand --duration 0.3 --sim-arg --camera --sim-arg off";

void expectStart(const Json& report, double x, double y, double z, double yaw) {
  const Json& s = report.at("sim").at("start");
  ASSERT_EQ(s.size(), 4u) << report.dump(2);
  EXPECT_NEAR(s[0].get<double>(), x, 1e-12);
  EXPECT_NEAR(s[1].get<double>(), y, 1e-12);
  EXPECT_NEAR(s[2].get<double>(), z, 1e-12);
  EXPECT_NEAR(s[3].get<double>(), yaw, 1e-12);
}

TEST(RunTrialStartOffset, MovesTheScenarioStartInItsFrame) {
  if (!haveTrialBinaries()) GTEST_SKIP() << "needs " << kRunTrial;
  const TempDir dir;
  // A scenario whose start is turned by 0.5 rad: the offset is along its heading and to its left.
  writeText(dir.path + "/scenarios.yaml", R"(turned:
  scene: {generator: flat}
  start: {x: 1.0, y: 2.0, z: 0.56, yaw: 0.5}
  goal: {x: 6.0, y: 2.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 5.0
)");
  const std::string file = " --scenarios-file " + dir.path + "/scenarios.yaml";
  const TrialResult plain = runTrial("--scenario turned" + file + kShort);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const Json p = Json::parse(plain.out);
  expectStart(p, 1.0, 2.0, 0.56, 0.5);
  EXPECT_TRUE(p.at("start_offset").is_null());

  const TrialResult moved = runTrial("--scenario turned --start-offset 0.2,0.1,-0.3" + file + kShort);
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  const Json m = Json::parse(moved.out);
  const double c = std::cos(0.5), s = std::sin(0.5);
  expectStart(m, 1.0 + 0.2 * c - 0.1 * s, 2.0 + 0.2 * s + 0.1 * c, 0.56, 0.2);
  EXPECT_EQ(m.at("start_offset"), Json::parse("[0.2, 0.1, -0.3]"));
  // The robot stands where it was put.
  const Json& base = m.at("sim").at("final_base");
  EXPECT_NEAR(base[0].get<double>(), 1.0 + 0.2 * c - 0.1 * s, 0.03);
  EXPECT_NEAR(base[1].get<double>(), 2.0 + 0.2 * s + 0.1 * c, 0.03);
  // The goal stays the scenario's.
  EXPECT_EQ(m.at("sim").at("goal"), Json::parse("[6.0, 2.0]"));

  // A random family: the offset applies to the start drawn from the seed.
  const auto scenarios = perceptive::loadScenarios(kSource + "/config/scenarios.yaml");
  const perceptive::ScenarioConfig* steps = nullptr;
  for (const auto& sc : scenarios) {
    if (sc.name == "random_steps") steps = &sc;
  }
  ASSERT_NE(steps, nullptr);
  const perceptive::ScenarioConfig drawn = perceptive::drawScenario(*steps, 5);
  const TrialResult r = runTrial("--scenario random_steps --seed 5 --start-offset 0,-0.15,0.1" + kShort);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double cd = std::cos(drawn.yaw_start), sd = std::sin(drawn.yaw_start);
  expectStart(Json::parse(r.out), drawn.p_W_start.x() + 0.15 * sd, drawn.p_W_start.y() - 0.15 * cd,
              drawn.p_W_start.z(), drawn.yaw_start + 0.1);

  // Usage: three numbers, and not with --scene.
  EXPECT_EQ(runTrial("--scenario flat --start-offset 0.1,0.2").exit_code, 2);
  EXPECT_EQ(runTrial("--scene x.xml --start 0,0,0.56,0 --goal 1,0 --start-offset 0,0,0").exit_code, 2);
}

// The figures of a trial that lockstep makes the same in every run (no wall-clock figure).
const std::vector<std::string> kDeterministicColumns = {
    "id", "cell", "status", "success", "cause", "outcome", "failure_reason", "distance_m", "duration_s",
    "mean_velocity_mps", "walk_start_s", "seed", "start_offset.0", "start_offset.1", "start_offset.2",
    "sim.start.0", "sim.start.1", "sim.start.3", "sim.final_base.0", "sim.final_base.1", "sim.final_base.2",
    "sim.ticks", "controller_stats.ticks", "clouds.published", "plot.path"};

TEST(RunExperimentsIntegrationTest, TwoShardsThroughGnuParallelMergeToTheSingleRun) {
  if (!haveTrialBinaries()) GTEST_SKIP() << "needs " << kRunTrial;
  if (runCommand("parallel --version").exit_code != 0) {
    GTEST_SKIP() << "needs GNU parallel (Debian package parallel: ./setup.sh)";
  }
  const TempDir dir;
  std::string campaign = kSource + "/config/experiments/ci.yaml";
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer a controller tick takes ~20 ms (~8x slower than real time): the same campaign
  // with 1.5 s trials keeps the test near a minute and a half.
  {
    std::string text = readText(campaign);
    for (const std::string d : {"duration_s: 3.0", "duration_s: 4.0"}) {
      for (std::size_t at = text.find(d); at != std::string::npos; at = text.find(d)) {
        text.replace(at, d.size(), "duration_s: 1.5");
      }
    }
    campaign = dir.path + "/ci_short.yaml";
    writeText(campaign, text);
  }
#endif
  const std::string base = kRunExperiments + " " + campaign + " --no-progress";
  const CommandResult single = runCommand(base + " --jobs 2 --out " + dir.path + "/single");
  ASSERT_EQ(single.exit_code, 0) << single.out;
  // Two shards as two GNU parallel jobs on this host (with --sshloginfile, on other hosts), then the merge.
  const CommandResult sharded = runCommand("parallel --will-cite --halt now,fail=1 -j 2 " + base +
                                           " --jobs 1 --shard {}/2 --out " + dir.path + "/shard{} ::: 1 2");
  ASSERT_EQ(sharded.exit_code, 0) << sharded.out;
  const Csv s1 = readCsv(dir.path + "/shard1/trials.csv"), s2 = readCsv(dir.path + "/shard2/trials.csv");
  const CommandResult merged =
      runCommand(base + " --out " + dir.path + "/merged --merge " + dir.path + "/shard1 " + dir.path + "/shard2");
  ASSERT_EQ(merged.exit_code, 0) << merged.out;

  const Csv a = readCsv(dir.path + "/single/trials.csv"), b = readCsv(dir.path + "/merged/trials.csv");
  ASSERT_EQ(a.rows.size(), 4u) << single.out;
  ASSERT_EQ(b.rows.size(), 4u) << merged.out;
  // Each shard ran its half.
  EXPECT_EQ(s1.rows.size(), 2u);
  EXPECT_EQ(s2.rows.size(), 2u);
  EXPECT_EQ(a.header, b.header);
  for (const auto& row : a.rows) {
    const auto ra = a.row(row[0]);
    const auto rb = b.row(row[0]);
    // A trial that did not run to its end (e.g. a process that did not come up) shows its log.
    EXPECT_EQ(ra.at("status"), "ran") << row[0] << ": " << ra.at("campaign.exit") << "\n"
                                      << readText(dir.path + "/single/logs/" + row[0] + ".log");
    EXPECT_EQ(rb.at("status"), "ran") << row[0] << ": " << rb.at("campaign.exit") << "\n"
                                      << readText(dir.path + "/shard1/logs/" + row[0] + ".log")
                                      << readText(dir.path + "/shard2/logs/" + row[0] + ".log");
    for (const std::string& col : kDeterministicColumns) {
      ASSERT_TRUE(ra.count(col)) << col;
      EXPECT_EQ(ra.at(col), rb.at(col)) << row[0] << " " << col;
    }
    // The trial ran its simulated time or ended before it.
    EXPECT_GT(std::stod(ra.at("sim.ticks")), 0.0);
  }
  EXPECT_EQ(readText(dir.path + "/single/table.md"), readText(dir.path + "/merged/table.md"));
  // The merged directory has every cell's trace from its shard.
  for (const std::string cell : {"flat_blind", "step_down"}) {
    EXPECT_TRUE(isPng(dir.path + "/merged/plots/trace_" + cell + ".png")) << cell;
  }
  EXPECT_TRUE(isPng(dir.path + "/merged/plots/success_rate.png"));
}

}  // namespace
