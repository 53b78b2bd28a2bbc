#include "perceptive/config/robot_config.hpp"


#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Reads {HAA: .., HFE: .., KFE: ..} into an array indexed by joint type.
std::array<double, kJointsPerLeg> readPerJoint(const YamlSection& s, ValueRange range) {
  std::array<double, kJointsPerLeg> out{};
  for (std::size_t j = 0; j < kJointsPerLeg; ++j) out[j] = s.number(std::string(kJointSuffixes[j]), range);
  return out;
}
}  // namespace

RobotConfig loadRobotConfig(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  RobotConfig c;
  c.urdf = root.string("urdf");
  c.armature_kgm2 = readPerJoint(root.section("armature_kgm2"), ValueRange::nonNegative());
  if (root.has("joint_damping_Nms_per_rad")) {
    c.joint_damping_Nms_per_rad = readPerJoint(root.section("joint_damping_Nms_per_rad"), ValueRange::nonNegative());
  }
  c.torque_limit_Nm = root.number("torque_limit_Nm", ValueRange::positive());
  c.velocity_limit_rad_s = root.number("velocity_limit_rad_s", ValueRange::positive());

  const YamlSection pose = root.section("standing_pose_rad");
  const ValueRange angle = ValueRange::closed(-kPi, kPi);
  const std::array<double, kJointsPerLeg> front = readPerJoint(pose.section("front"), angle);
  const std::array<double, kJointsPerLeg> hind = readPerJoint(pose.section("hind"), angle);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const auto& q = isFront(static_cast<Leg>(leg)) ? front : hind;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) c.q_j_stand(leg * kJointsPerLeg + j) = q[j];
  }
  c.nominal_base_height_m = root.number("nominal_base_height_m", ValueRange::positive());
  file.checkNoUnknownKeys();
  return c;
}

}  // namespace perceptive
