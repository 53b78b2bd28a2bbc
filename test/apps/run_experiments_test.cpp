// Tests of the campaign runner (apps/run_experiments, issue #14): the campaign files and their trials,
// the records, CSV and table with their numbers, resuming an interrupted campaign, a crashed / failed /
// hanging trial recorded while the campaign goes on — all on a fake run_trial (test/apps/fake_run_trial.sh,
// a canned report at once, its invocations logged). run_trial's --start-offset and the campaign run as two
// shards through GNU parallel, merged and compared with the single-process run, use the real run_trial:
// RunExperimentsIntegrationTest (label integration, test/apps/run_experiments_integration_test.cpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign.hpp"
#include "json_file.hpp"
#include "perceptive/common/errors.hpp"
#include "results.hpp"
#include "run_experiments_util.hpp"

namespace {

using namespace perceptive::app;
using namespace perceptive::test;

const std::string kSource = PERCEPTIVE_SOURCE_DIR;
const std::string kFake = kSource + "/test/apps/fake_run_trial.sh";

// A campaign of two cells: "alpha" (stairs up, seeds 1..3: seed 3 fails with body contact) and "beta"
// (stairs down, impedance off, seeds 3..6: seeds 3 and 6 are stuck), in one table beside paper figures.
const char* kTwoCells = R"(campaign: twocells
spread: {y_m: 0.1, yaw_deg: 6}
seed_base: 1
tables:
  - {name: main, title: "Main table", note: "A note."}
cells:
  - {name: alpha, table: main, row: "up", column: "impedance on", scenario: stairs_steep_up, velocity: 0.3,
     trials: 3, paper: {success: 10, trials: 18}}
  - {name: beta, table: main, row: "down", column: "impedance off", scenario: stairs_steep_down, impedance: off,
     velocity: 0.3, trials: 4, seed_base: 3, paper: {success: 12, trials: 18}}
)";

TEST(RunExperimentsCampaign, PaperCampaignHasTheSectionVITrials) {
  const Campaign c = loadCampaign(kSource + "/config/experiments/paper.yaml");
  const std::vector<Trial> trials = expandTrials(c);
  std::map<std::string, int> per_scenario_perceptive, per_scenario_blind;
  int gap = 0, stairs = 0, blind = 0;
  std::set<std::string> ids;
  for (const Trial& t : trials) {
    const CampaignCell& cell = c.cells[t.cell];
    EXPECT_TRUE(ids.insert(t.id).second) << t.id;
    if (cell.controller == "blind") {
      ++blind;
      continue;
    }
    if (cell.scenario.rfind("stair_gap_", 0) == 0) ++gap;
    if (cell.scenario.rfind("stairs_", 0) == 0) {
      ++stairs;
      EXPECT_DOUBLE_EQ(*cell.velocity, 0.3) << cell.name;
      EXPECT_EQ(cell.trials, 18) << cell.name;
    }
  }
  EXPECT_EQ(gap, 12);      // up/down x 0.3/0.5 m/s x 3
  EXPECT_EQ(stairs, 144);  // up/down x moderate/steep x impedance on/off x 18
  EXPECT_EQ(blind, 18);    // the stair gap up/down and the four stairs, 3 each
  EXPECT_EQ(trials.size(), 174u);
  // The paper's figures beside the cells of Table I.
  std::map<std::string, std::string> paper;
  for (const CampaignCell& cell : c.cells) paper[cell.name] = cell.paper.describe();
  EXPECT_EQ(paper["stairs_steep_up_imp_on"], "10/18");
  EXPECT_EQ(paper["stairs_steep_up_imp_off"], "3/18");
  EXPECT_EQ(paper["stairs_steep_down_imp_on"], "14/18");
  EXPECT_EQ(paper["stairs_steep_down_imp_off"], "12/18");
  EXPECT_EQ(paper["stairs_moderate_down_imp_off"], "18/18");
  EXPECT_EQ(paper["stair_gap_up_0.5"], "3/3");
  EXPECT_EQ(paper["stair_gap_down_blind"], "fails");

  const Campaign r = loadCampaign(kSource + "/config/experiments/random.yaml");
  const std::vector<Trial> rt = expandTrials(r);
  EXPECT_EQ(rt.size(), 80u);
  std::set<long long> seeds;
  for (const Trial& t : rt) seeds.insert(t.seed);
  EXPECT_EQ(seeds.size(), 20u);
  EXPECT_EQ(*seeds.begin(), 1);
  EXPECT_EQ(*seeds.rbegin(), 20);
  EXPECT_GE(expandTrials(loadCampaign(kSource + "/config/experiments/ci.yaml")).size(), 2u);
}

