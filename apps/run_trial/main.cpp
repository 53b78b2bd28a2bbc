// run_trial: runs one trial — the simulator and the controller as separate processes on a private LCM
// network inside a private network namespace this process creates — and writes a JSON report.
//
//   run_trial --scenario flat --duration 10 --report /tmp/r.json
//
// Exit status: 0 when the trial ran (whatever its outcome: see "success" / "failure_reason" in the
// report); 2 usage error; 3 the private network namespace could not be created; 4 the trial could not
// run (an executable is missing, the controller did not come up, the simulator wrote no summary).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app_util.hpp"
#include "json.hpp"
#include "netns.hpp"
#include "perceptive/config/scenario_config.hpp"

namespace {

using namespace perceptive::app;

// The fixed LCM URL of the private network (ttl=0: never leaves the host, and the host is the namespace).
constexpr const char* kTrialLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

std::atomic<bool> g_interrupted{false};
void onSignal(int) { g_interrupted.store(true); }

constexpr const char* kUsage = R"(usage: run_trial (--scenario NAME | --scene FILE --start x,y,z,yaw --goal x,y) [options]
  --scenario NAME                 scenario of --scenarios-file (default <repo>/config/scenarios.yaml)
  --scene FILE --start x,y,z,yaw  an MJCF scene and start pose (with --goal)
  --goal x,y                      goal (overrides the scenario's)
  --controller perceptive|blind   pipeline mode of the controller (default perceptive)
  --controller-kind stand|trot    controller: trot (default, the blind/perceptive trot) or stand
  --stand-only                    same as --controller-kind stand
  --impedance on|off              joint impedance (default on)
  --velocity VX[,VY,WZ]           operator command (default: the scenario's command, else 0)
  --duration S                    simulated time (default: the scenario's)
  --seed N                        random seed of the simulator (default 0)
  --realtime                      real-time mode (default: lockstep, deterministic for a seed)
  --report FILE                   write the JSON report there (it is always printed to stdout)
  --sim-arg ARG                   extra argument for sim_anymal (repeatable, e.g. --sim-arg --camera
                                  --sim-arg off)
  --controller-arg ARG            extra argument for perceptive_controller (repeatable)
  --sim-exe PATH, --controller-exe PATH   executables (default: siblings in the build tree)
  --repo DIR                      repository root (default: found from the executable or the cwd)
  --scenarios-file FILE           scenario file
  --wall-timeout S                kill the simulator after S wall seconds (default: derived from duration)
  --keep-temp                     keep the temporary directory with the raw summary/stats/logs
)";

int usageError(const std::string& msg) {
  std::cerr << "run_trial: " << msg << "\n" << kUsage;
  return 2;
}

std::string findSibling(const std::string& name) {
  const std::string dir = dirName(executablePath());
  for (const std::string& candidate : {dir + "/../" + name + "/" + name, dir + "/" + name}) {
    if (isExecutableFile(candidate)) return candidate;
  }
  return "";
}

pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // Children log to run_trial's stderr; run_trial's stdout carries only the report.
    dup2(STDERR_FILENO, STDOUT_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(cargv[0], cargv.data());
    std::fprintf(stderr, "run_trial: exec %s: %s\n", cargv[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// Waits for `pid` up to `timeout_s` wall seconds (forever if < 0). Returns the status, or nullopt on
// timeout or interruption.
std::optional<int> waitFor(pid_t pid, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return std::nullopt;
    if (g_interrupted.load()) return std::nullopt;
    if (timeout_s >= 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// SIGINT, then SIGKILL after `grace_s`. Returns the final status.
int stopChild(pid_t pid, double grace_s) {
  kill(pid, SIGINT);
  const bool was_interrupted = g_interrupted.exchange(false);
  std::optional<int> st = waitFor(pid, grace_s);
  if (was_interrupted) g_interrupted.store(true);
  if (st) return *st;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

Json percentilesOr(const Json* stats, const char* key) {
  if (stats != nullptr) {
    if (const Json* v = stats->find(key)) return *v;
  }
  Json zero = Json::object();
  zero["p50"] = 0.0;
  if (std::string(key) == "control_tick_us") zero["p99"] = 0.0;
  zero["max"] = 0.0;
  return zero;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, scene, repo, scenarios_file, report_path, sim_exe, controller_exe;
  std::optional<std::vector<double>> start, goal, velocity;
  std::optional<double> duration, wall_timeout;
  std::string mode = "perceptive", kind = "trot", impedance = "on";
  long long seed = 0;
  bool realtime = false, keep_temp = false;
  std::vector<std::string> sim_extra, controller_extra;

  const std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--scenario") {
      if (!value(scenario)) return usageError("--scenario expects a name");
    } else if (a == "--scene") {
      if (!value(scene)) return usageError("--scene expects an MJCF file");
    } else if (a == "--start") {
      start = value(v) ? parseNumberList(v, 4, 4) : std::nullopt;
      if (!start) return usageError("--start expects x,y,z,yaw");
    } else if (a == "--goal") {
      goal = value(v) ? parseNumberList(v, 2, 2) : std::nullopt;
      if (!goal) return usageError("--goal expects x,y");
    } else if (a == "--controller") {
      if (!value(v) || (v != "perceptive" && v != "blind")) return usageError("--controller expects perceptive or blind");
      mode = v;
    } else if (a == "--controller-kind") {
      if (!value(v) || (v != "stand" && v != "trot")) return usageError("--controller-kind expects stand or trot");
      kind = v;
    } else if (a == "--stand-only") {
      kind = "stand";
    } else if (a == "--impedance") {
      if (!value(v) || (v != "on" && v != "off")) return usageError("--impedance expects on or off");
      impedance = v;
    } else if (a == "--velocity") {
      velocity = value(v) ? parseNumberList(v, 1, 3) : std::nullopt;
      if (!velocity) return usageError("--velocity expects VX[,VY,WZ]");
      velocity->resize(3, 0.0);
    } else if (a == "--duration") {
      duration = value(v) ? parseNumber(v) : std::nullopt;
      if (!duration || *duration <= 0.0) return usageError("--duration expects seconds > 0");
    } else if (a == "--seed") {
      const auto n = value(v) ? parseInteger(v) : std::nullopt;
      if (!n || *n < 0) return usageError("--seed expects an integer >= 0");
      seed = *n;
    } else if (a == "--realtime") {
      realtime = true;
    } else if (a == "--lockstep") {
      realtime = false;
    } else if (a == "--report") {
      if (!value(report_path)) return usageError("--report expects a file");
    } else if (a == "--sim-arg") {
      if (!value(v)) return usageError("--sim-arg expects an argument");
      sim_extra.push_back(v);
    } else if (a == "--controller-arg") {
      if (!value(v)) return usageError("--controller-arg expects an argument");
      controller_extra.push_back(v);
    } else if (a == "--sim-exe") {
      if (!value(sim_exe)) return usageError("--sim-exe expects a path");
    } else if (a == "--controller-exe") {
      if (!value(controller_exe)) return usageError("--controller-exe expects a path");
    } else if (a == "--repo") {
      if (!value(repo)) return usageError("--repo expects a directory");
    } else if (a == "--scenarios-file") {
      if (!value(scenarios_file)) return usageError("--scenarios-file expects a file");
    } else if (a == "--wall-timeout") {
      wall_timeout = value(v) ? parseNumber(v) : std::nullopt;
      if (!wall_timeout || *wall_timeout <= 0.0) return usageError("--wall-timeout expects seconds > 0");
    } else if (a == "--keep-temp") {
      keep_temp = true;
    } else {
      return usageError("unknown option '" + a + "'");
    }
  }
  if (scenario.empty() == scene.empty()) return usageError("give exactly one of --scenario and --scene");
  if (!scene.empty() && (!start || !goal)) return usageError("--scene needs --start x,y,z,yaw and --goal x,y");

  if (repo.empty()) repo = defaultRepoRoot();
  if (repo.empty()) return usageError("cannot find the repository root; pass --repo DIR");
  // A relative scene file is taken from the current directory if it is there, else from the repository.
  if (!scene.empty() && scene[0] != '/') {
    if (pathExists(scene)) {
      char cwd[4096];
      if (getcwd(cwd, sizeof cwd) != nullptr) scene = std::string(cwd) + "/" + scene;
    } else if (pathExists(repo + "/" + scene)) {
      scene = repo + "/" + scene;
    } else {
      return usageError("--scene '" + scene + "': no such file in the current directory or in " + repo);
    }
  }
  if (scenarios_file.empty()) scenarios_file = repo + "/config/scenarios.yaml";

  // The scenario's command and duration (for the controller and the wall-time guard).
  double scenario_duration = 10.0;
  std::vector<double> command = {0.0, 0.0, 0.0};
  if (!scenario.empty()) {
    try {
      bool found = false;
      std::string names;
      for (const auto& s : perceptive::loadScenarios(scenarios_file)) {
        names += (names.empty() ? "" : ", ") + s.name;
        if (s.name == scenario) {
          found = true;
          scenario_duration = s.duration_s;
          command = {s.twist_command(0), s.twist_command(1), s.twist_command(2)};
        }
      }
      if (!found) return usageError("--scenario '" + scenario + "' is not in " + scenarios_file + " (have: " + names + ")");
    } catch (const std::exception& e) {
      std::cerr << "run_trial: " << e.what() << "\n";
      return 2;
    }
  }
  if (velocity) command = *velocity;
  const double sim_duration = duration ? *duration : scenario_duration;

  if (sim_exe.empty()) sim_exe = findSibling("sim_anymal");
  if (controller_exe.empty()) controller_exe = findSibling("perceptive_controller");
  if (sim_exe.empty() || !isExecutableFile(sim_exe)) {
    std::cerr << "run_trial: sim_anymal not found (looked next to " << executablePath()
              << " in ../sim_anymal/ and ./; build target sim_anymal or pass --sim-exe)\n";
    return 4;
  }
  if (controller_exe.empty() || !isExecutableFile(controller_exe)) {
    std::cerr << "run_trial: perceptive_controller not found (looked next to " << executablePath()
              << "; build target perceptive_controller or pass --controller-exe)\n";
    return 4;
  }

  const std::string ns_error = enterPrivateNetworkNamespace();
  if (!ns_error.empty()) {
    std::cerr << "run_trial: " << ns_error << "\n";
    return 3;
  }
  setenv("LCM_DEFAULT_URL", kTrialLcmUrl, 1);

  char tmpl[] = "/tmp/run_trial.XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    std::cerr << "run_trial: mkdtemp: " << std::strerror(errno) << "\n";
    return 4;
  }
  const std::string tmp = tmpl;
  const std::string summary_path = tmp + "/sim_summary.json";
  const std::string stats_path = tmp + "/controller_stats.json";

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  char vel[128];
  std::snprintf(vel, sizeof vel, "%.17g,%.17g,%.17g", command[0], command[1], command[2]);
  const auto wall_start = std::chrono::steady_clock::now();

  // Controller first: it must be subscribed before the simulator publishes its first state.
  int ready[2];
  if (pipe2(ready, O_CLOEXEC) != 0) {
    std::cerr << "run_trial: pipe: " << std::strerror(errno) << "\n";
    return 4;
  }
  fcntl(ready[1], F_SETFD, 0);  // the controller inherits the write end
  std::vector<std::string> cargs = {controller_exe, realtime ? "--realtime" : "--lockstep", "--mode", mode,
                                    "--controller", kind, "--impedance", impedance, "--velocity", vel,
                                    "--stats", stats_path, "--lcm-url", kTrialLcmUrl, "--repo", repo,
                                    "--ready-fd", std::to_string(ready[1])};
  cargs.insert(cargs.end(), controller_extra.begin(), controller_extra.end());
  const pid_t controller_pid = spawn(cargs);
  close(ready[1]);
  char byte = 0;
  pollfd pfd{ready[0], POLLIN, 0};
  const bool came_up = poll(&pfd, 1, 30000) == 1 && read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  if (!came_up) {
    int status = 0;
    const bool exited = waitpid(controller_pid, &status, WNOHANG) == controller_pid;
    if (!exited) status = stopChild(controller_pid, 2.0);
    std::cerr << "run_trial: the controller did not come up (" << describeStatus(status) << ")\n";
    rmdir(tmp.c_str());  // still empty
    return 4;
  }

  std::vector<std::string> sargs = {sim_exe, realtime ? "--realtime" : "--lockstep", "--seed", std::to_string(seed),
                                    "--summary", summary_path, "--lcm-url", kTrialLcmUrl, "--repo", repo,
                                    "--scenarios-file", scenarios_file};
  if (!scenario.empty()) {
    sargs.insert(sargs.end(), {"--scenario", scenario});
  } else {
    char s[160];
    std::snprintf(s, sizeof s, "%.17g,%.17g,%.17g,%.17g", (*start)[0], (*start)[1], (*start)[2], (*start)[3]);
    sargs.insert(sargs.end(), {"--scene", scene, "--start", s});
  }
  if (goal) {
    char g[96];
    std::snprintf(g, sizeof g, "%.17g,%.17g", (*goal)[0], (*goal)[1]);
    sargs.insert(sargs.end(), {"--goal", g});
  }
  if (duration) {
    char d[48];
    std::snprintf(d, sizeof d, "%.17g", *duration);
    sargs.insert(sargs.end(), {"--duration", d});
  }
  sargs.insert(sargs.end(), sim_extra.begin(), sim_extra.end());
  const pid_t sim_pid = spawn(sargs);

  // Wall-time guard: generous in lockstep (slower than real time on a loaded machine), tight in real time.
  const double guard_s = wall_timeout ? *wall_timeout : (realtime ? sim_duration + 30.0 : 30.0 * sim_duration + 60.0);
  std::optional<int> sim_status = waitFor(sim_pid, guard_s);
  std::string runner_failure;
  if (!sim_status) {
    runner_failure = g_interrupted.load() ? "interrupted" : "sim_wall_timeout";
    sim_status = stopChild(sim_pid, 3.0);
  }
  const int controller_status = stopChild(controller_pid, 5.0);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  Json sim = Json();
  Json controller_stats = Json();
  std::string read_error;
  try {
    sim = readJsonFile(summary_path);
  } catch (const std::exception& e) {
    read_error = e.what();
  }
  try {
    controller_stats = readJsonFile(stats_path);
  } catch (const std::exception& e) {
    std::cerr << "run_trial: controller stats: " << e.what() << "\n";
  }
  const Json* cs = controller_stats.isObject() ? &controller_stats : nullptr;
  const auto simNumber = [&](const char* key) {
    const Json* v = sim.find(key);
    return v != nullptr && v->isNumber() ? v->asNumber() : 0.0;
  };

  Json report = Json::object();
  const bool have_sim = sim.isObject() && runner_failure.empty();
  const Json* success = sim.find("success");
  report["success"] = have_sim && success != nullptr && success->isBool() && success->asBool();
  std::string failure;
  if (!runner_failure.empty()) {
    failure = runner_failure;
  } else if (!sim.isObject()) {
    failure = "sim_failed: " + describeStatus(*sim_status) + (read_error.empty() ? "" : " (" + read_error + ")");
  } else if (const Json* fr = sim.find("failure_reason"); fr != nullptr && fr->isString()) {
    failure = fr->asString();
  }
  report["failure_reason"] = failure;
  const Json* outcome = sim.find("outcome");
  report["outcome"] = outcome != nullptr && outcome->isString() ? outcome->asString() : std::string("none");
  report["distance_m"] = simNumber("distance_m");
  report["duration_s"] = simNumber("duration_s");
  report["mean_velocity_mps"] = simNumber("mean_velocity_mps");
  report["control_tick_us"] = percentilesOr(cs, "control_tick_us");
  report["foothold_search_us"] = percentilesOr(cs, "foothold_search_us");
  report["map_update_ms"] = percentilesOr(cs, "map_update_ms");
  const Json* overruns = cs != nullptr ? cs->find("overruns") : nullptr;
  report["overruns"] = overruns != nullptr && overruns->isNumber() ? overruns->asNumber() : 0.0;
  report["controller"] = mode;
  report["controller_kind"] = kind;
  report["impedance"] = impedance;
  report["scenario"] = scenario.empty() ? scene : scenario;
  report["seed"] = static_cast<std::int64_t>(seed);
  report["velocity_command"] = Json::numbers(command);
  report["mode"] = realtime ? "realtime" : "lockstep";
  report["wall_time_s"] = wall_s;
  report["sim_exit"] = describeStatus(*sim_status);
  report["controller_exit"] = describeStatus(controller_status);
  report["sim"] = sim;
  report["controller_stats"] = controller_stats;

  const std::string text = report.dump(2);
  std::cout << text << std::endl;
  int rc = 0;
  if (!report_path.empty()) {
    try {
      writeJsonFile(report_path, report);
    } catch (const std::exception& e) {
      std::cerr << "run_trial: " << e.what() << "\n";
      rc = 4;
    }
  }
  if (!keep_temp) {
    unlink(summary_path.c_str());
    unlink(stats_path.c_str());
    rmdir(tmp.c_str());
  } else {
    std::cerr << "run_trial: raw outputs kept in " << tmp << "\n";
  }
  if (!sim.isObject() || runner_failure == "interrupted") rc = 4;  // the trial did not run to its end
  return rc;
}
