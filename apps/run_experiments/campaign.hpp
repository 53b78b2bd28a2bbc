#pragma once
/// \file
/// A campaign of trials (issue #14), read from `config/experiments/*.yaml`: cells (one scenario,
/// pipeline, impedance and velocity, run `trials` times from a deterministic spread of start offsets and
/// seeds), their place in the Markdown table (Table I layout) and the paper's figure. Expanded into
/// trials, each one `run_trial` command line. Layout of the file:
/// ```
/// campaign: paper                           # name (the table's title)
/// spread: {x_m: 0.0, y_m: 0.15, yaw_deg: 10.0}   # start offsets of a cell's trials: [-v, +v]
/// seed_base: 1                              # trial k (0-based) of a cell runs --seed seed_base + k
/// trial_timeout_s: 1800                     # optional: kill one run_trial after this many wall seconds
/// tables:                                   # optional: titles and notes of the tables, in order
///   - {name: stairs, title: "Stairs", note: "..."}
/// cells:
///   - name: stairs_steep_up_on              # unique, [A-Za-z0-9_.-]: names its trials' files
///     table: stairs                         # the table, row and column the cell fills
///     row: steep up
///     column: impedance on
///     scenario: stairs_steep_up             # of config/scenarios.yaml
///     controller: perceptive                # optional (perceptive | blind), default perceptive
///     impedance: on                         # optional (on | off), default on
///     velocity: 0.3                         # optional vx [m/s], default the scenario's command
///     duration_s: 45                        # optional, default the scenario's
///     trials: 18
///     paper: {success: 10, trials: 18}      # optional: the paper's figure; or {text: "fails"}
///     spread: {...}                         # optional, overrides the campaign's
///     seed_base: 100                        # optional, overrides the campaign's
///     args: "--sim-arg --camera-width --sim-arg 212"   # optional extra run_trial arguments (split on spaces)
/// ```
/// The start offset of trial k of n: dy = y_m · u_k, dyaw = yaw_deg · w_k, dx = x_m · w_k with u_k evenly
/// spaced in [-1, 1] (u = -1 + 2k/(n-1); 0 for n = 1) and w_k = 2·frac(0.5 + k·φ) − 1 (φ = golden ratio
/// conjugate 0.6180339887…, so heading and lateral offset are not correlated); passed as
/// `run_trial --start-offset dx,dy,dyaw` (the scenario's frame).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace perceptive::app {

/// Maximum start offsets of a cell's trials.
struct StartSpread {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_deg = 0.0;
};

/// The paper's figure for a cell: `success`/`trials`, or a text ("fails").
struct PaperFigure {
  int success = -1;  ///< < 0: none (use text)
  int trials = 0;
  std::string text;  ///< e.g. "fails"; "" with a number
  bool present() const { return success >= 0 || !text.empty(); }
  /// "10/18", the text, or "—".
  std::string describe() const;
};

struct CampaignCell {
  std::string name;
  std::string table, row, column;
  std::string scenario;
  std::string controller = "perceptive";
  std::string impedance = "on";
  std::optional<double> velocity;    ///< vx; none: the scenario's command
  std::optional<double> duration_s;  ///< none: the scenario's
  int trials = 1;
  PaperFigure paper;
  StartSpread spread;
  long long seed_base = 1;
  std::vector<std::string> extra_args;
};

struct CampaignTable {
  std::string name, title, note;
};

struct Campaign {
  std::string name;
  std::string file;
  std::optional<double> trial_timeout_s;
  std::vector<CampaignTable> tables;  ///< every table a cell names, in the file's order, then first use
  std::vector<CampaignCell> cells;
};

/// One trial: cell `cell` (index into Campaign::cells), trial `index` (0-based) of it.
struct Trial {
  std::string id;  ///< "<cell>-<index+1, two digits>", e.g. "stairs_steep_up_on-07"
  std::size_t cell = 0;
  int index = 0;
  long long seed = 0;
  double dx_m = 0.0, dy_m = 0.0, dyaw_rad = 0.0;
  /// run_trial arguments without the executable and without the output paths (--report, --plot).
  std::vector<std::string> args;
  bool plot = false;  ///< the first trial of its cell draws the Fig. 5-style trace (--plot)
};

/// Loads and checks a campaign file. \throws ConfigError naming the file and key (yaml_reader.hpp),
///   also for a repeated cell name or a name that is not [A-Za-z0-9_.-]+.
Campaign loadCampaign(const std::string& path);

/// Every trial of the campaign, cell by cell, in file order (the global order of --shard and the CSV).
std::vector<Trial> expandTrials(const Campaign& campaign);

/// The offsets of trial k of n (see the file comment): {dx, dy, dyaw [rad]}.
void startOffset(const StartSpread& spread, int k, int n, double& dx_m, double& dy_m, double& dyaw_rad);

/// "K/N" with 1 <= K <= N; nullopt otherwise.
std::optional<std::pair<int, int>> parseShard(const std::string& text);

/// True if global trial index `i` belongs to shard K of N (round robin: i mod N = K − 1).
inline bool inShard(std::size_t i, int k, int n) { return static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1; }

/// `arg` quoted for a POSIX shell when it needs it ('…' with ' as '\'').
std::string shellQuote(const std::string& arg);

/// The output paths of a trial relative to the output directory: "trials/<id>.json", "plots/trace_<cell>.png".
std::string trialRecordPath(const Trial& trial);
std::string tracePlotPath(const Campaign& campaign, const Trial& trial);

}  // namespace perceptive::app
