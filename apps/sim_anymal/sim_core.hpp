#pragma once
/// \file
/// The simulation core of sim_anymal, without transport: MuJoCo physics of the composed scene, the
/// actuator law of joint_command_t, the command watchdog, external pushes, and the robot_state_t / imu_t
/// messages. The runners (sim_runner.hpp) connect it to LCM; tests drive it directly.
///
/// Timing: one call of step() advances one control period T = 1 / control_rate_hz, made of
/// n = T / timestep_s physics substeps (n must be an integer). The actuator law is evaluated before
/// every substep with the current q, q̇ (as a joint drive does at its own rate), clamped to ±80 N·m:
///   torque mode   τ = τ_ff + kp (q_des − q) + kd (q̇_des − q̇)   (joint_command_t, paper eq. (15))
///   damping mode  τ = −kd · q̇ (kd from the command), or τ = −kd_damp · q̇ when the watchdog has tripped
///                 or no command has arrived yet.
/// After the substeps mj_forward brings positions, velocities, sensors and contacts to the new state, so
/// the published state, IMU and contact flags all belong to time t_k = k·T.
///
/// Watchdog (enabled for real time, disabled for lockstep where every command answers its state): the
/// latest command is usable if it was received at most watchdog_timeout_s before `now_s` (the caller's
/// wall clock) and answers a state at most watchdog_max_state_age ticks old. Otherwise the joints are
/// damped with kd_damp; each change from command-fed to watchdog damping counts one trip.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <perceptive_lcm/imu_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include "scene.hpp"

namespace perceptive::sim {

/// A world-frame force on the base origin, active for t in [t0_s, t0_s + duration_s).
struct ForcePush {
  double t0_s = 0.0;
  double duration_s = 0.0;
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  ///< [N]
};

/// Parameters of the simulation core.
struct SimCoreConfig {
  double timestep_s = 0.0005;        ///< physics step [s], > 0, must divide the control period
  double control_rate_hz = 400.0;    ///< state publishing / command rate [Hz], > 0
  double drift_z_mps = 0.0;          ///< odometry drift added to the published base z: drift·t [m/s]
  std::vector<ForcePush> pushes;     ///< external pushes on the base
  bool watchdog_enabled = true;      ///< false in lockstep
  double watchdog_timeout_s = 0.05;  ///< maximum command age [s] (wall clock)
  std::int64_t watchdog_max_state_age = 20;  ///< maximum tick − state_seq of a usable command
  double kd_damp = 5.0;              ///< watchdog damping gain [N·m·s/rad]
  double torque_limit_Nm = 80.0;     ///< actuator clamp [N·m] (the MJCF's ctrlrange as well)
  // ---- A more honest robot (issue #15); each part off at 0 / false ----
  /// Torque–speed limit of the drives: motoring (τ·q̇ > 0) beyond `corner_speed_radps` the available
  /// torque falls linearly from torque_limit_Nm to 0 at `no_load_speed_radps` (a DC drive's line; the
  /// 7.5 rad/s of ../shared/anymal_c_parameters.md is the corner). Braking keeps the full torque.
  bool torque_speed_limit = false;
  double corner_speed_radps = 7.5;
  double no_load_speed_radps = 12.0;
  /// First-order lag of the produced torque behind the commanded one [s] (0: none). 2.5 ms ≈ 64 Hz.
  double actuator_time_constant_s = 0.0;
  /// Commands take effect this many control periods after the state they answer [ticks], 0..kMaxLatency.
  std::int64_t command_latency_ticks = 0;
  static constexpr std::int64_t kMaxCommandLatency = 8;
  /// Sliding friction of every geom (terrain and feet) [-], so every contact has it; 0: the scene's own.
  double friction = 0.0;
  /// false (the default, the fall criterion of issue #7): every contact of a non-foot robot geom with the
  /// terrain is a body contact. true: a contact of a leg geom whose point lies inside its own foot sphere
  /// is left to the foot (the lower end of the shank adapter's collision cylinder runs inside the foot
  /// sphere; on the robot that part is enclosed by the foot, so the terrain reaches it only through the
  /// foot). An option for measuring that criterion beside the default (docs/results.md, #10).
  bool contacts_inside_feet_are_foot_contacts = false;
};

/// The torque a drive produces for the demand `tau` [N·m] (already within ±torque_limit_Nm) at joint speed
/// `qd` [rad/s]: with torque_speed_limit, motoring (τ·q̇ > 0) beyond corner_speed_radps it is capped on the
/// line falling to 0 at no_load_speed_radps; braking and slower motion keep `tau`.
double speedLimitedTorque(double tau, double qd, const SimCoreConfig& config);

/// How the joints were driven during the last step().
enum class DriveMode { kCommandTorque, kCommandDamping, kWatchdogDamping, kNoCommandDamping };

/// MuJoCo simulation of ANYmal C in its scene. Construction allocates; step() and the fill functions do not
/// allocate and never throw.
class SimCore {
 public:
  /// Takes ownership of the scene, sets the start pose (setStartPose) and the physics timestep.
  /// \throws ConfigError if timestep_s or control_rate_hz is not > 0, if the timestep does not divide the
  ///   control period (|n·timestep − T| > 1e-9·T for n = round(T / timestep)), or if a push has a negative
  ///   duration.
  SimCore(SimScene scene, const StartPose& start, const SimCoreConfig& config);

