// config/robot.yaml loads with the ANYmal C figures, its standing height agrees with the leg geometry,
// and malformed copies of it fail with exact messages.
#include "perceptive/config/robot_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

TEST(RobotConfig, JointDampingIsOptional) {
  const std::string p = mutatedConfig("robot.yaml", "joint_damping_Nms_per_rad: {HAA: 1.0, HFE: 1.0, KFE: 1.0}", "");
  EXPECT_EQ(loadRobotConfig(p).joint_damping_Nms_per_rad, (std::array<double, 3>{0.0, 0.0, 0.0}));
}

TEST(RobotConfig, ShippedFileLoads) {
  const RobotConfig c = loadRobotConfig(test::repoPath("config/robot.yaml"));
  EXPECT_EQ(c.urdf, "models/anymal_c/anymal_c.urdf");
  EXPECT_EQ(c.armature_kgm2, (std::array<double, 3>{0.01, 0.01, 0.01}));
  EXPECT_EQ(c.joint_damping_Nms_per_rad, (std::array<double, 3>{1.0, 1.0, 1.0}));  // = the MJCF (model_files_test: kDamping)
  EXPECT_EQ(c.torque_limit_Nm, 80.0);
  EXPECT_EQ(c.velocity_limit_rad_s, 7.5);
  EXPECT_EQ(c.nominal_base_height_m, 0.54);
  // Leg order LF, RF, LH, RH: front legs HFE +0.6 / KFE -0.9, hind legs the opposite, HAA 0.
  Eigen::Matrix<double, 12, 1> expected;
  expected << 0, 0.6, -0.9, 0, 0.6, -0.9, 0, -0.6, 0.9, 0, -0.6, 0.9;
  EXPECT_EQ(c.q_j_stand, expected);
}

// Independent reference: planar forward kinematics of one leg from anymal_c_parameters.md §1.2 (HFE->KFE
// (0, -0.285) in x-z, KFE->sphere centre (±0.08795, -0.31547), sphere radius 0.03; HFE/KFE about +y,
// HFE at base height). The nominal base height is the touch-down height of the standing pose, which for
// this pose is 0.54061 m; the file rounds it to 0.54.
double touchDownHeight(double hfe, double kfe, double x_sign) {
  const auto rotY = [](double t, double x, double z) {
    return Eigen::Vector2d(x * std::cos(t) + z * std::sin(t), -x * std::sin(t) + z * std::cos(t));
  };
  const Eigen::Vector2d knee = rotY(hfe, 0.0, -0.285);
  const Eigen::Vector2d sphere = knee + rotY(hfe + kfe, x_sign * 0.08795, -0.31547);
  return -(sphere.y() - 0.03);
}

TEST(RobotConfig, NominalBaseHeightMatchesStandingPoseGeometry) {
  const RobotConfig c = loadRobotConfig(test::repoPath("config/robot.yaml"));
  const double front = touchDownHeight(c.q_j_stand(1), c.q_j_stand(2), +1.0);   // LF
  const double hind = touchDownHeight(c.q_j_stand(7), c.q_j_stand(8), -1.0);    // LH
  EXPECT_NEAR(front, 0.540610, 1e-6);
  EXPECT_NEAR(hind, front, 1e-12);  // front/hind mirror symmetry of the pose
  EXPECT_NEAR(c.nominal_base_height_m, front, 1e-3);
}

TEST(RobotConfig, MissingUrdf) {
  const std::string p = mutatedConfig("robot.yaml", "urdf: models/anymal_c/anymal_c.urdf\n", "");
  EXPECT_EQ(configError([&] { loadRobotConfig(p); }), p + ": key 'urdf': missing (expected a string)");
}

TEST(RobotConfig, NegativeTorqueLimit) {
  const std::string p = mutatedConfig("robot.yaml", "torque_limit_Nm: 80.0", "torque_limit_Nm: -80.0");
  EXPECT_EQ(configError([&] { loadRobotConfig(p); }),
            p + ": key 'torque_limit_Nm': expected a number > 0, got -80.0");
}

TEST(RobotConfig, StandingAngleOutOfRange) {
  const std::string p = mutatedConfig("robot.yaml", "hind:  {HAA: 0.0, HFE: -0.6",
                                      "hind:  {HAA: 0.0, HFE: -4");
  EXPECT_EQ(configError([&] { loadRobotConfig(p); }),
            p + ": key 'standing_pose_rad.hind.HFE': expected a number in [-3.14159265358979, "
                "3.14159265358979], got -4");
}

TEST(RobotConfig, UnknownJointName) {
  const std::string p = mutatedConfig("robot.yaml", "KFE: 0.01}", "KFE: 0.01, HIP: 0.02}");
  EXPECT_EQ(configError([&] { loadRobotConfig(p); }),
            p + ": key 'armature_kgm2.HIP': unknown key (allowed: HAA, HFE, KFE)");
}

TEST(RobotConfig, WrongTypeForSection) {
  const std::string p = mutatedConfig("robot.yaml", "armature_kgm2: {HAA: 0.01, HFE: 0.01, KFE: 0.01}",
                                      "armature_kgm2: 0.01");
  EXPECT_EQ(configError([&] { loadRobotConfig(p); }), p + ": key 'armature_kgm2': expected a map, got 0.01");
}

}  // namespace
}  // namespace perceptive
