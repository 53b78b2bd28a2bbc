// perceptive_controller: the 400 Hz control loop between the simulator (or robot) and a
// perceptive::Controller, over LCM. See apps/common/controller_node.hpp for the two time modes and
// `perceptive_controller --help` for the options.
//
// Exit status: 0 after a clean stop (SIGINT/SIGTERM), 2 on a usage error, 3 if the configuration, the
// model or LCM cannot be loaded/started.
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "app_util.hpp"
#include "controller_node.hpp"
#include "json.hpp"
#include "planner_thread.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::app;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

constexpr const char* kUsage = R"(usage: perceptive_controller [options]
  --lockstep | --realtime     time mode (default --lockstep): lockstep answers each state as it
                              arrives; realtime ticks a dedicated thread at the control rate
  --mode blind|perceptive     pipeline mode (default perceptive). trot: blind uses flat-ground friction
                              cones and foothold heights from the stance-foot plane; perceptive equals
                              blind until the elevation map exists (issue #10)
  --controller stand|trot     controller (default trot): trot = LocomotionController (schedule,
                              footholds eq. 12, ZMP plan, swing, WBC, impedance eq. 15)
  --impedance on|off          joint impedance on top of the WBC (default: config; no effect on 'stand')
  --velocity VX[,VY,WZ]       operator command [m/s, m/s, rad/s] (default 0)
  --stand-ramp S              stand controller: duration of the ramp to the standing pose (default 1.5)
  --config-dir DIR            configuration directory (default <repo>/config)
  --repo DIR                  repository root (default: found from the executable or the cwd)
  --stats FILE                write the loop statistics as JSON at exit
  --lcm-url URL               LCM URL (default $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)
  --cpu N                     realtime: pin the loop thread to CPU N
  --no-fifo                   realtime: do not request SCHED_FIFO
  --ready-fd N                write one byte to file descriptor N once subscribed, then close it
  --help
)";

