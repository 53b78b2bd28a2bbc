#include "perceptive/control/locomotion_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "perceptive/common/errors.hpp"
#include "perceptive/foothold/default_foot_vector.hpp"
#include "perceptive/gait/swing_over_height.hpp"

namespace perceptive {

namespace {

// kStageFootholdSearch: the provider's call inside kStageFootholds (the report's foothold_search_us).
enum Stage { kStageSchedule = 0, kStageFootholds, kStagePlan, kStageSwing, kStageWbc, kStageImpedance, kStageFootholdSearch };
constexpr const char* kStageNames[] = {"schedule", "footholds", "plan", "swing", "wbc", "impedance", "foothold_search"};

[[noreturn]] void throwParam(const char* name, const char* expected, double found) {
  std::ostringstream os;
  os << "LocomotionControllerParams." << name << ": expected " << expected << ", got " << found;
  throw ConfigError(os.str());
}

void validateParams(const LocomotionControllerParams& p) {
  auto positive = [](const char* name, double x) {
    if (!(std::isfinite(x) && x > 0.0)) throwParam(name, "a finite number > 0", x);
  };
  positive("stand_up_duration_s", p.stand_up_duration_s);
  if (!(std::isfinite(p.settle_duration_s) && p.settle_duration_s >= 0.0)) {
    throwParam("settle_duration_s", "a finite number >= 0", p.settle_duration_s);
  }
  if (p.plan_every_n_ticks < 1) throwParam("plan_every_n_ticks", "an integer >= 1", p.plan_every_n_ticks);
  positive("max_plan_age_s", p.max_plan_age_s);
  if (!(std::isfinite(p.max_map_age_s) && p.max_map_age_s >= 0.0)) {
    throwParam("max_map_age_s", "a finite number >= 0", p.max_map_age_s);
  }
  positive("max_plan_deviation_m", p.max_plan_deviation_m);
  positive("plan_merge_s", p.plan_merge_s);
  positive("max_linear_acceleration_mps2", p.max_linear_acceleration_mps2);
  positive("max_yaw_acceleration_radps2", p.max_yaw_acceleration_radps2);
  positive("fallback_time_constant_s", p.fallback_time_constant_s);
  positive("max_yaw_lead_rad", p.max_yaw_lead_rad);
  if (!(std::isfinite(p.stop_threshold) && p.stop_threshold >= 0.0)) {
    throwParam("stop_threshold", "a finite number >= 0", p.stop_threshold);
  }
  if (!(p.early_touchdown_min_phase >= 0.0 && p.early_touchdown_min_phase <= 1.0)) {
    throwParam("early_touchdown_min_phase", "a number in [0, 1]", p.early_touchdown_min_phase);
  }
  if (!(std::isfinite(p.foot_point_height_m))) throwParam("foot_point_height_m", "a finite number", p.foot_point_height_m);
  if (!(std::isfinite(p.blind_obstacle_height_m) && p.blind_obstacle_height_m >= 0.0)) {
    throwParam("blind_obstacle_height_m", "a finite number >= 0", p.blind_obstacle_height_m);
  }
  if (!(p.swing_apex_fraction > 0.0 && p.swing_apex_fraction < 1.0)) {
    throwParam("swing_apex_fraction", "a number in (0, 1)", p.swing_apex_fraction);
  }
  if (!(std::isfinite(p.touchdown_penetration_m) && p.touchdown_penetration_m >= 0.0)) {
    throwParam("touchdown_penetration_m", "a finite number >= 0", p.touchdown_penetration_m);
  }
  if (!(std::isfinite(p.late_touchdown_max_s) && p.late_touchdown_max_s >= 0.0)) {
    throwParam("late_touchdown_max_s", "a finite number >= 0", p.late_touchdown_max_s);
  }
  if (!(std::isfinite(p.late_touchdown_speed_mps) && p.late_touchdown_speed_mps >= 0.0)) {
    throwParam("late_touchdown_speed_mps", "a finite number >= 0", p.late_touchdown_speed_mps);
  }
  if (!(std::isfinite(p.late_touchdown_min_drop_m) && p.late_touchdown_min_drop_m >= 0.0)) {
    throwParam("late_touchdown_min_drop_m", "a finite number >= 0", p.late_touchdown_min_drop_m);
  }
  if (!(std::isfinite(p.kd_damping) && p.kd_damping >= 0.0)) throwParam("kd_damping", "a finite number >= 0", p.kd_damping);
}

const GaitPattern& findGait(const std::vector<GaitPattern>& gaits, const std::string& name) {
  for (const GaitPattern& g : gaits) {
    if (g.name == name) return g;
  }
  std::ostringstream os;
  os << "LocomotionController: gait '" << name << "' not found in the gait list (have:";
  for (const GaitPattern& g : gaits) os << " " << g.name;
  os << ")";
  throw ConfigError(os.str());
}

SwingTrajectoryParams swingParams(const SwingConfig& c, double apex_fraction) {
  SwingTrajectoryParams p;
  p.apex_fraction = apex_fraction;
  p.apex_height_m = c.apex_height_m;
  p.clearance_m = c.obstacle_clearance_m;
  p.touchdown_speed = c.touchdown_velocity_mps;
  return p;
}

SwingClearanceParams clearanceParams(const SwingConfig& c, const LocomotionControllerParams& l) {
  SwingClearanceParams p;
  const auto& q = c.path_clearance;
  p.path_clearance_m = q.clearance_m;
  p.window_m = q.window_m;
  p.lateral_m = q.lateral_m;
  p.endpoint_tolerance_m = q.endpoint_tolerance_m;
  p.foot_bottom_m = std::max(0.0, l.foot_point_height_m);
  p.xy_begin_max = q.xy_begin_max;
  p.apex_begin_min = q.apex_begin_min;
  p.xy_end_min = q.xy_end_min;
  p.apex_end_max = q.apex_end_max;
  p.levels = q.levels;
  validateSwingClearanceParams(p, l.swing_apex_fraction);
  return p;
}

ContactScheduleParams scheduleParams(const FootholdConfig& f) {
  ContactScheduleParams p;
  p.obstacle_gain_s_per_m = f.k_o;  // eq. (14)
  return p;
}

ZmpPlannerParams plannerParams(const ZmpConfig& z) {
  ZmpPlannerParams p;
  p.max_phases = ComPlan::kMaxPhases;
  p.samples_per_phase = static_cast<std::size_t>(std::max<std::int64_t>(2, z.samples_per_phase));
  p.margin_m = z.support_margin_m;
  p.line_tolerance_m = z.line_tolerance_m;
  p.w_acc = z.acceleration_weight;
  p.w_path = z.path_weight;
  p.max_iterations = static_cast<int>(z.max_iterations);
  // Ipopt's max_cpu_time counts the whole process's CPU time, so it is only a backstop here (and must
  // never cut a lockstep solve short depending on load). The real-time deadline, zmp.max_wall_time_s, is
  // a wall-clock one enforced by the app through requestPlannerStop().
  p.max_cpu_time_s = 1.0;
  return p;
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double approach(double x, double target, double max_step) {
  const double d = target - x;
  return x + std::clamp(d, -max_step, max_step);
}

}  // namespace

LocomotionController::LocomotionController(const RobotModel& model, const RobotConfig& robot,
                                           const ControllerConfig& config, const std::vector<GaitPattern>& gaits,
                                           const FootholdConfig& foothold)
    : LocomotionController(model, robot, config, gaits, foothold, config.locomotion) {}

LocomotionController::LocomotionController(const RobotModel& model, const RobotConfig& robot,
                                           const ControllerConfig& config, const std::vector<GaitPattern>& gaits,
                                           const FootholdConfig& foothold, const LocomotionControllerParams& params)
    : model_(model),
      robot_(robot),
      config_(config),
      params_((validateParams(params), params)),
      gait_(findGait(gaits, params.gait)),
      foothold_params_(makeNominalFootholdParams(config.torso)),
      dt_nominal_(1.0 / config.control_rate_hz),
      data_(model_),
      stand_(model_, robot, [&] {
        StandControllerParams sp;
        sp.ramp_duration_s = params.stand_up_duration_s;
        sp.kd_damping = params.kd_damping;
        return sp;
      }()),
      schedule_(scheduleParams(foothold)),
      swing_{{SwingTrajectory(swingParams(config.swing, params.swing_apex_fraction)), SwingTrajectory(swingParams(config.swing, params.swing_apex_fraction)),
              SwingTrajectory(swingParams(config.swing, params.swing_apex_fraction)), SwingTrajectory(swingParams(config.swing, params.swing_apex_fraction))}},
      clearance_(clearanceParams(config.swing, params)),
      wbc_(model_, makeWbcParams(config, robot)),
      impedance_(model_, makeJointImpedanceParams(config.impedance, config.wbc.joint_damping_feedforward
                                                                        ? robot.joint_damping_Nms_per_rad
                                                                        : std::array<double, kJointsPerLeg>{})),
      planner_(std::make_unique<ZmpPlanner>(plannerParams(config.zmp))),
      zmp_request_(ComPlan::kMaxPhases) {
  validateGaitPattern(gait_, "gaits");
  validateNominalFootholdParams(foothold_params_);
  if (!(config.torso.nominal_height_m > 0.0)) throwParam("torso.nominal_height_m", "> 0", config.torso.nominal_height_m);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    p_W_foothold_[i].setZero();
    p_W_hold_[i].setZero();
    wbc_in_.p_WF_des[i].setZero();
    wbc_in_.v_WF_des[i].setZero();
    wbc_in_.a_WF_des[i].setZero();
  }
  contact_.fill(true);
  early_.fill(false);
  late_.fill(false);
  have_foothold_.fill(false);
  for (auto& p : p_late_) p.setZero();
}

LocomotionController::~LocomotionController() = default;

void LocomotionController::attachStageTimer(StageTimer& timer) {
  timer_ = &timer;
  for (std::size_t k = 0; k < stage_ids_.size(); ++k) stage_ids_[k] = timer.addStage(kStageNames[k]);
}

bool LocomotionController::isValid(const RobotState& s) noexcept {
  if (!std::isfinite(s.t_s) || !s.p_WB.allFinite() || !s.q_WB.coeffs().allFinite() || !s.v_WB_W.allFinite() ||
      !s.w_WB_B.allFinite() || !s.q_j.allFinite() || !s.qd_j.allFinite()) {
    return false;
  }
  const double n = s.q_WB.norm();
  return n >= 0.5 && n <= 2.0;
}

void LocomotionController::writeDamping(JointCommand& out) const noexcept {
  out.mode = JointCommand::Mode::kDamping;
  out.q_des.setZero();
  out.qd_des.setZero();
  out.tau_ff.setZero();
  out.kp.setZero();
  out.kd.setConstant(params_.kd_damping);
}

void LocomotionController::reset(const RobotState& state) noexcept {
  stand_.reset(state);
  phase_ = Phase::kStandUp;
  reset_done_ = std::isfinite(state.t_s);
  t_reset_ = t_prev_ = state.t_s;
  schedule_ = ContactSchedule(schedule_.params(), std::isfinite(state.t_s) ? state.t_s : 0.0);
  tau_hold_ = stand_.standingTorques();
  cmd_.setZero();
  contact_.fill(true);
  early_.fill(false);
  late_.fill(false);
}

void LocomotionController::enterBalance(const RobotState& s) noexcept {
  phase_ = Phase::kBalance;
  t_balance_ = s.t_s;
  tick_in_balance_ = 0;
  torso_lowering_ = 0.0;
  const Eigen::Matrix3d& R = data_.R_WB;
  yaw_ref_ = std::atan2(R(1, 0), R(0, 0));
  planes_ = TerrainPlaneEstimator(data_.p_WF);
  planes_.updateControlPlane(contact_, data_.p_WF);
  planes_.updateTorsoPlane(contact_, data_.p_WF, data_.p_WF);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    p_W_hold_[i] = data_.p_WF[i];
    p_W_foothold_[i] = data_.p_WF[i];
  }
  have_foothold_.fill(false);
  p_fallback_ = data_.com_W.head<2>();
  com_ref_.p_W = data_.com_W;
  com_ref_.v_W.setZero();
  com_ref_.a_W.setZero();
  com_from_plan_ = false;
  schedule_ = ContactSchedule(schedule_.params(), s.t_s);
  gait_requested_ = false;
  cmd_.setZero();
}

