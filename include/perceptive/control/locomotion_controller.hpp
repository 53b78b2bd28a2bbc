#pragma once
/// \file
/// LocomotionController: the paper's locomotion stack as one Controller (Fig. 2; blind trot of footnote 4
/// until the map-dependent parts arrive). Each tick, in this order (each a stage of the StageTimer hook):
///  1. "schedule": contact schedule advanced to the state's time (ContactSchedule, Sec. V-A); contact
///     state from the schedule, plus early touch-down: a swinging leg whose measured contact flag is set
///     after `early_touchdown_min_phase` of its swing is treated as grounded for the rest of that swing;
///     late touch-down: a leg without measured contact at its scheduled touch-down keeps moving straight
///     down (swing task, not a stance constraint) until contact or late_touchdown_max_s.
///  2. "footholds": control frame C from the terrain plane of the stance feet (Sec. IV-A), smoothed
///     command twist, nominal footholds of eq. (12) with the eq. (4) velocity feedback (nominal_foothold
///     .hpp) for every leg, optionally replaced by a FootholdProvider (the seam of the batch search, #9);
///     foothold height from the terrain if one is given, else from the control plane (blind). A grounded
///     leg's foothold (used by the ZMP plan for its next stance) takes eq. (1)'s swinging-case times as if
///     it already swung: t_lift-off = t until stance + the gait's stance duration (the paper's grounded
///     case, t until swing, would put the foot under the thigh's mid-swing position instead).
///  3. "plan": ZMP COM plan hand-off. Every plan_every_n_ticks the support phases over the horizon are
///     built from the schedule and footholds (buildSupportPhases) into a request; in kSynchronous mode the
///     tick solves it itself (deterministic lockstep; Ipopt allocates then), in kExternal mode it only
///     publishes the request and planOnce(), called by the app's planner thread, solves it. The tick then
///     samples the latest accepted plan without waiting. A plan that is missing, older than
///     max_plan_age_s, ends before now + 0.05 s or deviates more than max_plan_deviation_m from the
///     measured COM is not used: the fallback COM reference (a point that moves with the commanded
///     velocity and relaxes toward the centroid of the stance feet with time constant
///     fallback_time_constant_s) is, and the tick is counted in LocomotionCounters::fallback_ticks.
///  4. "swing": per swinging leg a SwingTrajectory started at lift-off and re-planned every tick toward the
///     (moving) foothold, aimed touchdown_penetration_m below it so the foot reaches the ground on time
///     (the early touch-down rule then stands it); eq. (13)–(14) swing-over heights feed
///     ContactSchedule::adaptSwing. Blind: the apex clears an assumed blind_obstacle_height_m.
///  5. "wbc": torso reference (plan COM + measured COM→base offset in xy; base height nominal_height_m
///     above the control plane; orientation from the torso plane of Sec. V-C with the yaw of the integrated
///     command) and the WholeBodyController (friction cones along world z in blind mode, along the terrain
///     normal at each foot when `terrain_normals`).
///  6. "impedance": joint impedance eq. (15) around IK references (JointImpedance), on/off from config.
/// Start-up: reset() starts a StandController ramp (stand_up_duration_s) to the standing pose; the WBC
/// then takes over standing; after settle_duration_s the gait starts when the command is non-zero and
/// stops (all feet down) when it returns to zero.
///
/// Real time: all buffers are sized at construction; update() never throws and, in kExternal planning
/// mode, never allocates. It never blocks: the plan exchanges are lock-free triple buffers.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/control/joint_impedance.hpp"
#include "perceptive/control/locomotion_planning.hpp"
#include "perceptive/control/stage_timer.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/control/wbc.hpp"
#include "perceptive/foothold/nominal_foothold.hpp"
#include "perceptive/gait/contact_schedule.hpp"
#include "perceptive/gait/gait_pattern.hpp"
#include "perceptive/gait/swing_trajectory.hpp"
#include "perceptive/map/analytic_terrain.hpp"
#include "perceptive/map/terrain.hpp"
#include "perceptive/model/robot_model.hpp"
#include "perceptive/planning/com_plan.hpp"
#include "perceptive/planning/terrain_plane.hpp"
#include "perceptive/planning/zmp_planner.hpp"

