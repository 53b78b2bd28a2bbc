// run_experiments: runs a campaign of trials (config/experiments/*.yaml, issue #14), each one run_trial,
// in parallel, resumably, and writes trials.csv, table.md (Table I layout beside the paper's figures),
// summary.json and PNG plots into --out DIR. Scales past one machine with --list (one self-contained
// run_trial command line per trial), --shard K/N and --merge DIR... (apps/run_experiments/README.md).
//
//   run_experiments config/experiments/paper.yaml --out /data/paper [--jobs N]
//
// Exit status: 0 when every trial of the (shard's) campaign is recorded, whatever their outcomes, or
// after --help / --list / --merge; 2 usage error (also a malformed campaign file); 3 interrupted (the
// trials not recorded run on the next invocation); 4 the campaign could not run (no run_trial, output
// directory not writable).
#include <limits.h>
#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "app_util.hpp"
#include "campaign.hpp"
#include "cli.hpp"
#include "results.hpp"
#include "runner.hpp"

namespace {

using namespace perceptive::app;

int processorCount() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

std::string absolutePath(const std::string& path) {
  if (!path.empty() && path[0] == '/') return path;
  char cwd[4096];
  if (getcwd(cwd, sizeof cwd) == nullptr) return path;
  return std::string(cwd) + "/" + path;
}

}  // namespace