void LocomotionController::buildAndSendRequest(double t) noexcept {
  PlanRequestData& r = request_;
  std::array<Eigen::Vector3d, kNumLegs> stance;
  for (std::size_t i = 0; i < kNumLegs; ++i) stance[i] = planes_.stanceFoot(static_cast<Leg>(i));
  const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
  const Eigen::Vector3d step = R_WC * Eigen::Vector3d(cmd_.x(), cmd_.y(), 0.0) * gait_.cycle_s;
  buildSupportPhases(schedule_, gait_.cycle_s, stance, p_W_foothold_, step, config_.zmp.horizon_s,
                     params_.plan_merge_s, r.phases);
  r.t_start_s = t;
  if (com_from_plan_) {
    r.p_com = com_ref_.p_W.head<2>();
    r.v_com = com_ref_.v_W.head<2>();
    r.a_com = com_ref_.a_W.head<2>();
  } else {
    r.p_com = data_.com_W.head<2>();
    r.v_com = data_.vcom_W.head<2>();
    r.a_com.setZero();
  }
  // The planner requires the current ZMP (p − h/g p̈, flat model) inside the first support region. The
  // initial acceleration is the least trustworthy part of the state (measured: noisy; from the previous
  // plan: planned for the previous support geometry), so it is the one adjusted: the ZMP is projected
  // onto the first region (alternating projections onto its rows, 2 mm inside) and p̈ follows from it.
  const double g = -model_.options().gravity.z();
  const double h = std::max(0.1, data_.com_W.z() - planes_.controlPlane().height(data_.com_W.x(), data_.com_W.y()));
  if (r.phases.size > 0) {
    SupportRegion region;
    if (computeSupportRegion(r.phases.phases[0], config_.zmp.support_margin_m, config_.zmp.line_tolerance_m, 0.0,
                             0.0, region) &&
        region.kind != SupportRegion::Kind::kNone) {
      Eigen::Vector2d zmp = r.p_com - h / g * r.a_com;
      const Eigen::Vector2d zmp0 = zmp;
      for (int pass = 0; pass < 20; ++pass) {
        for (std::size_t k = 0; k < region.num_rows; ++k) {
          const double inset = 0.002;
          double lo = region.lo[k] + inset, hi = region.b[k] - inset;
          if (lo > hi) lo = hi = 0.5 * (region.lo[k] + region.b[k]);
          const double val = region.n[k].dot(zmp);
          const double c = std::clamp(val, lo, hi);
          zmp += (c - val) * region.n[k];
        }
      }
      if ((zmp - zmp0).squaredNorm() > 0.0) {
        r.a_com = g / h * (r.p_com - zmp);
        ++counters_.plan_zmp_projections;
      }
    }
  }
  r.v_C_des = cmd_.head<2>();
  r.wz_des = cmd_.z();
  r.yaw = yaw_meas_;
  r.com_height = h;
  r.plane_c = planes_.controlPlane().c;
  r.sequence = ++request_sequence_;
  phases_ = r.phases;
  ++counters_.plan_requests;
  request_exchange_.publish(r);
}

