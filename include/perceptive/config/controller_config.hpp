#pragma once
/// \file
/// Locomotion controller parameters (config/controller.yaml): rate, friction, whole-body control tasks,
/// joint impedance (paper eq. 15), swing trajectory, torso / default foothold (eqs. 3–4), ZMP planner.
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"

namespace perceptive {

/// Gains and weight of one WBC motion task; gains per axis (x, y, z) of the task frame.
struct WbcTaskGains {
  Eigen::Vector3d kp = Eigen::Vector3d::Zero();  ///< proportional gain per axis [1/s²], each >= 0
  Eigen::Vector3d kd = Eigen::Vector3d::Zero();  ///< derivative gain per axis [1/s], each >= 0
  double weight = 1.0;                           ///< task weight in the WBC cost [-], > 0
};

/// Whole-body controller (paper Sec. II, after its ref. [8]).
struct WbcConfig {
  WbcTaskGains torso_position;     ///< base position task (acceleration level)
  WbcTaskGains torso_orientation;  ///< base orientation task (angular acceleration level)
  WbcTaskGains swing_foot;         ///< swing foot position task
  /// Weight of the contact-force regulariser ‖f‖² [-], >= 0.
  double force_regularization_weight = 1e-4;
  /// Minimum normal contact force of a stance foot [N], >= 0.
  double min_normal_force_N = 5.0;
};

/// Joint impedance around the inverse-kinematics reference, eq. (15):
/// τ_des = τ_wbc + K_p (q_des − q) + K_d (q̇_des − q̇) with K_p, K_d diagonal positive definite (the
/// paper writes the errors as q − q_des; with positive gains the restoring sign is the one above).
/// Per-joint-type arrays are indexed HAA = 0, HFE = 1, KFE = 2.
struct ImpedanceConfig {
  /// Impedance on top of the WBC torques. Optional key, default true (Table I: it raises success rates).
  bool enabled = true;
  std::array<double, kJointsPerLeg> kp{};  ///< stiffness per joint type [N·m/rad], each > 0
  std::array<double, kJointsPerLeg> kd{};  ///< damping per joint type [N·m·s/rad], each > 0
};

/// Swing-leg trajectory (paper Sec. II, conjoined splines; Sec. V-A).
struct SwingConfig {
  double apex_height_m = 0.1;            ///< apex above the higher of lift-off and touch-down [m], > 0
  double obstacle_clearance_m = 0.05;    ///< margin of the apex over h_obstacle along the path [m], >= 0
  /// Downward foot speed at touch-down [m/s], >= 0. Optional key, default 0.
  double touchdown_velocity_mps = 0.0;
};

/// Torso height and the default foothold of eqs. (3)–(4).
struct TorsoConfig {
  double nominal_height_m = 0.52;  ///< base height above the terrain plane while walking [m], > 0
  double kappa = 0.5;              ///< κ of eq. (3): blend world z / plane normal [-], in [0, 1]
  double l_nom_m = 0.52;           ///< l_nom of eq. (3): nominal leg extension [m], > 0
  double k_v = 0.1;                ///< k_v of eq. (4): thigh velocity feedback gain [s], > 0
};

/// ZMP-constrained COM planner (paper Sec. II, after its refs. [8], [13]).
struct ZmpConfig {
  double horizon_s = 0.8;              ///< planning horizon [s], > 0 (at least one gait cycle)
  double support_margin_m = 0.02;      ///< support polygon shrink margin [m], >= 0
  double line_tolerance_m = 0.01;      ///< half-width of the band around a 2-foot support segment [m], > 0
  std::int64_t samples_per_phase = 5;  ///< ZMP constraint samples per support phase [-], >= 1
  double acceleration_weight = 1e-3;   ///< weight of ∫‖p̈_com‖² [-], >= 0
  double path_weight = 1.0;            ///< weight of the deviation from the path regulariser [-], >= 0
  std::int64_t max_iterations = 100;   ///< solver iteration limit [-], >= 1
  double max_wall_time_s = 0.02;       ///< solver wall-time limit [s], > 0
};

/// Immutable controller parameters.
struct ControllerConfig {
  double control_rate_hz = 400.0;    ///< control loop rate [Hz], > 0 (paper Sec. VI: 400 Hz)
  double friction_coefficient = 0.6; ///< μ of the friction cones [-], > 0
  WbcConfig wbc;
  ImpedanceConfig impedance;
  SwingConfig swing;
  TorsoConfig torso;
  ZmpConfig zmp;
};

/// Loads config/controller.yaml (or a file of the same layout; see that file for the keys, which mirror
/// the fields above one to one). Optional keys:
/// `impedance.enabled` (default true), `swing.touchdown_velocity_mps` (default 0).
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown.
ControllerConfig loadControllerConfig(const std::string& path);

}  // namespace perceptive
