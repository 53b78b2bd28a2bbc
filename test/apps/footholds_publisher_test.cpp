// The controller's foothold debug output (apps/common/footholds_publisher.hpp): what it publishes on
// PERCEPTIVE_FOOTHOLDS equals the LocomotionController's footholds, and filling + encoding the message
// does not allocate (what lcm_publish does inside is LCM's: its file provider used here allocates one
// event per message; the UDP provider of the trials is not measured here). LCM's file provider
// (file://…?mode=w) stands in for the network: it writes every published message to a log, so the test
// reads back exactly what went out.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcm/lcm.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <perceptive_lcm/footholds_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include "alloc_counter.hpp"
#include "channels.hpp"
#include "footholds_publisher.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/control/locomotion_planning.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

TEST(FootholdsPublisherTest, PublishesTheControllersFootholdsWithoutAllocating) {
  const RobotConfig robot = loadRobotConfig(kRoot + "/config/robot.yaml");
  const ControllerConfig config = loadControllerConfig(kRoot + "/config/controller.yaml");
  const std::vector<GaitPattern> gaits = loadGaits(kRoot + "/config/gaits.yaml");
  const FootholdConfig foothold = loadFootholdConfig(kRoot + "/config/foothold.yaml");
  RobotModelOptions o;
  o.armature = JointArmature::fromPerType(robot.armature_kgm2);
  const RobotModel model = RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, o);
  LocomotionController controller(model, robot, config, gaits, foothold, config.locomotion);
  LockstepPlanner planner(controller, 2);

  const std::string path = "/tmp/footholds_publisher_test_" + std::to_string(getpid()) + ".lcm";
  lcm_t* lcm = lcm_create(("file://" + path + "?mode=w").c_str());
  ASSERT_NE(lcm, nullptr);
  app::FootholdsPublisher publisher(lcm, controller, nullptr);

  // Standing on the nominal pose, trot commanded (0.3 m/s): stand-up, then the gait starts and the
  // footholds move. Record what the controller holds after each tick.
  RobotState s;
  s.p_WB = Eigen::Vector3d(0.0, 0.0, robot.nominal_base_height_m);
  s.q_j = robot.q_j_stand;
  s.contact = {true, true, true, true};
  controller.reset(s);
  OperatorCommand command;
  command.vx_mps = 0.3;
  JointCommand cmd;
  perceptive_lcm::robot_state_t state_msg{};
  constexpr int kTicks = 800;
  std::vector<std::array<Eigen::Vector3d, kNumLegs>> used, nominal;
  used.reserve(kTicks);
  nominal.reserve(kTicks);
  std::size_t allocations = 0;
  for (int k = 0; k < kTicks; ++k) {
    s.t_s = 0.0025 * k;
    planner.beforeTick();
    controller.update(s, command, cmd);
    planner.afterTick();
    state_msg.utime = std::llround(s.t_s * 1e6);
    state_msg.seq = k;
    {
      test::AllocationCounter counter;
      ASSERT_EQ(publisher.encode(state_msg), static_cast<int>(publisher.buffer().size()));
      allocations += counter.count();
    }
    publisher.afterTick(state_msg);
    used.push_back(controller.footholds());
    std::array<Eigen::Vector3d, kNumLegs> nom;
    for (std::size_t i = 0; i < kNumLegs; ++i) nom[i] = controller.nominalFootholds()[i].p_W;
    nominal.push_back(nom);
  }
  lcm_destroy(lcm);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(publisher.published(), static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(publisher.errors(), 0u);

  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  int n = 0;
  double moved_m = 0.0;  // how far the footholds moved over the run (the test is not about zeros)
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
    ASSERT_STREQ(e->channel.c_str(), lcm_channels::FOOTHOLDS);
    perceptive_lcm::footholds_t m;
    ASSERT_GE(m.decode(e->data, 0, e->datalen), 0);
    ASSERT_LT(n, kTicks);
    EXPECT_EQ(m.utime, std::llround(0.0025 * n * 1e6));
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(m.p_WF_optimal[i][c], used[static_cast<std::size_t>(n)][i][c]);
        EXPECT_EQ(m.p_WF_nominal[i][c], nominal[static_cast<std::size_t>(n)][i][c]);
      }
      EXPECT_FALSE(m.valid[i]);  // no foothold search attached
      EXPECT_EQ(m.search_duration_s[i], 0.0);
    }
    moved_m = std::max(moved_m, (used[static_cast<std::size_t>(n)][0] - used[0][0]).norm());
    ++n;
  }
  EXPECT_EQ(n, kTicks);
  EXPECT_GT(moved_m, 0.05);  // LF stepped forward after the stand-up
  std::remove(path.c_str());
}

}  // namespace