LocomotionController::PlanOnceResult LocomotionController::solveRequest(const PlanRequestData& r) noexcept {
  ZmpPlanRequest& z = zmp_request_;
  z.phases.clear();
  for (std::size_t k = 0; k < r.phases.size; ++k) z.phases.push_back(r.phases.phases[k]);  // within capacity
  z.t_start_s = r.t_start_s;
  z.p_W_com_xy = r.p_com;
  z.v_W_com_xy = r.v_com;
  z.a_W_com_xy = r.a_com;
  z.v_C_des_xy = r.v_C_des;
  z.wz_des = r.wz_des;
  z.yaw_WC = r.yaw;
  z.com_height_m = r.com_height;
  z.gravity_mps2 = -model_.options().gravity.z();
  z.terrain_a = 0.0;
  z.terrain_b = 0.0;
  z.terrain_c = r.plane_c;
  const ZmpPlanStatus status = planner_->solveAndPublish(z, plan_exchange_);
  if (status == ZmpPlanStatus::kSolved) {
    plans_solved_.fetch_add(1, std::memory_order_relaxed);
    return PlanOnceResult::kSolved;
  }
  plans_failed_.fetch_add(1, std::memory_order_relaxed);
  if (status == ZmpPlanStatus::kInfeasible) plans_infeasible_.fetch_add(1, std::memory_order_relaxed);
  return PlanOnceResult::kFailed;
}

LocomotionController::PlanOnceResult LocomotionController::planOnce() noexcept {
  const PlanRequestData* r = request_exchange_.latest();
  if (r == nullptr || r->sequence == last_solved_request_) return PlanOnceResult::kNoRequest;
  last_solved_request_ = r->sequence;
  return solveRequest(*r);
}

bool LocomotionController::planRequestPending() noexcept {
  const PlanRequestData* r = request_exchange_.latest();
  return r != nullptr && r->sequence != last_solved_request_;
}

void LocomotionController::requestPlannerStop() noexcept { planner_->requestStop(); }

void LocomotionController::clearPlannerStop() noexcept { planner_->clearStopRequest(); }

