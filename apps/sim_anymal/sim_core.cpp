#include "sim_core.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "perceptive/common/errors.hpp"
#include "perceptive/common/legs.hpp"

namespace perceptive::sim {

namespace {
constexpr int kLegs = 4;    // legs LF, RF, LH, RH
constexpr int kJoints = 12; // joints, order LF,RF,LH,RH x HAA,HFE,KFE
}  // namespace

namespace {

constexpr const char* kWarningNames[mjNWARNING] = {
    "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
    "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};

}  // namespace

SimCore::SimCore(SimScene scene, const StartPose& start, const SimCoreConfig& config)
    : scene_(std::move(scene)), config_(config) {
  if (!(config_.timestep_s > 0.0)) {
    throw ConfigError("sim: timestep_s: expected > 0, got " + std::to_string(config_.timestep_s));
  }
  if (!(config_.control_rate_hz > 0.0)) {
    throw ConfigError("sim: control_rate_hz: expected > 0, got " + std::to_string(config_.control_rate_hz));
  }
  period_s_ = 1.0 / config_.control_rate_hz;
  const double n = std::round(period_s_ / config_.timestep_s);
  if (n < 1.0 || std::abs(n * config_.timestep_s - period_s_) > 1e-9 * period_s_) {
    throw ConfigError("sim: timestep_s " + std::to_string(config_.timestep_s) +
                      ": expected a divisor of the control period " + std::to_string(period_s_) +
                      " s (1 / control_rate_hz)");
  }
  for (const ForcePush& p : config_.pushes) {
    if (p.duration_s < 0.0) {
      throw ConfigError("sim: push at t0 " + std::to_string(p.t0_s) + ": expected duration >= 0, got " +
                        std::to_string(p.duration_s));
    }
  }
  if (config_.command_latency_ticks < 0 || config_.command_latency_ticks > SimCoreConfig::kMaxCommandLatency) {
    throw ConfigError("sim: command_latency_ticks: expected 0.." + std::to_string(SimCoreConfig::kMaxCommandLatency) +
                      ", got " + std::to_string(config_.command_latency_ticks));
  }
  if (!(config_.actuator_time_constant_s >= 0.0) || !(config_.friction >= 0.0) ||
      !(config_.no_load_speed_radps > config_.corner_speed_radps && config_.corner_speed_radps > 0.0)) {
    throw ConfigError("sim: actuator model: expected time constant >= 0, friction >= 0 and 0 < corner speed < "
                      "no-load speed, got " + std::to_string(config_.actuator_time_constant_s) + " s, " +
                      std::to_string(config_.friction) + ", " + std::to_string(config_.corner_speed_radps) + " / " +
                      std::to_string(config_.no_load_speed_radps) + " rad/s");
  }
  if (config_.friction > 0.0) {
    for (int g = 0; g < scene_.model->ngeom; ++g) scene_.model->geom_friction[3 * g] = config_.friction;
  }
  substeps_ = static_cast<int>(n);
  scene_.model->opt.timestep = period_s_ / substeps_;
  d_.reset(mj_makeData(scene_.model.get()));
  setStartPose(*scene_.model, scene_.index, start, *d_);
}

void SimCore::setCommand(const perceptive_lcm::joint_command_t& command, double receive_time_s) {
  command_ = command;
  command_receive_s_ = receive_time_s;
  has_command_ = true;
}

double speedLimitedTorque(double tau, double qd, const SimCoreConfig& config) {
  if (!config.torque_speed_limit || !(tau * qd > 0.0) || std::abs(qd) <= config.corner_speed_radps) return tau;
  const double available = config.torque_limit_Nm * std::max(0.0, (config.no_load_speed_radps - std::abs(qd)) /
                                                                      (config.no_load_speed_radps - config.corner_speed_radps));
  return std::clamp(tau, -available, available);
}

void SimCore::applyActuatorLaw(DriveMode mode, const perceptive_lcm::joint_command_t& command) {
  const mjModel& m = *scene_.model;
  mjData& d = *d_;
  const SceneIndex& ix = scene_.index;
  const double limit = config_.torque_limit_Nm;
  const double lag = config_.actuator_time_constant_s > 0.0 ? 1.0 - std::exp(-m.opt.timestep / config_.actuator_time_constant_s) : 1.0;
  for (int j = 0; j < kJoints; ++j) {
    const double q = d.qpos[ix.joint_qpos[j]];
    const double qd = d.qvel[ix.joint_dof[j]];
    double tau = 0.0;
    switch (mode) {
      case DriveMode::kCommandTorque:
        tau = command.tau_ff[j] + command.kp[j] * (command.q_des[j] - q) + command.kd[j] * (command.qd_des[j] - qd);
        break;
      case DriveMode::kCommandDamping:
        tau = -command.kd[j] * qd;
        break;
      case DriveMode::kWatchdogDamping:
      case DriveMode::kNoCommandDamping:
        tau = -config_.kd_damp * qd;
        break;
    }
    // A non-finite command (never expected) must not poison the physics: treat as zero torque.
    if (!std::isfinite(tau)) tau = 0.0;
    tau = std::clamp(tau, -limit, limit);
    // The drive's torque follows the demand with a first-order lag, then the torque–speed line caps it.
    tau_applied_[static_cast<std::size_t>(j)] += lag * (tau - tau_applied_[static_cast<std::size_t>(j)]);
    d.ctrl[ix.actuator[j]] = speedLimitedTorque(tau_applied_[static_cast<std::size_t>(j)], qd, config_);
  }
}

void SimCore::step(double now_s) {
  // Command latency: the command in effect is the latest one as of command_latency_ticks steps ago.
  const std::size_t ring = history_.size();
  Delayed& now_slot = history_[static_cast<std::size_t>(tick_) % ring];
  now_slot.has = has_command_;
  now_slot.command = command_;
  now_slot.receive_s = command_receive_s_;
  const std::int64_t from = tick_ - config_.command_latency_ticks;
  static const Delayed kNone{};
  const Delayed& used = from >= 0 ? history_[static_cast<std::size_t>(from) % ring] : kNone;
  const perceptive_lcm::joint_command_t& command = used.command;
  DriveMode mode = DriveMode::kNoCommandDamping;
  if (used.has) {
    const bool fresh = !config_.watchdog_enabled ||
                       (now_s - used.receive_s <= config_.watchdog_timeout_s + period_s_ * static_cast<double>(config_.command_latency_ticks) &&
                        tick_ - command.state_seq <= config_.watchdog_max_state_age + config_.command_latency_ticks);
    if (fresh) {
      mode = command.mode == perceptive_lcm::joint_command_t::MODE_TORQUE ? DriveMode::kCommandTorque
                                                                          : DriveMode::kCommandDamping;
    } else {
      mode = DriveMode::kWatchdogDamping;
    }
  }
  const bool fed = mode == DriveMode::kCommandTorque || mode == DriveMode::kCommandDamping;
  if (mode == DriveMode::kWatchdogDamping && was_command_fed_) ++watchdog_trips_;
  was_command_fed_ = fed;
  last_mode_ = mode;

  const mjModel& m = *scene_.model;
  mjData& d = *d_;
  double* f_base = d.xfrc_applied + 6 * scene_.index.base_body;
  for (int s = 0; s < substeps_; ++s) {
    Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
    for (const ForcePush& p : config_.pushes) {
      if (d.time >= p.t0_s && d.time < p.t0_s + p.duration_s) f_W += p.f_W;
    }
    f_base[0] = f_W.x();
    f_base[1] = f_W.y();
    f_base[2] = f_W.z();
    applyActuatorLaw(mode, command);
    mj_step(&m, &d);
  }
  ++tick_;
  // The time of tick k is exactly k·T (no accumulated round-off of the substeps).
  d.time = static_cast<double>(tick_) * period_s_;
  mj_forward(&m, &d);
}

void SimCore::fillRobotState(perceptive_lcm::robot_state_t& msg) const {
  const mjData& d = *d_;
  const SceneIndex& ix = scene_.index;
  msg.utime = std::llround(d.time * 1e6);
  msg.seq = tick_;
  const double* q_base = d.qpos + ix.base_qpos;
  const double* v_base = d.qvel + ix.base_dof;
  for (int i = 0; i < 3; ++i) msg.p_WB[i] = q_base[i];
  msg.p_WB[2] += config_.drift_z_mps * d.time;
  for (int i = 0; i < 4; ++i) msg.quat_WB[i] = q_base[3 + i];
  for (int i = 0; i < 3; ++i) {
    msg.v_WB_W[i] = v_base[i];
    msg.omega_WB_B[i] = v_base[3 + i];
  }
  for (int j = 0; j < kJoints; ++j) {
    msg.q[j] = d.qpos[ix.joint_qpos[j]];
    msg.qd[j] = d.qvel[ix.joint_dof[j]];
    msg.tau[j] = d.actuator_force[ix.actuator[j]];
  }
  const std::array<bool, 4> contact = footContacts();
  for (int leg = 0; leg < kLegs; ++leg) msg.contact[leg] = contact[leg] ? 1 : 0;
}

void SimCore::fillImu(perceptive_lcm::imu_t& msg) const {
  const mjData& d = *d_;
  const SceneIndex& ix = scene_.index;
  msg.utime = std::llround(d.time * 1e6);
  for (int i = 0; i < 4; ++i) msg.quat_WI[i] = d.sensordata[ix.imu_quat_adr + i];
  for (int i = 0; i < 3; ++i) {
    msg.omega_WI_I[i] = d.sensordata[ix.gyro_adr + i];
    msg.a_I[i] = d.sensordata[ix.accelerometer_adr + i];
  }
}

Eigen::Matrix<double, 12, 1> SimCore::appliedTorque() const {
  Eigen::Matrix<double, 12, 1> tau;
  for (int j = 0; j < kJoints; ++j) tau[j] = d_->actuator_force[scene_.index.actuator[j]];
  return tau;
}

Eigen::Matrix<double, 12, 1> SimCore::jointPositions() const {
  Eigen::Matrix<double, 12, 1> q;
  for (int j = 0; j < kJoints; ++j) q[j] = d_->qpos[scene_.index.joint_qpos[j]];
  return q;
}

Eigen::Matrix<double, 12, 1> SimCore::jointVelocities() const {
  Eigen::Matrix<double, 12, 1> qd;
  for (int j = 0; j < kJoints; ++j) qd[j] = d_->qvel[scene_.index.joint_dof[j]];
  return qd;
}

std::array<bool, 4> SimCore::footContacts() const {
  std::array<bool, 4> contact{false, false, false, false};
  const SceneIndex& ix = scene_.index;
  for (int c = 0; c < d_->ncon; ++c) {
    const int g1 = d_->contact[c].geom1;
    const int g2 = d_->contact[c].geom2;
    for (int leg = 0; leg < kLegs; ++leg) {
      if ((g1 == ix.foot_geom[leg] && !ix.is_robot_geom[g2]) || (g2 == ix.foot_geom[leg] && !ix.is_robot_geom[g1])) {
        contact[leg] = true;
      }
    }
  }
  return contact;
}

int SimCore::bodyContactGeom() const { return bodyContact().robot_geom; }

SimCore::BodyContact SimCore::bodyContact() const {
  const SceneIndex& ix = scene_.index;
  BodyContact out;
  for (int c = 0; c < d_->ncon; ++c) {
    const int g1 = d_->contact[c].geom1;
    const int g2 = d_->contact[c].geom2;
    const bool r1 = ix.is_robot_geom[g1] != 0;
    const bool r2 = ix.is_robot_geom[g2] != 0;
    if (r1 == r2) continue;
    const int robot_geom = r1 ? g1 : g2;
    if (std::find(ix.foot_geom.begin(), ix.foot_geom.end(), robot_geom) == ix.foot_geom.end()) {
      if (config_.contacts_inside_feet_are_foot_contacts && insideOwnFoot(robot_geom, d_->contact[c].pos)) continue;
      out.robot_geom = robot_geom;
      out.other_geom = r1 ? g2 : g1;
      out.p_W = Eigen::Map<const Eigen::Vector3d>(d_->contact[c].pos);
      out.depth_m = -d_->contact[c].dist;
      // The same body's foot against the same geom (a shank adapter's contact where its foot is on the edge).
      const int foot = footOnBodyOf(robot_geom);
      for (int c2 = 0; foot >= 0 && c2 < d_->ncon; ++c2) {
        const int a = d_->contact[c2].geom1, b = d_->contact[c2].geom2;
        if ((a == foot && b == out.other_geom) || (b == foot && a == out.other_geom)) {
          out.foot_depth_m = std::max(out.foot_depth_m, -d_->contact[c2].dist);
        }
      }
      return out;
    }
  }
  return out;
}

int SimCore::footOnBodyOf(int geom) const {
  const mjModel& m = *scene_.model;
  for (const int foot : scene_.index.foot_geom) {
    if (m.geom_bodyid[foot] == m.geom_bodyid[geom]) return foot;
  }
  return -1;
}

bool SimCore::insideOwnFoot(int robot_geom, const mjtNum* p) const {
  const int foot = footOnBodyOf(robot_geom);
  if (foot < 0) return false;
  const Eigen::Map<const Eigen::Vector3d> c(d_->geom_xpos + 3 * foot), q(p);
  return (q - c).norm() < scene_.model->geom_size[3 * foot];
}

std::array<Eigen::Vector3d, 4> SimCore::footPositions() const {
  std::array<Eigen::Vector3d, 4> p{};
  for (std::size_t i = 0; i < 4 && i < scene_.index.foot_geom.size(); ++i) {
    p[i] = Eigen::Map<const Eigen::Vector3d>(d_->geom_xpos + 3 * scene_.index.foot_geom[i]);
  }
  return p;
}

double SimCore::heightAboveTerrain() const { return baseHeightAboveTerrain(*scene_.model, scene_.index, *d_); }

Eigen::Vector3d SimCore::basePosition() const {
  return Eigen::Map<const Eigen::Vector3d>(d_->qpos + scene_.index.base_qpos);
}

Eigen::Matrix3d SimCore::baseRotation() const {
  const double* q = d_->qpos + scene_.index.base_qpos + 3;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

int SimCore::warningCount() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d_->warning[i].number;
  return n;
}

std::string SimCore::warningText() const {
  std::string text;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d_->warning[i].number == 0) continue;
    if (!text.empty()) text += ", ";
    text += std::string(kWarningNames[i]) + " x" + std::to_string(d_->warning[i].number);
  }
  return text;
}

}  // namespace perceptive::sim
