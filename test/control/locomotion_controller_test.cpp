// Tests of the LocomotionController (src/control/locomotion_controller.cpp) and its plan hand-off pieces
// (src/control/locomotion_planning.cpp): support phases built from a trot schedule against the trot's
// closed-form timing, the latest-value exchange, the fallback COM reference and plan acceptance/staleness,
// the StageTimer hook, invalid input, and no allocation per tick over gait start, swings, touch-downs and
// re-plans. The closed loop in MuJoCo is tested through run_trial (test/apps/trot_integration_test.cpp).
#include <gtest/gtest.h>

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
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/control/locomotion_planning.hpp"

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
    o.armature = robot.armature_kgm2[0];
    return o;
  }());
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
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

TEST(LatestExchangeTest, ServesTheNewestValueAndTellsFreshness) {
  LatestExchange<int> x;
  bool fresh = true;
  EXPECT_EQ(x.latest(&fresh), nullptr);
  EXPECT_FALSE(fresh);
  x.publish(1);
  x.publish(2);
  const int* v = x.latest(&fresh);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(*v, 2);
  EXPECT_TRUE(fresh);
  v = x.latest(&fresh);
  EXPECT_EQ(*v, 2);
  EXPECT_FALSE(fresh);
  x.publish(3);
  EXPECT_EQ(*x.latest(&fresh), 3);
  EXPECT_TRUE(fresh);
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

std::unique_ptr<LocomotionController> makeController(PlanningMode mode) {
  const Fixture& f = fixture();
  LocomotionControllerParams p;
  p.planning = mode;
  // These tests check the plan hand-off logic, not the solver deadline: in external mode the deadline
  // (config 20 ms, an Ipopt CPU-time limit) is ~10x too tight for a cold solve in a sanitizer build.
  ControllerConfig config = f.config;
  config.zmp.max_wall_time_s = 1.0;
  return std::make_unique<LocomotionController>(f.model, f.robot, config, f.gaits, f.foothold, nullptr, p);
}

constexpr double kDt = 0.0025;

TEST(LocomotionControllerTest, UnknownGaitThrowsNamingIt) {
  const Fixture& f = fixture();
  LocomotionControllerParams p;
  p.gait = "gallop";
  try {
    LocomotionController c(f.model, f.robot, f.config, f.gaits, f.foothold, nullptr, p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gait 'gallop' not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trot"), std::string::npos) << e.what();
  }
  p = LocomotionControllerParams{};
  p.plan_every_n_ticks = 0;
  EXPECT_THROW(LocomotionController(f.model, f.robot, f.config, f.gaits, f.foothold, nullptr, p), ConfigError);
}

TEST(LocomotionControllerTest, StandsUpThenBalancesAndStandsStillOnZeroCommand) {
  auto c = makeController(PlanningMode::kSynchronous);
  JointCommand cmd;
  c->reset(standingState(0.0));
  int k = 1;
  for (; k < 400; ++k) ASSERT_EQ(c->update(standingState(k * kDt), OperatorCommand{}, cmd), ControlStatus::kOk);
  EXPECT_EQ(c->phase(), LocomotionController::Phase::kStandUp);
  EXPECT_EQ(c->counters().stand_up_ticks, 399u);  // the ramp ends at 1.0 s: the tick at t = 1.0 balances
  for (; k <= 1200; ++k) ASSERT_EQ(c->update(standingState(k * kDt), OperatorCommand{}, cmd), ControlStatus::kOk);
  EXPECT_EQ(c->phase(), LocomotionController::Phase::kBalance);
  EXPECT_TRUE(c->schedule().isStanding());
  EXPECT_EQ(c->counters().walking_ticks, 0u);
  EXPECT_EQ(cmd.mode, JointCommand::Mode::kTorque);
  // Synchronous planning: a plan every 8 ticks, all accepted, and the COM reference comes from them.
  EXPECT_EQ(c->counters().plan_requests, (801u + 7u) / 8u);
  EXPECT_EQ(c->counters().plans_solved, c->counters().plan_requests);
  EXPECT_TRUE(c->comReferenceFromPlan());
  EXPECT_EQ(c->counters().fallback_ticks, 1u);  // the first balance tick, before the first plan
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
  auto c = makeController(PlanningMode::kExternal);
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

TEST(LocomotionControllerTest, ReportsItsSixStagesEveryBalanceTick) {
  auto c = makeController(PlanningMode::kExternal);
  RecordingTimer timer;
  c->attachStageTimer(timer);
  EXPECT_EQ(timer.names, (std::vector<std::string>{"schedule", "footholds", "plan", "swing", "wbc", "impedance"}));
  JointCommand cmd;
  c->reset(standingState(0.0));
  for (int k = 1; k <= 500; ++k) c->update(standingState(k * kDt), OperatorCommand{}, cmd);
  const int balance = static_cast<int>(c->counters().ticks - c->counters().stand_up_ticks);
  EXPECT_EQ(balance, 101);
  for (std::size_t s = 0; s < timer.names.size(); ++s) {
    EXPECT_EQ(timer.begins[s], balance) << timer.names[s];
    EXPECT_EQ(timer.ends[s], balance) << timer.names[s];
  }
}

TEST(LocomotionControllerTest, InvalidStateGivesDamping) {
  auto c = makeController(PlanningMode::kExternal);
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
  // late touch-down rule (every touch-down searches downward and times out).
  for (int variant = 0; variant < 3; ++variant) {
    SCOPED_TRACE(variant);
    const bool measured_contact = variant == 0;
    const Fixture& f = fixture();
    LocomotionControllerParams p;
    p.planning = PlanningMode::kExternal;
    p.late_touchdown = variant == 2;
    auto c = std::make_unique<LocomotionController>(f.model, f.robot, f.config, f.gaits, f.foothold, nullptr, p);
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
      {
        perceptive::test::AllocationCounter counter;
        c->update(s, walk, cmd);
        allocations += counter.count();
      }
      if (k % 8 == 0) c->planOnce();  // the planner thread's work, outside the tick (Ipopt allocates)
    }
    EXPECT_EQ(allocations, 0u);
    const LocomotionCounters& n = c->counters();
    EXPECT_GT(n.walking_ticks, 1000u);
    EXPECT_GT(n.plan_requests, 150u);
    EXPECT_GT(n.plans_solved, 0u);
    EXPECT_GT(n.plan_ticks, 0u);
    EXPECT_GT(n.touchdowns, 8u);
    EXPECT_EQ(n.early_touchdowns > 0, measured_contact);
    EXPECT_EQ(n.late_touchdowns, variant == 2 ? n.touchdowns : 0u);
    EXPECT_EQ(n.late_touchdown_timeouts, n.late_touchdowns);
  }
}

}  // namespace