namespace perceptive {

/// What a FootholdProvider sees for one leg (world frame W).
struct FootholdQuery {
  Leg leg = Leg::LF;
  double t_s = 0.0;                  ///< controller time [s]
  bool swinging = false;             ///< the leg swings now (else: the foothold of its next swing)
  NominalFoothold nominal;           ///< eq. (12) nominal foothold and its parts
  Eigen::Vector3d p_W_stance = Eigen::Vector3d::Zero();  ///< previous / current stance foot [m]
  std::array<Eigen::Vector3d, kNumLegs> p_W_stance_all{};  ///< stance feet of all legs [m]
};

/// The input seam of the footholds: the batch search of #9 implements it. Called from update() for each
/// leg every tick: must not allocate, block or throw.
class FootholdProvider {
 public:
  virtual ~FootholdProvider() = default;
  /// Writes the foothold to use (foot point, W [m]) and returns true; returns false to keep the nominal one.
  virtual bool selectFoothold(const FootholdQuery& query, Eigen::Vector3d& p_W_foothold) noexcept = 0;
};

/// How the ZMP planner is run.
enum class PlanningMode : std::uint8_t {
  kSynchronous,  ///< the tick solves every plan_every_n_ticks (lockstep, deterministic)
  kExternal,     ///< the tick publishes requests; the app calls planOnce() from its own thread
};

/// Parameters of the LocomotionController beyond the configuration files.
struct LocomotionControllerParams {
  std::string gait = "trot";           ///< name of the gait in the gaits list
  double stand_up_duration_s = 1.0;    ///< StandController ramp after reset [s], > 0
  double settle_duration_s = 0.5;      ///< WBC standing before the gait may start [s], >= 0
  PlanningMode planning = PlanningMode::kSynchronous;
  int plan_every_n_ticks = 8;          ///< request period in ticks (8 at 400 Hz = 50 Hz), >= 1
  double max_plan_age_s = 0.3;         ///< a plan older than this is stale [s], > 0
  double max_plan_deviation_m = 0.15;  ///< plan COM farther than this from the measured COM is rejected [m]
  double plan_merge_s = 0.005;         ///< support-phase boundaries closer than this are merged [s], > 0
  double max_linear_acceleration_mps2 = 1.0;  ///< command smoothing [m/s²], > 0
  double max_yaw_acceleration_radps2 = 2.0;   ///< command smoothing [rad/s²], > 0
  double stop_threshold = 0.02;        ///< |command| (m/s and rad/s summed) below which the gait stops
  double fallback_time_constant_s = 0.5;  ///< fallback COM relaxation toward the stance centroid [s], > 0
  double max_yaw_lead_rad = 0.3;       ///< integrated yaw target kept within this of the measured yaw
  bool terrain_normals = false;        ///< friction cones along terrain normals (perceptive) or world z
  bool early_touchdown = true;         ///< use measured contact flags for early touch-down
  double early_touchdown_min_phase = 0.6;  ///< swing phase after which a contact flag counts
  /// Late touch-down: a leg without a measured contact at its scheduled touch-down keeps swinging straight
  /// down at late_touchdown_speed_mps until contact, for at most late_touchdown_max_s [s], then stands.
  bool late_touchdown = false;
  double late_touchdown_max_s = 0.1;
  double late_touchdown_speed_mps = 0.2;
  double foot_point_height_m = 0.0075;     ///< foot point above the terrain surface in contact [m]
  /// The swing aims this far below the foothold height [m], >= 0, so that the foot reaches the ground by
  /// the scheduled touch-down despite tracking lag (the early touch-down rule catches the contact).
  double touchdown_penetration_m = 0.015;
  /// Blind mode (no terrain): the swing assumes an obstacle this high above the higher end point [m], >= 0
  /// (the apex is then max(this + swing.obstacle_clearance_m, swing.apex_height_m) above it).
  double blind_obstacle_height_m = 0.08;
  /// Apex time as a fraction of the swing, in (0, 1) (SwingTrajectoryParams::apex_fraction).
  double swing_apex_fraction = 0.4;
  double kd_damping = 5.0;             ///< damping gain of the safe command [N·m·s/rad]
};

/// Counts kept by the controller (reported by the app next to the ControlStatus counts).
struct LocomotionCounters {
  std::uint64_t ticks = 0;             ///< update() calls
  std::uint64_t stand_up_ticks = 0;    ///< ticks of the StandController ramp
  std::uint64_t walking_ticks = 0;     ///< ticks with the gait running (schedule not standing)
  std::uint64_t plan_requests = 0;     ///< requests built
  std::uint64_t plans_solved = 0;      ///< accepted solves (kSolved)
  std::uint64_t plans_failed = 0;      ///< solves with any other status
  std::uint64_t plans_infeasible = 0;  ///< of those: kInfeasible (e.g. current ZMP outside the first region)
  std::uint64_t plan_zmp_projections = 0;  ///< requests whose initial ZMP was projected into the first region
  std::uint64_t plan_ticks = 0;        ///< ticks that used a ZMP plan
  std::uint64_t fallback_ticks = 0;    ///< ticks on the fallback COM reference (no/stale/rejected plan)
  std::uint64_t plan_stale = 0;        ///< of those: a plan existed but was too old / too short
  std::uint64_t plan_deviating = 0;    ///< of those: a plan existed but deviated from the measured COM
  std::uint64_t wbc_lower_level_failures = 0;  ///< kLevel2Failed / kLevel3Failed (output still applied)
  std::uint64_t wbc_failures = 0;      ///< kLevel1Infeasible / kInvalidInput (held torques applied)
  std::uint64_t early_touchdowns = 0;  ///< swings ended early by a measured contact
  std::uint64_t touchdowns = 0;        ///< scheduled, early or late touch-downs
  std::uint64_t late_touchdowns = 0;   ///< scheduled touch-downs without measured contact (kept swinging down)
  std::uint64_t late_touchdown_timeouts = 0;  ///< of those: no contact within late_touchdown_max_s
  /// Sum over touch-downs of the measured foot minus its swing target at that instant (W, [m]): the
  /// mean is the foothold tracking bias of the swing.
  Eigen::Vector3d sum_touchdown_error = Eigen::Vector3d::Zero();
  std::uint64_t invalid_states = 0;    ///< non-finite or implausible states (damping)
  std::uint64_t ik_unreachable = 0;    ///< leg-ticks whose impedance IK target was out of reach
  /// Sums over walking ticks of the measured base velocity in C (x, y) and yaw rate, and of the command
  /// (velocity tracking figures = sums / walking_ticks).
  Eigen::Vector3d sum_measured_twist = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_commanded_twist = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_reference_velocity = Eigen::Vector3d::Zero();  ///< COM reference velocity in C (x, y, 0)
  double sum_reference_lead_m = 0.0;  ///< COM reference minus measured COM along x_C [m]
  Eigen::Vector3d sum_abs_twist_error = Eigen::Vector3d::Zero();
};

/// The locomotion controller (see the file comment).
class LocomotionController final : public Controller, public StageTimedController {
 public:
  /// Phases of the controller.
  enum class Phase : std::uint8_t { kStandUp, kBalance };

