// sim_anymal: MuJoCo 2.2 simulation of ANYmal C speaking LCM (see sim_runner.hpp for the protocol).
//
//   sim_anymal --scenario flat [--scenarios-file config/scenarios.yaml]
//   sim_anymal --scene terrain.xml --start x,y,z,yaw --goal x,y
// Options: --goal x,y --duration S --seed N --timestep S --control-rate HZ --drift-z MPS
//   --push T0,DUR,FX,FY,FZ (repeatable) --camera on|off --camera-width W --camera-height H
//   --lockstep | --realtime --lockstep-timeout S --watchdog-ms MS --summary FILE --lcm-url URL --repo DIR
// Exit status: 0 on success (goal reached), 1 on a trial failure, 2 on a usage / configuration error.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "perceptive/common/errors.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "scene.hpp"
#include "sim_core.hpp"
#include "sim_runner.hpp"

namespace fs = std::filesystem;
using namespace perceptive;
using namespace perceptive::sim;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

// MuJoCo warnings go to stderr (the summary counts them from mjData.warning) instead of MUJOCO_LOG.TXT.
void onMujocoWarning(const char* msg) { std::fprintf(stderr, "sim_anymal: MuJoCo warning: %s\n", msg); }
void onMujocoError(const char* msg) {
  std::fprintf(stderr, "sim_anymal: MuJoCo error: %s\n", msg);
  std::exit(2);
}

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "sim_anymal: " << why << "\n"
            << "usage: sim_anymal (--scenario NAME [--scenarios-file FILE] | --scene FILE --start x,y,z,yaw)\n"
            << "  [--goal x,y] [--duration S] [--seed N] [--timestep S] [--control-rate HZ] [--drift-z MPS]\n"
            << "  [--stuck-window S]  (stuck = < 0.1 m progress toward the goal in S seconds; 0 = off)\n"
            << "  [--push T0,DUR,FX,FY,FZ]... [--camera on|off] [--camera-width W] [--camera-height H]\n"
            << "  [--lockstep | --realtime] [--lockstep-timeout S] [--watchdog-ms MS] [--summary FILE]\n"
            << "  [--lcm-url URL] [--repo DIR]\n";
  std::exit(2);
}

std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      usage(option + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
    }
  }
  if (out.size() != n) usage(option + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
  return out;
}

double number(const std::string& option, const std::string& text) { return numbers(option, text, 1)[0]; }

bool isRepo(const fs::path& dir) {
  return fs::exists(dir / "models/anymal_c/anymal_c.xml") && fs::exists(dir / "config/scenarios.yaml");
}

