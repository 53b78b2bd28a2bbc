#include "results.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app_util.hpp"
#include "plots.hpp"

namespace perceptive::app {

namespace {

std::string readWholeFile(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  if (!ok) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The campaign entry of a record (null for a report of a --list command line).
const Json* campaignEntry(const Json& record) {
  if (record.is_object() && record.contains("campaign") && record.at("campaign").is_object()) {
    return &record.at("campaign");
  }
  return nullptr;
}

double numberOr(const Json& j, const char* key, double fallback) {
  return j.is_object() && j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : fallback;
}

// j[a][b] as a number, NaN when missing.
double nested(const Json& j, const char* a, const char* b) {
  if (!j.is_object() || !j.contains(a)) return std::nan("");
  return numberOr(j.at(a), b, std::nan(""));
}

struct Figures {
  std::vector<double> v;
  void add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  Json mean() const {
    if (v.empty()) return nullptr;
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  }
  Json median() const {
    if (v.empty()) return nullptr;
    std::vector<double> w = v;
    std::sort(w.begin(), w.end());
    const std::size_t n = w.size();
    return n % 2 == 1 ? w[n / 2] : 0.5 * (w[n / 2 - 1] + w[n / 2]);
  }
  Json min() const { return v.empty() ? Json(nullptr) : Json(*std::min_element(v.begin(), v.end())); }
  Json max() const { return v.empty() ? Json(nullptr) : Json(*std::max_element(v.begin(), v.end())); }
};

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// "17/18", with " (6 of 18 run)" when not every trial has a record; "—" when none has.
std::string oursText(const CellStats& s) {
  if (s.recorded == 0) return "— (0 of " + std::to_string(s.trials) + " run)";
  std::string t = std::to_string(s.success) + "/" + std::to_string(s.recorded);
  if (s.recorded < s.trials) t += " (" + std::to_string(s.recorded) + " of " + std::to_string(s.trials) + " run)";
  return t;
}

std::string causesText(const CellStats& s) {
  std::string t;
  for (const auto& [cause, n] : s.causes) {
    if (cause == "goal") continue;
    t += (t.empty() ? "" : ", ") + cause + " " + std::to_string(n);
  }
  return t.empty() ? "—" : t;
}

std::string mdCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

void makeDirs(const std::string& path) {
  std::string partial;
  std::stringstream ss(path);
  std::string part;
  if (!path.empty() && path[0] == '/') partial = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error(partial + ": cannot create the directory: " + std::strerror(errno));
    }
  }
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string tmp = dir + "/." + base + ".part." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write the file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": rename: " + why);
  }
}

