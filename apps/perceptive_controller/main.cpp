// perceptive_controller: the 400 Hz control loop between the simulator (or robot) and a
// perceptive::Controller, over LCM. See apps/common/controller_node.hpp for the two time modes and
// `perceptive_controller --help` for the options.
//
// Exit status: 0 after a clean stop (SIGINT/SIGTERM) or --help, 2 on a usage error, 3 if the
// configuration, the model or LCM cannot be loaded/started.
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "app_config.hpp"
#include "app_util.hpp"
#include "cli.hpp"
#include "controller_node.hpp"
#include "footholds_publisher.hpp"
#include "json_file.hpp"
#include "map_handoff.hpp"
#include "planner_thread.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/foothold/foothold_optimizer.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::app;

/// Diagnostic trace (--trace FILE): after every tick of a LocomotionController, the measured foot points
/// (forward kinematics of the state), the swing references, the footholds, the joint torques, the base
/// position, the hips (HFE) and the knees (KFE), into rows preallocated for
/// max_rows ticks (later ticks are dropped, nothing allocates in the tick); written as CSV at exit.
class TracingController final : public Controller {
 public:
  static constexpr std::size_t kCols = 1 + 4 * (1 + 3 + 3 + 3) + 12 + 3 + 4 * 6;
  TracingController(Controller& inner, const LocomotionController& loco, const RobotModel& model,
                    std::size_t max_rows)
      : inner_(inner), loco_(loco), model_(model), data_(model) {
    rows_.reserve(max_rows * kCols);
    max_rows_ = max_rows;
  }
  void reset(const RobotState& state) noexcept override { inner_.reset(state); }
  ControlStatus update(const RobotState& state, const OperatorCommand& command, JointCommand& out) noexcept override {
    const ControlStatus st = inner_.update(state, command, out);
    if (rows_.size() / kCols < max_rows_) {
      Vector19d q;
      q.head<3>() = state.p_WB;
      q(3) = state.q_WB.w();
      q(4) = state.q_WB.x();
      q(5) = state.q_WB.y();
      q(6) = state.q_WB.z();
      q.tail<12>() = state.q_j;
      forwardKinematics(model_, data_, q);
      rows_.push_back(state.t_s);
      for (std::size_t i = 0; i < kNumLegs; ++i) {
        rows_.push_back(loco_.contactState()[i] ? 1.0 : 0.0);
        for (int k = 0; k < 3; ++k) rows_.push_back(data_.p_WF[i](k));
        for (int k = 0; k < 3; ++k) rows_.push_back(loco_.wbcInput().p_WF_des[i](k));
        for (int k = 0; k < 3; ++k) rows_.push_back(loco_.footholds()[i](k));
      }
      // The total joint torque the actuators apply for this command at this state (eq. (15)).
      for (int j = 0; j < 12; ++j) {
        rows_.push_back(out.tau_ff(j) + out.kp(j) * (out.q_des(j) - state.q_j(j)) + out.kd(j) * (out.qd_des(j) - state.qd_j(j)));
      }
      for (int k = 0; k < 3; ++k) rows_.push_back(state.p_WB(k));
      for (std::size_t i = 0; i < kNumLegs; ++i) {  // hip (HFE) and knee (KFE): origins of thigh and shank
        for (int k = 0; k < 3; ++k) rows_.push_back(data_.p_WL[bodyIndex(static_cast<Leg>(i), 1)](k));
        for (int k = 0; k < 3; ++k) rows_.push_back(data_.p_WL[bodyIndex(static_cast<Leg>(i), 2)](k));
      }
    }
    return st;
  }
  void write(const std::string& path) const {
    FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      std::cerr << "perceptive_controller: --trace " << path << ": " << std::strerror(errno) << "\n";
      return;
    }
    std::fprintf(f, "t");
    for (const char* leg : {"LF", "RF", "LH", "RH"}) {
      std::fprintf(f, ",%s_contact,%s_x,%s_y,%s_z,%s_xdes,%s_ydes,%s_zdes,%s_xfh,%s_yfh,%s_zfh", leg, leg, leg, leg,
                   leg, leg, leg, leg, leg, leg);
    }
    for (const char* leg : {"LF", "RF", "LH", "RH"}) {
      for (const char* jn : {"HAA", "HFE", "KFE"}) std::fprintf(f, ",%s_%s_tau", leg, jn);
    }
    std::fprintf(f, ",base_x,base_y,base_z");
    for (const char* leg : {"LF", "RF", "LH", "RH"}) {
      std::fprintf(f, ",%s_hip_x,%s_hip_y,%s_hip_z,%s_knee_x,%s_knee_y,%s_knee_z", leg, leg, leg, leg, leg, leg);
    }
    std::fprintf(f, "\n");
    for (std::size_t r = 0; r + kCols <= rows_.size(); r += kCols) {
      for (std::size_t c = 0; c < kCols; ++c) std::fprintf(f, c == 0 ? "%.4f" : ",%.4f", rows_[r + c]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
    // The terrain of the last tick, sampled every 1 cm over 1.6 m x 1.6 m around the last LF foot position.
    const Terrain* terrain = loco_.terrain();
    if (terrain == nullptr || rows_.size() < kCols) return;
    FILE* g = std::fopen((path + ".terrain.csv").c_str(), "w");
    if (g == nullptr) return;
    const double cx = rows_[rows_.size() - kCols + 2], cy = rows_[rows_.size() - kCols + 3];  // LF foot
    std::fprintf(g, "x,y,h\n");
    for (int i = -80; i <= 80; ++i) {
      for (int j = -80; j <= 80; ++j) {
        const Eigen::Vector2d p(cx + 0.01 * i, cy + 0.01 * j);
        if (terrain->isValid(p)) std::fprintf(g, "%.3f,%.3f,%.4f\n", p.x(), p.y(), terrain->height(p));
      }
    }
    std::fclose(g);
  }

 private:
  Controller& inner_;
  const LocomotionController& loco_;
  const RobotModel& model_;
  RobotData data_;
  std::vector<double> rows_;
  std::size_t max_rows_ = 0;
};

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  std::string pipeline = "perceptive";
  std::string controller_kind = "trot";
  std::string impedance_arg;  // "" = the configuration's
  std::vector<double> velocity = {0.0};
  double stand_ramp_s = 1.5;
  std::string config_dir, repo, stats_path;
  std::string lcm_url = defaultLcmUrl();
  int cpu = -1;
  double planner_poll_us = 1000.0;
  bool no_fifo = false;
  int ready_fd = -1;

