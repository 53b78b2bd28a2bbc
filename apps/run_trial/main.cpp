// run_trial: runs one trial — the simulator, the controller and (with --controller perceptive) the
// elevation mapper as separate processes on a private LCM network inside a private network namespace
// this process creates — and writes a JSON report.
//
//   run_trial --scenario flat --duration 10 --report /tmp/r.json
//
// Exit status: 0 when the trial ran (whatever its outcome: see "success" / "failure_reason" in the
// report) or after --help; 2 usage error; 3 the private network namespace could not be created; 4 the
// trial could not run (an executable is missing, the controller did not come up, the simulator wrote no
// summary). `run_trial --help` lists every option with its default.
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app_config.hpp"
#include "app_util.hpp"
#include "cli.hpp"
#include "json_file.hpp"
#include "netns.hpp"
#include "perceptive/config/scenario_config.hpp"
#include <lcm/lcm-cpp.hpp>

#include "channels.hpp"
#include "trial_plot.hpp"
#include "video_strip.hpp"

namespace {

using namespace perceptive::app;

// The fixed LCM URL of the private network (ttl=0: never leaves the host, and the host is the namespace).
constexpr const char* kTrialLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

std::atomic<bool> g_interrupted{false};
void onSignal(int) { g_interrupted.store(true); }

// A usage error found after parsing (it needs the repository or the scenario file).
int usageError(const std::string& msg) {
  std::cerr << "run_trial: " << msg << "\nRun with --help for more information.\n";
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

// Events per channel of an LCM log file (lcm::LogFile); empty if it cannot be read.
Json countLogEvents(const std::string& path) {
  Json counts = Json::object();
  lcm::LogFile log(path, "r");
  if (!log.good()) return counts;
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
    counts[e->channel] = counts.value(e->channel, 0LL) + 1;
  }
  return counts;
}

// `name` on $PATH (execv needs a path), "" if not found.
std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (end > start && isExecutableFile(candidate)) return candidate;
    start = end + 1;
  }
  return "";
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

// `key` of the controller statistics, null when the statistics or the figure are missing.
Json statsFigure(const Json& stats, const char* key) {
  return stats.is_object() && stats.contains(key) ? stats.at(key) : Json(nullptr);
}

// stats[a][b], null when missing.
Json nestedFigure(const Json& stats, const char* a, const char* b) {
  const Json x = statsFigure(stats, a);
  return statsFigure(x, b);
}

// Starts `argv` with the write end of a fresh pipe as the value of its --ready-fd argument (appended)
// and waits up to 30 s for its byte. Returns the pid, or -1 (the child stopped) if it did not come up;
// `status` then describes why.
pid_t spawnAndWaitReady(std::vector<std::string> argv, std::string& status);