void LocomotionController::computeComReference(double t, double dt) noexcept {
  bool fresh = false;
  const ComPlan* plan = plan_exchange_.latest(&fresh);
  if (fresh && plan != nullptr) {
    // Latency of the hand-off: ticks from the requesting tick (the plan's start time) to this one.
    const double ticks = std::max(0.0, std::round((t - plan->startTime()) / dt_nominal_));
    const auto n = static_cast<std::uint64_t>(ticks);
    ++counters_.plans_received;
    ++counters_.plan_latency_ticks_histogram[std::min<std::size_t>(n, LocomotionCounters::kLatencyBins - 1)];
    counters_.plan_latency_ticks_max = std::max(counters_.plan_latency_ticks_max, n);
  }
  bool use = false;
  ComSample s;
  if (plan != nullptr && !plan->empty()) {
    const double age = t - plan->startTime();
    if (age < -1e-9 || age > params_.max_plan_age_s || plan->endTime() < t + 0.05) {
      ++counters_.plan_stale;
    } else {
      s = plan->evaluate(t);
      if ((s.p_W.head<2>() - data_.com_W.head<2>()).norm() > params_.max_plan_deviation_m || !s.p_W.allFinite() ||
          !s.v_W.allFinite() || !s.a_W.allFinite()) {
        ++counters_.plan_deviating;
      } else {
        use = true;
      }
    }
  }
  if (use) {
    com_ref_ = s;
    p_fallback_ = s.p_W.head<2>();
    ++counters_.plan_ticks;
  } else {
    // Fallback: moves with the commanded velocity, relaxes toward the centroid of the stance feet.
    const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
    const Eigen::Vector2d v_des = (R_WC * Eigen::Vector3d(cmd_.x(), cmd_.y(), 0.0)).head<2>();
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < kNumLegs; ++i) centroid += 0.25 * planes_.stanceFoot(static_cast<Leg>(i)).head<2>();
    const double tau = params_.fallback_time_constant_s;
    p_fallback_ += v_des * dt + (dt / (tau + dt)) * (centroid - p_fallback_);
    com_ref_.p_W << p_fallback_, data_.com_W.z();
    com_ref_.v_W << v_des, 0.0;
    com_ref_.a_W.setZero();
    ++counters_.fallback_ticks;
  }
  com_from_plan_ = use;
}

ControlStatus LocomotionController::update(const RobotState& state, const OperatorCommand& command,
                                           JointCommand& out) noexcept {
  ++counters_.ticks;
  if (!isValid(state)) {
    ++counters_.invalid_states;
    writeDamping(out);
    return ControlStatus::kInvalidState;
  }
  if (!reset_done_) reset(state);
  const double t = state.t_s;
  double dt = t - t_prev_;
  if (!(dt >= 0.0) || dt > 0.1) dt = dt_nominal_;
  t_prev_ = t;

  // The terrain snapshot of this tick (the seam of map/terrain_source.hpp), taken once per tick so that
  // every stage sees the same map even while the app publishes a new one.
  terrain_ = terrain_source_ != nullptr ? terrain_source_->acquire() : nullptr;
  // A map older than max_map_age_s (the mapper stopped, or its clouds stopped) is not used: this tick runs
  // blind (issue #15). A source without stamps (NaN) is never stale.
  if (terrain_ != nullptr && params_.max_map_age_s > 0.0) {
    const double age = t - terrain_source_->acquiredStampS();
    if (age > params_.max_map_age_s) {
      terrain_ = nullptr;
      ++counters_.map_stale_ticks;
    }
  }

  if (phase_ == Phase::kStandUp) {
    if (t - t_reset_ < params_.stand_up_duration_s) {
      ++counters_.stand_up_ticks;
      return stand_.update(state, command, out);
    }
  }

  // Generalised coordinates and all model terms of this tick.
  q_.head<3>() = state.p_WB;
  const Eigen::Quaterniond qn = state.q_WB.normalized();
  q_(3) = qn.w();
  q_(4) = qn.x();
  q_(5) = qn.y();
  q_(6) = qn.z();
  q_.tail<12>() = state.q_j;
  v_.head<3>() = state.v_WB_W;
  v_.segment<3>(3) = state.w_WB_B;
  v_.tail<12>() = state.qd_j;
  computeAllTerms(model_, data_, q_, v_);
  yaw_meas_ = std::atan2(data_.R_WB(1, 0), data_.R_WB(0, 0));
  if (phase_ == Phase::kStandUp) enterBalance(state);
  ++tick_in_balance_;
  if (terrain_ != nullptr) ++counters_.terrain_ticks;

  {
    ScopedStage stage(timer_, stage_ids_[kStageSchedule]);
    stageSchedule(state, command, dt);
  }
  {
    ScopedStage stage(timer_, stage_ids_[kStageFootholds]);
    stageFootholds(state);
  }
  {
    ScopedStage stage(timer_, stage_ids_[kStagePlan]);
    stagePlan(t, dt);
  }
  {
    ScopedStage stage(timer_, stage_ids_[kStageSwing]);
    stageSwing(t);
  }
  WbcStatus wbc_status;
  {
    ScopedStage stage(timer_, stage_ids_[kStageWbc]);
    wbc_status = stageWbc(state, dt);
  }
  ScopedStage stage(timer_, stage_ids_[kStageImpedance]);
  return stageImpedance(state, wbc_status, out);
}