  CLI::App app("perceptive_controller: the 400 Hz control loop between the simulator (or robot) and a "
               "perceptive::Controller, over LCM (ROBOT_STATE in, JOINT_COMMAND out).",
               "perceptive_controller");
  app.option_defaults()->always_capture_default();
  auto* lockstep_flag = app.add_flag("--lockstep", "time mode (the default): answer each state as it arrives");
  auto* realtime_flag = app.add_flag("--realtime", "time mode: tick a dedicated thread at the control rate");
  lockstep_flag->excludes(realtime_flag);
  app.add_option("--controller", pipeline,
                 "pipeline. trot: blind is the paper's blind trot (footnote 4: friction cones along world z, no "
                 "gait adaptation); perceptive adds eqs. (13)-(14) adaptation and terrain normals, on the "
                 "elevation map received on ELEVATION_MAP (--map)")
      ->check(CLI::IsMember({"perceptive", "blind"}));
  app.add_option("--controller-kind", controller_kind,
                 "controller: trot = LocomotionController (schedule, footholds eq. 12, ZMP plan, swing, WBC, "
                 "impedance eq. 15); stand = StandController")
      ->check(CLI::IsMember({"trot", "stand"}));
  app.add_option("--impedance", impedance_arg, "joint impedance on top of the WBC (no effect on 'stand')")
      ->check(CLI::IsMember({"on", "off"}))
      ->default_str("config");
  cli::addNumberList(app, "--velocity", velocity, 1, 3, "VX[,VY,WZ]", "operator command [m/s, m/s, rad/s]")
      ->default_str("0");
  app.add_option("--stand-ramp", stand_ramp_s, "stand controller: duration of the ramp to the standing pose [s]")
      ->check(cli::positive());
  app.add_option("--config-dir", config_dir, "configuration directory")->default_str("<repo>/config");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable or the cwd");
  app.add_option("--stats", stats_path, "write the loop statistics as JSON at exit")->default_str("none");
  std::string trace_path;
  app.add_option("--trace", trace_path, "diagnostics: write per-tick feet, swing references and footholds "
                 "(CSV, first 60 s) at exit")->default_str("none");
  app.add_option("--lcm-url", lcm_url, "LCM URL ($LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  app.add_option("--planner-poll-us", planner_poll_us,
                 "realtime: the planner thread checks for a new plan request this often [us]")
      ->check(CLI::Range(10.0, 20000.0));
  app.add_option("--cpu", cpu, "realtime: pin the loop thread to this CPU (-1: no pinning)")
      ->check(CLI::Range(-1, CPU_SETSIZE - 1));
  app.add_flag("--no-fifo", no_fifo, "realtime: do not request SCHED_FIFO");
  app.add_option("--ready-fd", ready_fd, "write one byte to this file descriptor once subscribed, then close it "
                                         "(-1: none)")
      ->check(CLI::Range(-1, std::numeric_limits<int>::max()));
  std::string map_arg = "on";
  app.add_option("--map", map_arg, "perceptive trot: subscribe ELEVATION_MAP and use the map as the terrain "
                                   "(lockstep: synchronised by robot_state_t.map_utime)")
      ->check(CLI::IsMember({"on", "off"}));
  std::string publish_footholds = "off";
  app.add_option("--publish-footholds", publish_footholds, "trot: publish the footholds of every tick on "
                                                           "PERCEPTIVE_FOOTHOLDS (debug: video markers, logs)")
      ->check(CLI::IsMember({"on", "off"}));
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  const bool lockstep = realtime_flag->count() == 0;
  const bool fifo = !no_fifo;
  OperatorCommand command;
  command.vx_mps = velocity[0];
  command.vy_mps = velocity.size() > 1 ? velocity[1] : 0.0;
  command.wz_radps = velocity.size() > 2 ? velocity[2] : 0.0;
  bool impedance = impedance_arg != "off";
  const bool impedance_given = !impedance_arg.empty();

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
  std::unique_ptr<MapHandoff> map_handoff;
  std::unique_ptr<FootholdSearchProvider> foothold_search;
  double map_timeout_s = 2.0;
  ControlTick::StalePolicy stale_policy;
  try {
    const RobotConfig robot = loadRobotConfig(config_dir + "/robot.yaml");
    ControllerConfig ccfg = loadControllerConfig(config_dir + "/controller.yaml");
    stale_policy.hold_ticks = loadAppConfig(config_dir + "/apps.yaml").realtime_stale_state_hold_ticks;
    stale_policy.damping_kd = ccfg.locomotion.kd_damping;
    period_s = 1.0 / ccfg.control_rate_hz;
    const std::string urdf = repoPath(repo, robot.urdf);
    RobotModelOptions mopt;
    mopt.armature = JointArmature::fromPerType(robot.armature_kgm2);  // one per joint, as configured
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
      if (pipeline == "blind") {
        // The paper's blind trot (footnote 4): no map-dependent tasks and no gait adaptation.
        lp.terrain_normals = false;
        lp.gait_adaptation = false;
        lp.swing_clearance = false;
        lp.reach_limit_m = 0.0;
        // ... and the paper's torso and eq. (3): one κ both ways, the torso plane at the footholds, the
        // nominal height (the downhill adaptations of controller.yaml's torso section are perceptive only).
        ccfg.torso.kappa_downhill = ccfg.torso.kappa;
        ccfg.torso.torso_plane_swing_blend = false;
        ccfg.torso.downhill_height_gain_m = 0.0;
        ccfg.torso.downhill_pitch_scale = 1.0;
        if (ccfg.wbc.joint_damping_feedforward_downhill_only) {  // a downhill-only feed-forward is one of them
          ccfg.wbc.joint_damping_feedforward = false;
          ccfg.wbc.joint_damping_feedforward_downhill_only = false;
        }
      }
      auto loco = std::make_unique<LocomotionController>(model, robot, ccfg, gaits, fcfg, lp);
      if (pipeline == "perceptive" && map_arg == "on") {
        // The map's grid (rows x cols exactly; any other size is rejected) and the lockstep wait.
        const MappingConfig mapping = loadMappingConfig(config_dir + "/mapping.yaml");
        const AppConfig apps = loadAppConfig(config_dir + "/apps.yaml");
        map_timeout_s = apps.lockstep_controller_map_timeout_s;
        map_handoff = std::make_unique<MapHandoff>(mapping.grid);  // three GridMaps + staging, once
        loco->setTerrainSource(map_handoff.get());
        // The paper's batch foothold search (Sec. IV) on that map, every tick, for every leg; a leg it
        // cannot serve (no map there, no feasible cell) keeps its nominal foothold.
        FootholdOptimizerParams fp = makeFootholdOptimizerParams(fcfg, ccfg.torso);
        for (std::size_t i = 0; i < kNumLegs; ++i) fp.legs[i] = model.legGeometry(static_cast<Leg>(i));  // optional IK constraints
        foothold_search = std::make_unique<FootholdSearchProvider>(fp, mapping.grid.resolution_m, lp.foot_point_height_m);
        loco->setFootholdProvider(foothold_search.get());
      }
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

  installStopHandler(onSignal);

  std::unique_ptr<TracingController> tracer;
  std::unique_ptr<RobotModel> trace_model;
  if (!trace_path.empty() && locomotion != nullptr) {
    trace_model = std::make_unique<RobotModel>(locomotion->model());
    tracer = std::make_unique<TracingController>(*controller, *locomotion, *trace_model,
                                                 static_cast<std::size_t>(60.0 / period_s));
  }
  ControllerNode node(lcm, tracer ? static_cast<Controller&>(*tracer) : *controller, command, period_s, lockstep ? TimeMode::kLockstep : TimeMode::kRealtime);
  if (map_handoff) node.setMapHandoff(map_handoff.get(), map_timeout_s);
  node.setStalePolicy(stale_policy);
  std::unique_ptr<FootholdsPublisher> footholds_publisher;
  if (publish_footholds == "on" && locomotion != nullptr) {
    footholds_publisher = std::make_unique<FootholdsPublisher>(lcm.getUnderlyingLCM(), *locomotion, foothold_search.get());
    node.setTickListener(footholds_publisher.get());
  }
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
  if (locomotion != nullptr && !lockstep) {
    planner = std::make_unique<PlannerThread>(*locomotion, plan_deadline_s, 1e-6 * planner_poll_us);
  }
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
    node.poll();  // lockstep: a tick held for its map runs once the map is overdue
  }
  node.stop();
  if (planner) planner->stop();
  if (tracer) tracer->write(trace_path);