int main(int argc, char** argv) {
  std::string campaign_path, out_dir, run_trial, shard_text, repo;
  std::vector<std::string> merge_dirs;
  int jobs = processorCount();
  double trial_timeout = 0.0;
  bool list = false, retry_failed = false, no_progress = false;

  CLI::App app("run_experiments: a campaign of run_trial trials (config/experiments/*.yaml) in parallel, "
               "resumable; writes trials.csv, table.md (Table I layout, the paper's figures beside ours), "
               "summary.json and PNG plots into --out.\n"
               "  run_experiments CAMPAIGN.yaml --out DIR [--jobs N] [--shard K/N]\n"
               "  run_experiments CAMPAIGN.yaml --out DIR --list [--shard K/N]    one run_trial command line per trial\n"
               "  run_experiments CAMPAIGN.yaml --out DIR --merge DIR...          merge shard outputs, write the summary",
               "run_experiments");
  app.option_defaults()->always_capture_default();
  app.add_option("campaign", campaign_path, "campaign file (relative: to the current directory, else the repository)")
      ->required();
  app.add_option("--out", out_dir, "output directory (created; holds trials/, logs/, plots/ and the summary)")
      ->required();
  app.add_option("--jobs", jobs, "trials at a time")->check(CLI::Range(1, 4096))->default_str("nproc");
  app.add_option("--shard", shard_text, "run only shard K of N (trial i when i mod N = K - 1), 1 <= K <= N")
      ->default_str("1/1");
  app.add_flag("--list", list, "print one self-contained run_trial command line per trial (of the shard; reports "
                               "and plots under --out) and exit");
  app.add_option("--merge", merge_dirs, "copy the trial records of these output directories into --out and write "
                                        "the summary (no trial runs)")
      ->expected(1, -1)
      ->default_str("none");
  app.add_option("--run-trial", run_trial, "the run_trial executable")
      ->default_str("../run_trial/run_trial next to this executable");
  app.add_option("--trial-timeout", trial_timeout, "wall-time guard of one trial [s] (SIGINT, SIGKILL 10 s later)")
      ->check(cli::positive())
      ->default_str("the campaign's trial_timeout_s, else 3600");
  app.add_flag("--retry-failed", retry_failed, "also run again the recorded trials that did not run to their end "
                                               "(failed, crashed, timed out)");
  app.add_flag("--no-progress", no_progress, "no progress bar on a terminal (one line per trial)");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable or the cwd");
  const auto checks = [&] {
    if (!shard_text.empty() && !parseShard(shard_text)) {
      throw CLI::ValidationError("--shard: expected K/N with 1 <= K <= N, got '" + shard_text + "'");
    }
    if (list && !merge_dirs.empty()) throw CLI::ValidationError("--list and --merge exclude each other");
  };
  if (const auto rc = cli::parse(app, argc, argv, checks)) return *rc;
  const auto shard = shard_text.empty() ? std::make_pair(1, 1) : *parseShard(shard_text);

  if (repo.empty()) repo = defaultRepoRoot();
  std::string campaign_file = campaign_path;
  if (!pathExists(campaign_file) && !repo.empty() && campaign_file[0] != '/' &&
      pathExists(repo + "/" + campaign_file)) {
    campaign_file = repo + "/" + campaign_file;
  }
  Campaign campaign;
  try {
    campaign = loadCampaign(campaign_file);
  } catch (const std::exception& e) {
    std::cerr << "run_experiments: " << e.what() << "\n";
    return 2;
  }
  campaign.file = campaign_path;  // as given: the table names it so
  const std::vector<Trial> all = expandTrials(campaign);
  std::vector<Trial> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (inShard(i, shard.first, shard.second)) mine.push_back(all[i]);
  }
  out_dir = absolutePath(out_dir);

  if (run_trial.empty()) {
    const std::string dir = dirName(executablePath());
    for (const std::string& c : {dir + "/../run_trial/run_trial", dir + "/run_trial"}) {
      if (isExecutableFile(c)) {
        run_trial = c;
        break;
      }
    }
  }
  if (!run_trial.empty()) {
    char resolved[4096];
    run_trial = realpath(run_trial.c_str(), resolved) != nullptr ? std::string(resolved) : absolutePath(run_trial);
  }

  if (!merge_dirs.empty()) {
    try {
      std::vector<std::string> dirs;
      for (const std::string& d : merge_dirs) dirs.push_back(absolutePath(d));
      const int n = mergeDirs(campaign, all, dirs, out_dir);
      const CampaignResults r = writeSummary(campaign, all, out_dir);
      std::fprintf(stderr, "run_experiments: merged %d of %zu trials from %zu directories into %s\n", n, all.size(),
                   dirs.size(), out_dir.c_str());
      (void)r;
    } catch (const std::exception& e) {
      std::cerr << "run_experiments: " << e.what() << "\n";
      return 4;
    }
    return 0;
  }

  if (run_trial.empty() || !isExecutableFile(run_trial)) {
    std::cerr << "run_experiments: run_trial not found (looked next to " << executablePath()
              << " in ../run_trial/; build target run_trial or pass --run-trial)\n";
    return 4;
  }

  if (list) {
    // The lines write their reports and plots there (on another host without a shared disk: mkdir -p them).
    try {
      makeDirs(out_dir + "/trials");
      makeDirs(out_dir + "/plots");
    } catch (const std::exception& e) {
      std::cerr << "run_experiments: " << e.what() << "\n";
      return 4;
    }
    for (const Trial& t : mine) {
      const std::vector<std::string> cmd = trialCommand(campaign, t, run_trial, trialRecordPath(t), out_dir + "/");
      std::string line;
      for (const std::string& a : cmd) line += (line.empty() ? "" : " ") + shellQuote(a);
      std::cout << line << "\n";
    }
    return 0;
  }

  RunnerOptions o;
  o.run_trial = run_trial;
  o.out_dir = out_dir;
  o.jobs = jobs;
  o.trial_timeout_s = trial_timeout > 0.0 ? trial_timeout : campaign.trial_timeout_s.value_or(3600.0);
  o.progress_bar = !no_progress && isatty(STDERR_FILENO) == 1;
  o.retry_failed = retry_failed;
  RunnerResult r;
  try {
    r = runTrials(campaign, mine, o);
    // The summary covers every trial of the campaign recorded in this directory (a shard's own: its share).
    writeSummary(campaign, all, out_dir);
  } catch (const std::exception& e) {
    std::cerr << "run_experiments: " << e.what() << "\n";
    return 4;
  }
  std::fprintf(stderr, "run_experiments: wrote %s/trials.csv, table.md, summary.json, plots/\n", out_dir.c_str());
  return r.interrupted ? 3 : 0;
}
