// Tests of the LocomotionController (src/control/locomotion_controller.cpp) and its plan hand-off pieces
// (src/control/locomotion_planning.cpp): support phases built from a trot schedule against the trot's
// closed-form timing, the latest-value exchange, the fallback COM reference and plan acceptance/staleness,
// the StageTimer hook, invalid input, and no allocation per tick over gait start, swings, touch-downs and
// re-plans. The closed loop in MuJoCo is tested through run_trial (test/apps/trot_integration_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/joint_impedance.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/control/locomotion_planning.hpp"
#include "perceptive/foothold/foothold_optimizer.hpp"
#include "perceptive/map/analytic_terrain.hpp"
#include "perceptive/map/grid_map.hpp"
#include "perceptive/map/terrain_source.hpp"

namespace {

using namespace perceptive;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

struct Fixture {
  RobotConfig robot = loadRobotConfig(kRoot + "/config/robot.yaml");
  ControllerConfig config = loadControllerConfig(kRoot + "/config/controller.yaml");
  std::vector<GaitPattern> gaits = loadGaits(kRoot + "/config/gaits.yaml");
  FootholdConfig foothold = loadFootholdConfig(kRoot + "/config/foothold.yaml");
  RobotModel model = RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, [this] {
    RobotModelOptions o;
    o.armature = JointArmature::fromPerType(robot.armature_kgm2);
    return o;
  }());
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

/// The search as perceptive_controller builds it: the shipped foothold.yaml (its shank-clearance check
/// needs the leg geometry) and controller.yaml's torso.
FootholdOptimizerParams shippedSearchParams() {
  FootholdOptimizerParams p = makeFootholdOptimizerParams(fixture().foothold, fixture().config.torso);
  for (std::size_t i = 0; i < kNumLegs; ++i) p.legs[i] = fixture().model.legGeometry(static_cast<Leg>(i));
  return p;
}

GaitPattern trot() {
  GaitPattern g;
  g.name = "trot";
  g.cycle_s = 0.8;
  g.liftoff_phase = {0.0, 0.5, 0.5, 0.0};
  g.swing_fraction = {0.45, 0.45, 0.45, 0.45};
  return g;
}

// ---------------------------------------------------------------------------------------------------
// buildSupportPhases

TEST(SupportPhasesTest, TrotPhasesFollowTheScheduleAndTheFootholds) {
  ContactSchedule s(ContactScheduleParams{}, 0.0);
  ASSERT_EQ(s.start(trot()), ScheduleStatus::kOk);
  s.advance(0.2);
  // Trot timing from start_delay 0.1 s: LF+RH swing [0.1, 0.46], RF+LH swing [0.5, 0.86], LF+RH again at 0.9.
  ASSERT_FALSE(s.inContact(Leg::LF));
  ASSERT_NEAR(s.nextTouchdownTime(Leg::LF), 0.46, 1e-12);
  ASSERT_NEAR(s.nextLiftoffTime(Leg::RF), 0.5, 1e-12);

  std::array<Eigen::Vector3d, kNumLegs> stance, foothold;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    stance[i] = Eigen::Vector3d(0.1 * i, 1.0 + i, 0.0);
    foothold[i] = Eigen::Vector3d(10.0 + i, 20.0 + i, 0.01 * i);
  }
  const Eigen::Vector3d step(0.24, 0.0, 0.0);
  SupportPhaseSequence seq;
  buildSupportPhases(s, 0.8, stance, foothold, step, 1.6, 0.005, seq);

  // Boundaries (relative to now = 0.2): 0.26, 0.30, 0.66, 0.70, 1.06, 1.10, 1.46, 1.50, horizon 1.6.
  const std::vector<double> ends{0.26, 0.30, 0.66, 0.70, 1.06, 1.10, 1.46, 1.50, 1.60};
  ASSERT_EQ(seq.size, ends.size());
  double t = 0.0, total = 0.0;
  for (std::size_t k = 0; k < seq.size; ++k) {
    EXPECT_NEAR(seq.phases[k].duration_s, ends[k] - t, 1e-12) << "phase " << k;
    t = ends[k];
    total += seq.phases[k].duration_s;
  }
  EXPECT_NEAR(total, 1.6, 1e-12);
  // Contact sets: RF+LH, all, LF+RH, all, RF+LH, all, LF+RH, all, RF+LH.
  const std::array<bool, 4> rf_lh{false, true, true, false}, lf_rh{true, false, false, true}, all{true, true, true, true};
  const std::vector<std::array<bool, 4>> sets{rf_lh, all, lf_rh, all, rf_lh, all, lf_rh, all, rf_lh};
  for (std::size_t k = 0; k < seq.size; ++k) EXPECT_EQ(seq.phases[k].in_contact, sets[k]) << "phase " << k;
  // Feet: RF stands on its current foot until its lift-off at 0.3, on its foothold after its touch-down
  // at 0.66, on foothold + step after the next one (1.46). LF on its foothold from 0.26, + step from 1.06.
  const auto RF = index(Leg::RF), LF = index(Leg::LF);
  EXPECT_EQ(seq.phases[0].p_W_foot[RF], stance[RF]);
  EXPECT_EQ(seq.phases[1].p_W_foot[RF], stance[RF]);
  EXPECT_EQ(seq.phases[3].p_W_foot[RF], foothold[RF]);
  EXPECT_EQ(seq.phases[4].p_W_foot[RF], foothold[RF]);
  EXPECT_NEAR((seq.phases[7].p_W_foot[RF] - (foothold[RF] + step)).norm(), 0.0, 1e-15);
  EXPECT_EQ(seq.phases[1].p_W_foot[LF], foothold[LF]);
  EXPECT_EQ(seq.phases[3].p_W_foot[LF], foothold[LF]);
  EXPECT_NEAR((seq.phases[5].p_W_foot[LF] - (foothold[LF] + step)).norm(), 0.0, 1e-15);
}

TEST(SupportPhasesTest, StandingIsOneFourFootPhaseAndCloseEventsMerge) {
  ContactSchedule s(ContactScheduleParams{}, 0.0);
  std::array<Eigen::Vector3d, kNumLegs> stance, foothold;
  for (std::size_t i = 0; i < kNumLegs; ++i) stance[i] = foothold[i] = Eigen::Vector3d(i, 0, 0);
  SupportPhaseSequence seq;
  buildSupportPhases(s, 0.8, stance, foothold, Eigen::Vector3d::Zero(), 0.8, 0.005, seq);
  ASSERT_EQ(seq.size, 1u);
  EXPECT_DOUBLE_EQ(seq.phases[0].duration_s, 0.8);
  EXPECT_EQ(seq.phases[0].in_contact, (std::array<bool, 4>{true, true, true, true}));
  // An event 3 ms ahead (< merge 5 ms) is no boundary: the first phase already has the new contact set.
  ASSERT_EQ(s.start(trot()), ScheduleStatus::kOk);
  s.advance(0.097);
  buildSupportPhases(s, 0.8, stance, foothold, Eigen::Vector3d::Zero(), 0.8, 0.005, seq);
  ASSERT_GE(seq.size, 2u);
  EXPECT_NEAR(seq.phases[0].duration_s, 0.46 - 0.097, 1e-12);  // until LF+RH touch down
  EXPECT_FALSE(seq.phases[0].in_contact[index(Leg::LF)]);
}

// ---------------------------------------------------------------------------------------------------
// LocomotionController on a synthetic (kinematic) standing state