// Stance-reach speed limit (see LocomotionConfig::reach_limit_m). For stance leg i with hip h and foot f
// (now), the hip moving by s along the commanded direction u keeps |h + s u − f| <= l while
// (d_u + s)² <= l² − d_⊥² − d_z², d = h − f split into d_u = d_xy·u, d_⊥ and d_z; so s_i = sqrt(l² − d_⊥² −
// d_z²) − d_u of travel is left, to be spread over τ_i, the time to the leg's scheduled lift-off.
void LocomotionController::limitSpeedByStanceReach(Eigen::Vector3d& goal) noexcept {
  const double l = params_.reach_limit_m;
  const double speed = goal.head<2>().norm();
  if (!(l > 0.0) || schedule_.isStanding() || !(speed > 0.0)) return;
  const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
  Eigen::Vector2d u = (R_WC * Eigen::Vector3d(goal.x(), goal.y(), 0.0)).head<2>();
  if (!(u.norm() > 1e-9)) return;
  u.normalize();
  double cap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    if (!schedule_.inContact(leg)) continue;
    const double tau = schedule_.timeUntilSwing(leg);
    if (!(tau > 1e-3) || tau >= ContactSchedule::kNever) continue;
    const Eigen::Vector3d d = data_.p_WL[bodyIndex(leg, 1)] - data_.p_WF[i];
    const double d_u = d.head<2>().dot(u);
    const double d_perp2 = std::max(0.0, d.head<2>().squaredNorm() - d_u * d_u);
    const double r2 = l * l - d_perp2 - d.z() * d.z();
    const double s = r2 > 0.0 ? std::sqrt(r2) - d_u : 0.0;
    cap = std::min(cap, std::max(0.0, s) / tau);
  }
  cap = std::max(cap, params_.reach_limit_min_speed_mps);
  if (cap >= speed) return;
  goal.head<2>() *= cap / speed;
  ++counters_.reach_limited_ticks;
  counters_.min_reach_speed_mps = std::min(counters_.min_reach_speed_mps, cap);
}

// ---- 1. contact schedule (Sec. V-A), early / late touch-down ----
void LocomotionController::stageSchedule(const RobotState& state, const OperatorCommand& command,
                                         double dt) noexcept {
  const double t = state.t_s;
  const bool allowed = t - t_balance_ >= params_.settle_duration_s;
  const Eigen::Vector3d target(command.vx_mps, command.vy_mps, command.wz_radps);
  const bool want = allowed && target.allFinite() && target.cwiseAbs().sum() > params_.stop_threshold;
  if (want && !gait_requested_) {
    if (schedule_.start(gait_) == ScheduleStatus::kOk) gait_requested_ = true;
  } else if (!want && gait_requested_) {
    schedule_.stop();
    gait_requested_ = false;
  }
  // Command smoothing (acceleration limits); zero until the gait may start.
  Eigen::Vector3d goal = want ? target : Eigen::Vector3d::Zero();
  limitSpeedByStanceReach(goal);
  cmd_.x() = approach(cmd_.x(), goal.x(), params_.max_linear_acceleration_mps2 * dt);
  cmd_.y() = approach(cmd_.y(), goal.y(), params_.max_linear_acceleration_mps2 * dt);
  cmd_.z() = approach(cmd_.z(), goal.z(), params_.max_yaw_acceleration_radps2 * dt);
  schedule_.advance(dt);

  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    if (schedule_.liftedOff(leg)) early_[i] = late_[i] = false;
    const bool sched = schedule_.inContact(leg);
    if (!sched && !early_[i] && params_.early_touchdown && state.contact[i] &&
        schedule_.swingPhase(leg) >= params_.early_touchdown_min_phase) {
      early_[i] = true;
      ++counters_.early_touchdowns;
      countTouchdown(i, swing_[i].target());
      p_W_hold_[i] = data_.p_WF[i];
    }
    if (sched && schedule_.touchedDown(leg) && !early_[i]) {
      // (late_touchdown_min_drop_m: only a swing that steps down by at least that much.)
      if (params_.late_touchdown && !state.contact[i] &&
          planes_.stanceFoot(leg).z() - swing_[i].target().z() >= params_.late_touchdown_min_drop_m) {
        // Late: no contact at the scheduled touch-down; keep swinging downward (swing stage).
        late_[i] = true;
        t_late_[i] = schedule_.lastTouchdownTime(leg);
        p_late_[i] = swing_[i].target();
        ++counters_.late_touchdowns;
      } else {
        p_W_hold_[i] = data_.p_WF[i];
        countTouchdown(i, swing_[i].target());
      }
    }
    if (late_[i] && (state.contact[i] || t - t_late_[i] >= params_.late_touchdown_max_s)) {
      if (!state.contact[i]) ++counters_.late_touchdown_timeouts;
      late_[i] = false;
      p_W_hold_[i] = data_.p_WF[i];
      countTouchdown(i, p_late_[i]);
    }
    if (sched) early_[i] = false;
    contact_[i] = (sched && !late_[i]) || early_[i];
  }
  if (!schedule_.isStanding()) {
    ++counters_.walking_ticks;
    const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
    const Eigen::Vector3d v_C = R_WC.transpose() * state.v_WB_W;
    const double wz = (data_.R_WB * state.w_WB_B).z();
    const Eigen::Vector3d meas(v_C.x(), v_C.y(), wz);
    counters_.sum_measured_twist += meas;
    counters_.sum_commanded_twist += target;
    counters_.sum_abs_twist_error += (meas - target).cwiseAbs();
  }
}

// ---- 2. control frame (Sec. IV-A) and footholds: eq. (12) nominal, then the provider's batch search ----
void LocomotionController::countTouchdown(std::size_t i, const Eigen::Vector3d& target) noexcept {
  ++counters_.touchdowns;
  counters_.sum_touchdown_error += data_.p_WF[i] - target;
  const double d = (p_W_foothold_[i] - nominal_[i].p_W).head<2>().norm();
  if (std::isfinite(d)) {
    counters_.sum_foothold_displacement_m += d;
    counters_.max_foothold_displacement_m = std::max(counters_.max_foothold_displacement_m, d);
    if (d > LocomotionCounters::kDisplacedFootholdM) ++counters_.displaced_touchdowns;
  }
}

