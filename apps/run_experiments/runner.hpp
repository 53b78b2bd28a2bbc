#pragma once
/// \file
/// Runs trials as run_trial processes, `jobs` at a time. Each trial runs in its own process group with
/// the output directory as working directory, stdout to /dev/null (the report goes to --report), stderr
/// to logs/<id>.log. When it ends, its record (results.hpp: the report with the "campaign" entry) is
/// written atomically to trials/<id>.json; a trial that crashed, failed or ran past the wall-time guard
/// is recorded as such and the campaign goes on. A trial whose record exists is not run again (with
/// `retry_failed`, one whose status is not "ran" is). SIGINT/SIGTERM stop the running trials (SIGINT to
/// their process groups, SIGKILL after 10 s) without recording them: a later run picks them up.
#include <string>
#include <vector>

#include "campaign.hpp"

namespace perceptive::app {

struct RunnerOptions {
  std::string run_trial;          ///< the run_trial executable (absolute path)
  std::string out_dir;            ///< absolute
  int jobs = 1;
  double trial_timeout_s = 3600;  ///< wall-time guard of one run_trial (SIGINT, then SIGKILL after 10 s)
  bool progress_bar = false;      ///< redraw a bar with ETA on stderr (a terminal); else one line per trial
  bool retry_failed = false;
};

struct RunnerResult {
  int to_run = 0;       ///< trials without a record at the start
  int skipped = 0;      ///< trials already recorded
  int finished = 0;     ///< recorded by this run
  int succeeded = 0;    ///< of `finished`, reached the goal
  bool interrupted = false;
  double wall_s = 0.0;
};

/// The command line of a trial: run_trial, its arguments, --report and (first trial of a cell) --plot
/// with paths relative to the output directory, or under `out_prefix` (e.g. "/data/camp/") when given.
std::vector<std::string> trialCommand(const Campaign& campaign, const Trial& trial, const std::string& run_trial,
                                      const std::string& report_path, const std::string& out_prefix);

/// Runs `trials` (a shard's share) as described in the file comment.
RunnerResult runTrials(const Campaign& campaign, const std::vector<Trial>& trials, const RunnerOptions& options);

}  // namespace perceptive::app
