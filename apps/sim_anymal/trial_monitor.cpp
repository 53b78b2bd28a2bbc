#include "trial_monitor.hpp"

#include <cmath>

#include "perceptive/common/errors.hpp"

namespace perceptive::sim {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kGoal: return "goal";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kFall: return "fall";
    case Outcome::kStuck: return "stuck";
    case Outcome::kControllerTimeout: return "controller_timeout";
  }
  return "running";
}

TrialMonitor::TrialMonitor(const TrialMonitorConfig& config) : config_(config) {
  if (!(config_.period_s > 0.0)) {
    throw ConfigError("trial monitor: period_s: expected > 0, got " + std::to_string(config_.period_s));
  }
  if (!(config_.duration_s > 0.0)) {
    throw ConfigError("trial monitor: duration_s: expected > 0, got " + std::to_string(config_.duration_s));
  }
  if (!(config_.stuck_window_s == 0.0 || config_.stuck_window_s >= config_.period_s)) {
    throw ConfigError("trial monitor: stuck_window_s: expected 0 (off) or >= period_s, got " +
                      std::to_string(config_.stuck_window_s));
  }
  const Eigen::Vector2d to_goal = config_.goal_xy - config_.start_xy;
  goal_distance0_ = to_goal.norm();
  if (goal_distance0_ > 0.0) heading_ = to_goal / goal_distance0_;
  window_ticks_ = std::llround(config_.stuck_window_s / config_.period_s);
  duration_ticks_ = std::llround(config_.duration_s / config_.period_s);
  distance_ring_.assign(static_cast<std::size_t>(window_ticks_ + 1), 0.0);
}

void TrialMonitor::setControllerTimeout() {
  if (outcome_ != Outcome::kRunning) return;
  outcome_ = Outcome::kControllerTimeout;
  failure_reason_ = "controller_timeout";
}

Outcome TrialMonitor::update(std::int64_t k, const Eigen::Vector3d& p_WB, const Eigen::Matrix3d& R_WB,
                             double height_above_terrain_m, const char* body_contact_geom) {
  if (outcome_ != Outcome::kRunning) return outcome_;
  const Eigen::Vector2d p_xy = p_WB.head<2>();
  const double goal_distance = (config_.goal_xy - p_xy).norm();
  const std::size_t n = distance_ring_.size();
  distance_ring_[static_cast<std::size_t>(k) % n] = goal_distance;

  // ZYX Euler angles of R_WB = Rz(yaw) Ry(pitch) Rx(roll).
  const double roll = std::atan2(R_WB(2, 1), R_WB(2, 2));
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R_WB(2, 0))));
  if (height_above_terrain_m < config_.min_base_height_m) {
    outcome_ = Outcome::kFall;
    failure_reason_ = "base_height";
  } else if (std::abs(roll) > config_.max_tilt_rad || std::abs(pitch) > config_.max_tilt_rad) {
    outcome_ = Outcome::kFall;
    failure_reason_ = "orientation";
  } else if (body_contact_geom != nullptr) {
    outcome_ = Outcome::kFall;
    failure_reason_ = std::string("body_contact:") + body_contact_geom;
  } else if (goal_distance <= config_.goal_radius_m ||
             (goal_distance0_ > 0.0 && (p_xy - config_.start_xy).dot(heading_) >= goal_distance0_)) {
    outcome_ = Outcome::kGoal;
    failure_reason_.clear();
  } else if (window_ticks_ > 0 && k >= window_ticks_ &&
             distance_ring_[static_cast<std::size_t>(k - window_ticks_) % n] - goal_distance <
                 config_.stuck_min_progress_m) {
    outcome_ = Outcome::kStuck;
    failure_reason_ = "stuck";
  } else if (k >= duration_ticks_) {
    outcome_ = Outcome::kTimeout;
    failure_reason_ = "timeout";
  }
  return outcome_;
}

}  // namespace perceptive::sim