void LocomotionController::stageFootholds(const RobotState& state) noexcept {
  planes_.updateControlPlane(contact_, data_.p_WF);
  const TerrainPlane& plane = planes_.controlPlane();
  const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
  FootholdBatchQuery& query = foothold_query_;
  query.t_s = state.t_s;
  query.n_plane_W = plane.normal();
  query.heading_W = R_WC.col(0);
  query.terrain = terrain_;
  Matrix6x18d J;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    query.p_W_stance[i] = planes_.stanceFoot(leg);
    query.p_W_foot_measured[i] = data_.p_WF[i];
    query.p_W_previous[i] = p_W_foothold_[i];
    query.has_previous[i] = have_foothold_[i];
    query.requested[i] = !(early_[i] || late_[i]);  // landed or landing: keep its foothold
    query.swinging[i] = !schedule_.inContact(leg);
    if (!query.requested[i]) continue;
    const std::size_t thigh = bodyIndex(leg, 1);
    computeFrameJacobian(model_, data_, thigh, Eigen::Vector3d::Zero(), J);
    NominalFootholdInput in;
    in.p_W_thigh = data_.p_WL[thigh];
    in.v_W_thigh = J.topRows<3>() * v_;
    in.p_W_base = state.p_WB;
    in.R_WC = R_WC;
    in.v_C_des = cmd_.head<2>();
    in.wz_des_radps = cmd_.z();
    in.n_plane_W = plane.normal();
    in.t_touchdown_s = schedule_.timeToTouchdown(leg);  // eq. (1)
    if (query.swinging[i]) {
      in.t_liftoff_s = schedule_.timeToLiftoff(leg);  // eq. (1), swinging case
    } else {
      // Grounded: the foothold it will get once it swings (eq. (1), swinging case, with the gait's
      // stance duration), so the ZMP plan sees where the leg will land.
      const double stance = gait_.cycle_s * (1.0 - gait_.swing_fraction[i]);
      in.t_liftoff_s = in.t_touchdown_s + stance;
    }
    query.t_liftoff_s[i] = in.t_liftoff_s;
    query.t_touchdown_s[i] = in.t_touchdown_s;
    // The base at touch-down under the desired twist (Sec. IV-A projection), for the search's optional IK
    // constraints.
    const double t_td = std::fmin(std::fmax(in.t_touchdown_s, 0.0), foothold_params_.max_prediction_s);
    query.p_W_base_touchdown[i] = predictThigh(state.p_WB, state.p_WB, R_WC, in.v_C_des, in.wz_des_radps, t_td);
    query.R_W_base_touchdown[i] = Eigen::AngleAxisd(in.wz_des_radps * t_td, Eigen::Vector3d::UnitZ()) * data_.R_WB;
    query.q_leg[i] = state.q_j.segment<3>(kJointsPerLeg * i);
    NominalFoothold nom = computeNominalFoothold(foothold_params_, in, terrain_);
    if (nom.height_from_terrain) {
      nom.p_W.z() += params_.foot_point_height_m;
    } else {
      nom.p_W.z() = plane.height(nom.p_W.x(), nom.p_W.y());  // no terrain there: the plane of the stance feet
    }
    nominal_[i] = nom;
    query.nominal[i] = nom;
  }

  FootholdBatchResult& result = foothold_result_;
  const bool ask = provider_ != nullptr;
  if (ask) {
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      result.status[i] = FootholdStatus::kFailed;
      result.kept_previous[i] = false;
    }
    {
      ScopedStage stage(timer_, stage_ids_[kStageFootholdSearch]);
      provider_->selectFootholds(query, result);
    }
    ++counters_.foothold_provider_calls;
  }
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (!query.requested[i]) continue;
    Eigen::Vector3d p = nominal_[i].p_W;
    if (ask) {
      const auto k = static_cast<std::size_t>(result.status[i]);
      if (k < kNumFootholdStatus) ++counters_.foothold_status_counts[k];
      if (result.status[i] == FootholdStatus::kOk && result.p_W[i].allFinite()) {
        p = result.p_W[i];
        if (result.kept_previous[i]) ++counters_.foothold_kept_previous;
      }
    }
    if (p.allFinite()) {
      p_W_foothold_[i] = p;
      have_foothold_[i] = true;
    }
  }
}

// ---- 3. ZMP plan hand-off ----
void LocomotionController::stagePlan(double t, double dt) noexcept {
  // The reference of this tick first: a request starts from it at the same instant t (starting from an
  // older sample would set the COM back by v·dt at every re-plan).
  computeComReference(t, dt);
  if ((tick_in_balance_ - 1) % static_cast<std::uint64_t>(params_.plan_every_n_ticks) == 0) buildAndSendRequest(t);
  counters_.plans_solved = plans_solved_.load(std::memory_order_relaxed);
  counters_.plans_failed = plans_failed_.load(std::memory_order_relaxed);
  counters_.plans_infeasible = plans_infeasible_.load(std::memory_order_relaxed);
  if (!schedule_.isStanding()) {
    const Eigen::Matrix3d R_WC = planes_.controlFrame(yaw_meas_);
    const Eigen::Vector3d v_C = R_WC.transpose() * com_ref_.v_W;
    const Eigen::Vector3d d_C = R_WC.transpose() * (com_ref_.p_W - data_.com_W);
    counters_.sum_reference_velocity += Eigen::Vector3d(v_C.x(), v_C.y(), 0.0);
    counters_.sum_reference_lead_m += d_C.x();
  }
}

