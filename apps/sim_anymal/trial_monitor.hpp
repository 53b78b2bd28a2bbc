#pragma once
/// \file
/// End-of-trial detection of the simulator (the sim ⇄ controller ⇄ launcher protocol): goal reached,
/// fall, stuck, timeout. Pure logic on the base trajectory, so it is tested on scripted trajectories.
///
/// Evaluated once per control tick k (time t = k·period_s), in this order:
///   fall   base height above the local terrain < min_base_height_m           -> "base_height"
///          |roll| > max_tilt_rad or |pitch| > max_tilt_rad (ZYX Euler of R_WB) -> "orientation"
///          a terrain geom touches a robot geom other than the four foot spheres -> "body_contact:<geom>"
///   goal   xy distance to the goal <= goal_radius_m, or the base has passed the goal along the
///          start→goal heading: (p_xy − start_xy)·h >= |goal − start_xy|, h = unit(goal − start_xy)
///   stuck  k >= W, W = round(stuck_window_s / period_s), and
///          dist_goal(k − W) − dist_goal(k) < stuck_min_progress_m
///   timeout k >= round(duration_s / period_s)
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace perceptive::sim {

/// Outcome of a trial (the summary's "outcome" strings).
enum class Outcome { kRunning, kGoal, kTimeout, kFall, kStuck, kControllerTimeout };

/// Summary string of an outcome: "running", "goal", "timeout", "fall", "stuck", "controller_timeout".
const char* outcomeName(Outcome o);

/// Thresholds of the trial (defaults: the protocol's).
struct TrialMonitorConfig {
  Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();  ///< base start (x, y) in W [m]
  Eigen::Vector2d goal_xy = Eigen::Vector2d(5.0, 0.0);  ///< goal (x, y) in W [m]
  double period_s = 0.0025;            ///< control period [s], > 0
  double duration_s = 25.0;            ///< simulated time limit [s], > 0
  double goal_radius_m = 0.3;
  double min_base_height_m = 0.25;
  double max_tilt_rad = 60.0 * 3.14159265358979323846 / 180.0;
  double stuck_window_s = 10.0;        ///< 0 turns stuck detection off (e.g. turning in place)
  double stuck_min_progress_m = 0.1;
};

/// Goal / fall / stuck / timeout detector. The ring buffer of goal distances is allocated at
/// construction; update() does not allocate and never throws.
class TrialMonitor {
 public:
  /// \throws ConfigError if period_s <= 0, duration_s <= 0 or 0 < stuck_window_s < period_s.
  explicit TrialMonitor(const TrialMonitorConfig& config);

  /// Evaluates tick k (must be called for k = 0, 1, 2, ... in order). `p_WB` base position [m],
  /// `R_WB` base orientation, `height_above_terrain_m` base height over the terrain below it,
  /// `body_contact_geom` name of a robot geom (not a foot) touching terrain, or nullptr. Returns
  /// kRunning until the trial ends; after that the first final outcome is latched and returned again.
  Outcome update(std::int64_t k, const Eigen::Vector3d& p_WB, const Eigen::Matrix3d& R_WB,
                 double height_above_terrain_m, const char* body_contact_geom);

  /// Marks the trial as ended by a controller timeout (lockstep: no command in time).
  void setControllerTimeout();

  Outcome outcome() const { return outcome_; }
  /// "" on success (goal) and while running, else e.g. "base_height", "orientation",
  /// "body_contact:LF_shank_adapter", "stuck", "timeout", "controller_timeout".
  const std::string& failureReason() const { return failure_reason_; }
  const TrialMonitorConfig& config() const { return config_; }

 private:
  TrialMonitorConfig config_;
  Eigen::Vector2d heading_ = Eigen::Vector2d::UnitX();
  double goal_distance0_ = 0.0;
  std::int64_t window_ticks_ = 0;
  std::int64_t duration_ticks_ = 0;
  std::vector<double> distance_ring_;  // (window_ticks + 1) goal distances, index k mod size
  Outcome outcome_ = Outcome::kRunning;
  std::string failure_reason_;
};

}  // namespace perceptive::sim