RobotState standingState(double t) {
  const Fixture& f = fixture();
  RobotState s;
  s.t_s = t;
  s.p_WB = Eigen::Vector3d(0.0, 0.0, f.robot.nominal_base_height_m);
  s.q_j = f.robot.q_j_stand;
  s.contact = {true, true, true, true};
  return s;
}

/// The shipped locomotion parameters without the stance-reach speed limit: these tests hold the state (the
/// hips and feet) still while the gait runs, so the limit would read standing legs that never move (its own
/// test, StanceReachLimitSlowsTheCommandWhileAStanceLegIsStretched, switches it on).
LocomotionControllerParams harnessParams() {
  LocomotionControllerParams p = fixture().config.locomotion;
  p.reach_limit_m = 0.0;
  return p;
}

std::unique_ptr<LocomotionController> makeController(const LocomotionControllerParams& p = harnessParams()) {
  const Fixture& f = fixture();
  return std::make_unique<LocomotionController>(f.model, f.robot, f.config, f.gaits, f.foothold, p);
}

constexpr double kDt = 0.0025;

TEST(LocomotionControllerTest, UnknownGaitThrowsNamingIt) {
  const Fixture& f = fixture();
  LocomotionControllerParams p;
  p.gait = "gallop";
  try {
    LocomotionController c(f.model, f.robot, f.config, f.gaits, f.foothold, p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gait 'gallop' not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trot"), std::string::npos) << e.what();
  }
  p = LocomotionControllerParams{};
  p.plan_every_n_ticks = 0;
  EXPECT_THROW(LocomotionController(f.model, f.robot, f.config, f.gaits, f.foothold, p), ConfigError);
}

// One lockstep tick: the app's order (LockstepPlanner around update()).
ControlStatus lockstepTick(LocomotionController& c, LockstepPlanner& planner, const RobotState& s,
                           const OperatorCommand& command, JointCommand& cmd) {
  planner.beforeTick();
  const ControlStatus status = c.update(s, command, cmd);
  planner.afterTick();
  return status;
}

TEST(LocomotionControllerTest, StandsUpThenBalancesAndStandsStillOnZeroCommand) {
  auto c = makeController();
  LockstepPlanner planner(*c, 2);
  JointCommand cmd;
  c->reset(standingState(0.0));
  int k = 1;
  for (; k < 400; ++k) {
    ASSERT_EQ(lockstepTick(*c, planner, standingState(k * kDt), OperatorCommand{}, cmd), ControlStatus::kOk);
  }
  EXPECT_EQ(c->phase(), LocomotionController::Phase::kStandUp);
  EXPECT_EQ(c->counters().stand_up_ticks, 399u);  // the ramp ends at 1.0 s: the tick at t = 1.0 balances
  for (; k <= 1200; ++k) {
    ASSERT_EQ(lockstepTick(*c, planner, standingState(k * kDt), OperatorCommand{}, cmd), ControlStatus::kOk);
  }
  EXPECT_EQ(c->phase(), LocomotionController::Phase::kBalance);
  EXPECT_TRUE(c->schedule().isStanding());
  EXPECT_EQ(c->counters().walking_ticks, 0u);
  EXPECT_EQ(cmd.mode, JointCommand::Mode::kTorque);
  // Lockstep planning with a latency of 2 ticks: a request every 8 balance ticks (801 of them: 101
  // requests), each solved before the tick 2 later, except the last one (made at the last tick).
  EXPECT_EQ(c->counters().plan_requests, (801u + 7u) / 8u);
  EXPECT_EQ(c->counters().plans_solved, c->counters().plan_requests - 1u);
  EXPECT_TRUE(c->comReferenceFromPlan());
  EXPECT_EQ(c->counters().fallback_ticks, 2u);  // the first 2 balance ticks, before the first plan
  // Standing still: the reference stays at the COM it started from (no command, 4 feet).
  EXPECT_LT(c->comReference().v_W.head<2>().norm(), 1e-6);
  // Newton on the whole robot from the WBC's own solution: Σ f = m (a_COM + g e_z), a_COM = J_com v̇ (v = 0).
  RobotData d(fixture().model);
  jacobianCenterOfMass(fixture().model, d, c->wbcInput().q);
  const Eigen::Vector3d a_com = d.J_com * c->wbcOutput().vdot;
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero();
  for (const auto& f : c->wbcOutput().f_W) f_sum += f;
  const double m = fixture().model.totalMass();
  EXPECT_NEAR((f_sum - m * (a_com + Eigen::Vector3d(0, 0, 9.81))).norm(), 0.0, 1e-6 * m * 9.81);
  EXPECT_EQ(c->wbcOutput().status, WbcStatus::kOk);
}

TEST(LocomotionControllerTest, FallbackReferenceUntilAPlanArrivesThenPlanUntilStale) {
  auto c = makeController();
  JointCommand cmd;
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  c->reset(standingState(0.0));
  int k = 1;
  for (; k <= 400; ++k) c->update(standingState(k * kDt), walk, cmd);
  const std::uint64_t stand = c->counters().stand_up_ticks;
  // 0.5 s settle + 0.3 s command ramp (1 m/s²) + margin, without any planOnce(): fallback only.
  for (; k <= 400 + 360; ++k) ASSERT_EQ(c->update(standingState(k * kDt), walk, cmd), ControlStatus::kOk);
  const std::uint64_t balance = c->counters().ticks - stand;
  EXPECT_EQ(c->counters().fallback_ticks, balance);
  EXPECT_EQ(c->counters().plan_ticks, 0u);
  EXPECT_FALSE(c->comReferenceFromPlan());
  EXPECT_GT(c->counters().plan_requests, 40u);
  // The fallback moves with the commanded velocity (yaw 0, flat: world x).
  EXPECT_NEAR(c->comReference().v_W.x(), 0.3, 1e-9);
  EXPECT_NEAR(c->comReference().v_W.y(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(c->comReference().a_W.norm(), 0.0);
  EXPECT_FALSE(c->schedule().isStanding());

  // The planner thread's call: solves the latest request and publishes it; nothing new on a second call.
  EXPECT_EQ(c->planOnce(), LocomotionController::PlanOnceResult::kSolved);
  EXPECT_EQ(c->planOnce(), LocomotionController::PlanOnceResult::kNoRequest);
  c->update(standingState(k++ * kDt), walk, cmd);
  EXPECT_TRUE(c->comReferenceFromPlan());
  EXPECT_EQ(c->counters().plan_ticks, 1u);
  EXPECT_EQ(c->counters().plans_solved, 1u);
  // No further plans: after max_plan_age_s (0.3 s) the plan is stale and the fallback takes over again,
  // continuing from where the plan was (no jump).
  const double age = c->params().max_plan_age_s;
  Eigen::Vector2d last_plan_p = c->comReference().p_W.head<2>();
  int plan_ticks = 1;
  for (int j = 0; j < static_cast<int>(age / kDt) + 10; ++j, ++k) {
    c->update(standingState(k * kDt), walk, cmd);
    if (c->comReferenceFromPlan()) {
      ++plan_ticks;
      last_plan_p = c->comReference().p_W.head<2>();
    }
  }
  EXPECT_FALSE(c->comReferenceFromPlan());
  EXPECT_GT(c->counters().plan_stale, 0u);
  EXPECT_NEAR(plan_ticks, static_cast<int>(std::floor(age / kDt)) + 1, 2);
  c->update(standingState(k++ * kDt), walk, cmd);
  EXPECT_LT((c->comReference().p_W.head<2>() - last_plan_p).norm(), 0.02);
}

class RecordingTimer final : public StageTimer {
 public:
  int addStage(const std::string& name) override {
    names.push_back(name);
    begins.push_back(0);
    ends.push_back(0);
    return static_cast<int>(names.size()) - 1;
  }
  void begin(int id) noexcept override { ++begins[static_cast<std::size_t>(id)]; }
  void end(int id) noexcept override { ++ends[static_cast<std::size_t>(id)]; }
  std::vector<std::string> names;
  std::vector<int> begins, ends;
};

TEST(LocomotionControllerTest, ReportsItsSixStagesEveryBalanceTickAndTheSearchOnlyWithAProvider) {
  auto c = makeController();
  RecordingTimer timer;
  c->attachStageTimer(timer);
  EXPECT_EQ(timer.names, (std::vector<std::string>{"schedule", "footholds", "plan", "swing", "wbc", "impedance",
                                                   "foothold_search"}));
  JointCommand cmd;
  c->reset(standingState(0.0));
  for (int k = 1; k <= 500; ++k) c->update(standingState(k * kDt), OperatorCommand{}, cmd);
  const int balance = static_cast<int>(c->counters().ticks - c->counters().stand_up_ticks);
  EXPECT_EQ(balance, 101);
  for (std::size_t s = 0; s < timer.names.size(); ++s) {
    const int expected = timer.names[s] == "foothold_search" ? 0 : balance;  // no provider attached
    EXPECT_EQ(timer.begins[s], expected) << timer.names[s];
    EXPECT_EQ(timer.ends[s], expected) << timer.names[s];
  }
}

/// LH's HFE -> foot distance in state `st` (forward kinematics into `d`).
double lhReach(const RobotState& st, RobotData& d) {
  Vector19d q;
  q << st.p_WB, 1.0, 0.0, 0.0, 0.0, st.q_j;
  forwardKinematics(fixture().model, d, q);
  return (d.p_WL[bodyIndex(Leg::LH, 1)] - d.p_WF[index(Leg::LH)]).norm();
}

/// The standing state with LH's knee straightened until its HFE -> foot distance is 0.62 m (standing:
/// ~0.5 m), as for a hind foot left below a step the others stand on.
RobotState stretchedLhState() {
  RobotState s = standingState(0.0);
  RobotData d(fixture().model);
  const std::size_t kfe = jointIndex(Leg::LH, 2);
  const double q0 = s.q_j(kfe);
  for (int k = 0; k < 400 && lhReach(s, d) < 0.62; ++k) s.q_j(kfe) = q0 * (1.0 - 0.0025 * k);
  return s;
}

// Leg reach (torso.max_leg_extension_m): a hind foot stretched 0.6+ m below its hip (as on a step, the
// others on top) lowers the torso target until that foot is within reach; the standing pose does not.
TEST(LocomotionControllerTest, LegReachLowersTheTorsoTargetUntilAStretchedStanceFootIsWithinReach) {
  const Fixture& f = fixture();
  const RobotState stretched = stretchedLhState();
  RobotData d(f.model);
  const std::size_t hfe_body = bodyIndex(Leg::LH, 1);
  auto reach = [&](const RobotState& st) { return lhReach(st, d); };
  const double standing_reach = reach(standingState(0.0));
  ASSERT_GT(reach(stretched), 0.615);
  auto run = [&](double l_max, const RobotState& pose) {
    ControllerConfig cfg = f.config;
    cfg.torso.max_leg_extension_m = l_max;
    LocomotionController c(f.model, f.robot, cfg, f.gaits, f.foothold, f.config.locomotion);
    LockstepPlanner planner(c, 2);
    JointCommand cmd;
    RobotState s = pose;
    s.t_s = 0.0;
    c.reset(s);
    for (int k = 1; k <= 800; ++k) {
      s.t_s = k * kDt;
      lockstepTick(c, planner, s, OperatorCommand{}, cmd);
    }
    return std::make_pair(c.wbcInput().p_WB_des, c.counters());
  };
  const auto [z_off, n_off] = run(0.0, stretched);
  const auto [z_on, n_on] = run(0.58, stretched);
  const auto [z_stand, n_stand] = run(0.58, standingState(0.0));
  EXPECT_EQ(n_off.torso_reach_ticks, 0u);
  EXPECT_GT(n_on.torso_reach_ticks, 300u);
  EXPECT_EQ(n_stand.torso_reach_ticks, 0u);  // the standing pose (reach ~0.5 m) is untouched
  EXPECT_LT(standing_reach, 0.55);
  // At the lowered target (base translated from the state to p_WB_des) the LH hip is 0.58 m from its
  // foot: the rule binds exactly; without it the target leaves the leg stretched beyond 0.58 m.
  reach(stretched);  // d: the stretched state's kinematics
  const Eigen::Vector3d foot = d.p_WF[index(Leg::LH)], hip = d.p_WL[hfe_body];
  const auto hipFootAt = [&](const Eigen::Vector3d& p_des) { return (hip + (p_des - stretched.p_WB) - foot).norm(); };
  EXPECT_NEAR(hipFootAt(z_on), 0.58, 2e-3);
  EXPECT_GT(hipFootAt(z_off), 0.585);
  EXPECT_LT(z_on.z(), z_off.z() - 0.005);
  EXPECT_NEAR(n_on.max_torso_lowering_m, z_off.z() - z_on.z(), 1e-3);
  std::printf("leg reach: LH at %.3f m from its hip; torso target %.3f -> %.3f m, hip-foot there %.3f -> %.3f m\n",
              reach(stretched), z_off.z(), z_on.z(), hipFootAt(z_off), hipFootAt(z_on));
}

// The WBC input after 1 s of standing still with the base pitched by `pitch` (+: nose down), so that the feet
// lie on a plane that falls (+) or rises (−) along the heading; lockstep planning.
perceptive::WbcInput wbcInputStandingPitched(const ControllerConfig& cfg, double pitch) {
  const Fixture& f = fixture();
  LocomotionController c(f.model, f.robot, cfg, f.gaits, f.foothold, harnessParams());
  LockstepPlanner planner(c, 2);
  JointCommand cmd;
  RobotState s = standingState(0.0);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  c.reset(s);
  for (int k = 1; k <= 400; ++k) {
    s.t_s = k * kDt;
    lockstepTick(c, planner, s, OperatorCommand{}, cmd);
  }
  return c.wbcInput();
}

// torso.downhill_height_gain_m: the robot standing pitched nose-down by 15° (its feet on a plane that falls
// along the heading) gets a torso target higher by gain · sin 15° above the same plane; nose-up (uphill)
// and with the gain 0 it is unchanged.
TEST(LocomotionControllerTest, DownhillHeightGainRaisesTheTorsoTargetOnlyWhereThePlaneFallsAlongTheHeading) {
  const Fixture& f = fixture();
  const double angle = 15.0 * M_PI / 180.0;
  auto target = [&](double gain, double pitch) {
    ControllerConfig cfg = f.config;
    cfg.torso.downhill_height_gain_m = gain;
    cfg.torso.max_leg_extension_m = 0.0;  // the reach rule would mix in
    return wbcInputStandingPitched(cfg, pitch).p_WB_des.z();
  };
  const double gain = 0.08;
  EXPECT_NEAR(target(gain, angle) - target(0.0, angle), gain * std::sin(angle), 1e-3);
  EXPECT_NEAR(target(gain, -angle), target(0.0, -angle), 1e-9);
  EXPECT_NEAR(target(gain, 0.0), target(0.0, 0.0), 1e-9);
  EXPECT_EQ(f.config.torso.downhill_height_gain_m, 0.08);  // shipped (config/controller.yaml)
}

// torso.downhill_pitch_scale: standing pitched nose-down by 15° (the feet on a plane falling along the
// heading), the orientation target pitches by atan(s tan 15°) instead of 15°; nose-up (uphill) it follows the
// plane fully.
TEST(LocomotionControllerTest, DownhillPitchScaleFlattensTheTorsoTargetOnlyWhereThePlaneFallsAlongTheHeading) {
  const Fixture& f = fixture();
  const double angle = 15.0 * M_PI / 180.0;
  auto pitch = [&](double scale, double body_pitch) {
    ControllerConfig cfg = f.config;
    cfg.torso.downhill_pitch_scale = scale;
    const Eigen::Vector3d x_B = wbcInputStandingPitched(cfg, body_pitch).q_WB_des * Eigen::Vector3d::UnitX();
    return std::atan2(-x_B.z(), std::hypot(x_B.x(), x_B.y()));  // nose-down pitch of the target
  };
  const double full = pitch(1.0, angle);
  EXPECT_NEAR(full, angle, 0.01);  // the feet's plane
  EXPECT_NEAR(pitch(0.5, angle), std::atan(0.5 * std::tan(full)), 1e-6);
  EXPECT_NEAR(pitch(0.5, -angle), pitch(1.0, -angle), 1e-9);
  EXPECT_NEAR(pitch(0.5, -angle), -angle, 0.01);
  EXPECT_EQ(f.config.torso.downhill_pitch_scale, 1.0);  // shipped: off
}

// wbc.joint_damping_feedforward(_downhill_only): tau_ff = τ_wbc + s · b ⊙ q̇_des with b robot.yaml's joint
// damping. Trotting on flat ground (downhill weight 0): with the impedance on (shipped) s = 0; with it off
// s = 1 (the feed-forward is the only damping compensation left); with the feed-forward off, s = 0 either way.
TEST(LocomotionControllerTest, JointDampingFeedForwardActsEverywhereWithTheImpedanceOffOnly) {
  const Fixture& f = fixture();
  ASSERT_TRUE(f.config.wbc.joint_damping_feedforward);
  ASSERT_TRUE(f.config.wbc.joint_damping_feedforward_downhill_only);
  // b per joint, expanded from robot.yaml's per-type values as the controller does.
  const JointVector b = makeJointImpedanceParams(f.config.impedance, f.robot.joint_damping_Nms_per_rad).damping_ff;
  ASSERT_GT(b.minCoeff(), 0.0);
  // Largest |tau_ff − τ_wbc − s b ⊙ q̇_des| over the walking ticks, and the largest |b ⊙ q̇_des| seen.
  auto run = [&](bool impedance, bool feedforward, double s_expected, double& max_ff) {
    ControllerConfig cfg = f.config;
    cfg.impedance.enabled = impedance;
    cfg.wbc.joint_damping_feedforward = feedforward;
    LocomotionController c(f.model, f.robot, cfg, f.gaits, f.foothold, harnessParams());
    LockstepPlanner planner(c, 2);
    JointCommand cmd;
    OperatorCommand walk;
    walk.vx_mps = 0.3;
    c.reset(standingState(0.0));
    double worst = 0.0;
    max_ff = 0.0;
    for (int k = 1; k <= 1000; ++k) {
      const ControlStatus st = lockstepTick(c, planner, standingState(k * kDt), walk, cmd);
      if (k <= 420 || st != ControlStatus::kOk || c.wbcOutput().status != perceptive::WbcStatus::kOk) continue;
      const JointVector ff = b.cwiseProduct(cmd.qd_des);
      max_ff = std::max(max_ff, ff.cwiseAbs().maxCoeff());
      worst = std::max(worst, (cmd.tau_ff - c.wbcOutput().tau - s_expected * ff).cwiseAbs().maxCoeff());
      EXPECT_EQ(cmd.kd.isZero(), !impedance);
    }
    return worst;
  };
  double max_ff = 0.0;
  EXPECT_LT(run(true, true, 0.0, max_ff), 1e-9);
  EXPECT_GT(max_ff, 0.5);  // the swings move the joints: b q̇_des above 0.5 N m somewhere
  EXPECT_LT(run(false, true, 1.0, max_ff), 1e-9);
  EXPECT_GT(max_ff, 0.5);
  EXPECT_LT(run(false, false, 0.0, max_ff), 1e-9);
}

// Stance-reach speed limit (locomotion.reach_limit_m): a stance foot already farther than the limit from its
// hip (LH stretched to 0.62 m) leaves no travel, so while LH stands with a lift-off ahead the smoothed
// command is driven toward reach_limit_min_speed_mps; off it is not limited, and the standing pose only
// briefly (the long first stance of the gait).
TEST(LocomotionControllerTest, StanceReachLimitSlowsTheCommandWhileAStanceLegIsStretched) {
  const Fixture& f = fixture();
  const RobotState stretched = stretchedLhState();
  RobotData d(f.model);
  ASSERT_GT(lhReach(stretched, d), 0.615);
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  struct Run {
    LocomotionCounters n;
    double min_vx = 1e9, max_vx = -1e9;
  };
  auto run = [&](double limit, const RobotState& pose) {
    LocomotionControllerParams lp = f.config.locomotion;
    lp.reach_limit_m = limit;
    lp.reach_limit_min_speed_mps = 0.05;
    LocomotionController c(f.model, f.robot, f.config, f.gaits, f.foothold, lp);
    LockstepPlanner planner(c, 2);
    JointCommand cmd;
    RobotState s = pose;
    s.t_s = 0.0;
    c.reset(s);
    Run r;
    for (int k = 1; k <= 1200; ++k) {
      s.t_s = k * kDt;
      lockstepTick(c, planner, s, walk, cmd);
      if (s.t_s > 2.2) {  // the gait runs (stand-up 1 s, settle 0.5 s, ramp 0.3 s)
        r.min_vx = std::min(r.min_vx, c.smoothedCommand().x());
        r.max_vx = std::max(r.max_vx, c.smoothedCommand().x());
      }
    }
    r.n = c.counters();
    return r;
  };
  const Run off = run(0.0, stretched), on = run(0.56, stretched), stand = run(0.56, standingState(0.0));
  EXPECT_EQ(off.n.reach_limited_ticks, 0u);
  EXPECT_NEAR(off.min_vx, 0.3, 1e-12);
  EXPECT_GT(on.n.reach_limited_ticks, 100u);
  EXPECT_EQ(on.n.min_reach_speed_mps, 0.05);  // no travel left: the floor
  EXPECT_LT(on.min_vx, 0.1);
  EXPECT_LE(on.max_vx, 0.3 + 1e-12);
  // Standing legs (HFE 0.49 m above the foot, 0.11 m outboard) have sqrt(0.56² − 0.11² − 0.49²) ≈ 0.25 m
  // of travel: only the first stance of the second pair, 0.84 s long, limits the speed, to about 0.25/0.84.
  EXPECT_GT(stand.min_vx, 0.25);
  EXPECT_LT(stand.n.reach_limited_ticks, on.n.reach_limited_ticks);
  std::printf("reach limit: %llu limited ticks, smoothed vx in [%.3f, %.3f] m/s (off: [%.3f, %.3f])\n",
              static_cast<unsigned long long>(on.n.reach_limited_ticks), on.min_vx, on.max_vx, off.min_vx, off.max_vx);
}

TEST(LocomotionControllerTest, InvalidStateGivesDamping) {
  auto c = makeController();
  JointCommand cmd;
  c->reset(standingState(0.0));
  RobotState bad = standingState(0.0025);
  bad.q_j(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c->update(bad, OperatorCommand{}, cmd), ControlStatus::kInvalidState);
  EXPECT_EQ(cmd.mode, JointCommand::Mode::kDamping);
  EXPECT_EQ(cmd.kd, JointVector::Constant(c->params().kd_damping));
  EXPECT_EQ(cmd.kp, JointVector::Zero());
  EXPECT_EQ(cmd.tau_ff, JointVector::Zero());
  bad = standingState(0.005);
  bad.q_WB.coeffs() *= 3.0;  // |q| = 3: implausible
  EXPECT_EQ(c->update(bad, OperatorCommand{}, cmd), ControlStatus::kInvalidState);
  EXPECT_EQ(c->counters().invalid_states, 2u);
}

TEST(LocomotionControllerTest, NoAllocationPerTickThroughGaitStartSwingsTouchdownsAndReplans) {
  // 0: contact flags set (early touch-downs); 1: no flags (scheduled touch-downs); 2: no flags with the
  // late touch-down rule (every touch-down searches downward and times out); 3: the same with
  // late_touchdown_min_drop_m 0.05 (on flat ground no swing steps down that far: no late touch-down). Each variant runs in both
  // time modes' planning paths: the planner thread's call every 8 ticks (real time), and LockstepPlanner
  // (lockstep). A terrain source with a terrain snapshot is attached, so the terrain paths run too.
  for (int variant = 0; variant < 4; ++variant) {
    for (const bool lockstep : {false, true}) {
      SCOPED_TRACE(std::to_string(variant) + (lockstep ? " lockstep" : " realtime"));
      const bool measured_contact = variant == 0;
      LocomotionControllerParams p = fixture().config.locomotion;  // shipped: the reach limit runs too
      p.late_touchdown = variant >= 2;
      p.late_touchdown_min_drop_m = variant == 3 ? 0.05 : 0.0;
      auto c = makeController(p);
      LockstepPlanner planner(*c, 2);
      LatestTerrain<FlatTerrain> terrain(FlatTerrain(0.0));
      terrain.publish(FlatTerrain(0.0));
      c->setTerrainSource(&terrain);
      RecordingTimer timer;
      c->attachStageTimer(timer);
      JointCommand cmd;
      OperatorCommand walk;
      walk.vx_mps = 0.3;
      walk.wz_radps = 0.2;
      c->reset(standingState(0.0));
      int k = 1;
      // Warm-up: the stand-up ramp and the first balance tick.
      for (; k <= 401; ++k) c->update(standingState(k * kDt), walk, cmd);
      std::size_t allocations = 0;
      for (; k <= 401 + 1600; ++k) {
        RobotState s = standingState(k * kDt);
        s.contact = {measured_contact, measured_contact, measured_contact, measured_contact};
        if (lockstep) planner.beforeTick();  // Ipopt allocates: outside the counted tick
        {
          perceptive::test::AllocationCounter counter;
          c->update(s, walk, cmd);
          allocations += counter.count();
        }
        if (lockstep) {
          planner.afterTick();
        } else if (k % 8 == 0) {
          c->planOnce();  // the planner thread's work, outside the tick
        }
      }
      EXPECT_EQ(allocations, 0u);
      const LocomotionCounters& n = c->counters();
      EXPECT_GT(n.walking_ticks, 1000u);
      EXPECT_GT(n.plan_requests, 150u);
      EXPECT_GT(n.plans_solved, lockstep ? 150u : 0u);
      EXPECT_GT(n.plan_ticks, 0u);
      EXPECT_EQ(n.terrain_ticks, 1602u);  // balance from t = 1.0 s (tick 400) to tick 2001
      EXPECT_GT(n.touchdowns, 8u);
      EXPECT_EQ(n.early_touchdowns > 0, measured_contact);
      // (the swing aims touchdown_penetration_m = 0.015 m below the foothold: a drop of 0.015 m < 0.05 m)
      EXPECT_EQ(n.late_touchdowns, variant == 2 ? n.touchdowns : 0u);
      EXPECT_EQ(n.late_touchdown_timeouts, n.late_touchdowns);
    }
  }
}

// The perceptive tick: a GridMap handed over through LatestTerrain (the mapper's 6 Hz hand-off, filled in
// place and published every 66 ticks) and the batch foothold search as the provider. Neither the producer's
// hand-off nor the tick allocates.
TEST(LocomotionControllerTest, PerceptiveTickWithGridMapHandOffAndFootholdSearchDoesNotAllocate) {
  auto c = makeController();
  LockstepPlanner planner(*c, 2);
  const GridMap prototype(1.6, 1.6, 0.035, {"elevation", "score", "normal_x", "normal_y", "normal_z"});
  LatestTerrain<GridMap> terrain(prototype);
  FootholdSearchProvider provider(shippedSearchParams(), 0.035,
                                  c->params().foot_point_height_m);
  c->setTerrainSource(&terrain);
  c->setFootholdProvider(&provider);
  // The mapper's side: fill the write slot in place (ground with 2 cm bumps, bad cells under the nominal
  // footholds), recentre
  // on the robot, publish.
  const auto handOff = [&terrain](double x0) {
    GridMap& m = terrain.writeSlot();
    m.moveTo(Eigen::Vector2d(x0, 0.0));
    const int e = m.layerIndex("elevation"), sc = m.layerIndex("score"), nz = m.layerIndex("normal_z");
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        const Eigen::Vector2d p = m.position({ix, iy});
        m.at(e, {ix, iy}) = static_cast<float>(0.01 * std::sin(20.0 * p.x()));
        m.at(sc, {ix, iy}) = std::abs(p.x()) > 0.30 && std::abs(p.x()) < 0.48 ? 0.8f : 0.0f;  // under the feet
        m.at(nz, {ix, iy}) = 1.0f;
      }
    }
    terrain.publish();
  };
  JointCommand cmd;
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  c->reset(standingState(0.0));
  int k = 1;
  for (; k <= 401; ++k) {
    if (k % 66 == 1) handOff(0.0);
    lockstepTick(*c, planner, standingState(k * kDt), walk, cmd);
  }
  std::size_t allocations = 0;
  for (; k <= 401 + 1600; ++k) {
    RobotState s = standingState(k * kDt);
    planner.beforeTick();  // Ipopt allocates: outside the counted tick
    {
      perceptive::test::AllocationCounter counter;
      if (k % 66 == 1) handOff(0.0);
      c->update(s, walk, cmd);
      allocations += counter.count();
    }
    planner.afterTick();
  }
  EXPECT_EQ(allocations, 0u);
  const LocomotionCounters& n = c->counters();
  EXPECT_EQ(n.terrain_ticks, n.foothold_provider_calls);
  EXPECT_GT(n.foothold_status_counts[static_cast<std::size_t>(FootholdStatus::kOk)], 4000u);
  EXPECT_GT(n.touchdowns, 8u);
  EXPECT_GT(n.displaced_touchdowns, 0u);  // the score ridges move footholds off the nominal
}

// Issue #15, stale and bad maps. A map older than max_map_age_s (tick time − its stamp) is not used: the
// ticks run blind, counted in map_stale_ticks, and the foothold provider gets no terrain (kNoTerrain: the
// nominal footholds); a fresh map is used again at once. A map without any valid cell (all NaN) is used, the search falls back to the nominal
// footholds, and the commands stay finite.
TEST(LocomotionControllerTest, StaleMapRunsBlindAndAllNanMapFallsBackToNominal) {
  LocomotionControllerParams p = harnessParams();
  EXPECT_EQ(p.max_map_age_s, 2.0);  // config/controller.yaml
  p.max_map_age_s = 0.5;            // a shorter threshold keeps the test short
  auto c = makeController(p);
  LockstepPlanner planner(*c, 2);
  const GridMap prototype(1.6, 1.6, 0.035, {"elevation", "score", "normal_x", "normal_y", "normal_z"});
  LatestTerrain<GridMap> terrain(prototype);
  FootholdSearchProvider provider(shippedSearchParams(), 0.035,
                                  c->params().foot_point_height_m);
  c->setTerrainSource(&terrain);
  c->setFootholdProvider(&provider);
  const auto publish = [&terrain](float height, double stamp_s) {
    GridMap& m = terrain.writeSlot();
    const int e = m.layerIndex("elevation"), sc = m.layerIndex("score"), nz = m.layerIndex("normal_z");
    m.fill(e, height);
    m.fill(sc, std::isnan(height) ? height : 0.0f);
    m.fill(nz, std::isnan(height) ? height : 1.0f);
    terrain.publish(stamp_s);
  };
  JointCommand cmd;
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  c->reset(standingState(0.0));
  publish(0.0f, 0.0);
  // 0 .. 1.5 s: the map of t = 0 is fresh until 0.5 s, then stale.
  int k = 1;
  for (; k <= 600; ++k) ASSERT_EQ(lockstepTick(*c, planner, standingState(k * kDt), walk, cmd), ControlStatus::kOk);
  const auto status = [](const LocomotionCounters& n, FootholdStatus s) {
    return n.foothold_status_counts[static_cast<std::size_t>(s)];
  };
  LocomotionCounters n = c->counters();
  EXPECT_EQ(n.map_stale_ticks, 400u);  // t in (0.5, 1.5]
  EXPECT_EQ(n.terrain_ticks, 0u);      // balance starts at 1.0 s (stand-up): only stale ticks since
  // The provider is asked without a terrain: every requested leg gets kNoTerrain (the nominal foothold).
  EXPECT_EQ(status(n, FootholdStatus::kOk), 0u);
  EXPECT_GT(status(n, FootholdStatus::kNoTerrain), 400u);
  // A fresh map: used from the next tick on.
  publish(0.0f, k * kDt);
  const auto no_terrain = status(n, FootholdStatus::kNoTerrain);
  for (const int end = k + 200; k < end; ++k) ASSERT_EQ(lockstepTick(*c, planner, standingState(k * kDt), walk, cmd), ControlStatus::kOk);
  n = c->counters();
  EXPECT_EQ(n.map_stale_ticks, 400u);
  EXPECT_EQ(n.terrain_ticks, 200u);
  EXPECT_EQ(status(n, FootholdStatus::kNoTerrain), no_terrain);
  EXPECT_GT(status(n, FootholdStatus::kOk), 400u);
  // All NaN, fresh: used, nothing on it is feasible, the footholds are the nominal ones and finite.
  const auto ok_before = status(n, FootholdStatus::kOk);
  EXPECT_GT(ok_before, 0u);
  publish(std::numeric_limits<float>::quiet_NaN(), k * kDt);
  for (const int end = k + 400; k < end; ++k) {
    if ((end - k) % 66 == 0) publish(std::numeric_limits<float>::quiet_NaN(), k * kDt);
    ASSERT_EQ(lockstepTick(*c, planner, standingState(k * kDt), walk, cmd), ControlStatus::kOk);
    ASSERT_TRUE(cmd.tau_ff.allFinite() && cmd.q_des.allFinite() && cmd.qd_des.allFinite()) << "tick " << k;
    for (const auto& f : c->footholds()) ASSERT_TRUE(f.allFinite()) << "tick " << k;
  }
  n = c->counters();
  EXPECT_EQ(n.map_stale_ticks, 400u);
  EXPECT_GT(n.touchdowns, 4u);
  EXPECT_EQ(status(n, FootholdStatus::kOk), ok_before);
  EXPECT_GT(status(n, FootholdStatus::kNoTerrain) + status(n, FootholdStatus::kNoFeasibleCell) - no_terrain, 400u);
  EXPECT_EQ(n.invalid_states, 0u);
  EXPECT_EQ(n.wbc_failures, 0u);
}

// ---------------------------------------------------------------------------------------------------
// Lockstep planning: the modelled latency and determinism

TEST(LockstepPlannerTest, PlansBecomeUsableExactlyLatencyTicksAfterTheirRequest) {
  for (const std::int64_t latency : {1, 3, 8}) {
    SCOPED_TRACE(latency);
    auto c = makeController();
    LockstepPlanner planner(*c, latency);
    JointCommand cmd;
    OperatorCommand walk;
    walk.vx_mps = 0.3;
    c->reset(standingState(0.0));
    for (int k = 1; k <= 400 + 800; ++k) lockstepTick(*c, planner, standingState(k * kDt), walk, cmd);
    const LocomotionCounters& n = c->counters();
    EXPECT_GT(n.plans_received, 90u);
    EXPECT_EQ(n.plans_received, n.plans_solved);
    // Every plan was first seen `latency` ticks after the tick that requested it.
    EXPECT_EQ(n.plan_latency_ticks_histogram[static_cast<std::size_t>(latency)], n.plans_received);
    EXPECT_EQ(n.plan_latency_ticks_max, static_cast<std::uint64_t>(latency));
    // Before the first plan: `latency` fallback ticks (the requesting tick and the ones in between).
    EXPECT_GE(n.fallback_ticks, static_cast<std::uint64_t>(latency));
  }
  auto c = makeController();
  EXPECT_THROW(LockstepPlanner(*c, 0), ConfigError);
  EXPECT_THROW(LockstepPlanner(*c, 9), ConfigError);  // > plan_every_n_ticks (8)
}

TEST(LockstepPlannerTest, TwoRunsWithTheSameInputsGiveIdenticalCommands) {
  // The lockstep path is deterministic: the same states give bit-identical commands and counters.
  std::vector<JointVector> tau[2];
  LocomotionCounters counters[2];
  for (int run = 0; run < 2; ++run) {
    auto c = makeController();
    LockstepPlanner planner(*c, 2);
    JointCommand cmd;
    OperatorCommand walk;
    walk.vx_mps = 0.3;
    walk.wz_radps = 0.1;
    c->reset(standingState(0.0));
    for (int k = 1; k <= 400 + 800; ++k) {
      RobotState s = standingState(k * kDt);
      s.q_j(2) += 0.01 * std::sin(0.01 * k);  // a state that changes from tick to tick
      lockstepTick(*c, planner, s, walk, cmd);
      tau[run].push_back(cmd.tau_ff + cmd.kp.cwiseProduct(cmd.q_des));
    }
    counters[run] = c->counters();
  }
  ASSERT_EQ(tau[0].size(), tau[1].size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < tau[0].size(); ++k) differing += (tau[0][k].array() != tau[1][k].array()).any() ? 1 : 0;
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(counters[0].plans_solved, counters[1].plans_solved);
  EXPECT_GT(counters[0].plans_solved, 90u);
  EXPECT_EQ(counters[0].plan_ticks, counters[1].plan_ticks);
}

// ---------------------------------------------------------------------------------------------------
// The terrain seam, end to end through the stages (analytic terrains through a LatestTerrain source)

// Runs the controller on the kinematic standing state, walking forward at 0.3 m/s without contact flags
// (scheduled touch-downs), until LF has finished its third swing (the first at full commanded speed) and
// records that swing: maximum of the desired foot height, the foothold at its end, the scheduled
// touch-down time (after any eq. (14) extension), the stance foot it started from. The state does not
// move, so the eq. (12) foothold slides back toward the thigh during the swing (t_touch-down shrinks);
// it stays ahead of the stance foot. The state reports the commanded velocity (position fixed).
struct SwingRecord {
  double max_foot_z = -1e9;
  double touchdown_s = 0.0;
  Eigen::Vector3d foothold = Eigen::Vector3d::Zero();
  Eigen::Vector3d stance = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kNumLegs> normals{};
  bool wbc_ok = true;
};

SwingRecord recordThirdLfSwing(LocomotionController& c) {
  LockstepPlanner planner(c, 2);
  JointCommand cmd;
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  c.reset(standingState(0.0));
  SwingRecord r;
  bool swinging = false;
  int swings = 0;
  for (int k = 1; k <= 400 + 2400 && !(swings == 3 && !swinging); ++k) {
    RobotState s = standingState(k * kDt);
    s.contact = {false, false, false, false};
    s.v_WB_W.x() = walk.vx_mps;  // measured velocity = command: no eq. (4) feedback pulling the foothold back
    lockstepTick(c, planner, s, walk, cmd);
    if (c.phase() != LocomotionController::Phase::kBalance) continue;
    bool now = !c.contactState()[index(Leg::LF)];
    if (now && !swinging) ++swings;
    if (swings < 3) {
      swinging = now;
      continue;
    }
    if (now && !swinging) {
      r.touchdown_s = c.schedule().nextTouchdownTime(Leg::LF);
      r.stance = c.wbcInput().p_WF_des[index(Leg::LF)];
    }
    if (now) {
      r.max_foot_z = std::max(r.max_foot_z, c.wbcInput().p_WF_des[index(Leg::LF)].z());
      r.foothold = c.footholds()[index(Leg::LF)];
      r.touchdown_s = std::max(r.touchdown_s, c.schedule().nextTouchdownTime(Leg::LF));
      r.wbc_ok = r.wbc_ok && c.wbcOutput().status == WbcStatus::kOk;
    }
    swinging = now;
    r.normals = c.wbcInput().n_W;
  }
  return r;
}

TEST(LocomotionTerrainTest, StepAndBoxDriveFootholdHeightsSwingOverAndGaitAdaptation) {
  const Fixture& f = fixture();
  const double foot_point = f.config.locomotion.foot_point_height_m;
  // Flat reference run: where LF stands and where it steps.
  auto flat_c = makeController();
  const SwingRecord flat = recordThirdLfSwing(*flat_c);
  ASSERT_GT(flat.foothold.x() - flat.stance.x(), 0.02);  // it steps forward
  const double z0 = flat.stance.z() - foot_point;          // the ground under the kinematic feet
  const Eigen::Vector2d mid = 0.5 * (flat.stance.head<2>() + flat.foothold.head<2>());
  const double gap = flat.foothold.x() - flat.stance.x();

  // A 0.12 m step up halfway to LF's foothold (also under RF's: the step spans y).
  {
    auto c = makeController();
    LatestTerrain<StepTerrain> terrain(StepTerrain(mid.x(), z0, z0 + 0.12));
    terrain.publish(StepTerrain(mid.x(), z0, z0 + 0.12));
    c->setTerrainSource(&terrain);
    const SwingRecord step = recordThirdLfSwing(*c);
    EXPECT_NE(c->terrain(), nullptr);
    // Foothold height from the terrain (+ the foot point), not from the plane of the stance feet.
    EXPECT_NEAR(step.foothold.z(), z0 + 0.12 + foot_point, 1e-9);
    EXPECT_NEAR(flat.foothold.z(), z0 + foot_point, 1e-3);
    // Swing over the step edge: the apex clears h_obstacle (= the step top) by the configured clearance.
    EXPECT_GE(step.max_foot_z, z0 + 0.12 + f.config.swing.obstacle_clearance_m - 0.02);
    // Eq. (14): the swing over a higher obstacle is extended (touch-down later than on flat ground).
    EXPECT_GT(step.touchdown_s, flat.touchdown_s + 0.01);
    EXPECT_TRUE(step.wbc_ok);

    // The blind trot (footnote 4: no gait adaptation) keeps the nominal timing on the same terrain.
    LocomotionControllerParams blind = harnessParams();
    blind.gait_adaptation = false;
    blind.terrain_normals = false;
    auto b = makeController(blind);
    b->setTerrainSource(&terrain);
    const SwingRecord blind_step = recordThirdLfSwing(*b);
    EXPECT_NEAR(blind_step.touchdown_s, flat.touchdown_s, 1e-9);
  }
  // A 0.18 m box between the stance foot and the foothold, ground level on both sides: the foothold stays
  // on the ground, the swing clears the box top (h_obstacle of eq. (13) from the terrain), far higher
  // than the blind apex over flat ground.
  {
    auto c = makeController();
    const Eigen::Vector2d lo(mid.x() - 0.25 * gap, -1.0), hi(mid.x() + 0.25 * gap, 1.0);
    LatestTerrain<BoxTerrain> terrain(BoxTerrain(z0, lo, hi, 0.18));
    terrain.publish(BoxTerrain(z0, lo, hi, 0.18));
    c->setTerrainSource(&terrain);
    const SwingRecord box = recordThirdLfSwing(*c);
    EXPECT_NEAR(box.foothold.z(), z0 + foot_point, 1e-9);
    EXPECT_GE(box.max_foot_z, z0 + 0.18 + f.config.swing.obstacle_clearance_m - 0.02);
    EXPECT_LT(flat.max_foot_z, z0 + 0.18);
  }
}

TEST(LocomotionTerrainTest, FrictionConesFollowTheTerrainNormalInPerceptiveModeOnly) {
  const double angle = 10.0 * M_PI / 180.0;
  LatestTerrain<SlopeTerrain> terrain(SlopeTerrain(angle, Eigen::Vector2d::UnitX()));
  terrain.publish(SlopeTerrain(angle, Eigen::Vector2d::UnitX()));
  const Eigen::Vector3d n = terrain.acquire()->normal(Eigen::Vector2d::Zero());
  ASSERT_NEAR(n.z(), std::cos(angle), 1e-12);
  for (const bool perceptive : {true, false}) {
    LocomotionControllerParams p = harnessParams();
    p.terrain_normals = perceptive;
    auto c = makeController(p);
    c->setTerrainSource(&terrain);
    JointCommand cmd;
    c->reset(standingState(0.0));
    for (int k = 1; k <= 420; ++k) c->update(standingState(k * kDt), OperatorCommand{}, cmd);
    ASSERT_EQ(c->phase(), LocomotionController::Phase::kBalance);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      const Eigen::Vector3d expected = perceptive ? n : Eigen::Vector3d::UnitZ();
      EXPECT_NEAR((c->wbcInput().n_W[i] - expected).norm(), 0.0, 1e-12) << "leg " << i;
    }
  }
}