// ---- 4. swing trajectories, eqs. (13)-(14) ----
void LocomotionController::stageSwing(double t) noexcept {
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    wbc_in_.p_WF_des[i] = p_W_hold_[i];
    wbc_in_.v_WF_des[i].setZero();
    wbc_in_.a_WF_des[i].setZero();
    if (late_[i]) {
      // Late touch-down: move straight down from the foothold until contact (or late_touchdown_max_s).
      const double v = params_.late_touchdown_speed_mps;
      wbc_in_.p_WF_des[i] = p_late_[i] - Eigen::Vector3d::UnitZ() * (v * (t - t_late_[i]));
      wbc_in_.v_WF_des[i] = -v * Eigen::Vector3d::UnitZ();
      continue;
    }
    if (schedule_.inContact(leg) || early_[i]) continue;
    const Eigen::Vector3d& target = p_W_foothold_[i];
    const Eigen::Vector3d& p_stance = planes_.stanceFoot(leg);
    double h_obstacle;
    if (terrain_ != nullptr) {
      const SwingOverHeight h = swingOverHeight(*terrain_, p_stance, target);  // eq. (13)
      if (params_.gait_adaptation) schedule_.adaptSwing(leg, h.h_stance, h.h_star);  // eq. (14)
      h_obstacle = h.h_obstacle;
    } else {
      const double h_top = std::max(p_stance.z(), target.z());
      // eq. (13)-(14) from the two known heights only
      if (params_.gait_adaptation) schedule_.adaptSwing(leg, h_top - p_stance.z(), h_top - target.z());
      h_obstacle = h_top + params_.blind_obstacle_height_m;  // unseen obstacles: swing higher
    }
    const double t_td = schedule_.nextTouchdownTime(leg);
    const Eigen::Vector3d aim = target - params_.touchdown_penetration_m * Eigen::Vector3d::UnitZ();
    SwingShape shape = SwingShape::nominal(params_.swing_apex_fraction);
    const bool lifted_off = schedule_.liftedOff(leg);
    if (terrain_ != nullptr && params_.swing_clearance) {
      // Lift first / land last next to mapped obstacles (swing_clearance.hpp).
      sampleSwingEnvelope(*terrain_, p_stance.head<2>(), target.head<2>(), clearance_, envelope_);
      const double fph = params_.foot_point_height_m;
      const double z_lo = p_stance.z();  // the lift-off point (the stance foot of this swing)
      const SwingShapeChoice c =
          chooseSwingShape(envelope_, params_.swing_apex_fraction, z_lo, swing_[i].apexHeightFor(z_lo, aim.z(), h_obstacle),
                           aim.z(), p_stance.z() - fph, target.z() - fph, clearance_);
      shape = c.shape;
      if (!c.clear) ++counters_.swing_ticks_unclear;
      if (lifted_off) {
        counters_.swings_lift_first += c.lift_level > 0 ? 1 : 0;
        counters_.swings_land_last += c.land_level > 0 ? 1 : 0;
      }
    }
    if (lifted_off) {
      ++counters_.swings_started;
      swing_[i].start(schedule_.lastLiftoffTime(leg), t_td, p_stance, aim, h_obstacle, shape);
    } else {
      swing_[i].replan(t, t_td, aim, h_obstacle, shape);
    }
    swing_[i].evaluate(t, wbc_in_.p_WF_des[i], wbc_in_.v_WF_des[i], wbc_in_.a_WF_des[i]);
  }
}

// ---- 5. torso reference (Sec. V-C) and the WBC (friction cones on terrain normals) ----
WbcStatus LocomotionController::stageWbc(const RobotState& state, double dt) noexcept {
  const TerrainPlane& plane = planes_.controlPlane();
  com_offset_ = state.p_WB - data_.com_W;
  Eigen::Vector3d p_des;
  p_des.head<2>() = com_ref_.p_W.head<2>() + com_offset_.head<2>();
  p_des.z() = plane.height(p_des.x(), p_des.y()) + config_.torso.nominal_height_m - params_.foot_point_height_m;
  // Taller going down (torso.downhill_height_gain_m): the sine of the plane's slope times how straight the
  // heading runs down its fall line (downhillWeight(), also the swing blend's below), 0 level or uphill.
  const Eigen::Vector3d n_plane = plane.normal();
  const double w_downhill =
      downhillWeight(n_plane, Eigen::Vector3d(std::cos(yaw_meas_), std::sin(yaw_meas_), 0.0));
  // The switching adaptations (the swing blend's downhill-only mode, the downhill-only damping feed-forward)
  // fade in with the slope (torso.downhill_full_slope_deg): downhillSlopeWeight() from the weight above.
  w_downhill_ = w_downhill * downhillSlopeFade(n_plane, config_.torso.downhill_full_slope_deg * (EIGEN_PI / 180.0));
  if (w_downhill > 0.0) {  // (a level or non-finite normal gives 0: nothing added)
    p_des.z() += config_.torso.downhill_height_gain_m * std::hypot(n_plane.x(), n_plane.y()) * w_downhill;
  }
  // Leg reach: no stance foot, nor the lift-off point of a leg in the first half of its swing (a stretched
  // leg cannot lift its foot: it swings it forward instead), nor the foothold of a leg landing soon,
  // farther than max_leg_extension_m from its hip at the target base position (hips shifted with the
  // base, orientation as measured).
  double lowering = 0.0;
  const double l_max = config_.torso.max_leg_extension_m;
  if (l_max > 0.0) {
    double cap = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d shift(p_des.x() - state.p_WB.x(), p_des.y() - state.p_WB.y(), 0.0);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      const Leg leg = static_cast<Leg>(i);
      const Eigen::Vector3d* foot = nullptr;
      if (contact_[i]) {
        foot = &data_.p_WF[i];
      } else if (schedule_.swingPhase(leg) <= 0.5) {
        foot = &planes_.stanceFoot(leg);
      } else if (have_foothold_[i]) {
        foot = &p_W_foothold_[i];
      }
      if (foot == nullptr) continue;
      const Eigen::Vector3d hip = data_.p_WL[bodyIndex(leg, 1)] + shift;  // HFE
      const double dxy2 = (hip.head<2>() - foot->head<2>()).squaredNorm();
      if (dxy2 >= l_max * l_max) continue;  // out of reach sideways: height cannot help
      cap = std::min(cap, foot->z() + std::sqrt(l_max * l_max - dxy2) - (hip.z() - state.p_WB.z()));
    }
    if (std::isfinite(cap)) lowering = std::max(0.0, p_des.z() - cap);
  }
  const double max_step = config_.torso.height_rate_mps * dt;
  torso_lowering_ += std::clamp(lowering - torso_lowering_, -max_step, max_step);
  p_des.z() -= torso_lowering_;
  if (torso_lowering_ > 1e-4) {
    ++counters_.torso_reach_ticks;
    counters_.max_torso_lowering_m = std::max(counters_.max_torso_lowering_m, torso_lowering_);
  }
  Eigen::Vector3d v_des;
  v_des.head<2>() = com_ref_.v_W.head<2>();
  v_des.z() = plane.a * v_des.x() + plane.b * v_des.y();
  const Eigen::Vector3d a_des(com_ref_.a_W.x(), com_ref_.a_W.y(), 0.0);
  // Yaw target: the integrated command, kept within max_yaw_lead of the measured heading.
  yaw_ref_ += cmd_.z() * dt;
  yaw_ref_ = yaw_meas_ + std::clamp(wrapAngle(yaw_ref_ - yaw_meas_), -params_.max_yaw_lead_rad,
                                    params_.max_yaw_lead_rad);
  if (config_.torso.torso_plane_swing_blend) {
    const double w = config_.torso.torso_plane_swing_blend_downhill_only ? w_downhill_ : 1.0;
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      const Leg leg = static_cast<Leg>(i);
      // A leg the schedule has grounded but that has not touched down yet (late) counts as landed.
      const double phi = 1.0 - w * (1.0 - (schedule_.inContact(leg) ? 1.0 : schedule_.swingPhase(leg)));
      torso_points_[i] = swingTorsoPlanePoint(planes_.stanceFoot(leg), p_W_foothold_[i], phi);
    }
    planes_.updateTorsoPlane(contact_, data_.p_WF, torso_points_);  // Sec. V-C, blended with the swing
  } else {
    planes_.updateTorsoPlane(contact_, data_.p_WF, p_W_foothold_);  // Sec. V-C
  }
  // Torso pitch going down (torso.downhill_pitch_scale, 1 = the paper's torso plane).
  const Eigen::Matrix3d R_des =
      config_.torso.downhill_pitch_scale < 1.0
          ? controlFrameRotation(torsoPlaneWithDownhillScale(planes_.torsoPlane(), yaw_ref_,
                                                             config_.torso.downhill_pitch_scale),
                                 yaw_ref_)
          : planes_.torsoOrientationTarget(yaw_ref_);

  wbc_in_.q = q_;
  wbc_in_.v = v_;
  wbc_in_.stance = contact_;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    if (params_.terrain_normals && terrain_ != nullptr) {
      const Eigen::Vector2d xy = data_.p_WF[i].head<2>();
      if (terrain_->isValid(xy)) {
        const Eigen::Vector3d m = terrain_->normal(xy);
        if (m.allFinite() && m.norm() > 0.5) n = m.normalized();
      }
    }
    wbc_in_.n_W[i] = n;
  }
  wbc_in_.p_WB_des = p_des;
  wbc_in_.v_WB_des = v_des;
  wbc_in_.a_WB_des = a_des;
  wbc_in_.q_WB_des = Eigen::Quaterniond(R_des);
  wbc_in_.w_WB_des_W = Eigen::Vector3d(0.0, 0.0, cmd_.z());
  wbc_in_.dw_WB_des_W.setZero();
  return wbc_.solve(data_, wbc_in_, wbc_out_);
}

