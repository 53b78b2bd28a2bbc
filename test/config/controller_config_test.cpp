// config/controller.yaml loads with the values the pipeline uses, optional keys default as documented,
// and malformed copies fail with exact messages.
#include "perceptive/config/controller_config.hpp"

#include <gtest/gtest.h>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

TEST(ControllerConfig, ShippedFileLoads) {
  const ControllerConfig c = loadControllerConfig(test::repoPath("config/controller.yaml"));
  EXPECT_EQ(c.control_rate_hz, 400.0);
  EXPECT_EQ(c.friction_coefficient, 0.6);
  EXPECT_EQ(c.wbc.torso_position.kp, Eigen::Vector3d(100.0, 100.0, 200.0));
  EXPECT_EQ(c.wbc.torso_position.kd, Eigen::Vector3d(20.0, 20.0, 28.0));
  EXPECT_EQ(c.wbc.torso_orientation.kp, Eigen::Vector3d(200.0, 200.0, 100.0));
  EXPECT_EQ(c.wbc.swing_foot.kd, Eigen::Vector3d(40.0, 40.0, 40.0));
  EXPECT_EQ(c.wbc.swing_foot.weight, 10.0);
  EXPECT_EQ(c.wbc.force_regularization_weight, 1e-4);
  EXPECT_EQ(c.wbc.min_normal_force_N, 5.0);
  EXPECT_TRUE(c.impedance.enabled);
  EXPECT_EQ(c.impedance.kp, (std::array<double, 3>{40.0, 40.0, 40.0}));
  EXPECT_EQ(c.impedance.kd, (std::array<double, 3>{1.0, 1.0, 1.0}));
  EXPECT_EQ(c.swing.apex_height_m, 0.10);
  EXPECT_EQ(c.swing.obstacle_clearance_m, 0.05);
  EXPECT_EQ(c.swing.touchdown_velocity_mps, 0.05);
  EXPECT_EQ(c.torso.nominal_height_m, 0.52);
  EXPECT_EQ(c.torso.kappa, 0.5);
  EXPECT_EQ(c.torso.l_nom_m, 0.52);
  EXPECT_EQ(c.torso.k_v, 0.1);
  EXPECT_EQ(c.zmp.horizon_s, 0.8);
  EXPECT_EQ(c.zmp.support_margin_m, 0.02);
  EXPECT_EQ(c.zmp.line_tolerance_m, 0.01);
  EXPECT_EQ(c.zmp.samples_per_phase, 5);
  EXPECT_EQ(c.zmp.acceleration_weight, 1e-3);
  EXPECT_EQ(c.zmp.path_weight, 1.0);
  EXPECT_EQ(c.zmp.max_iterations, 100);
  EXPECT_EQ(c.zmp.max_wall_time_s, 0.02);
}

TEST(ControllerConfig, OptionalKeysTakeDocumentedDefaults) {
  std::string text = test::readText(test::repoPath("config/controller.yaml"));
  for (const std::string line :
       {"  enabled: true\n", "  touchdown_velocity_mps: 0.05   # downward foot speed at touch-down\n"}) {
    const std::size_t pos = text.find(line);
    ASSERT_NE(pos, std::string::npos) << line;
    text.erase(pos, line.size());
  }
  const ControllerConfig c = loadControllerConfig(test::writeFixture("controller.yaml", text));
  EXPECT_TRUE(c.impedance.enabled);
  EXPECT_EQ(c.swing.touchdown_velocity_mps, 0.0);
  EXPECT_EQ(c.impedance.kp[1], 40.0);  // the rest is unaffected
}

TEST(ControllerConfig, ImpedanceCanBeDisabled) {
  const std::string p = mutatedConfig("controller.yaml", "  enabled: true\n", "  enabled: false\n");
  EXPECT_FALSE(loadControllerConfig(p).impedance.enabled);
}

TEST(ControllerConfig, NegativeImpedanceGain) {
  const std::string p = mutatedConfig("controller.yaml", "kp: {HAA: 40.0, HFE: 40.0",
                                      "kp: {HAA: 40.0, HFE: -3");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'impedance.kp.HFE': expected a number > 0, got -3");
}

TEST(ControllerConfig, GainVectorOfWrongLength) {
  const std::string p = mutatedConfig("controller.yaml", "kp: [100.0, 100.0, 200.0]", "kp: [100.0, 100.0]");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'wbc.torso_position.kp': expected a sequence of 3 numbers, got a sequence of 2");
}

TEST(ControllerConfig, KappaOutsideUnitInterval) {
  const std::string p = mutatedConfig("controller.yaml", "kappa: 0.5", "kappa: 1.5");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'torso.kappa': expected a number in [0, 1], got 1.5");
}

TEST(ControllerConfig, NonIntegerIterationCount) {
  const std::string p = mutatedConfig("controller.yaml", "samples_per_phase: 5", "samples_per_phase: 2.5");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'zmp.samples_per_phase': expected an integer >= 1, got 2.5");
}

TEST(ControllerConfig, UnknownNestedKey) {
  const std::string p = mutatedConfig("controller.yaml", "  apex_height_m: 0.10\n",
                                      "  apex_height_m: 0.10\n  apex_time: 0.5\n");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'swing.apex_time': unknown key (allowed: apex_height_m, obstacle_clearance_m, "
                "touchdown_velocity_mps)");
}

}  // namespace
}  // namespace perceptive
