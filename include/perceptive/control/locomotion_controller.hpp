#pragma once
/// \file
/// LocomotionController: the paper's locomotion stack as one Controller (Fig. 2). Each tick first takes
/// the terrain snapshot of the tick from its TerrainSource (map/terrain_source.hpp; none: no map), then
/// runs, in this order, one method per stage, each inside its StageTimer stage:
///  1. "schedule": contact schedule advanced to the state's time (ContactSchedule, Sec. V-A); contact
///     state from the schedule, plus early touch-down: a swinging leg whose measured contact flag is set
///     after `early_touchdown_min_phase` of its swing is treated as grounded for the rest of that swing;
///     late touch-down: a leg without measured contact at its scheduled touch-down keeps moving straight
///     down (swing task, not a stance constraint) until contact or late_touchdown_max_s. The command
///     smoothing's target is first scaled down by the stance-reach speed limit (reach_limit_m, perceptive
///     pipeline) so that every stance leg can still reach its scheduled lift-off within reach_limit_m of
///     its hip.
///  2. "footholds": control frame C from the terrain plane of the stance feet (Sec. IV-A), smoothed
///     command twist, nominal footholds of eq. (12) with the eq. (4) velocity feedback (nominal_foothold
///     .hpp) for every leg; then, if a FootholdProvider is set (foothold/foothold_provider.hpp, the seam of
///     the batch search), one batch query for all legs, whose kOk results replace the nominal footholds
///     (any other status keeps the nominal one for that leg); foothold height from the terrain where it
///     is valid, else from the control plane. A grounded
///     leg's foothold (used by the ZMP plan for its next stance) takes eq. (1)'s swinging-case times as if
///     it already swung: t_lift-off = t until stance + the gait's stance duration (the paper's grounded
///     case, t until swing, would put the foot under the thigh's mid-swing position instead).
///  3. "plan": ZMP COM plan hand-off. Every plan_every_n_ticks the support phases over the horizon are
///     built from the schedule and footholds (buildSupportPhases) into a request, which the tick only
///     publishes (lock-free); it never solves. planOnce(), called by the app, solves the latest request
///     and publishes the plan: from a planner thread in real time, or between ticks in lockstep through
///     LockstepPlanner (the plan requested at tick k becomes usable at tick k + L, L modelling the real-time
///     planner's latency, so lockstep is deterministic and exercises the same hand-off). The tick samples
///     the latest accepted plan without waiting. A plan that is missing, older than
///     max_plan_age_s, ends before now + 0.05 s or deviates more than max_plan_deviation_m from the
///     measured COM is not used: the fallback COM reference (a point that moves with the commanded
///     velocity and relaxes toward the centroid of the stance feet with time constant
///     fallback_time_constant_s) is, and the tick is counted in LocomotionCounters::fallback_ticks.
///  4. "swing": per swinging leg a SwingTrajectory started at lift-off and re-planned every tick toward the
///     (moving) foothold, aimed touchdown_penetration_m below it so the foot reaches the ground on time
///     (the early touch-down rule then stands it). With gait_adaptation, the eq. (13) swing-over heights
///     (from the terrain, or without one from the two end points' heights) extend the swing by eq. (14)
///     (ContactSchedule::adaptSwing); the blind trot (footnote 4) has no gait adaptation. Without a
///     terrain the apex clears an assumed blind_obstacle_height_m; with one, h_obstacle of eq. (13), and
///     with swing_clearance the swing's shape (lift first / land last, gait/swing_clearance.hpp) is chosen
///     every tick from the terrain next to the path (swing.path_clearance).
///  5. "wbc": torso reference (plan COM + measured COM→base offset in xy; base height nominal_height_m
///     above the control plane; orientation from the torso plane of Sec. V-C with the yaw of the integrated
///     command) and the WholeBodyController (friction cones along the terrain normal at each foot when
///     `terrain_normals` and the terrain is valid there, else along world z).
///  6. "impedance": joint impedance eq. (15) around IK references (JointImpedance), on/off from config.
/// Start-up: reset() starts a StandController ramp (stand_up_duration_s) to the standing pose; the WBC
/// then takes over standing; after settle_duration_s the gait starts when the command is non-zero and
/// stops (all feet down) when it returns to zero.
///
/// Blind vs perceptive: the blind trot of the paper (footnote 4) is this controller with no terrain source,
/// terrain_normals and gait_adaptation off; the perceptive one has them on (config/controller.yaml).
///
/// Real time: all buffers are sized at construction; update() never throws, never allocates and never
/// blocks: the plan and terrain exchanges are lock-free triple buffers (common/latest_value.hpp).
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/common/latest_value.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/control/joint_impedance.hpp"
#include "perceptive/control/locomotion_planning.hpp"
#include "perceptive/control/stage_timer.hpp"
#include "perceptive/control/stand_controller.hpp"
#include "perceptive/control/wbc.hpp"
#include "perceptive/foothold/foothold_provider.hpp"
#include "perceptive/foothold/nominal_foothold.hpp"
#include "perceptive/gait/contact_schedule.hpp"
#include "perceptive/gait/gait_pattern.hpp"
#include "perceptive/gait/swing_clearance.hpp"
#include "perceptive/gait/swing_trajectory.hpp"
#include "perceptive/map/terrain.hpp"
#include "perceptive/map/terrain_source.hpp"
#include "perceptive/model/robot_model.hpp"
#include "perceptive/planning/com_plan.hpp"
#include "perceptive/planning/terrain_plane.hpp"
#include "perceptive/planning/zmp_planner.hpp"