  const LoopStats& stats = node.stats();
  std::cerr << "perceptive_controller: stopped after " << stats.ticks() << " ticks ("
            << node.statesReceived() << " states received)\n"
            << stats.summaryText();
  if (!stats_path.empty()) {
    Json j = stats.toJson();  // starts with "time_mode"
    j["controller"] = pipeline;
    j["controller_kind"] = controller_kind;
    j["impedance"] = impedance ? "on" : "off";
    j["velocity_command"] = Json::array({command.vx_mps, command.vy_mps, command.wz_radps});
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
      l["mean_touchdown_error_m"] = Json::array({td.x(), td.y(), td.z()});
      l["invalid_states"] = c.invalid_states;
      l["ik_unreachable"] = c.ik_unreachable;
      const double n = c.walking_ticks > 0 ? static_cast<double>(c.walking_ticks) : 1.0;
      const Eigen::Vector3d meas = c.sum_measured_twist / n, cmd = c.sum_commanded_twist / n,
                            err = c.sum_abs_twist_error / n;
      l["mean_measured_twist"] = Json::array({meas.x(), meas.y(), meas.z()});
      l["mean_commanded_twist"] = Json::array({cmd.x(), cmd.y(), cmd.z()});
      const Eigen::Vector3d ref = c.sum_reference_velocity / n;
      l["mean_reference_velocity"] = Json::array({ref.x(), ref.y()});
      l["mean_reference_lead_m"] = c.sum_reference_lead_m / n;
      l["mean_abs_twist_error"] = Json::array({err.x(), err.y(), err.z()});
      l["mean_twist_error"] = Json::array({meas.x() - cmd.x(), meas.y() - cmd.y(), meas.z() - cmd.z()});
      // Plan hand-off latency (ticks from the requesting tick to the first tick that saw the plan).
      Json lat = Json::object();
      lat["plans_received"] = c.plans_received;
      std::uint64_t below = 0, p50 = 0;
      for (std::size_t b = 0; b < c.plan_latency_ticks_histogram.size(); ++b) {
        below += c.plan_latency_ticks_histogram[b];
        if (2 * below < c.plans_received) p50 = b + 1;
      }
      lat["p50"] = c.plans_received > 0 ? Json(p50) : Json(nullptr);
      lat["max"] = c.plans_received > 0 ? Json(c.plan_latency_ticks_max) : Json(nullptr);
      lat["histogram"] = c.plan_latency_ticks_histogram;
      l["plan_latency_ticks"] = lat;
      l["terrain_ticks"] = c.terrain_ticks;
      l["map_stale_ticks"] = c.map_stale_ticks;
      l["foothold_provider_calls"] = c.foothold_provider_calls;
      Json fs = Json::object();
      for (std::size_t k = 0; k < kNumFootholdStatus; ++k) {
        fs[footholdStatusName(static_cast<FootholdStatus>(k))] = c.foothold_status_counts[k];
      }
      l["foothold_status_counts"] = fs;
      l["foothold_kept_previous"] = c.foothold_kept_previous;  // of the "ok" leg-ticks: p*_prev kept
      // Touch-downs whose foothold the search moved off the nominal of eq. (12) (horizontal distance).
      Json disp = Json::object();
      disp["touchdowns"] = c.touchdowns;
      disp["displaced_over_2cm"] = c.displaced_touchdowns;
      disp["mean_m"] = c.touchdowns > 0 ? Json(c.sum_foothold_displacement_m / static_cast<double>(c.touchdowns)) : Json(nullptr);
      disp["max_m"] = c.touchdowns > 0 ? Json(c.max_foothold_displacement_m) : Json(nullptr);
      l["foothold_displacement"] = disp;
      // Shaped swings (swing.path_clearance): lift first / land last next to mapped obstacles.
      l["swings"] = {{"started", c.swings_started},
                     {"lift_first", c.swings_lift_first},
                     {"land_last", c.swings_land_last},
                     {"ticks_unclear", c.swing_ticks_unclear}};
      // Leg reach (torso.max_leg_extension_m): ticks the torso target was lowered, and by how much at most.
      l["torso_reach"] = {{"ticks", c.torso_reach_ticks}, {"max_lowering_m", c.max_torso_lowering_m}};
      l["reach_speed_limit"] = {{"ticks", c.reach_limited_ticks},
                                {"min_speed_mps", c.reach_limited_ticks > 0 ? nlohmann::json(c.min_reach_speed_mps)
                                                                            : nlohmann::json(nullptr)}};
      j["locomotion"] = l;
      Json pl = Json::object();
      if (planner) {
        pl["kind"] = "thread";
        pl["deadline_s"] = plan_deadline_s;
        pl["solves"] = planner->solves();
        pl["failures"] = planner->failures();
        pl["deadline_stops"] = planner->deadlineStops();
        pl["solve_ms"] = {{"p50", 1e-3 * planner->solveTimes().percentile(50.0)},
                          {"max", 1e-3 * planner->solveTimes().max()}};
      } else if (lockstep_planner) {
        pl["kind"] = "lockstep";
        pl["latency_ticks"] = lockstep_planner->latencyTicks();
      }
      j["planner"] = pl;
    }
    // Elevation map input (null without it): counters and the map's age at each tick that had one.
    if (map_handoff) {
      j["map"] = node.mapJson();
      j["map_staleness_s"] = j["map"]["staleness_s"];
    } else {
      j["map"] = nullptr;
      j["map_staleness_s"] = nullptr;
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