int usageError(const std::string& msg) {
  std::cerr << "perceptive_controller: " << msg << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool lockstep = true;
  std::string mode = "perceptive";
  std::string controller_kind = "trot";
  bool impedance = true;
  bool impedance_given = false;
  OperatorCommand command;
  double stand_ramp_s = 1.5;
  std::string config_dir, repo, stats_path;
  std::string lcm_url = defaultLcmUrl();
  int cpu = -1;
  bool fifo = true;
  int ready_fd = -1;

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
    } else if (a == "--lockstep") {
      lockstep = true;
    } else if (a == "--realtime") {
      lockstep = false;
    } else if (a == "--mode") {
      if (!value(v) || (v != "blind" && v != "perceptive")) return usageError("--mode expects blind or perceptive");
      mode = v;
    } else if (a == "--controller") {
      if (!value(v) || (v != "stand" && v != "trot")) return usageError("--controller expects stand or trot");
      controller_kind = v;
    } else if (a == "--impedance") {
      if (!value(v) || (v != "on" && v != "off")) return usageError("--impedance expects on or off");
      impedance = v == "on";
      impedance_given = true;
    } else if (a == "--velocity") {
      if (!value(v)) return usageError("--velocity expects VX[,VY,WZ]");
      const auto xs = parseNumberList(v, 1, 3);
      if (!xs) return usageError("--velocity expects VX[,VY,WZ] (1 to 3 numbers), got '" + v + "'");
      command.vx_mps = (*xs)[0];
      command.vy_mps = xs->size() > 1 ? (*xs)[1] : 0.0;
      command.wz_radps = xs->size() > 2 ? (*xs)[2] : 0.0;
    } else if (a == "--stand-ramp") {
      const auto x = value(v) ? parseNumber(v) : std::nullopt;
      if (!x || *x <= 0.0) return usageError("--stand-ramp expects a duration > 0 [s]");
      stand_ramp_s = *x;
    } else if (a == "--config-dir") {
      if (!value(config_dir)) return usageError("--config-dir expects a directory");
    } else if (a == "--repo") {
      if (!value(repo)) return usageError("--repo expects a directory");
    } else if (a == "--stats") {
      if (!value(stats_path)) return usageError("--stats expects a file");
    } else if (a == "--lcm-url") {
      if (!value(lcm_url)) return usageError("--lcm-url expects a URL");
    } else if (a == "--cpu") {
      const auto n = value(v) ? parseInteger(v) : std::nullopt;
      if (!n || *n < 0 || *n >= CPU_SETSIZE) return usageError("--cpu expects a CPU index");
      cpu = static_cast<int>(*n);
    } else if (a == "--no-fifo") {
      fifo = false;
    } else if (a == "--ready-fd") {
      const auto n = value(v) ? parseInteger(v) : std::nullopt;
      if (!n || *n < 0) return usageError("--ready-fd expects a file descriptor");
      ready_fd = static_cast<int>(*n);
    } else {
      return usageError("unknown option '" + a + "'");
    }
  }

  if (repo.empty()) repo = defaultRepoRoot();
  if (config_dir.empty()) {
    if (repo.empty()) {
      std::cerr << "perceptive_controller: cannot find the repository root (no config/robot.yaml above the "
                   "executable or the current directory); pass --repo DIR or --config-dir DIR\n";
      return 3;
    }
    config_dir = repo + "/config";
  }

  std::unique_ptr<Controller> controller;
  LocomotionController* locomotion = nullptr;
  double period_s = 0.0025;
  std::int64_t lockstep_latency_ticks = 1;
  double plan_deadline_s = 0.02;
  try {
    const RobotConfig robot = loadRobotConfig(config_dir + "/robot.yaml");
    ControllerConfig ccfg = loadControllerConfig(config_dir + "/controller.yaml");
    period_s = 1.0 / ccfg.control_rate_hz;
    const std::string urdf = (!robot.urdf.empty() && robot.urdf[0] == '/') ? robot.urdf : repo + "/" + robot.urdf;
    RobotModelOptions mopt;
    mopt.armature = robot.armature_kgm2[0];
    const RobotModel model = RobotModel::fromUrdfFile(urdf, mopt);
    if (controller_kind == "stand") {
      StandControllerParams sp;
      sp.ramp_duration_s = stand_ramp_s;
      controller = std::make_unique<StandController>(model, robot, sp);
    } else {
      if (impedance_given) ccfg.impedance.enabled = impedance;
      impedance = ccfg.impedance.enabled;
      const std::vector<GaitPattern> gaits = loadGaits(config_dir + "/gaits.yaml");
      const FootholdConfig fcfg = loadFootholdConfig(config_dir + "/foothold.yaml");
      LocomotionControllerParams lp = ccfg.locomotion;
      if (mode == "blind") {
        // The paper's blind trot (footnote 4): no map-dependent tasks and no gait adaptation.
        lp.terrain_normals = false;
        lp.gait_adaptation = false;
      }
      auto loco = std::make_unique<LocomotionController>(model, robot, ccfg, gaits, fcfg, lp);
      lockstep_latency_ticks = ccfg.zmp.lockstep_latency_ticks;
      plan_deadline_s = ccfg.zmp.max_wall_time_s;
      locomotion = loco.get();
      controller = std::move(loco);
    }
  } catch (const std::exception& e) {
    std::cerr << "perceptive_controller: " << e.what() << "\n";
    return 3;
  }

  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "perceptive_controller: cannot start LCM on '" << lcm_url << "'\n";
    return 3;
  }

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  ControllerNode node(lcm, *controller, command, period_s);
  std::string scheduling = "lockstep (event driven in the LCM thread)";
  std::unique_ptr<LockstepPlanner> lockstep_planner;
  if (lockstep) {
    if (locomotion != nullptr) {
      lockstep_planner = std::make_unique<LockstepPlanner>(*locomotion, lockstep_latency_ticks);
    }
    node.startLockstep(lockstep_planner.get());
  } else {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::cerr << "perceptive_controller: mlockall not permitted (" << std::strerror(errno)
                << "), memory stays pageable\n";
    }
    RealtimeOptions ro;
    ro.cpu = cpu;
    ro.fifo_priority = fifo ? 80 : 0;
    scheduling = node.startRealtime(ro);
    std::cerr << "perceptive_controller: real-time loop at " << 1.0 / period_s << " Hz: " << scheduling << "\n";
  }
  // The one planning path: the tick only publishes plan requests and samples the latest accepted plan
  // (lock-free). Real time: the planner thread solves them beside the loop under a wall-clock deadline.
  // Lockstep: LockstepPlanner solves them between ticks, usable zmp.lockstep_latency_ticks after the
  // request (the measured real-time latency), so a trial is deterministic for a seed.
  std::unique_ptr<PlannerThread> planner;
  if (locomotion != nullptr && !lockstep) planner = std::make_unique<PlannerThread>(*locomotion, plan_deadline_s);
  if (ready_fd >= 0) {
    const char byte = 'R';
    if (write(ready_fd, &byte, 1) != 1) {
      std::cerr << "perceptive_controller: --ready-fd " << ready_fd << ": " << std::strerror(errno) << "\n";
    }
    close(ready_fd);
  }

  while (!g_stop.load()) {
    if (lcm.handleTimeout(50) < 0) {
      if (g_stop.load() || errno == EINTR) continue;  // a signal interrupted the wait
      std::cerr << "perceptive_controller: LCM handle failed, stopping\n";
      break;
    }
  }
  node.stop();
  if (planner) planner->stop();

  const LoopStats& stats = node.stats();
  std::cerr << "perceptive_controller: stopped after " << stats.ticks() << " ticks ("
            << node.statesReceived() << " states received)\n"
            << stats.summaryText();
  if (!stats_path.empty()) {
    Json j = stats.toJson();
    j["time_mode"] = lockstep ? "lockstep" : "realtime";
    j["mode"] = mode;
    j["controller"] = controller_kind;
    j["impedance"] = impedance ? "on" : "off";
    j["velocity_command"] = Json::numbers({command.vx_mps, command.vy_mps, command.wz_radps});
    j["control_rate_hz"] = 1.0 / period_s;
    j["states_received"] = node.statesReceived();
    j["decode_errors"] = node.decodeErrors();
    j["publish_errors"] = node.publishErrors();
    j["controller_resets"] = node.tick().resets();
    j["scheduling"] = scheduling;
    if (locomotion != nullptr) {
      const LocomotionCounters& c = locomotion->counters();
      Json l = Json::object();
      l["ticks"] = c.ticks;
      l["stand_up_ticks"] = c.stand_up_ticks;
      l["walking_ticks"] = c.walking_ticks;
      l["plan_requests"] = c.plan_requests;
      l["plans_solved"] = c.plans_solved;
      l["plans_failed"] = c.plans_failed;
      l["plans_infeasible"] = c.plans_infeasible;
      l["plan_ticks"] = c.plan_ticks;
      l["plan_zmp_projections"] = c.plan_zmp_projections;
      l["fallback_ticks"] = c.fallback_ticks;
      l["plan_stale"] = c.plan_stale;
      l["plan_deviating"] = c.plan_deviating;
      l["wbc_lower_level_failures"] = c.wbc_lower_level_failures;
      l["wbc_failures"] = c.wbc_failures;
      l["early_touchdowns"] = c.early_touchdowns;
      l["touchdowns"] = c.touchdowns;
      l["late_touchdowns"] = c.late_touchdowns;
      l["late_touchdown_timeouts"] = c.late_touchdown_timeouts;
      const Eigen::Vector3d td = c.sum_touchdown_error / (c.touchdowns > 0 ? static_cast<double>(c.touchdowns) : 1.0);
      l["mean_touchdown_error_m"] = Json::numbers({td.x(), td.y(), td.z()});
      l["invalid_states"] = c.invalid_states;
      l["ik_unreachable"] = c.ik_unreachable;
      const double n = c.walking_ticks > 0 ? static_cast<double>(c.walking_ticks) : 1.0;
      const Eigen::Vector3d meas = c.sum_measured_twist / n, cmd = c.sum_commanded_twist / n,
                            err = c.sum_abs_twist_error / n;
      l["mean_measured_twist"] = Json::numbers({meas.x(), meas.y(), meas.z()});
      l["mean_commanded_twist"] = Json::numbers({cmd.x(), cmd.y(), cmd.z()});
      const Eigen::Vector3d ref = c.sum_reference_velocity / n;
      l["mean_reference_velocity"] = Json::numbers({ref.x(), ref.y()});
      l["mean_reference_lead_m"] = c.sum_reference_lead_m / n;
      l["mean_abs_twist_error"] = Json::numbers({err.x(), err.y(), err.z()});
      l["mean_twist_error"] = Json::numbers({meas.x() - cmd.x(), meas.y() - cmd.y(), meas.z() - cmd.z()});
      j["locomotion"] = l;
    }
    j["sched_fifo"] = node.realtimeFifo();
    j["cpu_pinned"] = node.realtimePinned();
    try {
      writeJsonFile(stats_path, j);
    } catch (const std::exception& e) {
      std::cerr << "perceptive_controller: " << e.what() << "\n";
      return 3;
    }
  }
  return 0;
}