// ---- 6. joint impedance, eq. (15) ----
ControlStatus LocomotionController::stageImpedance(const RobotState& state, WbcStatus wbc_status,
                                                   JointCommand& out) noexcept {
  ControlStatus status = ControlStatus::kOk;
  if (wbc_status == WbcStatus::kOk || wbc_status == WbcStatus::kLevel2Failed ||
      wbc_status == WbcStatus::kLevel3Failed) {
    if (wbc_status != WbcStatus::kOk) ++counters_.wbc_lower_level_failures;
    tau_hold_ = wbc_out_.tau;
  } else {
    ++counters_.wbc_failures;
    status = ControlStatus::kSolverFailed;
  }
  imp_in_.p_WB_des = wbc_in_.p_WB_des;
  imp_in_.q_WB_des = wbc_in_.q_WB_des;
  imp_in_.v_WB_des = wbc_in_.v_WB_des;
  imp_in_.w_WB_des_W = wbc_in_.w_WB_des_W;
  imp_in_.p_WF_des = wbc_in_.p_WF_des;
  imp_in_.v_WF_des = wbc_in_.v_WF_des;
  imp_in_.q_j = state.q_j;
  // wbc.joint_damping_feedforward_downhill_only: with the joint impedance on, the damping feed-forward is
  // faded by the downhill weight (eq. (15)'s K_d q̇_des already pushes the joints along their reference).
  // With the impedance off the feed-forward is the only compensation of the joint damping and acts
  // everywhere: without it a swing up a step lagged below its apex and touched down in the air
  // (docs/results.md, eighth round on #13).
  const double ff_scale =
      config_.wbc.joint_damping_feedforward_downhill_only && config_.impedance.enabled ? w_downhill_ : 1.0;
  const auto ik = impedance_.writeCommand(imp_in_, tau_hold_, out, ff_scale);
  for (const LegIkStatus s : ik) {
    if (hasFlag(s, LegIkStatus::kUnreachable)) ++counters_.ik_unreachable;
  }
  return status;
}

// ---------------------------------------------------------------------------------------------------

LockstepPlanner::LockstepPlanner(LocomotionController& controller, std::int64_t latency_ticks)
    : controller_(controller), latency_(latency_ticks), seen_requests_(controller.planRequestCount()) {
  if (latency_ticks < 1 || latency_ticks > controller.params().plan_every_n_ticks) {
    std::ostringstream os;
    os << "LockstepPlanner: latency_ticks: expected an integer in [1, plan_every_n_ticks = "
       << controller.params().plan_every_n_ticks << "], got " << latency_ticks;
    throw ConfigError(os.str());
  }
}

void LockstepPlanner::beforeTick() noexcept {
  if (countdown_ > 0 && --countdown_ == 0) controller_.planOnce();
}

void LockstepPlanner::afterTick() noexcept {
  const std::uint64_t n = controller_.planRequestCount();
  if (n != seen_requests_) {
    seen_requests_ = n;
    countdown_ = latency_;  // a request made at this tick k: solved just before tick k + latency
  }
}

}  // namespace perceptive