TEST(RunExperimentsCampaign, StartOffsetsSpreadDeterministically) {
  const Campaign c = loadCampaign(kSource + "/config/experiments/paper.yaml");
  const std::vector<Trial> trials = expandTrials(c);
  std::vector<const Trial*> cell;
  for (const Trial& t : trials) {
    if (c.cells[t.cell].name == "stairs_steep_up_imp_on") cell.push_back(&t);
  }
  ASSERT_EQ(cell.size(), 18u);
  const double kYaw = 10.0 * M_PI / 180.0;
  std::set<long> yaws;
  for (std::size_t k = 0; k < cell.size(); ++k) {
    const Trial& t = *cell[k];
    EXPECT_EQ(t.seed, 1 + static_cast<long long>(k));
    EXPECT_NEAR(t.dy_m, -0.15 + 0.3 * static_cast<double>(k) / 17.0, 1e-12);  // evenly, ends included
    EXPECT_LE(std::abs(t.dyaw_rad), kYaw + 1e-12);
    EXPECT_EQ(t.dx_m, 0.0);
    EXPECT_EQ(t.plot, k == 0);
    yaws.insert(std::lround(t.dyaw_rad * 1e6));
    // The run_trial arguments carry the offset and the seed.
    const std::vector<std::string>& a = t.args;
    const auto at = [&](const std::string& opt) {
      for (std::size_t i = 0; i + 1 < a.size(); ++i) {
        if (a[i] == opt) return a[i + 1];
      }
      return std::string("(missing)");
    };
    EXPECT_EQ(at("--seed"), std::to_string(t.seed));
    EXPECT_EQ(at("--scenario"), "stairs_steep_up");
    EXPECT_EQ(at("--impedance"), "on");
    EXPECT_EQ(at("--velocity"), "0.3");
    char offset[96];
    std::snprintf(offset, sizeof offset, "%.10g,%.10g,%.10g", 0.0, t.dy_m, t.dyaw_rad);
    EXPECT_EQ(at("--start-offset"), offset);
  }
  EXPECT_EQ(yaws.size(), 18u);  // every heading differs
  // Heading spread over both sides, not tied to the lateral offset.
  EXPECT_LT(*yaws.begin(), -0.8 * kYaw * 1e6);
  EXPECT_GT(*yaws.rbegin(), 0.8 * kYaw * 1e6);
  // The same file gives the same trials.
  const std::vector<Trial> again = expandTrials(loadCampaign(kSource + "/config/experiments/paper.yaml"));
  ASSERT_EQ(again.size(), trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(again[i].args, trials[i].args);
}

TEST(RunExperimentsCampaign, MalformedFilesAreRejectedNamingTheKey) {
  const TempDir dir;
  const auto expectError = [&](const std::string& text, const std::string& needle) {
    writeText(dir.path + "/c.yaml", text);
    try {
      loadCampaign(dir.path + "/c.yaml");
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const perceptive::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("campaign: x\ncells:\n  - {name: a, scenario: flat, trials: 1}\n  - {name: a, scenario: flat, trials: 2}\n",
              "cells[1].name': expected a cell name used once, got 'a' again");
  expectError("campaign: x\ncells:\n  - {name: a, scenario: flat, trials: 1, trails: 2}\n", "cells[0].trails': unknown key");
  expectError("campaign: x\ncells:\n  - {name: 'a b', scenario: flat, trials: 1}\n", "cells[0].name'");
  expectError("campaign: x\ncells:\n  - {name: a, scenario: flat, trials: 0}\n", "cells[0].trials'");
  expectError("campaign: x\ncells:\n  - {name: a, scenario: flat, trials: 1, impedance: maybe}\n",
              "cells[0].impedance': expected one of 'on', 'off'");
}

TEST(RunExperimentsCampaign, ShardsPartitionTheTrials) {
  EXPECT_EQ(parseShard("2/3"), std::make_optional(std::make_pair(2, 3)));
  EXPECT_FALSE(parseShard("0/3"));
  EXPECT_FALSE(parseShard("4/3"));
  EXPECT_FALSE(parseShard("1/0"));
  EXPECT_FALSE(parseShard("1/2x"));
  EXPECT_FALSE(parseShard("12"));
  for (int n = 1; n <= 5; ++n) {
    for (std::size_t i = 0; i < 23; ++i) {
      int owners = 0;
      for (int k = 1; k <= n; ++k) owners += inShard(i, k, n) ? 1 : 0;
      EXPECT_EQ(owners, 1) << i << " of " << n;
    }
  }
  EXPECT_EQ(shellQuote("--scenario"), "--scenario");
  EXPECT_EQ(shellQuote("a b"), "'a b'");
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
}

TEST(RunExperimentsResults, CsvFieldsAndFlattening) {
  std::vector<std::pair<std::string, std::string>> flat;
  flattenJson(Json::parse(R"({"a": 1.5, "b": {"c": [1, 2], "d": null, "e": {}}, "s": "x,y", "t": true})"), "", flat);
  const std::vector<std::pair<std::string, std::string>> want = {
      {"a", "1.5"}, {"b.c.0", "1"}, {"b.c.1", "2"}, {"b.d", ""}, {"b.e", "{}"}, {"s", "x,y"}, {"t", "true"}};
  EXPECT_EQ(flat, want);
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("x,y"), "\"x,y\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(causeCategory("body_contact:LF_SHANK"), "body_contact:SHANK");
  EXPECT_EQ(causeCategory("body_contact:RH_shank_kfe_flange"), "body_contact:shank_kfe_flange");
  EXPECT_EQ(causeCategory("body_contact:base"), "body_contact:base");
  EXPECT_EQ(causeCategory("sim_failed: exit status 1"), "sim_failed");
  EXPECT_EQ(causeCategory("stuck"), "stuck");
  // A plain run_trial report (a --list command line) and the runner's records.
  EXPECT_EQ(recordStatus(Json::parse(R"({"success": true, "failure_reason": "", "sim_exit": "exit status 0"})")), "ran");
  EXPECT_EQ(recordStatus(Json::parse(R"({"success": false, "failure_reason": "sim_failed: exit status 1",
                                         "sim_exit": "exit status 1"})")),
            "failed");
  EXPECT_EQ(recordCause(Json::parse(R"({"campaign": {"status": "crashed"}})")), "crashed");
  EXPECT_FALSE(recordSuccess(Json::parse(R"({"campaign": {"status": "timed_out"}, "success": true})")));
}

// (d) The CSV and the table of a campaign on the fake run_trial, number by number.
TEST(RunExperimentsRun, CsvAndTableHoldTheTrialsNumbers) {
  const TempDir dir;
  writeText(dir.path + "/c.yaml", kTwoCells);
  const std::string log = dir.path + "/invocations.log";
  const std::string out = dir.path + "/out";
  const CommandResult r =
      runCommand("FAKE_RUN_TRIAL_LOG=" + log + " " + kRunExperiments + " " + dir.path + "/c.yaml --out " + out +
                 " --jobs 2 --run-trial " + kFake);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(readLines(log).size(), 7u);

  const Csv csv = readCsv(out + "/trials.csv");
  ASSERT_EQ(csv.rows.size(), 7u);
  const std::vector<std::string> first = {"id", "cell", "table", "row", "column", "trial", "status", "success", "cause"};
  ASSERT_GE(csv.header.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 9), first);
  const std::map<std::string, std::string> a3 = csv.row("alpha-03");
  EXPECT_EQ(a3.at("cell"), "alpha");
  EXPECT_EQ(a3.at("row"), "up");
  EXPECT_EQ(a3.at("trial"), "3");
  EXPECT_EQ(a3.at("status"), "ran");
  EXPECT_EQ(a3.at("success"), "false");
  EXPECT_EQ(a3.at("cause"), "body_contact:LF_SHANK");
  EXPECT_EQ(a3.at("seed"), "3");
  EXPECT_EQ(a3.at("distance_m"), "1.5");
  EXPECT_EQ(a3.at("sim.final_base.2"), "0.54");
  EXPECT_EQ(a3.at("mean_velocity_mps"), "");
  EXPECT_EQ(a3.at("campaign.exit"), "exit status 0");
  EXPECT_EQ(a3.at("impedance"), "on");
  // The start offset the runner gave is the campaign's spread: trial 3 of 3 at y = +0.1 m.
  EXPECT_DOUBLE_EQ(std::stod(a3.at("start_offset.1")), 0.1);
  const std::map<std::string, std::string> b1 = csv.row("beta-01");
  EXPECT_EQ(b1.at("seed"), "3");
  EXPECT_EQ(b1.at("cause"), "stuck");
  EXPECT_EQ(b1.at("impedance"), "off");
  EXPECT_DOUBLE_EQ(std::stod(b1.at("start_offset.1")), -0.1);
  const std::map<std::string, std::string> b2 = csv.row("beta-02");
  EXPECT_EQ(b2.at("success"), "true");
  EXPECT_EQ(b2.at("cause"), "goal");
  EXPECT_EQ(b2.at("mean_velocity_mps"), "0.25");
  EXPECT_EQ(b2.at("distance_m"), "2");
  // Only the first trial of a cell draws its trace.
  EXPECT_EQ(csv.row("alpha-01").at("plot.path"), "plots/trace_alpha.png");
  EXPECT_EQ(csv.row("alpha-02").at("plot"), "");
  EXPECT_TRUE(fileExists(out + "/plots/trace_alpha.png"));
  EXPECT_TRUE(fileExists(out + "/plots/trace_beta.png"));

  // Table I layout: rows up/down, columns impedance on/off, ours beside the paper's.
  const std::string md = readText(out + "/table.md");
  EXPECT_NE(md.find("## Main table\n\nA note.\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| | impedance on | paper | impedance off | paper |"), std::string::npos) << md;
  EXPECT_NE(md.find("| up | 2/3 | 10/18 | | |"), std::string::npos) << md;
  EXPECT_NE(md.find("| down | | | 2/4 | 12/18 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| alpha | stairs_steep_up | perceptive | on | 0.30 | 3 | 3 | 2 | 10/18 | body_contact:LF_SHANK 1 | 0.250 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| beta | stairs_steep_down | perceptive | off | 0.30 | 4 | 4 | 2 | 12/18 | stuck 2 | 0.250 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("7 trials, 7 recorded, 4 reached the goal"), std::string::npos) << md;
  EXPECT_NE(md.find("(plots/success_rate.png)"), std::string::npos);
  EXPECT_TRUE(isPng(out + "/plots/success_rate.png"));
  EXPECT_TRUE(isPng(out + "/plots/failure_causes.png"));

  const Json summary = readJsonFile(out + "/summary.json");
  EXPECT_EQ(summary.at("trials").get<int>(), 7);
  EXPECT_EQ(summary.at("success").get<int>(), 4);
  EXPECT_EQ(summary.at("cells")[1].at("causes").at("stuck").get<int>(), 2);
  // Simulated 3 s in 1.5 s wall per trial (the fake's figures).
  EXPECT_DOUBLE_EQ(summary.at("speed").at("sim_s_per_wall_s").at("mean").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(summary.at("speed").at("trial_wall_s").at("p50").get<double>(), 1.5);
  EXPECT_GT(summary.at("speed").at("trials_per_hour").get<double>(), 0.0);

  // Running it again runs nothing and writes the same table.
  const CommandResult again =
      runCommand("FAKE_RUN_TRIAL_LOG=" + log + " " + kRunExperiments + " " + dir.path + "/c.yaml --out " + out +
                 " --run-trial " + kFake);
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_EQ(readLines(log).size(), 7u);
  EXPECT_NE(again.out.find("7 already recorded, 0 to run"), std::string::npos) << again.out;
  EXPECT_EQ(readText(out + "/table.md"), md);
}

// --list: one self-contained run_trial command line per trial (of the shard), reports under --out; a line
// run by the shell writes the record the summary reads.
TEST(RunExperimentsRun, ListPrintsOneRunnableCommandLinePerTrial) {
  const TempDir dir;
  writeText(dir.path + "/c.yaml", kTwoCells);
  const std::string out = dir.path + "/out";
  const CommandResult all = runCommand(kRunExperiments + " " + dir.path + "/c.yaml --out " + out + " --list --run-trial " +
                                       kFake + " 2>/dev/null");
  ASSERT_EQ(all.exit_code, 0) << all.out;
  const std::vector<std::string> lines = splitLines(all.out);
  ASSERT_EQ(lines.size(), 7u) << all.out;
  EXPECT_EQ(lines[0].rfind(kFake + " --scenario stairs_steep_up --controller perceptive --impedance on --velocity 0.3 "
                                   "--seed 1 --start-offset ",
                           0),
            0u)
      << lines[0];
  EXPECT_NE(lines[0].find("--report " + out + "/trials/alpha-01.json --plot " + out + "/plots/trace_alpha.png"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[4].find("--seed 4 "), std::string::npos) << lines[4];
  const CommandResult shard = runCommand(kRunExperiments + " " + dir.path + "/c.yaml --out " + out +
                                         " --list --shard 2/3 --run-trial " + kFake + " 2>/dev/null");
  const std::vector<std::string> mine = splitLines(shard.out);
  ASSERT_EQ(mine.size(), 2u);  // trials 1 and 4 (0-based) of 7
  EXPECT_EQ(mine[0], lines[1]);
  EXPECT_EQ(mine[1], lines[4]);
  // Run two lines through the shell (--list made the directories), then --merge the directory into
  // itself: the summary reads them.
  ASSERT_EQ(runCommand(lines[0] + " >/dev/null").exit_code, 0);
  ASSERT_EQ(runCommand(lines[3] + " >/dev/null").exit_code, 0);
  const CommandResult merged = runCommand(kRunExperiments + " " + dir.path + "/c.yaml --out " + out + " --merge " + out);
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  const Csv csv = readCsv(out + "/trials.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.row("alpha-01").at("status"), "ran");
  EXPECT_EQ(csv.row("beta-01").at("cause"), "stuck");
  EXPECT_NE(readText(out + "/table.md").find("| up | 1/1 (1 of 3 run) | 10/18 |"), std::string::npos);
}

// (a) An interrupted campaign resumed: no finished trial runs again, every trial runs to its record.
TEST(RunExperimentsRun, ResumingAfterAKillRerunsNoFinishedTrial) {
  const TempDir dir;
  std::string yaml = "campaign: resume\ncells:\n  - {name: flat, scenario: flat, trials: 12}\n";
  writeText(dir.path + "/c.yaml", yaml);
  const std::string log1 = dir.path + "/run1.log", log2 = dir.path + "/run2.log", log3 = dir.path + "/run3.log";
  const std::string out = dir.path + "/out";
  const std::string cmd = kRunExperiments + " " + dir.path + "/c.yaml --out " + out + " --jobs 2 --run-trial " + kFake;
  const pid_t pid = startCommand("FAKE_RUN_TRIAL_SLEEP=0.4 FAKE_RUN_TRIAL_LOG=" + log1 + " exec " + cmd +
                                 " 2>" + dir.path + "/run1.err");
  ASSERT_GT(pid, 0);
  // Kill the runner outright (no chance to clean up) once a few trials have started.
  waitForLines(log1, 5);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // the orphaned fakes end
  const std::vector<std::string> first = trialIdsOf(readLines(log1));
  std::set<std::string> recorded;
  for (int k = 1; k <= 12; ++k) {
    char id[32];
    std::snprintf(id, sizeof id, "flat-%02d", k);
    if (readRecord(out + "/trials/" + id + ".json")) recorded.insert(id);
  }
  ASSERT_GE(first.size(), 5u);
  ASSERT_LT(first.size(), 12u) << "the campaign ended before the kill";
  EXPECT_GE(recorded.size(), 2u);
  EXPECT_LT(recorded.size(), first.size() + 0u);  // the trials running at the kill have no record
  for (const std::string& id : recorded) {
    EXPECT_NE(std::find(first.begin(), first.end(), id), first.end()) << id;
  }

  const CommandResult resumed = runCommand("FAKE_RUN_TRIAL_LOG=" + log2 + " " + cmd);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  const std::vector<std::string> second = trialIdsOf(readLines(log2));
  EXPECT_EQ(second.size(), 12u - recorded.size());
  std::set<std::string> all(recorded.begin(), recorded.end());
  for (const std::string& id : second) {
    EXPECT_EQ(recorded.count(id), 0u) << id << " was recorded and ran again";
    EXPECT_TRUE(all.insert(id).second) << id << " ran twice in the resumed run";
  }
  EXPECT_EQ(all.size(), 12u);
  EXPECT_NE(resumed.out.find(std::to_string(recorded.size()) + " already recorded"), std::string::npos) << resumed.out;
  EXPECT_EQ(readCsv(out + "/trials.csv").rows.size(), 12u);
  // No temporary file is left, and a third run runs nothing.
  EXPECT_EQ(runCommand("ls -A " + out + "/trials | grep -c '^\\.'").out, "0\n");
  ASSERT_EQ(runCommand("FAKE_RUN_TRIAL_LOG=" + log3 + " " + cmd).exit_code, 0);
  EXPECT_TRUE(readLines(log3).empty());
}

// SIGINT stops the campaign: the running trials are stopped, not recorded, and run on the next invocation.
TEST(RunExperimentsRun, InterruptStopsRunningTrialsAndExitsThree) {
  const TempDir dir;
  writeText(dir.path + "/c.yaml", "campaign: stop\ncells:\n  - {name: flat, scenario: flat, trials: 6}\n");
  const std::string log = dir.path + "/run.log", out = dir.path + "/out";
  const std::string cmd = kRunExperiments + " " + dir.path + "/c.yaml --out " + out + " --jobs 2 --run-trial " + kFake;
  const pid_t pid = startCommand("FAKE_RUN_TRIAL_SLEEP=30 FAKE_RUN_TRIAL_LOG=" + log + " exec " + cmd + " 2>/dev/null");
  const auto t0 = std::chrono::steady_clock::now();
  waitForLines(log, 2);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_LT(stop_s, 15.0);  // the 30 s trials were stopped
  EXPECT_EQ(readLines(log).size(), 2u);
  EXPECT_EQ(readCsv(out + "/trials.csv").rows.size(), 0u);
  const CommandResult resumed = runCommand("FAKE_RUN_TRIAL_LOG=" + log + " " + cmd);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_EQ(readCsv(out + "/trials.csv").rows.size(), 6u);
}

// (c) A crashed, a failed and a hanging trial are recorded as such; the campaign runs every other trial.
TEST(RunExperimentsRun, CrashedFailedAndHangingTrialsAreRecordedAndTheCampaignGoesOn) {
  const TempDir dir;
  writeText(dir.path + "/c.yaml", "campaign: faults\ncells:\n  - {name: gap, scenario: stair_gap_up, trials: 5}\n");
  const std::string out = dir.path + "/out";
  const auto t0 = std::chrono::steady_clock::now();
  const CommandResult r = runCommand("FAKE_RUN_TRIAL_CRASH_SEED=2 FAKE_RUN_TRIAL_FAIL_SEED=3 FAKE_RUN_TRIAL_HANG_SEED=4 " +
                                     kRunExperiments + " " + dir.path + "/c.yaml --out " + out +
                                     " --jobs 1 --trial-timeout 1.5 --run-trial " + kFake);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_LT(wall, 20.0);
  const Csv csv = readCsv(out + "/trials.csv");
  ASSERT_EQ(csv.rows.size(), 5u);
  EXPECT_EQ(csv.row("gap-01").at("status"), "ran");
  EXPECT_EQ(csv.row("gap-01").at("success"), "true");
  EXPECT_EQ(csv.row("gap-02").at("status"), "crashed");
  EXPECT_EQ(csv.row("gap-02").at("campaign.exit"), "killed by signal Segmentation fault");
  EXPECT_EQ(csv.row("gap-02").at("success"), "false");
  EXPECT_EQ(csv.row("gap-03").at("status"), "failed");
  EXPECT_EQ(csv.row("gap-03").at("campaign.exit"), "exit status 4");
  EXPECT_EQ(csv.row("gap-04").at("status"), "timed_out");
  EXPECT_EQ(csv.row("gap-05").at("status"), "ran");
  EXPECT_EQ(csv.row("gap-05").at("success"), "true");
  // The stderr of a trial is kept in logs/.
  EXPECT_NE(readText(out + "/logs/gap-03.log").find("fake run_trial: failing"), std::string::npos);
  const std::string md = readText(out + "/table.md");
  EXPECT_NE(md.find("| gap | stair_gap_up | perceptive | on | scenario's | 5 | 5 | 2 | — | crashed 1, failed 1, timed_out 1 |"),
            std::string::npos)
      << md;
  // --retry-failed runs exactly the three again (now without faults).
  const std::string log = dir.path + "/retry.log";
  ASSERT_EQ(runCommand("FAKE_RUN_TRIAL_LOG=" + log + " " + kRunExperiments + " " + dir.path + "/c.yaml --out " + out +
                       " --retry-failed --run-trial " + kFake)
                .exit_code,
            0);
  const std::vector<std::string> retried = trialIdsOf(readLines(log));
  EXPECT_EQ(std::set<std::string>(retried.begin(), retried.end()), (std::set<std::string>{"gap-02", "gap-03", "gap-04"}));
  EXPECT_EQ(readCsv(out + "/trials.csv").row("gap-04").at("status"), "ran");
}

TEST(RunExperimentsRun, UsageErrors) {
  EXPECT_EQ(runCommand(kRunExperiments + " --help").exit_code, 0);
  EXPECT_EQ(runCommand(kRunExperiments + " " + kSource + "/config/experiments/ci.yaml --out /tmp/x --shard 3/2").exit_code, 2);
  const CommandResult missing = runCommand(kRunExperiments + " /nonexistent.yaml --out /tmp/x");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("/nonexistent.yaml"), std::string::npos) << missing.out;
  EXPECT_EQ(runCommand(kRunExperiments + " " + kSource + "/config/experiments/ci.yaml --out /tmp/x --run-trial /nonexistent")
                .exit_code,
            4);
}

}  // namespace