TEST(LocomotionTerrainTest, TheTerrainIsTakenFromTheSourceEveryTick) {
  auto c = makeController();
  LatestTerrain<FlatTerrain> terrain(FlatTerrain(0.0));
  c->setTerrainSource(&terrain);
  JointCommand cmd;
  c->reset(standingState(0.0));
  c->update(standingState(kDt), OperatorCommand{}, cmd);
  EXPECT_EQ(c->terrain(), nullptr);  // nothing published yet
  terrain.publish(FlatTerrain(0.25));
  c->update(standingState(2 * kDt), OperatorCommand{}, cmd);
  ASSERT_NE(c->terrain(), nullptr);
  EXPECT_EQ(c->terrain()->height(Eigen::Vector2d(3.0, 1.0)), 0.25);
  terrain.publish(FlatTerrain(0.5));  // the app swaps the map between ticks
  c->update(standingState(3 * kDt), OperatorCommand{}, cmd);
  EXPECT_EQ(c->terrain()->height(Eigen::Vector2d(3.0, 1.0)), 0.5);
  c->setTerrainSource(nullptr);
  c->update(standingState(4 * kDt), OperatorCommand{}, cmd);
  EXPECT_EQ(c->terrain(), nullptr);
}

// ---------------------------------------------------------------------------------------------------
// The foothold seam: a fake provider