  /// Builds everything once. `model` is copied. `terrain` (may be null) is referenced and must outlive the
  /// controller: null means blind (foothold heights from the control plane, swing apex above the higher
  /// end point); otherwise foothold heights and swing obstacles come from it.
  /// \throws ConfigError if the gait `params.gait` is not in `gaits` or invalid, or a parameter is out of
  ///   range (the message names it); ModelError never (the model is already built).
  LocomotionController(const RobotModel& model, const RobotConfig& robot, const ControllerConfig& config,
                       const std::vector<GaitPattern>& gaits, const FootholdConfig& foothold,
                       const Terrain* terrain, const LocomotionControllerParams& params = {});
  ~LocomotionController() override;
  LocomotionController(const LocomotionController&) = delete;
  LocomotionController& operator=(const LocomotionController&) = delete;

  void reset(const RobotState& state) noexcept override;
  /// One tick (file comment). Returns kOk, kSolverFailed (WBC level 1 failed: the previous torques are
  /// held with the impedance) or kInvalidState (damping command).
  ControlStatus update(const RobotState& state, const OperatorCommand& command, JointCommand& out) noexcept override;
  /// Registers "schedule", "footholds", "plan", "swing", "wbc", "impedance".
  void attachStageTimer(StageTimer& timer) override;

  /// The foothold seam: `provider` (may be null: nominal footholds) must outlive its use. Not thread-safe
  /// with update(); set it between ticks.
  void setFootholdProvider(FootholdProvider* provider) noexcept { provider_ = provider; }

  /// Result of planOnce().
  enum class PlanOnceResult : std::uint8_t { kNoRequest, kSolved, kFailed };
  /// kExternal mode, planner thread: solves the latest request not solved yet and publishes an accepted
  /// plan to the tick. Blocking (Ipopt); returns kNoRequest at once if there is nothing new. Exactly one
  /// thread may call it. Never throws.
  PlanOnceResult planOnce() noexcept;
  /// Asks a running planOnce() to stop (ZmpPlanner::requestStop). Thread-safe.
  void requestPlannerStop() noexcept;

