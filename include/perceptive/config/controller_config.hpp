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
  /// Feed-forward of the actuators' viscous joint damping (robot.yaml joint_damping_Nms_per_rad) at the
  /// reference joint velocity: tau_ff = τ_wbc + b ⊙ q̇_des. Inverse dynamics without it leave a fast
  /// swing behind its reference (a step-down swing's foot 4-7 cm above it at 1-2 m/s). Optional key,
  /// default false.
  bool joint_damping_feedforward = false;
  /// With the feed-forward on: scale it by the downhill weight of the control plane along the heading,
  /// faded in with the plane's slope (downhillSlopeWeight() with TorsoConfig::downhill_full_slope_deg, the
  /// weight of the downhill-only swing blend), so that it acts only where the plane falls along the heading.
  /// Only with the joint impedance on (ImpedanceConfig::enabled): its K_d q̇_des of eq. (15) moves the joints
  /// along their reference as well. With the impedance off the feed-forward acts everywhere (the only
  /// damping compensation left; docs/results.md, eighth round on #13). Optional key, default false.
  bool joint_damping_feedforward_downhill_only = false;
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
  /// Shaped swings that clear terrain next to the lift-off point and the foothold (gait/swing_clearance.hpp;
  /// used with a terrain when locomotion.swing_clearance is on). Optional section `swing.path_clearance`,
  /// every key optional with these defaults.
  struct PathClearance {
    double clearance_m = 0.03;           ///< foot's lowest point above nearby terrain [m], >= 0
    double window_m = 0.06;              ///< terrain this close (horizontally) to the foot centre counts [m], > 0
    double lateral_m = 0.03;             ///< half-width of the sampled corridor [m], >= 0
    double endpoint_tolerance_m = 0.02;  ///< near an end point, terrain this little above its ground is ground [m]
    double xy_begin_max = 0.2;           ///< boxiest shape: horizontal motion starts (fraction of the swing)
    double apex_begin_min = 0.3;         ///< boxiest shape: apex reached
    double xy_end_min = 0.8;             ///< boxiest shape: horizontal motion ends
    double apex_end_max = 0.7;           ///< boxiest shape: descent starts
    int levels = 4;                      ///< shapes per side between nominal and boxiest, >= 1
  } path_clearance;
};

/// Torso height and the default foothold of eqs. (3)–(4).
struct TorsoConfig {
  double nominal_height_m = 0.52;  ///< base height above the terrain plane while walking [m], > 0
  double kappa = 0.5;              ///< κ of eq. (3): blend world z / plane normal [-], in [0, 1]
  /// κ of eq. (3) where the terrain plane falls along the heading (kappaForHeading()); in [0, 1].
  /// Optional key, default = kappa (one κ for both directions, as in the paper).
  double kappa_downhill = 0.5;
  double l_nom_m = 0.52;           ///< l_nom of eq. (3): nominal leg extension [m], > 0
  double k_v = 0.1;                ///< k_v of eq. (4): thigh velocity feedback gain [s], > 0
  /// Leg reach: the torso height target is lowered so that no stance foot (nor the foothold of a leg in
  /// the second half of its swing) lies farther than this from its hip (HFE) [m]; 0 = off. The paper
  /// leaves over-extension to impedance control (Sec. IV-D.3, V-B); on steps a foot 0.17 m below the
  /// others otherwise stretches its leg straight and cannot lift. Optional key, default 0.58 (HFE → foot
  /// at most 0.634 m on ANYmal C).
  double max_leg_extension_m = 0.58;
  /// The lowering follows at most this vertical speed [m/s], > 0. Optional key, default 0.5.
  double height_rate_mps = 0.5;
  /// Torso plane (Sec. V-C) of a swinging leg: false = its desired foothold for the whole swing (the
  /// paper); true = its lift-off point moved toward the foothold with the swing phase φ
  /// (swingTorsoPlanePoint()), so the torso tilts as the foot travels instead of at lift-off. Optional
  /// key, default false.
  bool torso_plane_swing_blend = false;
  /// With the blend on: blend only as much as the control plane falls along the heading (w =
  /// downhillSlopeWeight() of default_foot_vector.hpp with downhill_full_slope_deg: φ_eff = 1 − w (1 − φ)), so
  /// uphill and level the paper's torso plane is kept. Optional key, default false.
  bool torso_plane_swing_blend_downhill_only = false;
  /// The torso's target height above the control plane grows by this times the sine of the plane's slope
  /// where it falls along the heading (0 level or uphill): a taller stance going down keeps ANYmal C's
  /// backward front knees off the edge behind a front foot [m], >= 0. 0: off (the paper). Optional key.
  double downhill_height_gain_m = 0.0;
  /// Torso pitch going down: the torso orientation target (Sec. V-C) follows this fraction of the torso
  /// plane's slope along the heading where that plane falls along it (torsoPlaneWithDownhillScale()); level
  /// or uphill, and across the heading, the plane is followed fully. < 1 keeps the front hips higher than
  /// the plane, so ANYmal C's backward front knees stay higher above the edge behind a front foot [-], in
  /// [0, 1]. 1: off (the paper). Optional key.
  double downhill_pitch_scale = 1.0;
  /// The downhill-only adaptations that switch rather than scale with the slope (the swing blend's
  /// torso_plane_swing_blend_downhill_only, wbc.joint_damping_feedforward_downhill_only) are faded in with the
  /// plane's slope, fully from this slope on (downhillSlopeWeight()) [deg], in [0, 90). 0: no fade (any
  /// downhill tilt counts fully). Optional key.
  double downhill_full_slope_deg = 0.0;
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
  /// Real-time planner deadline [s], > 0: the app's planner thread asks a solve that runs longer to stop
  /// (ZmpPlanner::requestStop from a wall-clock watchdog); Ipopt's own CPU-time limit is only a backstop.
  double max_wall_time_s = 0.02;
  /// Lockstep: the plan requested at tick k becomes usable at tick k + lockstep_latency_ticks [ticks],
  /// in [1, locomotion.plan_every_n_ticks]: models the real-time planner's latency (docs/results.md).
  std::int64_t lockstep_latency_ticks = 3;
};