class FakeProvider final : public FootholdProvider {
 public:
  void selectFootholds(const FootholdBatchQuery& q, FootholdBatchResult& r) noexcept override {
    ++calls;
    last = q;
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      if (!q.requested[i]) {
        r.status[i] = FootholdStatus::kNotRequested;
        continue;
      }
      switch (static_cast<Leg>(i)) {
        case Leg::LF:  // a foothold of its own, 5 cm ahead and 2 cm inward of the nominal one
          r.p_W[i] = q.nominal[i].p_W + Eigen::Vector3d(0.05, -0.02, 0.0);
          r.status[i] = FootholdStatus::kOk;
          r.kept_previous[i] = true;  // counted: ok and used
          break;
        case Leg::RF:  // failure with a point that must not be used
          r.p_W[i] = Eigen::Vector3d(100.0, 100.0, 100.0);
          r.status[i] = FootholdStatus::kNoFeasibleCell;
          r.kept_previous[i] = true;  // not counted: the status is not ok
          break;
        case Leg::LH:  // "ok" but not finite: rejected, nominal used
          r.p_W[i] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
          r.status[i] = FootholdStatus::kOk;
          break;
        default:
          r.status[i] = FootholdStatus::kNoTerrain;
      }
    }
  }
  int calls = 0;
  FootholdBatchQuery last;
};