namespace perceptive {

/// Parameters of the LocomotionController: the `locomotion` section of config/controller.yaml
/// (config/controller_config.hpp), so that every value is tuned in the file and loaded strictly.
using LocomotionControllerParams = LocomotionConfig;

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
  /// Plan latency: for each plan the tick sees for the first time, the ticks since the tick that
  /// requested it (round((t − plan start) / period)); histogram bins 0 .. kLatencyBins − 1, the last bin
  /// holding everything longer.
  static constexpr std::size_t kLatencyBins = 16;
  std::uint64_t plans_received = 0;
  std::array<std::uint64_t, kLatencyBins> plan_latency_ticks_histogram{};
  std::uint64_t plan_latency_ticks_max = 0;
  std::uint64_t terrain_ticks = 0;  ///< balance ticks that had a terrain from the TerrainSource
  std::uint64_t map_stale_ticks = 0;  ///< ticks whose terrain was older than max_map_age_s (run blind)
  /// Foothold provider: per status, the leg-ticks it returned that status for (index: FootholdStatus).
  std::array<std::uint64_t, kNumFootholdStatus> foothold_status_counts{};
  std::uint64_t foothold_provider_calls = 0;  ///< ticks the provider was called
  /// Leg-ticks whose kOk foothold (used) was the previous optimum kept by the provider because no candidate
  /// was feasible (FootholdBatchResult::kept_previous; counted in foothold_status_counts' "ok" as well).
  std::uint64_t foothold_kept_previous = 0;
  /// At each touch-down, the horizontal distance of the foothold the swing aimed at from the leg's nominal
  /// foothold of eq. (12) (both of the last tick the foothold was chosen): sum, maximum, and the number of
  /// touch-downs displaced by more than kDisplacedFootholdM (the foothold search moved the foot).
  static constexpr double kDisplacedFootholdM = 0.02;
  double sum_foothold_displacement_m = 0.0;
  double max_foothold_displacement_m = 0.0;
  std::uint64_t displaced_touchdowns = 0;
  /// Shaped swings (swing_clearance with a terrain): swings whose shape at lift-off was not the nominal
  /// one, split by side (a swing can count on both), and swing-ticks on which no shape of the family
  /// cleared the sampled terrain (the one with the largest margin was flown).
  std::uint64_t swings_started = 0;
  std::uint64_t swings_lift_first = 0;
  std::uint64_t swings_land_last = 0;
  std::uint64_t swing_ticks_unclear = 0;
  /// Balance ticks on which the leg-reach rule (torso.max_leg_extension_m) lowered the torso target.
  std::uint64_t torso_reach_ticks = 0;
  double max_torso_lowering_m = 0.0;  ///< largest lowering applied [m]
  /// Walking ticks on which the stance-reach speed limit (locomotion.reach_limit_m) lowered the
  /// commanded speed, and the lowest limit applied [m/s] (infinity if never).
  std::uint64_t reach_limited_ticks = 0;
  double min_reach_speed_mps = std::numeric_limits<double>::infinity();
};

