#pragma once
// Helpers of the run_experiments tests: temporary directories, files, commands run through the shell, a
// CSV reader (RFC 4180 quoting), and the trial ids of logged run_trial command lines. Commands: runCommand of
// run_trial_process.hpp.
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "run_trial_process.hpp"

namespace perceptive::test {

inline const std::string kRunExperiments = std::string(PERCEPTIVE_BINARY_DIR) + "/apps/run_experiments/run_experiments";

/// A fresh directory under /tmp, removed with its contents at the end of the scope.
struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/run_experiments_test.XXXXXX";
    if (mkdtemp(t) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = t;
  }
  ~TempDir() {
    const std::string cmd = "rm -rf '" + path + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "could not remove %s\n", path.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool fileExists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

/// True if the file starts with the PNG signature.
inline bool isPng(const std::string& path) { return readText(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

inline std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

/// The non-empty lines of a file (none if it is missing).
inline std::vector<std::string> readLines(const std::string& path) { return splitLines(readText(path)); }

/// Waits until the file at `path` has at least `n` non-empty lines, or 30 s have passed.
inline void waitForLines(const std::string& path, std::size_t n) {
  const auto t0 = std::chrono::steady_clock::now();
  while (readLines(path).size() < n && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// runCommand (run_trial_process.hpp): stdout and stderr together in `out`.
using CommandResult = TrialResult;

/// Starts `/bin/sh -c command` without waiting (use "exec …" to make the pid the command's). Returns the pid.
inline pid_t startCommand(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// The trial id of each logged run_trial command line: the file name of its --report path without ".json"
/// (the runner's temporary ".<id>.report.tmp" included).
inline std::vector<std::string> trialIdsOf(const std::vector<std::string>& lines) {
  std::vector<std::string> ids;
  for (const std::string& line : lines) {
    const std::size_t at = line.find("--report ");
    if (at == std::string::npos) continue;
    std::string path = line.substr(at + 9);
    path = path.substr(0, path.find(' '));
    std::string name = path.substr(path.rfind('/') + 1);
    if (!name.empty() && name[0] == '.') name = name.substr(1);
    for (const std::string suffix : {".report.tmp", ".json"}) {
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        name = name.substr(0, name.size() - suffix.size());
      }
    }
    ids.push_back(name);
  }
  return ids;
}

/// A CSV file: header and rows (RFC 4180 quoting).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// The row whose first column is `id`, as column → value. \throws std::out_of_range if none.
  std::map<std::string, std::string> row(const std::string& id) const {
    for (const auto& r : rows) {
      if (!r.empty() && r[0] == id) {
        std::map<std::string, std::string> m;
        for (std::size_t i = 0; i < header.size() && i < r.size(); ++i) m[header[i]] = r[i];
        return m;
      }
    }
    throw std::out_of_range("no CSV row " + id);
  }
};

inline Csv parseCsv(const std::string& text) {
  Csv csv;
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> rec;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      rec.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n') {
      rec.push_back(field);
      records.push_back(rec);
      rec.clear();
      field.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (any) {
    rec.push_back(field);
    records.push_back(rec);
  }
  if (!records.empty()) {
    csv.header = records[0];
    csv.rows.assign(records.begin() + 1, records.end());
  }
  return csv;
}

inline Csv readCsv(const std::string& path) { return parseCsv(readText(path)); }

}  // namespace perceptive::test