std::string findRepo() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path p = exe.parent_path(); !ec && !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (isRepo(p)) return p.string();
  }
  for (fs::path p = fs::current_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (isRepo(p)) return p.string();
  }
  return fs::current_path().string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_name, scenarios_file, scene_file, summary_file, repo;
  std::string lcm_url = std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : "udpm://239.255.76.67:7667?ttl=0";
  bool have_start = false, have_goal = false, have_duration = false;
  std::vector<double> start_v, goal_v;
  double duration = 0.0;
  RunConfig run;
  SimCoreConfig core_config;

  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + ": missing value");
      return argv[++i];
    };
    if (a == "--scenario") scenario_name = value();
    else if (a == "--scenarios-file") scenarios_file = value();
    else if (a == "--scene") scene_file = value();
    else if (a == "--start") { start_v = numbers(a, value(), 4); have_start = true; }
    else if (a == "--goal") { goal_v = numbers(a, value(), 2); have_goal = true; }
    else if (a == "--duration") { duration = number(a, value()); have_duration = true; }
    else if (a == "--seed") run.camera.seed = static_cast<std::uint64_t>(number(a, value()));
    else if (a == "--timestep") core_config.timestep_s = number(a, value());
    else if (a == "--control-rate") core_config.control_rate_hz = number(a, value());
    else if (a == "--drift-z") core_config.drift_z_mps = number(a, value());
    else if (a == "--push") {
      const std::vector<double> p = numbers(a, value(), 5);
      core_config.pushes.push_back(ForcePush{p[0], p[1], Eigen::Vector3d(p[2], p[3], p[4])});
    } else if (a == "--camera") {
      const std::string v = value();
      if (v != "on" && v != "off") usage("--camera: expected on or off, got '" + v + "'");
      run.camera_enabled = v == "on";
    } else if (a == "--camera-width") run.camera.width = static_cast<int>(number(a, value()));
    else if (a == "--camera-height") run.camera.height = static_cast<int>(number(a, value()));
    else if (a == "--lockstep") run.lockstep = true;
    else if (a == "--realtime") run.lockstep = false;
    else if (a == "--lockstep-timeout") run.lockstep_timeout_s = number(a, value());
    else if (a == "--watchdog-ms") core_config.watchdog_timeout_s = 1e-3 * number(a, value());
    else if (a == "--stuck-window") run.monitor.stuck_window_s = number(a, value());
    else if (a == "--summary") summary_file = value();
    else if (a == "--lcm-url") lcm_url = value();
    else if (a == "--repo") repo = value();
    else if (a == "--help" || a == "-h") usage("help");
    else usage("unknown option '" + a + "'");
  }
  if (scenario_name.empty() == scene_file.empty()) usage("expected exactly one of --scenario and --scene");
  if (!scene_file.empty() && !have_start) usage("--scene needs --start x,y,z,yaw");
  if (!scene_file.empty() && !have_goal) usage("--scene needs --goal x,y");
  if (repo.empty()) repo = findRepo();
  if (scenarios_file.empty()) scenarios_file = (fs::path(repo) / "config/scenarios.yaml").string();

  mju_user_warning = onMujocoWarning;
  mju_user_error = onMujocoError;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    SceneConfig scene;
    if (!scenario_name.empty()) {
      const std::vector<ScenarioConfig> scenarios = loadScenarios(scenarios_file);
      const ScenarioConfig* found = nullptr;
      std::string names;
      for (const ScenarioConfig& s : scenarios) {
        if (s.name == scenario_name) found = &s;
        names += (names.empty() ? "" : ", ") + s.name;
      }
      if (found == nullptr) {
        throw ConfigError(scenarios_file + ": expected a scenario named '" + scenario_name + "', found: " + names);
      }
      scene = found->scene;
      run.start.p_WB = found->p_W_start;
      run.start.yaw = found->yaw_start;
      run.monitor.goal_xy = found->p_W_goal_xy;
      run.monitor.duration_s = found->duration_s;
    } else {
      scene.kind = SceneConfig::Kind::kMjcf;
      scene.mjcf = fs::absolute(scene_file).string();
      run.monitor.duration_s = 30.0;
    }
    if (have_start) {
      run.start.p_WB = Eigen::Vector3d(start_v[0], start_v[1], start_v[2]);
      run.start.yaw = start_v[3];
    }
    if (have_goal) run.monitor.goal_xy = Eigen::Vector2d(goal_v[0], goal_v[1]);
    if (have_duration) run.monitor.duration_s = duration;
    run.monitor.start_xy = run.start.p_WB.head<2>();
    core_config.watchdog_enabled = !run.lockstep;

    SimScene sim_scene = loadScene(scene, repo);
    SimCore core(std::move(sim_scene), run.start, core_config);
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) throw ConfigError("--lcm-url '" + lcm_url + "': LCM failed to initialise");

    std::fprintf(stderr, "sim_anymal: %s, %s, timestep %g s x %d per %g s period, camera %s %dx%d, lcm %s\n",
                 scenario_name.empty() ? scene_file.c_str() : scenario_name.c_str(),
                 run.lockstep ? "lockstep" : "real time", core.model().opt.timestep, core.substeps(),
                 core.controlPeriod(), run.camera_enabled ? "on" : "off", run.camera.width, run.camera.height,
                 lcm_url.c_str());
    const RunSummary summary = runSimulation(core, lcm, run, &g_stop);
    const std::string json = summaryJson(summary);
    if (!summary_file.empty()) {
      std::ofstream out(summary_file);
      out << json;
      if (!out) throw ConfigError("--summary '" + summary_file + "': cannot write the file");
    }
    std::fprintf(stderr, "sim_anymal: %s%s%s after %.3f s simulated (%.3f s wall)%s%s\n", outcomeName(summary.outcome),
                 summary.failure_reason.empty() ? "" : ": ", summary.failure_reason.c_str(), summary.sim_time_s,
                 summary.wall_time_s, summary.mujoco_warnings > 0 ? "; MuJoCo warnings: " : "",
                 summary.mujoco_warning_text.c_str());
    return summary.outcome == Outcome::kGoal ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_anymal: %s\n", e.what());
    return 2;
  }
}