pid_t spawnAndWaitReady(std::vector<std::string> argv, std::string& status_text) {
  int ready[2];
  if (pipe2(ready, O_CLOEXEC) != 0) {
    status_text = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  fcntl(ready[1], F_SETFD, 0);  // the child inherits the write end
  argv.insert(argv.end(), {"--ready-fd", std::to_string(ready[1])});
  const pid_t pid = spawn(argv);
  close(ready[1]);
  char byte = 0;
  pollfd pfd{ready[0], POLLIN, 0};
  const bool came_up = poll(&pfd, 1, 30000) == 1 && read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  if (came_up) return pid;
  int status = 0;
  const bool exited = waitpid(pid, &status, WNOHANG) == pid;
  if (!exited) status = stopChild(pid, 2.0);
  status_text = describeStatus(status);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, scene, repo, scenarios_file, report_path, sim_exe, controller_exe, mapper_exe;
  std::vector<double> start, goal, velocity;
  double duration = 0.0, wall_timeout = 0.0;
  std::string pipeline = "perceptive", kind = "trot", impedance = "on";
  long long seed = 0;
  bool keep_temp = false, stand_only = false;
  std::vector<std::string> sim_extra, controller_extra, mapper_extra;

  CLI::App app("run_trial: one trial, sim_anymal, perceptive_controller and (--controller perceptive) "
               "elevation_mapper as LCM processes in a private network namespace, and its JSON report (always "
               "printed on stdout).\n"
               "  run_trial (--scenario NAME [--start-offset dx,dy,dyaw] | --scene FILE --start x,y,z,yaw --goal x,y) "
               "[options]",
               "run_trial");
  app.option_defaults()->always_capture_default();
  auto* scenario_opt = app.add_option("--scenario", scenario, "scenario of --scenarios-file")->default_str("none");
  auto* scene_opt = app.add_option("--scene", scene, "an MJCF scene (with --start and --goal)")->default_str("none");
  auto* start_opt = cli::addNumberList(app, "--start", start, 4, 4, "x,y,z,yaw", "start pose with --scene")
                        ->default_str("the scenario's");
  auto* goal_opt = cli::addNumberList(app, "--goal", goal, 2, 2, "x,y", "goal (overrides the scenario's)")
                       ->default_str("the scenario's");
  std::vector<double> start_offset;
  auto* start_offset_opt =
      cli::addNumberList(app, "--start-offset", start_offset, 3, 3, "dx,dy,dyaw",
                         "with --scenario: start pose moved by dx, dy [m] along the x and y axes of the scenario's "
                         "start heading and turned by dyaw [rad] (the campaigns' start variation; the goal stays)")
          ->default_str("0,0,0");
  scenario_opt->excludes(scene_opt);
  start_offset_opt->excludes(scene_opt);
  scene_opt->needs(start_opt)->needs(goal_opt);
  app.add_option("--controller", pipeline, "pipeline of the controller")->check(CLI::IsMember({"perceptive", "blind"}));
  app.add_option("--controller-kind", kind, "controller: trot (the blind/perceptive trot) or stand")
      ->check(CLI::IsMember({"trot", "stand"}));
  app.add_flag("--stand-only", stand_only, "same as --controller-kind stand");
  app.add_option("--impedance", impedance, "joint impedance")->check(CLI::IsMember({"on", "off"}));
  auto* velocity_opt = cli::addNumberList(app, "--velocity", velocity, 1, 3, "VX[,VY,WZ]",
                                          "operator command [m/s, m/s, rad/s]")
                           ->default_str("the scenario's command, else 0");
  auto* duration_opt = app.add_option("--duration", duration, "simulated time [s]")
                           ->check(cli::positive())
                           ->default_str("the scenario's");
  app.add_option("--seed", seed, "random seed of the simulator: camera noise and the terrain of a random scene family")
      ->check(cli::atLeast(0));
  auto* lockstep_flag = app.add_flag("--lockstep", "time mode (the default; deterministic for a seed)");
  auto* realtime_flag = app.add_flag("--realtime", "time mode: both processes against the wall clock");
  lockstep_flag->excludes(realtime_flag);
  app.add_option("--report", report_path, "also write the JSON report to this file")->default_str("none");
  app.add_option("--sim-arg", sim_extra, "extra argument for sim_anymal (repeatable, e.g. --sim-arg --camera "
                                         "--sim-arg off)")
      ->default_str("none");
  app.add_option("--controller-arg", controller_extra, "extra argument for perceptive_controller (repeatable)")
      ->default_str("none");
  app.add_option("--mapper-arg", mapper_extra, "extra argument for elevation_mapper (repeatable)")->default_str("none");
  app.add_option("--sim-exe", sim_exe, "simulator executable")->default_str("sibling in the build tree");
  app.add_option("--mapper-exe", mapper_exe, "elevation mapper executable")->default_str("sibling in the build tree");
  app.add_option("--controller-exe", controller_exe, "controller executable")->default_str("sibling in the build tree");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable or the cwd");
  app.add_option("--scenarios-file", scenarios_file, "scenario file")->default_str("<repo>/config/scenarios.yaml");
  auto* wall_timeout_opt = app.add_option("--wall-timeout", wall_timeout, "kill the simulator after this many wall "
                                                                          "seconds")
                               ->check(cli::positive())
                               ->default_str("lockstep 30 x duration + 60, realtime duration + 30");
  // Diagnosis (issue #13).
  std::string video_path, plot_path, lcm_log_path, video_footholds = "on", video_map = "off";
  int video_width = 640, video_height = 480;
  double video_fps = 30.0;
  app.add_option("--video", video_path, "render the trial offscreen (MuJoCo on headless EGL) into this video file "
                                        "(.mp4), chase camera; real time: on a render thread")
      ->default_str("none");
  app.add_option("--video-width", video_width, "video width [px], even")->check(CLI::Range(16, 4096));
  app.add_option("--video-height", video_height, "video height [px], even")->check(CLI::Range(16, 4096));
  app.add_option("--video-fps", video_fps, "video frames per second of simulated time")->check(CLI::Range(1.0, 400.0));
  app.add_option("--video-footholds", video_footholds, "draw the controller's footholds in the video")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--video-map", video_map, "draw the received elevation map in the video (cells coloured by "
                                           "foothold score)")
      ->check(CLI::IsMember({"on", "off"}));
  std::string strip_path;
  VideoStripOptions strip;
  auto* strip_opt = app.add_option("--video-strip", strip_path, "with --video: also write a strip of frames of the "
                                                                "video as PNG (for documents)")
                        ->default_str("none");
  app.add_option("--video-strip-frames", strip.count, "frames in the strip, evenly spaced")->check(CLI::Range(1, 64));
  app.add_option("--plot", plot_path, "draw Fig. 5-style plots of the trial into this PNG")->default_str("none");
  app.add_option("--lcm-log", lcm_log_path, "record every LCM channel of the trial into this file (lcm-logger; "
                                            "replay: apps/run_trial/README.md)")
      ->default_str("none");
  app.add_flag("--keep-temp", keep_temp, "keep the temporary directory with the raw summary/stats/logs");
  const auto checks = [&] {
    if (scenario.empty() && scene.empty()) throw CLI::ValidationError("give one of --scenario and --scene");
  };
  if (const auto rc = cli::parse(app, argc, argv, checks)) return *rc;
  const bool realtime = realtime_flag->count() > 0;
  if (strip_opt->count() > 0 && video_path.empty()) return usageError("--video-strip needs --video");
  if (!video_path.empty() && (video_width % 2 != 0 || video_height % 2 != 0)) {
    return usageError("--video-width/--video-height: expected even numbers, got " + std::to_string(video_width) + "x" +
                      std::to_string(video_height));
  }
  if (stand_only) kind = "stand";
  const bool have_goal = goal_opt->count() > 0;
  const bool have_duration = duration_opt->count() > 0;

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
  AppConfig apps;
  try {
    apps = loadAppConfig(repo + "/config/apps.yaml");
  } catch (const std::exception& e) {
    std::cerr << "run_trial: " << e.what() << "\n";
    return 2;
  }
  // The mapper runs with the perceptive pipeline (whose controller uses the map); lockstep synchronises it.
  const bool with_mapper = pipeline == "perceptive";

  // The scenario's command and duration (for the controller and the wall-time guard).
  double scenario_duration = 10.0;
  std::vector<double> command = {0.0, 0.0, 0.0};
  std::vector<double> offset_start;  // x, y, z, yaw for the simulator's --start with --start-offset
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
          if (start_offset_opt->count() > 0) {
            // The start the simulator would use (a random family draws it from the seed), moved in its frame.
            const perceptive::ScenarioConfig drawn = perceptive::drawScenario(s, static_cast<std::uint64_t>(seed));
            const double c = std::cos(drawn.yaw_start), sn = std::sin(drawn.yaw_start);
            offset_start = {drawn.p_W_start.x() + c * start_offset[0] - sn * start_offset[1],
                            drawn.p_W_start.y() + sn * start_offset[0] + c * start_offset[1], drawn.p_W_start.z(),
                            std::atan2(std::sin(drawn.yaw_start + start_offset[2]),
                                       std::cos(drawn.yaw_start + start_offset[2]))};  // in [-pi, pi]
          }
        }
      }
      if (!found) return usageError("--scenario '" + scenario + "' is not in " + scenarios_file + " (have: " + names + ")");
    } catch (const std::exception& e) {
      std::cerr << "run_trial: " << e.what() << "\n";
      return 2;
    }
  }
  if (velocity_opt->count() > 0) {
    command = velocity;
    command.resize(3, 0.0);
  }
  const double sim_duration = have_duration ? duration : scenario_duration;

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
  if (with_mapper) {
    if (mapper_exe.empty()) mapper_exe = findSibling("elevation_mapper");
    if (mapper_exe.empty() || !isExecutableFile(mapper_exe)) {
      std::cerr << "run_trial: elevation_mapper not found (looked next to " << executablePath()
                << "; build target elevation_mapper or pass --mapper-exe)\n";
      return 4;
    }
  }

  const std::string ns_error = enterPrivateNetworkNamespace();
  if (!ns_error.empty()) {
    std::cerr << "run_trial: " << ns_error << "\n";
    return 3;
  }
  // Every process gets the enlarged receive buffer (each socket on the group receives every ~1 MB cloud).
  const std::string trial_url = std::string(kTrialLcmUrl) + "&recv_buf_size=" + std::to_string(apps.lcm_recv_buf_bytes);
  setenv("LCM_DEFAULT_URL", trial_url.c_str(), 1);
  // Room for whole ~1 MB clouds in the mapper's socket: net.core.rmem_max of the namespace (where the
  // kernel keeps it per namespace and lets us write it) and the mapper's recv_buf_size.
  const RmemMaxResult rmem = setNamespaceRmemMax(apps.netns_rmem_max_bytes);
  if (!rmem.written) {
    std::cerr << "run_trial: net.core.rmem_max not set in the namespace (" << rmem.error << "); it reads "
              << rmem.after << " bytes there\n";
  }

  char tmpl[] = "/tmp/run_trial.XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    std::cerr << "run_trial: mkdtemp: " << std::strerror(errno) << "\n";
    return 4;
  }
  const std::string tmp = tmpl;
  const std::string summary_path = tmp + "/sim_summary.json";
  const std::string stats_path = tmp + "/controller_stats.json";
  const std::string mapper_path = tmp + "/mapper_summary.json";

  installStopHandler(onSignal);

  char vel[128];
  std::snprintf(vel, sizeof vel, "%.17g,%.17g,%.17g", command[0], command[1], command[2]);
  const auto wall_start = std::chrono::steady_clock::now();

  // The logger first (inside the namespace, on the trial's URL): it must be subscribed before anything
  // is published. It has no ready signal: wait until it has created its file, plus a margin (the mapper
  // and the controller then take longer than that to come up before the simulator's first state).
  const std::string record_path = tmp + "/record.json";
  pid_t logger_pid = -1;
  bool logger_niced = false;
  if (!lcm_log_path.empty()) {
    const std::string logger_exe = findOnPath("lcm-logger");
    if (logger_exe.empty()) {
      std::cerr << "run_trial: --lcm-log: lcm-logger not found on PATH (Debian package liblcm-bin: ./setup.sh)\n";
      rmdir(tmp.c_str());
      return 4;
    }
    unlink(lcm_log_path.c_str());
    logger_pid = spawn({logger_exe, "--lcm-url=" + trial_url, "--quiet", "--force", lcm_log_path});
    // A higher CPU share for the logger where permitted (root): it drops messages when it does not get
    // the CPU in time.
    logger_niced = setpriority(PRIO_PROCESS, static_cast<id_t>(logger_pid), -10) == 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (!pathExists(lcm_log_path) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
      int status = 0;
      if (waitpid(logger_pid, &status, WNOHANG) == logger_pid) {
        std::cerr << "run_trial: lcm-logger stopped at start (" << describeStatus(status) << ")\n";
        rmdir(tmp.c_str());
        return 4;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const auto stopLogger = [&]() -> int { return logger_pid > 0 ? stopChild(logger_pid, 5.0) : 0; };

  // Mapper and controller first: both must be subscribed before the simulator publishes its first state.
  pid_t mapper_pid = -1;
  if (with_mapper) {
    std::vector<std::string> margs = {mapper_exe, "--lcm-url", trial_url, "--summary", mapper_path, "--repo", repo,
                                      "--recv-buf-check", std::to_string(apps.lcm_recv_buf_bytes)};
    margs.insert(margs.end(), mapper_extra.begin(), mapper_extra.end());
    std::string why;
    mapper_pid = spawnAndWaitReady(margs, why);
    if (mapper_pid < 0) {
      std::cerr << "run_trial: the elevation mapper did not come up (" << why << ")\n";
      stopLogger();
      rmdir(tmp.c_str());
      return 4;
    }
  }
  std::vector<std::string> cargs = {controller_exe, realtime ? "--realtime" : "--lockstep", "--controller", pipeline,
                                    "--controller-kind", kind, "--impedance", impedance, "--velocity", vel,
                                    "--stats", stats_path, "--lcm-url", trial_url, "--repo", repo};
  // The footholds (debug channel) for the video's markers and for logs.
  if ((!video_path.empty() && video_footholds == "on") || !lcm_log_path.empty()) {
    cargs.insert(cargs.end(), {"--publish-footholds", "on"});
  }
  cargs.insert(cargs.end(), controller_extra.begin(), controller_extra.end());
  std::string why;
  const pid_t controller_pid = spawnAndWaitReady(cargs, why);
  if (controller_pid < 0) {
    std::cerr << "run_trial: the controller did not come up (" << why << ")\n";
    if (mapper_pid > 0) stopChild(mapper_pid, 5.0);
    stopLogger();
    unlink(mapper_path.c_str());
    rmdir(tmp.c_str());
    return 4;
  }

  std::vector<std::string> sargs = {sim_exe, realtime ? "--realtime" : "--lockstep", "--seed", std::to_string(seed),
                                    "--summary", summary_path, "--lcm-url", trial_url, "--repo", repo,
                                    "--scenarios-file", scenarios_file, "--map-sync",
                                    with_mapper && !realtime ? "on" : "off"};
  if (!scenario.empty()) {
    sargs.insert(sargs.end(), {"--scenario", scenario});
  } else {
    sargs.insert(sargs.end(), {"--scene", scene});
  }
  // The start pose: --scene's, or a scenario's moved by --start-offset (else the simulator's own).
  const std::vector<double>& sim_start = scenario.empty() ? start : offset_start;
  if (!sim_start.empty()) {
    char s[160];
    std::snprintf(s, sizeof s, "%.17g,%.17g,%.17g,%.17g", sim_start[0], sim_start[1], sim_start[2], sim_start[3]);
    sargs.insert(sargs.end(), {"--start", s});
  }
  if (have_goal) {
    char g[96];
    std::snprintf(g, sizeof g, "%.17g,%.17g", goal[0], goal[1]);
    sargs.insert(sargs.end(), {"--goal", g});
  }
  if (have_duration) {
    char d[48];
    std::snprintf(d, sizeof d, "%.17g", duration);
    sargs.insert(sargs.end(), {"--duration", d});
  }
  if (!video_path.empty()) {
    char fps[48];
    std::snprintf(fps, sizeof fps, "%.17g", video_fps);
    sargs.insert(sargs.end(), {"--video", video_path, "--video-width", std::to_string(video_width), "--video-height",
                               std::to_string(video_height), "--video-fps", fps, "--video-footholds", video_footholds,
                               "--video-map", video_map});
  }
  if (!plot_path.empty()) sargs.insert(sargs.end(), {"--record", record_path});
  sargs.insert(sargs.end(), sim_extra.begin(), sim_extra.end());
  const pid_t sim_pid = spawn(sargs);

  // Wall-time guard: generous in lockstep (slower than real time on a loaded machine), tight in real time.
  const double guard_s =
      wall_timeout_opt->count() > 0 ? wall_timeout : (realtime ? sim_duration + 30.0 : 30.0 * sim_duration + 60.0);
  std::optional<int> sim_status = waitFor(sim_pid, guard_s);
  std::string runner_failure;
  if (!sim_status) {
    runner_failure = g_interrupted.load() ? "interrupted" : "sim_wall_timeout";
    sim_status = stopChild(sim_pid, 3.0);
  }
  const int controller_status = stopChild(controller_pid, 5.0);
  const int mapper_status = mapper_pid > 0 ? stopChild(mapper_pid, 5.0) : 0;
  const int logger_status = stopLogger();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  Json sim;               // null unless the simulator wrote its summary
  Json controller_stats;  // null unless the controller wrote its statistics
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
  Json mapper;  // null unless the mapper ran and wrote its summary
  if (with_mapper) {
    try {
      mapper = readJsonFile(mapper_path);
    } catch (const std::exception& e) {
      std::cerr << "run_trial: mapper summary: " << e.what() << "\n";
    }
  }
  if (!mapper.is_object()) mapper = nullptr;
  if (!sim.is_object()) sim = nullptr;
  if (!controller_stats.is_object()) controller_stats = nullptr;
  // A figure of the simulator's summary; null when the summary or the figure is missing.
  const auto simFigure = [&](const char* key) { return sim.is_object() && sim.contains(key) ? sim.at(key) : Json(); };
  const auto simString = [&](const char* key) -> std::optional<std::string> {
    if (sim.is_object() && sim.contains(key) && sim.at(key).is_string()) return sim.at(key).get<std::string>();
    return std::nullopt;
  };

  Json report = Json::object();
  const bool have_sim = sim.is_object() && runner_failure.empty();
  report["success"] = have_sim && sim.contains("success") && sim.at("success").is_boolean() &&
                      sim.at("success").get<bool>();
  std::string failure;
  if (!runner_failure.empty()) {
    failure = runner_failure;
  } else if (!sim.is_object()) {
    failure = "sim_failed: " + describeStatus(*sim_status) + (read_error.empty() ? "" : " (" + read_error + ")");
  } else if (const auto fr = simString("failure_reason")) {
    failure = *fr;
  }
  report["failure_reason"] = failure;
  report["outcome"] = simString("outcome").value_or("none");
  report["distance_m"] = simFigure("distance_m");
  report["duration_s"] = simFigure("duration_s");
  // Over the walking phase (from the first foot lift-off after all four feet were down), null if the
  // robot never walked; the overall figure includes the drop and the stand-up.
  report["mean_velocity_mps"] = simFigure("mean_velocity_mps");
  report["mean_velocity_overall_mps"] = simFigure("mean_velocity_overall_mps");
  report["walk_start_s"] = simFigure("walk_start_s");
  report["time_mode"] = realtime ? "realtime" : "lockstep";
  report["control_tick_us"] = statsFigure(controller_stats, "control_tick_us");
  report["ticks_over_period"] = statsFigure(controller_stats, "ticks_over_period");
  if (realtime) {  // lockstep has no deadline, so no overruns
    report["overruns"] = statsFigure(controller_stats, "overruns");
    report["late_starts"] = statsFigure(controller_stats, "late_starts");
  }
  report["foothold_search_us"] = statsFigure(controller_stats, "foothold_search_us");
  // Touch-downs whose foothold the search moved off the nominal of eq. (12): {touchdowns,
  // displaced_over_2cm, mean_m, max_m} (null without a locomotion controller).
  report["foothold_displacement"] = nestedFigure(controller_stats, "locomotion", "foothold_displacement");
  // Elevation map figures (null without the mapper). map_update_ms: the mapper's ElevationMapping::update
  // + TerrainLayers::compute per cloud (wall clock); map_staleness_s: tick time − map utime at each
  // controller tick that had a map (simulated time).
  report["map_update_ms"] = statsFigure(mapper, "map_update_ms");
  report["map_staleness_s"] = statsFigure(controller_stats, "map_staleness_s");
  report["map_updates"] = statsFigure(mapper, "map_updates");
  {
    Json clouds = Json::object();
    clouds["published"] = simFigure("clouds_published");
    clouds["received"] = statsFigure(mapper, "clouds_received");
    clouds["lost"] = clouds["published"].is_number() && clouds["received"].is_number()
                         ? Json(clouds["published"].get<long long>() - clouds["received"].get<long long>())
                         : Json(nullptr);
    clouds["over_bound"] = statsFigure(mapper, "clouds_over_bound");
    clouds["superseded"] = statsFigure(mapper, "clouds_superseded");
    report["clouds"] = with_mapper ? clouds : Json(nullptr);
    Json maps = Json::object();
    maps["published"] = statsFigure(mapper, "maps_published");
    maps["received_by_sim"] = simFigure("maps_received");
    maps["received_by_controller"] = nestedFigure(controller_stats, "map", "received");
    maps["handed_over"] = nestedFigure(controller_stats, "map", "handed_over");
    maps["missed_by_sim"] = nestedFigure(sim, "map_sync", "missed");
    maps["missing_in_controller"] = nestedFigure(controller_stats, "map", "missing");
    report["maps"] = with_mapper ? maps : Json(nullptr);
  }
  report["netns_rmem_max"] = {{"requested", apps.netns_rmem_max_bytes},
                              {"before", rmem.before},
                              {"after", rmem.after},
                              {"written", rmem.written},
                              {"error", rmem.error}};
  report["controller"] = pipeline;
  report["controller_kind"] = kind;
  report["impedance"] = impedance;
  report["scenario"] = scenario.empty() ? scene : scenario;
  report["seed"] = seed;
  // --start-offset [dx, dy, dyaw] (null without it); the start pose used is sim.start.
  report["start_offset"] = start_offset_opt->count() > 0 ? Json(start_offset) : Json(nullptr);
  report["velocity_command"] = command;
  report["wall_time_s"] = wall_s;
  report["sim_exit"] = describeStatus(*sim_status);
  report["controller_exit"] = describeStatus(controller_status);
  report["mapper_exit"] = with_mapper ? Json(describeStatus(mapper_status)) : Json(nullptr);
  // Diagnosis outputs (null when not asked for). video: the simulator's figures (frames, render ms).
  report["video"] = !video_path.empty() ? simFigure("video") : Json(nullptr);
  report["video_strip"] = nullptr;
  if (!strip_path.empty()) {
    report["video_strip"] = {{"path", strip_path}, {"error", nullptr}};
    try {
      writeVideoStrip(video_path, strip_path, strip);
    } catch (const std::exception& e) {
      std::cerr << "run_trial: --video-strip: " << e.what() << "\n";
      report["video_strip"]["error"] = e.what();
    }
  }
  Json plot = nullptr;
  if (!plot_path.empty()) {
    plot = {{"path", plot_path}, {"error", nullptr}};
    try {
      TrialPlotInfo info;
      char title[256];
      std::snprintf(title, sizeof title, "%s   %s %s   %s   distance %.2f m in %.2f s",
                    (scenario.empty() ? scene : scenario).c_str(), pipeline.c_str(), kind.c_str(),
                    failure.empty() ? "goal" : failure.c_str(),
                    simFigure("distance_m").is_number() ? simFigure("distance_m").get<double>() : 0.0,
                    simFigure("duration_s").is_number() ? simFigure("duration_s").get<double>() : 0.0);
      info.title = title;
      info.command_vx_mps = command[0];
      writeTrialPlot(plot_path, readJsonFile(record_path), info);
    } catch (const std::exception& e) {
      std::cerr << "run_trial: --plot: " << e.what() << "\n";
      plot["error"] = e.what();
    }
  }
  report["plot"] = plot;
  // The log's events per channel, and the states the simulator published that are not in it (the logger
  // drops messages when it does not get the CPU in time: a log with missing states does not replay into
  // the controller identically past the first gap).
  report["lcm_log"] = nullptr;
  if (!lcm_log_path.empty()) {
    const Json events = countLogEvents(lcm_log_path);
    const Json ticks = simFigure("ticks");
    const long long logged_states = events.value(perceptive::lcm_channels::ROBOT_STATE, 0LL);
    const Json missing = ticks.is_number() ? Json(ticks.get<long long>() - logged_states) : Json(nullptr);
    report["lcm_log"] = {{"path", lcm_log_path},
                         {"logger_exit", describeStatus(logger_status)},
                         {"logger_nice", logger_niced ? -10 : 0},
                         {"events", events},
                         {"states_missing", missing}};
    if (missing.is_number() && missing.get<long long>() != 0) {
      std::cerr << "run_trial: --lcm-log: " << missing.get<long long>() << " of " << ticks.get<long long>()
                << " published states are not in the log (lcm-logger dropped them)\n";
    }
  }
  report["sim"] = sim;
  report["controller_stats"] = controller_stats;
  report["mapper"] = mapper;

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
    unlink(mapper_path.c_str());
    unlink(record_path.c_str());
    rmdir(tmp.c_str());
  } else {
    std::cerr << "run_trial: raw outputs kept in " << tmp << "\n";
  }
  if (!sim.is_object() || runner_failure == "interrupted") rc = 4;  // the trial did not run to its end
  return rc;
}
