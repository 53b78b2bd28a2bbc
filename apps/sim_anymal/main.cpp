// sim_anymal: MuJoCo 2.2 simulation of ANYmal C speaking LCM (see sim_runner.hpp for the protocol).
//
//   sim_anymal --scenario flat [--scenarios-file config/scenarios.yaml]
//   sim_anymal --scene terrain.xml --start x,y,z,yaw --goal x,y
//   sim_anymal --scenario stair_gap_up --write-scene /tmp/gap.xml   (writes the terrain, prints the
//                                        --start/--goal that run it again through --scene, and exits)
// `sim_anymal --help` lists every option with its default.
// Exit status: 0 on success (goal reached) or after --help, 1 on a trial failure, 2 on a usage /
// configuration error.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "app_config.hpp"
#include "cli.hpp"
#include "json_file.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/scenario_config.hpp"
#include "scene.hpp"
#include "sim_core.hpp"
#include "sim_runner.hpp"
#include "trial_recorder.hpp"
#include "video_recorder.hpp"

namespace fs = std::filesystem;
namespace cli = perceptive::app::cli;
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
  std::string scenario_name, scenarios_file, scene_file, summary_file, repo, write_scene;
  std::string lcm_url = std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : "udpm://239.255.76.67:7667?ttl=0";
  std::vector<double> start_v, goal_v;
  std::vector<std::string> pushes;
  double duration = 0.0;
  std::string camera = "on";
  RunConfig run;
  SimCoreConfig core_config;
  double watchdog_ms = 1e3 * core_config.watchdog_timeout_s;

  CLI::App app("sim_anymal: MuJoCo simulation of ANYmal C speaking LCM (ROBOT_STATE, IMU, POINT_CLOUD out; "
               "JOINT_COMMAND in).\n"
               "  sim_anymal (--scenario NAME [--scenarios-file FILE] | --scene FILE --start x,y,z,yaw --goal x,y) "
               "[options]",
               "sim_anymal");
  app.option_defaults()->always_capture_default();
  auto* scenario_opt = app.add_option("--scenario", scenario_name, "scenario of --scenarios-file")->default_str("none");
  app.add_option("--scenarios-file", scenarios_file, "scenario file")->default_str("<repo>/config/scenarios.yaml");
  auto* scene_opt = app.add_option("--scene", scene_file, "an MJCF terrain file (with --start and --goal)")
                        ->default_str("none");
  auto* start_opt = cli::addNumberList(app, "--start", start_v, 4, 4, "x,y,z,yaw", "start pose")
                        ->default_str("the scenario's");
  auto* goal_opt = cli::addNumberList(app, "--goal", goal_v, 2, 2, "x,y", "goal")->default_str("the scenario's");
  scenario_opt->excludes(scene_opt);
  scene_opt->needs(start_opt)->needs(goal_opt);
  auto* duration_opt = app.add_option("--duration", duration, "simulated time limit [s]")
                           ->check(cli::positive())
                           ->default_str("the scenario's, else 30");
  app.add_option("--seed", run.camera.seed,
                 "random seed: camera noise, and the terrain of a random scene family (scenario_config.hpp "
                 "drawScenario: the same seed always gives the same terrain)")
      ->check(cli::atLeast(0));
  app.add_option("--write-scene", write_scene,
                 "write the scenario's generated terrain MJCF to this file, print the matching "
                 "'--scene FILE --start x,y,z,yaw --goal x,y' on stdout and exit (no simulation)")
      ->default_str("none");
  app.add_option("--timestep", core_config.timestep_s, "physics step [s]; must divide the control period")
      ->check(cli::positive());
  app.add_option("--control-rate", core_config.control_rate_hz, "state / command rate [Hz]")->check(cli::positive());
  app.add_option("--drift-z", core_config.drift_z_mps, "odometry drift of the published base z [m/s]");
  app.add_option("--stuck-window", run.monitor.stuck_window_s,
                 "stuck = < 0.1 m progress toward the goal in this many seconds; 0 = off")
      ->check(cli::atLeast(0.0));
  // Fault injection and the more honest robot (issue #15).
  // The more honest robot is on by default (measured: docs/results.md, issue #15): the drives' torque-speed
  // line and lag, and one control period of command latency in lockstep (where the answer would otherwise
  // act at once; in real time the transport's own latency is there).
  std::string payload_arg, actuator = "on";
  std::int64_t command_latency = -1;
  double depth_noise_scale = 1.0;
  std::string inside_feet = "body";
  app.add_option("--contacts-inside-feet", inside_feet,
                 "a leg geom's terrain contact whose point lies inside its own foot sphere: 'body' (a body "
                 "contact, a fall: the default criterion) or 'foot' (left to the foot)")
      ->check(CLI::IsMember({"body", "foot"}));
  app.add_option("--friction", core_config.friction, "sliding friction of every contact (terrain and feet); 0: the scene's")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--payload", payload_arg, "a rigid payload on the base: mass [kg], position x, y, z in the base frame [m]")
      ->check(cli::numberList(4, 4, "kg,x,y,z"));
  app.add_option("--depth-noise-scale", depth_noise_scale, "multiplies the depth camera's noise model sigma(z) = a + b z^2")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--cloud-drop", run.cloud_drop_probability, "lockstep: probability that a captured cloud is not published")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--actuator-model", actuator, "drive model: torque-speed limit (80 N m to 7.5 rad/s, 0 at "
                 "--no-load-speed) and a first-order torque lag (--actuator-time-constant)")
      ->check(CLI::IsMember({"on", "off"}));
  double actuator_tc = 0.0025;
  app.add_option("--actuator-time-constant", actuator_tc, "with --actuator-model on: torque lag [s]")->check(CLI::Range(0.0, 1.0));
  app.add_option("--no-load-speed", core_config.no_load_speed_radps, "with --actuator-model on: speed of zero torque [rad/s]")
      ->check(CLI::Range(7.6, 1000.0));
  app.add_option("--command-latency", command_latency, "commands take effect this many control periods late "
                 "(default: 1 in lockstep, 0 in real time)")
      ->check(CLI::Range(-1, 8));
  app.add_option("--push", pushes, "force on the base: start [s], duration [s], force [N] (repeatable)")
      ->type_name("T0,DUR,FX,FY,FZ")
      ->check(cli::numberList(5, 5, "T0,DUR,FX,FY,FZ"))
      ->default_str("none");
  app.add_option("--camera", camera, "simulated depth camera")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--camera-width", run.camera.width, "depth image width [px]")->check(CLI::Range(1, 100000));
  app.add_option("--camera-height", run.camera.height, "depth image height [px]")->check(CLI::Range(1, 100000));
  auto* lockstep_flag = app.add_flag("--lockstep", "time mode (the default): wait for the answer to every state");
  auto* realtime_flag = app.add_flag("--realtime", "time mode: step against the wall clock, watchdog on");
  lockstep_flag->excludes(realtime_flag);
  app.add_option("--lockstep-timeout", run.lockstep_timeout_s, "lockstep: wall-clock wait for one answer [s]")
      ->check(cli::positive());
  app.add_option("--watchdog-ms", watchdog_ms, "realtime: maximum command age [ms]")->check(cli::positive());
  std::string map_sync = "off", config_dir;
  app.add_option("--map-sync", map_sync, "lockstep with the camera on: wait for the elevation map of each cloud "
                                         "(capture time + --map-latency) and announce it in robot_state_t.map_utime")
      ->check(CLI::IsMember({"on", "off"}));
  auto* latency_opt = app.add_option("--map-latency", run.map_latency_s, "map sync: simulated mapping latency [s]")
                          ->check(cli::atLeast(0.0))
                          ->default_str("config/apps.yaml lockstep.map_latency_s");
  auto* map_timeout_opt = app.add_option("--map-timeout", run.map_timeout_s, "map sync: wall-clock wait for one map [s]")
                              ->check(cli::positive())
                              ->default_str("config/apps.yaml lockstep.map_wait_timeout_s");
  app.add_option("--config-dir", config_dir, "directory of apps.yaml (map sync)")->default_str("<repo>/config");
  app.add_option("--summary", summary_file, "write the run summary as JSON there")->default_str("none");
  // Diagnosis (issue #13): video and time series, both only reading the simulation.
  VideoConfig video;
  std::string video_footholds = "on", video_map = "off", record_file;
  std::vector<double> video_camera = {video.azimuth_deg, video.elevation_deg, video.distance_m};
  double record_rate_hz = 50.0;
  app.add_option("--video", video.path, "render the trial offscreen (EGL) into this video file (.mp4); real time: on a render thread")
      ->default_str("none");
  app.add_option("--video-width", video.width, "video width [px], even")->check(CLI::Range(16, 4096));
  app.add_option("--video-height", video.height, "video height [px], even")->check(CLI::Range(16, 4096));
  app.add_option("--video-fps", video.fps, "video frames per second of simulated time")->check(CLI::Range(1.0, 400.0));
  app.add_option("--video-footholds", video_footholds, "draw the footholds of PERCEPTIVE_FOOTHOLDS")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--video-map", video_map, "draw the received elevation map (cells coloured by foothold score)")
      ->check(CLI::IsMember({"on", "off"}));
  cli::addNumberList(app, "--video-camera", video_camera, 3, 3, "AZ,EL,DIST",
                     "chase camera: azimuth [deg], elevation [deg], distance [m]")
      ->default_str("-60,-20,2.6");
  app.add_option("--record", record_file, "write the trial's time series (base, feet, terrain profile) as JSON")
      ->default_str("none");
  app.add_option("--record-rate", record_rate_hz, "time series rate [Hz]")->check(cli::positive());
  app.add_option("--lcm-url", lcm_url, "LCM URL ($LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable or the cwd");
  const auto checks = [&] {
    if (scenario_name.empty() && scene_file.empty()) throw CLI::ValidationError("give one of --scenario and --scene");
  };
  if (const auto rc = cli::parse(app, argc, argv, checks)) return *rc;
  const bool have_start = start_opt->count() > 0, have_goal = goal_opt->count() > 0;
  const bool have_duration = duration_opt->count() > 0;
  run.lockstep = realtime_flag->count() == 0;
  core_config.command_latency_ticks = command_latency >= 0 ? command_latency : (run.lockstep ? 1 : 0);
  run.camera_enabled = camera == "on";
  core_config.watchdog_timeout_s = 1e-3 * watchdog_ms;
  run.camera.noise_a_m *= depth_noise_scale;
  run.camera.noise_b_per_m *= depth_noise_scale;
  core_config.contacts_inside_feet_are_foot_contacts = inside_feet == "foot";
  core_config.torque_speed_limit = actuator == "on";
  core_config.actuator_time_constant_s = actuator == "on" ? actuator_tc : 0.0;
  Payload payload;
  if (!payload_arg.empty()) {
    const std::vector<double> v = *cli::toNumberList(payload_arg, 4, 4);
    payload.mass_kg = v[0];
    payload.p_B = Eigen::Vector3d(v[1], v[2], v[3]);
  }
  for (const std::string& p : pushes) {
    const std::vector<double> v = *cli::toNumberList(p, 5, 5);
    core_config.pushes.push_back(ForcePush{v[0], v[1], Eigen::Vector3d(v[2], v[3], v[4])});
  }
  if (repo.empty()) repo = findRepo();
  if (scenarios_file.empty()) scenarios_file = (fs::path(repo) / "config/scenarios.yaml").string();
  if (config_dir.empty()) config_dir = (fs::path(repo) / "config").string();
  run.map_sync = map_sync == "on";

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
      const ScenarioConfig drawn = drawScenario(*found, run.camera.seed);
      scene = drawn.scene;
      run.start.p_WB = drawn.p_W_start;
      run.start.yaw = drawn.yaw_start;
      run.monitor.goal_xy = drawn.p_W_goal_xy;
      run.monitor.duration_s = drawn.duration_s;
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
    if (!write_scene.empty()) {
      if (scene.kind == SceneConfig::Kind::kMjcf) {
        throw ConfigError("--write-scene: expected a generated scene (--scenario with a generator), got an MJCF file");
      }
      writeTerrainFile(scene, write_scene);
      std::printf("--scene %s --start %.17g,%.17g,%.17g,%.17g --goal %.17g,%.17g\n", write_scene.c_str(),
                  run.start.p_WB.x(), run.start.p_WB.y(), run.start.p_WB.z(), run.start.yaw, run.monitor.goal_xy.x(),
                  run.monitor.goal_xy.y());
      return 0;
    }
    run.monitor.start_xy = run.start.p_WB.head<2>();
    core_config.watchdog_enabled = !run.lockstep;

    if (run.map_sync) {
      const app::AppConfig apps = app::loadAppConfig(config_dir + "/apps.yaml");
      if (latency_opt->count() == 0) run.map_latency_s = apps.lockstep_map_latency_s;
      if (map_timeout_opt->count() == 0) run.map_timeout_s = apps.lockstep_map_wait_timeout_s;
      checkMapSync(run);
    }
    SimScene sim_scene = loadScene(scene, repo, payload);
    SimCore core(std::move(sim_scene), run.start, core_config);
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) throw ConfigError("--lcm-url '" + lcm_url + "': LCM failed to initialise");

    std::fprintf(stderr, "sim_anymal: %s, %s, timestep %g s x %d per %g s period, camera %s %dx%d, map sync %s, "
                 "lcm %s\n",
                 scenario_name.empty() ? scene_file.c_str() : scenario_name.c_str(),
                 run.lockstep ? "lockstep" : "real time", core.model().opt.timestep, core.substeps(),
                 core.controlPeriod(), run.camera_enabled ? "on" : "off", run.camera.width, run.camera.height,
                 run.map_sync ? "on" : "off", lcm_url.c_str());
    std::vector<RunObserver*> observers;
    std::unique_ptr<TrialRecorder> recorder;
    if (!record_file.empty()) {
      recorder = std::make_unique<TrialRecorder>(record_rate_hz, run.monitor.duration_s);
      observers.push_back(recorder.get());
    }
    std::unique_ptr<VideoRecorder> video_recorder;
    if (!video.path.empty()) {
      video.footholds = video_footholds == "on";
      video.map = video_map == "on";
      video.azimuth_deg = video_camera[0];
      video.elevation_deg = video_camera[1];
      video.distance_m = video_camera[2];
      // Real time: a render thread from snapshots (the physics loop only copies the state).
      video_recorder = std::make_unique<VideoRecorder>(core.model(), core.index(), video, !run.lockstep);
      observers.push_back(video_recorder.get());
      std::fprintf(stderr, "sim_anymal: video %s %dx%d at %g fps (%s)%s%s\n", video.path.c_str(), video.width,
                   video.height, video.fps, video_recorder->stats().fourcc.c_str(),
                   video.footholds ? ", footholds" : "", video.map ? ", map" : "");
    }
    const RunSummary summary = runSimulation(core, lcm, run, &g_stop, observers);
    if (recorder) {
      try {
        app::writeJsonFile(record_file, recorder->toJson(core));
      } catch (const std::exception& e) {
        throw ConfigError(std::string("--record: ") + e.what());
      }
    }
    if (video_recorder) {
      video_recorder->close();
      const VideoStats& vs = video_recorder->stats();
      std::fprintf(stderr, "sim_anymal: video: %d frames (%d rendered, %d skipped), render %.1f ms/frame (max %.1f), "
                   "encode %.1f ms/frame\n", vs.frames, vs.frames_rendered, vs.frames_skipped, vs.render_ms_mean,
                   vs.render_ms_max, vs.encode_ms_mean);
    }
    if (!summary_file.empty()) {
      try {
        app::Json json = summaryJson(summary);
        json["scene"] = describeScene(scene);  // the drawn terrain of a random family, for the report
        json["video"] = video_recorder ? videoJson(video, video_recorder->stats()) : app::Json(nullptr);
        // What was injected (issue #15), so that a report says which robot and faults it measured.
        const SimCoreConfig& cc = core_config;
        json["robot_model"] = {
            {"actuator_model", actuator},
            {"torque_speed_limit", cc.torque_speed_limit},
            {"no_load_speed_radps", cc.torque_speed_limit ? app::Json(cc.no_load_speed_radps) : app::Json(nullptr)},
            {"actuator_time_constant_s", cc.actuator_time_constant_s},
            {"command_latency_ticks", cc.command_latency_ticks},
            {"contacts_inside_feet", inside_feet}};
        json["faults"] = {
            {"drift_z_mps", cc.drift_z_mps},
            {"pushes", static_cast<int>(cc.pushes.size())},
            {"friction", cc.friction > 0.0 ? app::Json(cc.friction) : app::Json(nullptr)},
            {"payload_kg", payload.mass_kg},
            {"payload_p_B", app::Json::array({payload.p_B.x(), payload.p_B.y(), payload.p_B.z()})},
            {"depth_noise_scale", depth_noise_scale},
            {"cloud_drop_probability", run.cloud_drop_probability}};
        app::writeJsonFile(summary_file, json);
      } catch (const std::exception& e) {
        throw ConfigError(std::string("--summary: ") + e.what());
      }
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