std::optional<Json> readRecord(const std::string& path) {
  bool ok = false;
  const std::string text = readWholeFile(path, ok);
  if (!ok) return std::nullopt;
  try {
    Json j = Json::parse(text);
    if (!j.is_object()) return std::nullopt;
    return j;
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

std::string recordStatus(const Json& record) {
  if (const Json* c = campaignEntry(record)) {
    if (c->contains("status") && c->at("status").is_string()) return c->at("status").get<std::string>();
  }
  // A plain run_trial report: run_trial's own failures are not outcomes of the trial.
  const std::string fr = record.value("failure_reason", std::string());
  if (!record.contains("sim_exit") || fr.rfind("sim_failed", 0) == 0 || fr == "sim_wall_timeout" ||
      fr == "interrupted") {
    return "failed";
  }
  return "ran";
}

bool recordSuccess(const Json& record) {
  return recordStatus(record) == "ran" && record.contains("success") && record.at("success").is_boolean() &&
         record.at("success").get<bool>();
}

std::string recordCause(const Json& record) {
  const std::string status = recordStatus(record);
  if (status != "ran") return status;
  if (recordSuccess(record)) return "goal";
  const std::string fr = record.value("failure_reason", std::string());
  return fr.empty() ? "no_goal" : fr;
}

std::string causeCategory(const std::string& cause) {
  const std::string contact = "body_contact:";
  if (cause.rfind(contact, 0) == 0) {
    // The robot part without its leg: "body_contact:RH_shank_kfe_flange" → "body_contact:shank_kfe_flange".
    const std::string geom = cause.substr(contact.size());
    const bool leg = geom.size() > 3 && (geom[0] == 'L' || geom[0] == 'R') && (geom[1] == 'F' || geom[1] == 'H') &&
                     geom[2] == '_';
    return contact + (leg ? geom.substr(3) : geom);
  }
  return cause.substr(0, cause.find(':'));
}

void flattenJson(const Json& value, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  const auto key = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  if (value.is_object()) {
    if (value.empty()) out.emplace_back(prefix, "{}");
    for (auto it = value.begin(); it != value.end(); ++it) flattenJson(it.value(), key(it.key()), out);
  } else if (value.is_array()) {
    if (value.empty()) out.emplace_back(prefix, "[]");
    for (std::size_t i = 0; i < value.size(); ++i) flattenJson(value[i], key(std::to_string(i)), out);
  } else if (value.is_null()) {
    out.emplace_back(prefix, "");
  } else if (value.is_string()) {
    out.emplace_back(prefix, value.get<std::string>());
  } else {
    out.emplace_back(prefix, value.dump());
  }
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

CampaignResults readResults(const Campaign& campaign, const std::vector<Trial>& trials, const std::string& out_dir) {
  CampaignResults r;
  r.cells.resize(campaign.cells.size());
  for (std::size_t i = 0; i < campaign.cells.size(); ++i) r.cells[i].trials = campaign.cells[i].trials;
  for (const Trial& t : trials) {
    std::optional<Json> rec = readRecord(out_dir + "/" + trialRecordPath(t));
    if (rec) {
      CellStats& s = r.cells[t.cell];
      ++s.recorded;
      const std::string cause = recordCause(*rec);
      ++s.causes[cause];
      ++s.categories[causeCategory(cause)];
      if (recordSuccess(*rec)) {
        ++s.success;
        const double v = numberOr(*rec, "mean_velocity_mps", std::nan(""));
        if (std::isfinite(v)) {
          s.walk_velocity_sum += v;
          ++s.walk_velocity_n;
        }
      }
    }
    r.records.push_back(std::move(rec));
  }
  return r;
}

std::string trialsCsv(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results) {
  std::vector<std::string> columns = {"id", "cell", "table", "row", "column", "trial", "status", "success", "cause"};
  std::set<std::string> known(columns.begin(), columns.end());
  std::vector<std::vector<std::pair<std::string, std::string>>> rows;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (!results.records[i]) continue;
    const Json& rec = *results.records[i];
    const Trial& t = trials[i];
    const CampaignCell& cell = campaign.cells[t.cell];
    std::vector<std::pair<std::string, std::string>> row = {
        {"id", t.id},
        {"cell", cell.name},
        {"table", cell.table},
        {"row", cell.row},
        {"column", cell.column},
        {"trial", std::to_string(t.index + 1)},
        {"status", recordStatus(rec)},
        {"success", recordSuccess(rec) ? "true" : "false"},
        {"cause", recordCause(rec)}};
    flattenJson(rec, "", row);
    for (const auto& [k, v] : row) {
      if (known.insert(k).second) columns.push_back(k);
    }
    rows.push_back(std::move(row));
  }
  std::string csv;
  for (std::size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + csvField(columns[c]);
  csv += "\n";
  for (const auto& row : rows) {
    std::map<std::string, const std::string*> by_key;
    for (const auto& [k, v] : row) by_key.emplace(k, &v);  // the campaign columns come first and win
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto it = by_key.find(columns[c]);
      csv += (c ? "," : "") + (it == by_key.end() ? std::string() : csvField(*it->second));
    }
    csv += "\n";
  }
  return csv;
}

std::string tableMarkdown(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results,
                          const std::string& out_dir) {
  (void)trials;
  std::ostringstream md;
  int all = 0, recorded = 0, success = 0;
  for (const CellStats& s : results.cells) {
    all += s.trials;
    recorded += s.recorded;
    success += s.success;
  }
  md << "# Campaign `" << campaign.name << "`\n\n"
     << "From `" << campaign.file << "`: " << campaign.cells.size() << " cells, " << all << " trials, " << recorded
     << " recorded, " << success << " reached the goal. Each entry: ours (successes / trials run), the paper's "
     << "figure beside it (Jenelten et al., RA-L 2020, Sec. VI and Table I).\n";
  for (const CampaignTable& table : campaign.tables) {
    std::vector<std::string> rows, cols;
    for (const CampaignCell& c : campaign.cells) {
      if (c.table != table.name) continue;
      if (std::find(rows.begin(), rows.end(), c.row) == rows.end()) rows.push_back(c.row);
      if (std::find(cols.begin(), cols.end(), c.column) == cols.end()) cols.push_back(c.column);
    }
    if (rows.empty()) continue;
    md << "\n## " << table.title << "\n\n";
    if (!table.note.empty()) md << table.note << "\n\n";
    md << "| |";
    for (const std::string& col : cols) md << " " << mdCell(col) << " | paper |";
    md << "\n|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) md << "---|---|";
    md << "\n";
    for (const std::string& row : rows) {
      md << "| " << mdCell(row) << " |";
      for (const std::string& col : cols) {
        const CampaignCell* cell = nullptr;
        for (const CampaignCell& c : campaign.cells) {
          if (c.table == table.name && c.row == row && c.column == col) cell = &c;
        }
        if (cell == nullptr) {
          md << " | |";
          continue;
        }
        const CellStats& s = results.cells[static_cast<std::size_t>(cell - campaign.cells.data())];
        md << " " << oursText(s) << " | " << mdCell(cell->paper.describe()) << " |";
      }
      md << "\n";
    }
  }
  md << "\n## Cells\n\n"
     << "| cell | scenario | controller | impedance | v_cmd [m/s] | trials | run | goal | paper | failure causes | "
        "v_walk of the successes [m/s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < campaign.cells.size(); ++i) {
    const CampaignCell& c = campaign.cells[i];
    const CellStats& s = results.cells[i];
    md << "| " << c.name << " | " << c.scenario << " | " << c.controller << " | " << c.impedance << " | "
       << (c.velocity ? fixed(*c.velocity, 2) : std::string("scenario's")) << " | " << s.trials << " | " << s.recorded
       << " | " << s.success << " | " << mdCell(c.paper.describe()) << " | " << mdCell(causesText(s)) << " | "
       << (s.walk_velocity_n > 0 ? fixed(s.walk_velocity_sum / s.walk_velocity_n, 3) : std::string("—")) << " |\n";
  }
  const auto havePlot = [&](const std::string& rel) { return pathExists(out_dir + "/" + rel); };
  std::string plots;
  if (havePlot("plots/success_rate.png")) plots += "![success rate per cell](plots/success_rate.png)\n\n";
  if (havePlot("plots/failure_causes.png")) plots += "![failure causes per cell](plots/failure_causes.png)\n\n";
  std::string traces;
  for (const CampaignCell& c : campaign.cells) {
    const std::string rel = "plots/trace_" + c.name + ".png";
    if (havePlot(rel)) traces += "* `" + c.name + "` (trial 1): [" + rel + "](" + rel + ")\n";
  }
  if (!plots.empty() || !traces.empty()) {
    md << "\n## Plots\n\n" << plots;
    if (!traces.empty()) md << "Fig. 5-style traces, the first trial of each cell:\n\n" << traces;
  }
  return md.str();
}

Json summaryJson(const Campaign& campaign, const std::vector<Trial>& trials, const CampaignResults& results) {
  Json j = Json::object();
  j["campaign"] = campaign.name;
  j["file"] = campaign.file;
  int all = 0, recorded = 0, success = 0;
  Json cells = Json::array();
  for (std::size_t i = 0; i < campaign.cells.size(); ++i) {
    const CellStats& s = results.cells[i];
    const CampaignCell& c = campaign.cells[i];
    all += s.trials;
    recorded += s.recorded;
    success += s.success;
    Json causes = Json::object();
    for (const auto& [k, n] : s.causes) causes[k] = n;
    cells.push_back({{"cell", c.name},
                     {"trials", s.trials},
                     {"recorded", s.recorded},
                     {"success", s.success},
                     {"paper", c.paper.present() ? Json(c.paper.describe()) : Json(nullptr)},
                     {"causes", causes}});
  }
  j["trials"] = all;
  j["recorded"] = recorded;
  j["success"] = success;
  j["cells"] = cells;

  Figures wall, rate, sim_wall, map_ms, tick_us, foothold_us, sim_s;
  double first_start = std::nan(""), last_finish = std::nan("");
  int ran = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (!results.records[i]) continue;
    const Json& rec = *results.records[i];
    if (const Json* c = campaignEntry(rec)) {
      const double a = numberOr(*c, "started_unix_s", std::nan("")), b = numberOr(*c, "finished_unix_s", std::nan(""));
      if (std::isfinite(a)) first_start = std::isfinite(first_start) ? std::min(first_start, a) : a;
      if (std::isfinite(b)) last_finish = std::isfinite(last_finish) ? std::max(last_finish, b) : b;
    }
    if (recordStatus(rec) != "ran") continue;
    ++ran;
    const double w = numberOr(rec, "wall_time_s", std::nan(""));
    const double d = numberOr(rec, "duration_s", std::nan(""));
    wall.add(w);
    sim_s.add(d);
    if (std::isfinite(w) && w > 0.0 && std::isfinite(d)) rate.add(d / w);
    if (rec.contains("sim")) sim_wall.add(numberOr(rec.at("sim"), "wall_time_s", std::nan("")));
    map_ms.add(nested(rec, "map_update_ms", "p50"));
    tick_us.add(nested(rec, "control_tick_us", "p50"));
    foothold_us.add(nested(rec, "foothold_search_us", "p50"));
  }
  Json speed = Json::object();
  speed["trials_ran"] = ran;
  speed["trial_wall_s"] = {{"mean", wall.mean()}, {"p50", wall.median()}, {"max", wall.max()}};
  speed["trial_sim_s"] = {{"mean", sim_s.mean()}, {"max", sim_s.max()}};
  speed["sim_s_per_wall_s"] = {{"mean", rate.mean()}, {"min", rate.min()}, {"max", rate.max()}};
  const bool have_span = std::isfinite(first_start) && std::isfinite(last_finish) && last_finish > first_start;
  speed["span_s"] = have_span ? Json(last_finish - first_start) : Json(nullptr);
  speed["trials_per_hour"] =
      have_span ? Json(3600.0 * static_cast<double>(recorded) / (last_finish - first_start)) : Json(nullptr);
  speed["stage_means"] = {{"map_update_ms_p50", map_ms.mean()},
                          {"control_tick_us_p50", tick_us.mean()},
                          {"foothold_search_us_p50", foothold_us.mean()},
                          {"sim_wall_time_s", sim_wall.mean()}};
  j["speed"] = speed;
  return j;
}

