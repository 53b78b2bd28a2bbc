#include "campaign.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "perceptive/common/errors.hpp"
#include "perceptive/config/yaml_reader.hpp"

namespace perceptive::app {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGoldenConjugate = 0.61803398874989484820;

StartSpread readSpread(const YamlSection& s) {
  StartSpread sp;
  sp.x_m = s.numberOr("x_m", 0.0, ValueRange::nonNegative());
  sp.y_m = s.numberOr("y_m", 0.0, ValueRange::nonNegative());
  sp.yaw_deg = s.numberOr("yaw_deg", 0.0, ValueRange::closed(0.0, 90.0));
  return sp;
}

bool validName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::vector<std::string> splitWords(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream ss(text);
  std::string w;
  while (ss >> w) out.push_back(w);
  return out;
}

// A number for a command line: short, and the same text for the same value everywhere.
std::string formatArg(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

}  // namespace

std::string PaperFigure::describe() const {
  if (success >= 0) return std::to_string(success) + "/" + std::to_string(trials);
  if (!text.empty()) return text;
  return "—";
}

Campaign loadCampaign(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  Campaign c;
  c.file = path;
  c.name = root.string("campaign");
  StartSpread spread;
  if (root.has("spread")) spread = readSpread(root.section("spread"));
  const long long seed_base = root.integerOr("seed_base", 1, ValueRange::nonNegative());
  if (root.has("trial_timeout_s")) c.trial_timeout_s = root.number("trial_timeout_s", ValueRange::positive());
  if (root.has("tables")) {
    for (const YamlSection& t : root.sections("tables")) {
      CampaignTable table;
      table.name = t.string("name");
      table.title = t.stringOr("title", table.name);
      table.note = t.stringOr("note", "");
      for (const CampaignTable& other : c.tables) {
        if (other.name == table.name) t.fail("name", "a table name used once", "'" + table.name + "' again");
      }
      c.tables.push_back(table);
    }
  }
  std::set<std::string> names;
  for (const YamlSection& s : root.sections("cells", 1)) {
    CampaignCell cell;
    cell.name = s.string("name");
    if (!validName(cell.name)) s.fail("name", "a name of letters, digits and _ . -", "'" + cell.name + "'");
    if (!names.insert(cell.name).second) s.fail("name", "a cell name used once", "'" + cell.name + "' again");
    cell.table = s.stringOr("table", "results");
    cell.row = s.stringOr("row", cell.name);
    cell.column = s.stringOr("column", "success");
    cell.scenario = s.string("scenario");
    if (s.has("controller")) cell.controller = s.choice("controller", {"perceptive", "blind"});
    if (s.has("impedance")) cell.impedance = s.choice("impedance", {"on", "off"});
    if (s.has("velocity")) cell.velocity = s.number("velocity");
    if (s.has("duration_s")) cell.duration_s = s.number("duration_s", ValueRange::positive());
    cell.trials = static_cast<int>(s.integer("trials", ValueRange::closed(1, 100000)));
    if (s.has("paper")) {
      const YamlSection p = s.section("paper");
      if (p.has("text")) {
        cell.paper.text = p.string("text");
      } else {
        cell.paper.trials = static_cast<int>(p.integer("trials", ValueRange::atLeast(1)));
        cell.paper.success = static_cast<int>(p.integer("success", ValueRange::closed(0, cell.paper.trials)));
      }
    }
    cell.spread = s.has("spread") ? readSpread(s.section("spread")) : spread;
    cell.seed_base = s.integerOr("seed_base", seed_base, ValueRange::nonNegative());
    if (s.has("args")) cell.extra_args = splitWords(s.string("args"));
    bool known = false;
    for (const CampaignTable& t : c.tables) known = known || t.name == cell.table;
    if (!known) c.tables.push_back({cell.table, cell.table, ""});
    c.cells.push_back(cell);
  }
  file.checkNoUnknownKeys();
  return c;
}

void startOffset(const StartSpread& spread, int k, int n, double& dx_m, double& dy_m, double& dyaw_rad) {
  const double u = n > 1 ? -1.0 + 2.0 * k / (n - 1) : 0.0;
  double w = 0.0;
  if (n > 1) {
    const double f = 0.5 + k * kGoldenConjugate;
    w = 2.0 * (f - std::floor(f)) - 1.0;
  }
  dx_m = spread.x_m * w;
  dy_m = spread.y_m * u;
  dyaw_rad = spread.yaw_deg * w * kPi / 180.0;
}

std::vector<Trial> expandTrials(const Campaign& campaign) {
  std::vector<Trial> trials;
  for (std::size_t ci = 0; ci < campaign.cells.size(); ++ci) {
    const CampaignCell& cell = campaign.cells[ci];
    for (int k = 0; k < cell.trials; ++k) {
      Trial t;
      char id[32];
      std::snprintf(id, sizeof id, "-%02d", k + 1);
      t.id = cell.name + id;
      t.cell = ci;
      t.index = k;
      t.seed = cell.seed_base + k;
      startOffset(cell.spread, k, cell.trials, t.dx_m, t.dy_m, t.dyaw_rad);
      t.plot = k == 0;
      t.args = {"--scenario", cell.scenario, "--controller", cell.controller, "--impedance", cell.impedance};
      if (cell.velocity) t.args.insert(t.args.end(), {"--velocity", formatArg(*cell.velocity)});
      if (cell.duration_s) t.args.insert(t.args.end(), {"--duration", formatArg(*cell.duration_s)});
      t.args.insert(t.args.end(), {"--seed", std::to_string(t.seed), "--start-offset",
                                   formatArg(t.dx_m) + "," + formatArg(t.dy_m) + "," + formatArg(t.dyaw_rad),
                                   "--lockstep"});
      t.args.insert(t.args.end(), cell.extra_args.begin(), cell.extra_args.end());
      trials.push_back(std::move(t));
    }
  }
  return trials;
}

std::optional<std::pair<int, int>> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t used_k = 0, used_n = 0;
    const std::string ks = text.substr(0, slash), ns = text.substr(slash + 1);
    const int k = std::stoi(ks, &used_k);
    const int n = std::stoi(ns, &used_n);
    if (used_k != ks.size() || used_n != ns.size() || n < 1 || k < 1 || k > n) return std::nullopt;
    return std::make_pair(k, n);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string shellQuote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,/:=+@%") ==
                          std::string::npos) {
    return arg;
  }
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string trialRecordPath(const Trial& trial) { return "trials/" + trial.id + ".json"; }

std::string tracePlotPath(const Campaign& campaign, const Trial& trial) {
  return "plots/trace_" + campaign.cells[trial.cell].name + ".png";
}

}  // namespace perceptive::app
