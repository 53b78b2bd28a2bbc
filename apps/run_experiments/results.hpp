#pragma once
/// \file
/// The results of a campaign in its output directory:
///   trials/<id>.json   one record per finished trial: the run_trial report with a "campaign" entry first
///                      {id, cell, trial, status, exit, wall_s, started_unix_s, finished_unix_s, args}
///                      (a report written by a `--list` command line has no "campaign" entry; a crashed
///                      or timed-out trial has only it). Written atomically (temporary file + rename).
///   trials.csv         one row per recorded trial, every field of the record flattened ("a.b.0")
///   table.md           Table I layout: ours beside the paper's figure, per table, then every cell
///   summary.json       counts per cell and the speed figures (wall clock: they differ run to run)
///   plots/*.png        success rate and failure causes per cell (plots.hpp), traces (run_trial --plot)
/// Status of a trial: "ran" (run_trial exited 0 with a report), "failed" (exit status other than 0, or a
/// report whose failure_reason is run_trial's own: sim_failed, sim_wall_timeout, interrupted), "crashed"
/// (killed by a signal), "timed_out" (run_experiments' wall-time guard). Its cause: "goal" for a success;
/// the status when it did not run; else the report's failure_reason ("body_contact:<geom>", "stuck",
/// "base_height", "orientation", "timeout", …); its category (causeCategory) groups the failure-causes plot.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "json_file.hpp"

namespace perceptive::app {

/// Writes `text` to `path` through a temporary file in the same directory and rename(2): a reader sees
/// the whole file or none. \throws std::runtime_error naming the file.
void writeFileAtomic(const std::string& path, const std::string& text);

/// The record at `path`, or nullopt if it is missing or not a complete JSON object.
std::optional<Json> readRecord(const std::string& path);

/// The status ("ran", "failed", "crashed", "timed_out") of a record (see the file comment).
std::string recordStatus(const Json& record);
/// True if the trial ran and reached its goal.
bool recordSuccess(const Json& record);
/// "goal", the status of a trial that did not run, or the report's failure_reason.
std::string recordCause(const Json& record);
/// The category of a cause: a body contact keeps the robot part without its leg
/// ("body_contact:RH_shank_kfe_flange" → "body_contact:shank_kfe_flange"), any other cause its part
/// before ':'.
std::string causeCategory(const std::string& cause);

/// `value` flattened: objects and arrays as "key.sub" / "key.0" paths (empty ones as one column with
/// "{}" / "[]"), in document order; scalars as CSV text (strings raw, numbers as nlohmann dumps them,
/// booleans true/false, null empty).
void flattenJson(const Json& value, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);
/// One CSV field (RFC 4180: quoted when it holds a comma, quote or line break; quotes doubled).
std::string csvField(const std::string& text);

struct CellStats {
  int trials = 0;      ///< of the campaign
  int recorded = 0;    ///< with a record
  int success = 0;
  std::map<std::string, int> causes;      ///< full cause → count (successes as "goal")
  std::map<std::string, int> categories;  ///< category → count
  double walk_velocity_sum = 0.0;         ///< mean_velocity_mps over the successes that have one
  int walk_velocity_n = 0;
};

struct CampaignResults {
  std::vector<std::optional<Json>> records;  ///< per trial of expandTrials, nullopt when not recorded
  std::vector<CellStats> cells;              ///< per campaign cell
};

/// Reads every trial's record from `out_dir`/trials.
CampaignResults readResults(const Campaign& campaign, const std::vector<Trial>& trials, const std::string& out_dir);

/// trials.csv text: a header of campaign columns (id, cell, table, row, column, trial, status, success,
/// cause) then the union of the records' flattened fields in order of first appearance, one row per
/// recorded trial in campaign order.
std::string trialsCsv(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results);

/// table.md text (deterministic for the records' lockstep figures: no wall-clock figure in it).
/// `out_dir` is used to link only the plots that exist.
std::string tableMarkdown(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results,
                          const std::string& out_dir);

/// summary.json: counts per cell, and the speed figures over the records that ran: run_trial wall time
/// {mean, p50, max}, simulated seconds per wall second per trial {mean, min, max}, the wall span from the
/// first start to the last finish and the trials per hour over it, and the means of the report's stage
/// timings (map_update_ms.p50, control_tick_us.p50, foothold_search_us.p50, sim.wall_time_s).
Json summaryJson(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results);

/// Reads the results of `out_dir` and writes trials.csv, table.md, summary.json and the two summary
/// plots there. \throws std::runtime_error if a file cannot be written.
CampaignResults writeSummary(const Campaign& campaign, const std::vector<Trial>& trials, const std::string& out_dir);

/// Copies the records (and the cells' trace plots) of `dirs` into `out_dir` (atomic copies; the first
/// directory holding a trial wins; a trial recorded differently in two directories is reported on
/// stderr). Records of trials not in the campaign are ignored. Returns the number of records copied.
int mergeDirs(const Campaign& campaign, const std::vector<Trial>& trials, const std::vector<std::string>& dirs,
              const std::string& out_dir);

/// mkdir -p. \throws std::runtime_error.
void makeDirs(const std::string& path);

}  // namespace perceptive::app