  /// Counters (read them between ticks or after the loop stopped). plans_solved / plans_failed are
  /// maintained by the planning thread in kExternal mode (relaxed atomics copied here on each tick).
  const LocomotionCounters& counters() const { return counters_; }
  Phase phase() const { return phase_; }
  const ContactSchedule& schedule() const { return schedule_; }
  /// Footholds in use (foot points, W [m]); for swinging legs the current swing target.
  const std::array<Eigen::Vector3d, kNumLegs>& footholds() const { return p_W_foothold_; }
  /// Nominal footholds of the last tick (eq. 12).
  const std::array<NominalFoothold, kNumLegs>& nominalFootholds() const { return nominal_; }
  /// Contact state used by the last tick (schedule + early touch-down).
  const std::array<bool, kNumLegs>& contactState() const { return contact_; }
  /// Last support-phase sequence built for a request.
  const SupportPhaseSequence& lastSupportPhases() const { return phases_; }
  /// COM reference of the last tick (plan or fallback) and whether it came from a plan.
  const ComSample& comReference() const { return com_ref_; }
  bool comReferenceFromPlan() const { return com_from_plan_; }
  /// Last WBC input/output.
  const WbcInput& wbcInput() const { return wbc_in_; }
  const WbcOutput& wbcOutput() const { return wbc_out_; }
  const LocomotionControllerParams& params() const { return params_; }
  const GaitPattern& gait() const { return gait_; }

 private:
  struct PlanRequestData {
    SupportPhaseSequence phases;
    double t_start_s = 0.0;
    Eigen::Vector2d p_com = Eigen::Vector2d::Zero(), v_com = Eigen::Vector2d::Zero(),
                    a_com = Eigen::Vector2d::Zero();
    Eigen::Vector2d v_C_des = Eigen::Vector2d::Zero();
    double wz_des = 0.0, yaw = 0.0, com_height = 0.5, plane_c = 0.0;
    std::uint64_t sequence = 0;
  };

  static bool isValid(const RobotState& s) noexcept;
  void enterBalance(const RobotState& s) noexcept;
  void writeDamping(JointCommand& out) const noexcept;
  void buildAndSendRequest(double t) noexcept;
  PlanOnceResult solveRequest(const PlanRequestData& r) noexcept;
  void computeComReference(double t, double dt) noexcept;

  // ---- model (immutable after construction) ----
  RobotModel model_;
  RobotConfig robot_;
  ControllerConfig config_;
  LocomotionControllerParams params_;
  GaitPattern gait_;
  NominalFootholdParams foothold_params_;
  const Terrain* terrain_;
  double dt_nominal_ = 0.0025;

  // ---- components ----
  RobotData data_;
  StandController stand_;
  ContactSchedule schedule_;
  std::array<SwingTrajectory, kNumLegs> swing_;
  TerrainPlaneEstimator planes_;
  WholeBodyController wbc_;
  JointImpedance impedance_;
  std::unique_ptr<ZmpPlanner> planner_;
  ZmpPlanRequest zmp_request_;  // planner side
  ComPlanExchange plan_exchange_;
  LatestExchange<PlanRequestData> request_exchange_;
  PlanRequestData request_;     // tick side scratch
  std::uint64_t last_solved_request_ = 0;  // planner side
  std::uint64_t request_sequence_ = 0;     // tick side
  std::atomic<std::uint64_t> plans_solved_{0};
  std::atomic<std::uint64_t> plans_failed_{0};
  std::atomic<std::uint64_t> plans_infeasible_{0};
  FootholdProvider* provider_ = nullptr;
  StageTimer* timer_ = nullptr;
  std::array<int, 6> stage_ids_{{-1, -1, -1, -1, -1, -1}};

  // ---- tick state ----
  Phase phase_ = Phase::kStandUp;
  bool reset_done_ = false;
  double t_reset_ = 0.0, t_prev_ = 0.0, t_balance_ = 0.0;
  std::uint64_t tick_in_balance_ = 0;
  Vector19d q_ = Vector19d::Zero();
  Vector18d v_ = Vector18d::Zero();
  Eigen::Vector3d cmd_ = Eigen::Vector3d::Zero();  // smoothed (vx, vy, wz)
  double yaw_ref_ = 0.0;
  double yaw_meas_ = 0.0;
  bool gait_requested_ = false;
  std::array<bool, kNumLegs> contact_{};
  std::array<bool, kNumLegs> early_{};
  std::array<bool, kNumLegs> late_{};
  std::array<double, kNumLegs> t_late_{};
  std::array<Eigen::Vector3d, kNumLegs> p_late_{};
  std::array<Eigen::Vector3d, kNumLegs> p_W_foothold_{};
  std::array<Eigen::Vector3d, kNumLegs> p_W_hold_{};  // stance foot hold points (touch-down positions)
  std::array<NominalFoothold, kNumLegs> nominal_{};
  SupportPhaseSequence phases_;
  ComSample com_ref_;
  bool com_from_plan_ = false;
  Eigen::Vector2d p_fallback_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d com_offset_ = Eigen::Vector3d::Zero();  // base - COM, world
  WbcInput wbc_in_;
  WbcOutput wbc_out_;
  JointImpedanceInput imp_in_;
  JointVector tau_hold_ = JointVector::Zero();
  LocomotionCounters counters_;
};

}  // namespace perceptive