/// The locomotion controller (see the file comment).
class LocomotionController final : public Controller, public StageTimedController {
 public:
  /// Phases of the controller.
  enum class Phase : std::uint8_t { kStandUp, kBalance };

  /// Builds everything once with the parameters `params` (the first form: config.locomotion). `model` is
  /// copied. No terrain source: the controller runs without a map until setTerrainSource().
  /// \throws ConfigError if the gait `params.gait` is not in `gaits` or invalid, or a parameter is out of
  ///   range (the message names it); ModelError never (the model is already built).
  LocomotionController(const RobotModel& model, const RobotConfig& robot, const ControllerConfig& config,
                       const std::vector<GaitPattern>& gaits, const FootholdConfig& foothold);
  LocomotionController(const RobotModel& model, const RobotConfig& robot, const ControllerConfig& config,
                       const std::vector<GaitPattern>& gaits, const FootholdConfig& foothold,
                       const LocomotionControllerParams& params);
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
  /// The terrain seam: update() takes the terrain of each tick from `source` (may be null: no terrain).
  /// `source` must outlive its use; set it between ticks.
  void setTerrainSource(TerrainSource* source) noexcept { terrain_source_ = source; }
  /// The terrain used by the last tick (nullptr: none). Valid until the next tick.
  const Terrain* terrain() const { return terrain_; }

  /// Result of planOnce().
  enum class PlanOnceResult : std::uint8_t { kNoRequest, kSolved, kFailed };
  /// The planner side (the app's planner thread, or between ticks in lockstep): solves the latest request
  /// not solved yet and publishes an accepted plan to the tick. Blocking (Ipopt, allocates); returns
  /// kNoRequest at once if there is nothing new. One thread at a time may call it. Never throws.
  PlanOnceResult planOnce() noexcept;
  /// Planner side: true if a request not solved yet is waiting (planOnce() would solve it). Never blocks.
  bool planRequestPending() noexcept;
  /// Asks a running planOnce() (or, if none runs, the next one) to stop (ZmpPlanner::requestStop): the
  /// app's wall-clock deadline. Thread-safe.
  void requestPlannerStop() noexcept;
  /// Withdraws a stop request that arrived after the solve it was meant for had ended. Thread-safe.
  void clearPlannerStop() noexcept;
  /// Number of plan requests the tick has published so far (tick side: read between ticks).
  std::uint64_t planRequestCount() const { return request_sequence_; }

  /// Counters (read them between ticks or after the loop stopped). plans_solved / plans_failed are
  /// maintained by the planner side (relaxed atomics copied here on each tick).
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
  /// The smoothed command (vx, vy, wz) of the last tick, after the stance-reach speed limit.
  const Eigen::Vector3d& smoothedCommand() const { return cmd_; }
  const RobotModel& model() const { return model_; }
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
  // The six stages of update(), in order (file comment).
  void stageSchedule(const RobotState& state, const OperatorCommand& command, double dt) noexcept;
  void limitSpeedByStanceReach(Eigen::Vector3d& goal) noexcept;
  void stageFootholds(const RobotState& state) noexcept;
  /// Touch-down counters of leg i: tracking error against `target`, foothold displacement from nominal.
  void countTouchdown(std::size_t i, const Eigen::Vector3d& target) noexcept;
  void stagePlan(double t, double dt) noexcept;
  void stageSwing(double t) noexcept;
  WbcStatus stageWbc(const RobotState& state, double dt) noexcept;
  ControlStatus stageImpedance(const RobotState& state, WbcStatus wbc_status, JointCommand& out) noexcept;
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
  double dt_nominal_ = 0.0025;