TEST(FootholdSeamTest, ControllerUsesTheProvidersFootholdsAndFallsBackToNominalOnFailure) {
  auto c = makeController();
  LockstepPlanner planner(*c, 2);
  FakeProvider provider;
  c->setFootholdProvider(&provider);
  LatestTerrain<FlatTerrain> terrain(FlatTerrain(0.0));
  terrain.publish(FlatTerrain(0.0));
  c->setTerrainSource(&terrain);
  JointCommand cmd;
  OperatorCommand walk;
  walk.vx_mps = 0.3;
  c->reset(standingState(0.0));
  int k = 1;
  std::uint64_t requests_before_last_tick = 0;
  // Run on until a tick that sent a plan request, then keep what that request carried.
  for (; k <= 400 + 300 || c->planRequestCount() == requests_before_last_tick; ++k) {
    requests_before_last_tick = c->planRequestCount();
    lockstepTick(*c, planner, standingState(k * kDt), walk, cmd);
  }
  ASSERT_EQ(c->phase(), LocomotionController::Phase::kBalance);
  const int balance_ticks = static_cast<int>(c->counters().ticks - c->counters().stand_up_ticks);
  EXPECT_EQ(provider.calls, balance_ticks);  // once per balance tick, one batch for all legs
  const auto LF = index(Leg::LF), RF = index(Leg::RF), LH = index(Leg::LH), RH = index(Leg::RH);
  const auto& nominal = c->nominalFootholds();
  EXPECT_NEAR((c->footholds()[LF] - (nominal[LF].p_W + Eigen::Vector3d(0.05, -0.02, 0.0))).norm(), 0.0, 1e-12);
  for (const std::size_t i : {RF, LH, RH}) EXPECT_EQ(c->footholds()[i], nominal[i].p_W) << "leg " << i;
  // The query carries what eqs. (2)-(11) need.
  const FootholdBatchQuery& q = provider.last;
  EXPECT_EQ(q.terrain, c->terrain());
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    EXPECT_TRUE(q.requested[i]);
    EXPECT_EQ(q.nominal[i].p_W, nominal[i].p_W);
    EXPECT_GT((q.nominal[i].p_W_thigh_touchdown - q.nominal[i].p_W_thigh_liftoff).norm(), 0.0);
    EXPECT_TRUE(q.has_previous[i]);
    EXPECT_TRUE(q.p_W_foot_measured[i].allFinite());
    EXPECT_GE(q.t_liftoff_s[i], q.t_touchdown_s[i]);
  }
  EXPECT_NEAR(q.n_plane_W.z(), 1.0, 1e-12);
  // Previous optimum: LF's provider foothold of the previous tick.
  EXPECT_NEAR((q.p_W_previous[LF] - c->footholds()[LF]).norm(), 0.0, 0.01);
  // Counts per status over the requested leg-ticks.
  const LocomotionCounters& n = c->counters();
  const auto b = static_cast<std::uint64_t>(balance_ticks);
  EXPECT_EQ(n.foothold_provider_calls, b);
  EXPECT_EQ(n.foothold_status_counts[static_cast<std::size_t>(FootholdStatus::kOk)], 2u * b);
  EXPECT_EQ(n.foothold_status_counts[static_cast<std::size_t>(FootholdStatus::kNoFeasibleCell)], b);
  EXPECT_EQ(n.foothold_status_counts[static_cast<std::size_t>(FootholdStatus::kNoTerrain)], b);
  EXPECT_EQ(n.foothold_kept_previous, b);  // LF only (RF's flag comes with a failure)
  // The provider's foothold reaches the swing and the ZMP plan: LF's next stance in the support phases is
  // at the provider's point.
  bool found = false;
  const SupportPhaseSequence& seq = c->lastSupportPhases();
  for (std::size_t p = 0; p < seq.size; ++p) {
    if (seq.phases[p].in_contact[LF] && (seq.phases[p].p_W_foot[LF] - c->footholds()[LF]).norm() < 1e-9) found = true;
  }
  EXPECT_TRUE(found);
  // Two more gait cycles: touch-down displacement from the nominal. Only LF's footholds are displaced,
  // each by |(0.05, -0.02)|.
  for (const int end = k + 640; k < end; ++k) lockstepTick(*c, planner, standingState(k * kDt), walk, cmd);
  const double d_lf = std::hypot(0.05, 0.02);
  ASSERT_GE(n.touchdowns, 8u);
  ASSERT_GT(n.displaced_touchdowns, 0u);
  EXPECT_LT(n.displaced_touchdowns, n.touchdowns);
  EXPECT_NEAR(n.max_foothold_displacement_m, d_lf, 1e-9);
  EXPECT_NEAR(n.sum_foothold_displacement_m, d_lf * static_cast<double>(n.displaced_touchdowns), 1e-9);
}

}  // namespace
