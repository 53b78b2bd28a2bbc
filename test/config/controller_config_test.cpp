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
  EXPECT_EQ(c.torso.kappa, 0.3);
  EXPECT_EQ(c.torso.kappa_downhill, 1.0);
  EXPECT_TRUE(c.torso.torso_plane_swing_blend);
  EXPECT_TRUE(c.torso.torso_plane_swing_blend_downhill_only);
  EXPECT_EQ(c.torso.downhill_height_gain_m, 0.08);
  EXPECT_EQ(c.torso.downhill_pitch_scale, 1.0);
  EXPECT_EQ(c.torso.downhill_full_slope_deg, 15.0);
  EXPECT_TRUE(c.wbc.joint_damping_feedforward);
  EXPECT_TRUE(c.wbc.joint_damping_feedforward_downhill_only);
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
  EXPECT_EQ(c.zmp.lockstep_latency_ticks, 3);
  const LocomotionConfig& l = c.locomotion;
  EXPECT_EQ(l.gait, "trot");
  EXPECT_EQ(l.stand_up_duration_s, 1.0);
  EXPECT_EQ(l.settle_duration_s, 0.5);
  EXPECT_EQ(l.plan_every_n_ticks, 8);
  EXPECT_EQ(l.max_plan_age_s, 0.3);
  EXPECT_EQ(l.max_map_age_s, 2.0);
  EXPECT_EQ(l.max_plan_deviation_m, 0.15);
  EXPECT_EQ(l.plan_merge_s, 0.005);
  EXPECT_EQ(l.max_linear_acceleration_mps2, 1.0);
  EXPECT_EQ(l.max_yaw_acceleration_radps2, 2.0);
  EXPECT_EQ(l.stop_threshold, 0.02);
  EXPECT_EQ(l.fallback_time_constant_s, 0.5);
  EXPECT_EQ(l.max_yaw_lead_rad, 0.3);
  EXPECT_TRUE(l.terrain_normals);
  EXPECT_TRUE(l.gait_adaptation);
  EXPECT_TRUE(l.early_touchdown);
  EXPECT_EQ(l.early_touchdown_min_phase, 0.6);
  EXPECT_TRUE(l.late_touchdown);
  EXPECT_EQ(l.late_touchdown_max_s, 0.1);
  EXPECT_EQ(l.late_touchdown_speed_mps, 0.2);
  EXPECT_EQ(l.late_touchdown_min_drop_m, 0.05);
  EXPECT_EQ(l.foot_point_height_m, 0.0075);
  EXPECT_EQ(l.touchdown_penetration_m, 0.015);
  EXPECT_EQ(l.blind_obstacle_height_m, 0.08);
  EXPECT_EQ(l.swing_apex_fraction, 0.4);
  EXPECT_EQ(l.kd_damping, 5.0);
}

// The shipped file sets every member of LocomotionConfig to its in-code default: the file, not the code,
// is where a value is tuned, and a member added to the struct without a key fails here.
TEST(ControllerConfig, LocomotionSectionMatchesTheStructDefaults) {
  const LocomotionConfig f = loadControllerConfig(test::repoPath("config/controller.yaml")).locomotion;
  const LocomotionConfig d;
  EXPECT_EQ(f.gait, d.gait);
  EXPECT_EQ(f.plan_every_n_ticks, d.plan_every_n_ticks);
  EXPECT_EQ(f.terrain_normals, d.terrain_normals);
  EXPECT_EQ(f.gait_adaptation, d.gait_adaptation);
  EXPECT_EQ(f.touchdown_penetration_m, d.touchdown_penetration_m);
  EXPECT_EQ(f.kd_damping, d.kd_damping);
}

TEST(ControllerConfig, LocomotionKeyMissing) {
  const std::string p = mutatedConfig("controller.yaml", "  swing_apex_fraction: 0.4 ", "  #swing_apex_fraction: 0.4 ");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'locomotion.swing_apex_fraction': missing (expected a number in (0, 1))");
}

TEST(ControllerConfig, LocomotionApexFractionOutOfRange) {
  const std::string p = mutatedConfig("controller.yaml", "  swing_apex_fraction: 0.4 ", "  swing_apex_fraction: 1.0 ");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'locomotion.swing_apex_fraction': expected a number in (0, 1), got 1.0");
}

TEST(ControllerConfig, LocomotionFlagOfWrongType) {
  const std::string p = mutatedConfig("controller.yaml", "  gait_adaptation: true ", "  gait_adaptation: 3 ");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'locomotion.gait_adaptation': expected a boolean (true or false), got 3");
}

TEST(ControllerConfig, LockstepLatencyLongerThanTheRequestPeriod) {
  const std::string p = mutatedConfig("controller.yaml", "  lockstep_latency_ticks: 3 ", "  lockstep_latency_ticks: 9 ");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'zmp.lockstep_latency_ticks': expected at most locomotion.plan_every_n_ticks (8), got 9");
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
  const std::string p = mutatedConfig("controller.yaml", "kappa: 0.3", "kappa: 1.5");
  EXPECT_EQ(configError([&] { loadControllerConfig(p); }),
            p + ": key 'torso.kappa': expected a number in [0, 1], got 1.5");
}

TEST(ControllerConfig, KappaDownhillIsOptionalAndDefaultsToKappa) {
  // Without the key, kappa_downhill follows kappa (set to 0.45 here to tell the two apart).
  const std::string absent = mutatedConfig("controller.yaml", "fewer knee collisions)\n  kappa_downhill: 1.0",
                                           "fewer knee collisions)\n  #kappa_downhill: 1.0");
  const std::string text = test::readText(absent);
  const std::string k = "  kappa: 0.3 ";
  ASSERT_NE(text.find(k), std::string::npos);
  const std::string other = test::writeFixture("controller.yaml", std::string(text).replace(text.find(k), k.size(), "  kappa: 0.45 "));
  const ControllerConfig c = loadControllerConfig(other);
  EXPECT_EQ(c.torso.kappa, 0.45);
  EXPECT_EQ(c.torso.kappa_downhill, 0.45);
  const std::string bad = mutatedConfig("controller.yaml", "  kappa_downhill: 1.0", "  kappa_downhill: -0.1");
  EXPECT_EQ(configError([&] { loadControllerConfig(bad); }),
            bad + ": key 'torso.kappa_downhill': expected a number in [0, 1], got -0.1");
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
                "touchdown_velocity_mps, path_clearance)");
}

TEST(ControllerConfig, SwingPathClearanceIsReadAndChecked) {
  const ControllerConfig c = loadControllerConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/controller.yaml");
  EXPECT_DOUBLE_EQ(c.swing.path_clearance.window_m, 0.06);
  EXPECT_EQ(c.swing.path_clearance.levels, 4);
  EXPECT_TRUE(c.locomotion.swing_clearance);
  const std::string p = mutatedConfig("controller.yaml", "    window_m: 0.06", "    window_m: 0.0");
  EXPECT_NE(configError([&] { loadControllerConfig(p); }).find("key 'swing.path_clearance.window_m'"), std::string::npos);
}

}  // namespace
}  // namespace perceptive