  // ---- components ----
  RobotData data_;
  StandController stand_;
  ContactSchedule schedule_;
  std::array<SwingTrajectory, kNumLegs> swing_;
  SwingClearanceParams clearance_;
  SwingEnvelope envelope_;  // scratch of stageSwing
  TerrainPlaneEstimator planes_;
  WholeBodyController wbc_;
  JointImpedance impedance_;
  std::unique_ptr<ZmpPlanner> planner_;
  ZmpPlanRequest zmp_request_;  // planner side
  ComPlanExchange plan_exchange_;
  LatestValue<PlanRequestData> request_exchange_;
  PlanRequestData request_;     // tick side scratch
  std::uint64_t last_solved_request_ = 0;  // planner side
  std::uint64_t request_sequence_ = 0;     // tick side
  std::atomic<std::uint64_t> plans_solved_{0};
  std::atomic<std::uint64_t> plans_failed_{0};
  std::atomic<std::uint64_t> plans_infeasible_{0};
  FootholdProvider* provider_ = nullptr;
  TerrainSource* terrain_source_ = nullptr;
  const Terrain* terrain_ = nullptr;  // this tick's snapshot
  FootholdBatchQuery foothold_query_;
  FootholdBatchResult foothold_result_;
  StageTimer* timer_ = nullptr;
  std::array<int, 7> stage_ids_{{-1, -1, -1, -1, -1, -1, -1}};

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
  std::array<bool, kNumLegs> have_foothold_{};  // p_W_foothold_ holds this leg's previous optimum
  std::array<Eigen::Vector3d, kNumLegs> torso_points_{};  // swinging legs' torso-plane points (blend)
  std::array<Eigen::Vector3d, kNumLegs> p_W_hold_{};  // stance foot hold points (touch-down positions)
  std::array<NominalFoothold, kNumLegs> nominal_{};
  SupportPhaseSequence phases_;
  ComSample com_ref_;
  bool com_from_plan_ = false;
  Eigen::Vector2d p_fallback_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d com_offset_ = Eigen::Vector3d::Zero();  // base - COM, world
  double w_downhill_ = 0.0;     // downhill weight of the control plane along the heading (stageWbc), [0, 1]
  double torso_lowering_ = 0.0;  // leg-reach lowering of the torso target (rate limited), [m] >= 0
  WbcInput wbc_in_;
  WbcOutput wbc_out_;
  JointImpedanceInput imp_in_;
  JointVector tau_hold_ = JointVector::Zero();
  LocomotionCounters counters_;
};

/// Lockstep plan scheduling (the app's side of the one planning path, without a thread): after tick k
/// publishes a plan request, planOnce() runs just before tick k + latency_ticks, so that plan becomes
/// usable exactly `latency_ticks` ticks after it was requested, as the real-time planner thread's plans do
/// on average (docs/results.md), and a trial stays deterministic for a seed. Call beforeTick() and
/// afterTick() around every update(). Not real-time safe (planOnce runs Ipopt): it runs between ticks.
class LockstepPlanner {
 public:
  /// \throws ConfigError unless 1 <= latency_ticks <= the controller's plan_every_n_ticks (a longer
  ///   latency would drop requests, which the lockstep model does not represent).
  LockstepPlanner(LocomotionController& controller, std::int64_t latency_ticks);
  void beforeTick() noexcept;
  void afterTick() noexcept;
  std::int64_t latencyTicks() const { return latency_; }

 private:
  LocomotionController& controller_;
  std::int64_t latency_;
  std::uint64_t seen_requests_ = 0;
  std::int64_t countdown_ = 0;  // ticks until the pending request is solved; 0: none pending
};

}  // namespace perceptive