  /// Stores the latest command; `receive_time_s` is the caller's wall clock at reception [s].
  void setCommand(const perceptive_lcm::joint_command_t& command, double receive_time_s);

  /// Advances one control period. `now_s`: the caller's wall clock [s] (watchdog only).
  void step(double now_s);

  /// Robot state at the current tick k: seq = k, utime = round(t·1e6), base z + drift·t, contacts, τ.
  void fillRobotState(perceptive_lcm::robot_state_t& msg) const;
  /// IMU reading (MJCF sensors imu_orientation, imu_gyro, imu_accelerometer) at the current tick.
  void fillImu(perceptive_lcm::imu_t& msg) const;

  std::int64_t tick() const { return tick_; }
  double time() const { return d_->time; }
  double controlPeriod() const { return period_s_; }
  int substeps() const { return substeps_; }
  DriveMode lastDriveMode() const { return last_mode_; }
  int watchdogTrips() const { return watchdog_trips_; }

  /// Actuator torques applied during the last substep (12, joint order) [N·m].
  Eigen::Matrix<double, 12, 1> appliedTorque() const;
  /// Joint angles / rates now (12, joint order).
  Eigen::Matrix<double, 12, 1> jointPositions() const;
  Eigen::Matrix<double, 12, 1> jointVelocities() const;
  /// Foot sphere in contact with a non-robot geom, order LF, RF, LH, RH.
  std::array<bool, 4> footContacts() const;
  /// A robot geom other than the foot spheres touching a non-robot geom, or -1.
  int bodyContactGeom() const;
  /// The first robot–terrain contact of a non-foot robot geom (robot_geom < 0: none): the other geom and
  /// the contact point in W [m].
  struct BodyContact {
    int robot_geom = -1;
    int other_geom = -1;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    double depth_m = 0.0;  ///< penetration of that contact (−mjContact::dist) [m]
    /// Deepest penetration of a foot geom on the same body as robot_geom into other_geom at this instant
    /// [m], or −1 if that foot does not touch other_geom (or robot_geom's body has no foot).
    double foot_depth_m = -1.0;
  };
  BodyContact bodyContact() const;
  /// Positions of the four foot geoms in W [m], legs in the order LF, RF, LH, RH.
  std::array<Eigen::Vector3d, 4> footPositions() const;
  /// Height of the base origin above the terrain below it [m] (baseHeightAboveTerrain).
  double heightAboveTerrain() const;
  /// Ground-truth base position (no drift) [m] and orientation.
  Eigen::Vector3d basePosition() const;
  Eigen::Matrix3d baseRotation() const;

  /// Number of MuJoCo warnings raised so far (sum over mjData.warning), and a description such as
  /// "mjWARN_CONTACTFULL x3" ("" if none).
  int warningCount() const;
  std::string warningText() const;

  const mjModel& model() const { return *scene_.model; }
  const mjData& data() const { return *d_; }
  mjData& data() { return *d_; }
  const SceneIndex& index() const { return scene_.index; }
  const SimScene& scene() const { return scene_; }
  const SimCoreConfig& config() const { return config_; }

 private:
  void applyActuatorLaw(DriveMode mode, const perceptive_lcm::joint_command_t& command);
  /// The foot geom on the same body as `geom` (the shank of its leg), or −1.
  int footOnBodyOf(int geom) const;
  /// Whether point p (W) lies inside the foot sphere on robot_geom's body (false if that body has none).
  bool insideOwnFoot(int robot_geom, const mjtNum* p) const;

  SimScene scene_;
  SimCoreConfig config_;
  MjDataPtr d_;
  double period_s_ = 0.0;
  int substeps_ = 0;
  std::int64_t tick_ = 0;
  bool has_command_ = false;
  perceptive_lcm::joint_command_t command_{};
  double command_receive_s_ = 0.0;
  // Command latency: the latest command at the start of each of the last kMaxCommandLatency + 1 steps.
  struct Delayed {
    bool has = false;
    perceptive_lcm::joint_command_t command{};
    double receive_s = 0.0;
  };
  std::array<Delayed, SimCoreConfig::kMaxCommandLatency + 1> history_{};
  std::array<double, 12> tau_applied_{};  // actuator lag state [N·m]
  bool was_command_fed_ = false;
  int watchdog_trips_ = 0;
  DriveMode last_mode_ = DriveMode::kNoCommandDamping;
};

}  // namespace perceptive::sim