/// The locomotion controller's own parameters (section `locomotion`; LocomotionController, control/).
struct LocomotionConfig {
  std::string gait = "trot";           ///< name of the gait in config/gaits.yaml
  double stand_up_duration_s = 1.0;    ///< StandController ramp after reset [s], > 0
  double settle_duration_s = 0.5;      ///< WBC standing before the gait may start [s], >= 0
  std::int64_t plan_every_n_ticks = 8; ///< ZMP plan request period [ticks] (8 at 400 Hz = 50 Hz), >= 1
  double max_plan_age_s = 0.3;         ///< a plan older than this is stale [s], > 0
  /// A terrain (map) older than this is not used [s], >= 0, 0 = never: tick time − the terrain's capture
  /// time (TerrainSource::acquiredStampS). The tick then runs blind: nominal footholds on the stance feet's
  /// plane, the blind swing height, world-z friction cones; counted in map_stale_ticks (issue #15).
  double max_map_age_s = 2.0;
  double max_plan_deviation_m = 0.15;  ///< plan COM farther than this from the measured COM is rejected [m], > 0
  double plan_merge_s = 0.005;         ///< support-phase boundaries closer than this are merged [s], > 0
  double max_linear_acceleration_mps2 = 1.0;  ///< command smoothing [m/s²], > 0
  double max_yaw_acceleration_radps2 = 2.0;   ///< command smoothing [rad/s²], > 0
  double stop_threshold = 0.02;        ///< |command| (m/s and rad/s summed) below which the gait stops, >= 0
  double fallback_time_constant_s = 0.5;  ///< fallback COM relaxation toward the stance centroid [s], > 0
  double max_yaw_lead_rad = 0.3;       ///< integrated yaw target kept within this of the measured yaw, > 0
  /// Perceptive pipeline only (footnote 4: the blind trot has neither): friction cones along the terrain
  /// normal at each foot instead of world z, and the eq. (13)–(14) swing adaptation to the terrain.
  bool terrain_normals = true;
  bool gait_adaptation = true;
  /// Perceptive pipeline only: shaped swings that lift first / land last next to mapped obstacles
  /// (swing.path_clearance). Optional key, default true.
  bool swing_clearance = true;
  /// Perceptive pipeline only: the stance-reach speed limit. The commanded speed is lowered (never
  /// raised) so that no stance foot would be farther than reach_limit_m from its hip (HFE) at its
  /// scheduled lift-off: v <= min_i s_i / τ_i, s_i the travel left before leg i reaches reach_limit_m,
  /// τ_i the time to its lift-off. Eq. (14) lengthens the stance of the legs waiting for an extended
  /// swing; at the commanded speed the body would stretch them backwards (and lower the torso onto the
  /// other pair). Optional keys; 0 turns it off. [m], >= 0
  double reach_limit_m = 0.0;
  double reach_limit_min_speed_mps = 0.05;  ///< the limit never goes below this [m/s], >= 0
  bool early_touchdown = true;             ///< use measured contact flags for early touch-down
  double early_touchdown_min_phase = 0.6;  ///< swing phase after which a contact flag counts, in [0, 1]
  /// Late touch-down: a leg without a measured contact at its scheduled touch-down keeps swinging straight
  /// down at late_touchdown_speed_mps [m/s] until contact, for at most late_touchdown_max_s [s], then stands.
  bool late_touchdown = false;
  double late_touchdown_max_s = 0.1;
  double late_touchdown_speed_mps = 0.2;
  /// ... only for a swing whose target lies at least this far below its lift-off point (a step down, where a
  /// fast descent lags behind its reference); 0: every swing [m], >= 0. Optional key, default 0.
  double late_touchdown_min_drop_m = 0.0;
  double foot_point_height_m = 0.0075;     ///< foot point above the terrain surface in contact [m]
  /// The swing aims this far below the foothold height [m], >= 0, so that the foot reaches the ground by
  /// the scheduled touch-down despite tracking lag (the early touch-down rule catches the contact).
  double touchdown_penetration_m = 0.015;
  /// Without a terrain the swing assumes an obstacle this high above the higher end point [m], >= 0 (the
  /// apex is then max(this + swing.obstacle_clearance_m, swing.apex_height_m) above it).
  double blind_obstacle_height_m = 0.08;
  double swing_apex_fraction = 0.4;    ///< apex time as a fraction of the swing, in (0, 1)
  double kd_damping = 5.0;             ///< damping gain of the safe command [N·m·s/rad], >= 0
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
  LocomotionConfig locomotion;
};

/// Loads config/controller.yaml (or a file of the same layout; see that file for the keys, which mirror
/// the fields above one to one). Optional keys:
/// `impedance.enabled` (default true), `swing.touchdown_velocity_mps` (default 0). The `locomotion` section
/// is read whole (every LocomotionConfig member is a required key). Cross-key check:
/// zmp.lockstep_latency_ticks <= locomotion.plan_every_n_ticks.
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown.
ControllerConfig loadControllerConfig(const std::string& path);

}  // namespace perceptive