CampaignResults writeSummary(const Campaign& campaign, const std::vector<Trial>& trials, const std::string& out_dir) {
  makeDirs(out_dir + "/plots");
  CampaignResults results = readResults(campaign, trials, out_dir);
  writeFileAtomic(out_dir + "/trials.csv", trialsCsv(campaign, trials, results));
  writeSummaryPlots(campaign, results, out_dir + "/plots");
  writeFileAtomic(out_dir + "/table.md", tableMarkdown(campaign, trials, results, out_dir));
  writeFileAtomic(out_dir + "/summary.json", summaryJson(campaign, trials, results).dump(2) + "\n");
  return results;
}

int mergeDirs(const Campaign& campaign, const std::vector<Trial>& trials, const std::vector<std::string>& dirs,
              const std::string& out_dir) {
  makeDirs(out_dir + "/trials");
  makeDirs(out_dir + "/plots");
  int copied = 0;
  for (const std::string& dir : dirs) {
    if (!pathExists(dir + "/trials")) std::cerr << "run_experiments: --merge: " << dir << " has no trials/ directory\n";
  }
  char out_real[4096], dir_real[4096];
  const bool have_out_real = realpath(out_dir.c_str(), out_real) != nullptr;
  for (const Trial& t : trials) {
    std::optional<Json> chosen;
    std::string from;
    for (const std::string& dir : dirs) {
      std::optional<Json> rec = readRecord(dir + "/" + trialRecordPath(t));
      if (!rec) continue;
      if (!chosen) {
        chosen = std::move(rec);
        from = dir;
      } else if (recordCause(*rec) != recordCause(*chosen)) {
        std::cerr << "run_experiments: --merge: " << t.id << " is recorded in " << from << " and in " << dir
                  << " with different outcomes (" << recordCause(*chosen) << ", " << recordCause(*rec)
                  << "); keeping " << from << "\n";
      }
    }
    if (!chosen) continue;
    const bool same_dir = have_out_real && realpath(from.c_str(), dir_real) != nullptr &&
                          std::strcmp(out_real, dir_real) == 0;
    if (!same_dir) {
      bool ok = false;
      writeFileAtomic(out_dir + "/" + trialRecordPath(t), readWholeFile(from + "/" + trialRecordPath(t), ok));
      if (t.plot) {
        const std::string plot = tracePlotPath(campaign, t);
        const std::string data = readWholeFile(from + "/" + plot, ok);
        if (ok) writeFileAtomic(out_dir + "/" + plot, data);
      }
    }
    ++copied;
  }
  return copied;
}

}  // namespace perceptive::app
