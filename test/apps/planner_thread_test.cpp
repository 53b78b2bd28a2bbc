// Tests of the real-time planner thread (apps/common/planner_thread.hpp): it solves the tick's plan
// requests beside the loop and the tick uses its plans; its wall-clock deadline stops a solve that runs
// too long (the plan is then not replaced) and a stop that fires late never cuts the next solve short.
#include "planner_thread.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/robot_config.hpp"

namespace {

using namespace perceptive;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

std::unique_ptr<LocomotionController> makeController(RobotState& stand) {
  const RobotConfig robot = loadRobotConfig(kRoot + "/config/robot.yaml");
  const ControllerConfig config = loadControllerConfig(kRoot + "/config/controller.yaml");
  RobotModelOptions o;
  o.armature = JointArmature::fromPerType(robot.armature_kgm2);
  const RobotModel model = RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, o);
  stand.p_WB = Eigen::Vector3d(0.0, 0.0, robot.nominal_base_height_m);
  stand.q_j = robot.q_j_stand;
  stand.contact = {true, true, true, true};
  return std::make_unique<LocomotionController>(model, robot, config, loadGaits(kRoot + "/config/gaits.yaml"),
                                                loadFootholdConfig(kRoot + "/config/foothold.yaml"));
}

// Ticks the controller on the kinematic standing state at ~4x real time while the planner thread runs:
// `ticks` ticks, and then on while `more()` holds, up to `max_ticks` (the solver's share of a loaded
// machine, e.g. under the sanitizers beside other tests, decides how many solves fit in a fixed number
// of ticks; the test asks for a number of solves, not for a speed).
template <class More>
void walk(LocomotionController& c, RobotState s, int ticks, More&& more, int max_ticks) {
  JointCommand cmd;
  OperatorCommand command;
  command.vx_mps = 0.3;
  c.reset(s);
  for (int k = 1; k <= ticks || (k <= max_ticks && more()); ++k) {
    s.t_s = k * 0.0025;
    c.update(s, command, cmd);
    std::this_thread::sleep_for(std::chrono::microseconds(600));
  }
}

void walk(LocomotionController& c, RobotState s, int ticks) {
  walk(c, s, ticks, [] { return false; }, ticks);
}

TEST(PlannerThreadTest, SolvesTheTicksRequestsAndTheTickUsesThePlans) {
  RobotState s;
  auto c = makeController(s);
  app::PlannerThread planner(*c, 1.0);  // a generous deadline: every solve completes
  walk(*c, s, 400 + 800, [&] { return c->counters().plans_received <= 40u; }, 40000);
  planner.stop();
  EXPECT_GT(planner.solves(), 40u);
  EXPECT_EQ(planner.failures(), 0u);
  EXPECT_EQ(planner.deadlineStops(), 0u);
  EXPECT_GT(c->counters().plan_ticks, 600u);
  EXPECT_GT(c->counters().plans_received, 40u);
  // The hand-off took at least one tick (never the requesting tick itself).
  EXPECT_EQ(c->counters().plan_latency_ticks_histogram[0], 0u);
}

TEST(PlannerThreadTest, WallClockDeadlineStopsLongSolvesAndALateStopIsWithdrawn) {
  RobotState s;
  auto c = makeController(s);
  {
    app::PlannerThread planner(*c, 20e-6);  // 20 µs: shorter than any Ipopt solve
    walk(*c, s, 400 + 400);
    planner.stop();
    // The watchdog is an ordinary thread: on a loaded machine it may be scheduled after a short solve
    // has already ended, so a few solves can still complete; most must be stopped.
    EXPECT_GT(planner.deadlineStops(), 10u);
    EXPECT_GT(planner.failures(), 10u);
    EXPECT_LT(4 * planner.solves(), planner.failures());
    EXPECT_LT(c->counters().plan_ticks, c->counters().fallback_ticks);
  }
  // The same controller afterwards, with a normal deadline: no stop request left over from the watchdog.
  app::PlannerThread planner(*c, 1.0);
  walk(*c, s, 400 + 400);
  planner.stop();
  EXPECT_GT(planner.solves(), 20u);
  EXPECT_EQ(planner.failures(), 0u);
}

}  // namespace
