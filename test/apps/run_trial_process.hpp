#pragma once
// Runs the built run_trial executable as a child process for the integration tests: stdout (the JSON
// report, parsed with nlohmann-json by the tests: json_file.hpp) and stderr (the children's logs)
// captured separately, exit status decoded. runCommand runs any command that starts no LCM (e.g. --help).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace perceptive::test {

inline const std::string kBuildDir = PERCEPTIVE_BINARY_DIR;
inline const std::string kRunTrial = kBuildDir + "/apps/run_trial/run_trial";
inline const std::string kSim = kBuildDir + "/apps/sim_anymal/sim_anymal";
inline const std::string kController = kBuildDir + "/apps/perceptive_controller/perceptive_controller";
inline const std::string kMapper = kBuildDir + "/apps/elevation_mapper/elevation_mapper";

struct TrialResult {
  int exit_code = -1;
  std::string out;  // stdout: the report
  std::string err;  // stderr: logs
};

/// `run_trial <args>`; stderr goes through a private temporary directory.
inline TrialResult runTrial(const std::string& args) {
  char dir[] = "/tmp/run_trial_test.XXXXXX";
  if (mkdtemp(dir) == nullptr) return {};
  const std::string err_path = std::string(dir) + "/stderr.txt";
  const std::string cmd = kRunTrial + " " + args + " 2>" + err_path;
  TrialResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p != nullptr) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream e(err_path);
    std::stringstream ss;
    ss << e.rdbuf();
    r.err = ss.str();
  }
  std::remove(err_path.c_str());
  rmdir(dir);
  return r;
}

/// `command` through the shell, stdout and stderr captured together in `out`. Only for commands that
/// start no LCM process (multi-process trials go through runTrial: private network namespace).
inline TrialResult runCommand(const std::string& command) {
  TrialResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// True when run_trial, sim_anymal, perceptive_controller and elevation_mapper are built in this build tree.
inline bool haveTrialBinaries() {
  return access(kRunTrial.c_str(), X_OK) == 0 && access(kSim.c_str(), X_OK) == 0 &&
         access(kController.c_str(), X_OK) == 0 && access(kMapper.c_str(), X_OK) == 0;
}

}  // namespace perceptive::test
