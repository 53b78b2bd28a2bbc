#include "perceptive/config/controller_config.hpp"

#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

namespace {

WbcTaskGains readTask(const YamlSection& s) {
  WbcTaskGains t;
  t.kp = s.vector3("kp", ValueRange::nonNegative());
  t.kd = s.vector3("kd", ValueRange::nonNegative());
  t.weight = s.number("weight", ValueRange::positive());
  return t;
}

std::array<double, kJointsPerLeg> readPerJoint(const YamlSection& s, ValueRange range) {
  std::array<double, kJointsPerLeg> out{};
  for (std::size_t j = 0; j < kJointsPerLeg; ++j) out[j] = s.number(std::string(kJointSuffixes[j]), range);
  return out;
}

}  // namespace

ControllerConfig loadControllerConfig(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  ControllerConfig c;
  c.control_rate_hz = root.number("control_rate_hz", ValueRange::positive());
  c.friction_coefficient = root.number("friction_coefficient", ValueRange::positive());

  const YamlSection wbc = root.section("wbc");
  c.wbc.torso_position = readTask(wbc.section("torso_position"));
  c.wbc.torso_orientation = readTask(wbc.section("torso_orientation"));
  c.wbc.swing_foot = readTask(wbc.section("swing_foot"));
  c.wbc.force_regularization_weight = wbc.number("force_regularization_weight", ValueRange::nonNegative());
  c.wbc.min_normal_force_N = wbc.number("min_normal_force_N", ValueRange::nonNegative());

  // eq. (15)
  const YamlSection imp = root.section("impedance");
  c.impedance.enabled = imp.booleanOr("enabled", c.impedance.enabled);
  c.impedance.kp = readPerJoint(imp.section("kp"), ValueRange::positive());
  c.impedance.kd = readPerJoint(imp.section("kd"), ValueRange::positive());

  const YamlSection swing = root.section("swing");
  c.swing.apex_height_m = swing.number("apex_height_m", ValueRange::positive());
  c.swing.obstacle_clearance_m = swing.number("obstacle_clearance_m", ValueRange::nonNegative());
  c.swing.touchdown_velocity_mps =
      swing.numberOr("touchdown_velocity_mps", c.swing.touchdown_velocity_mps, ValueRange::nonNegative());

  const YamlSection torso = root.section("torso");
  c.torso.nominal_height_m = torso.number("nominal_height_m", ValueRange::positive());
  c.torso.kappa = torso.number("kappa", ValueRange::unitInterval());  // eq. (3)
  c.torso.l_nom_m = torso.number("l_nom_m", ValueRange::positive());  // eq. (3)
  c.torso.k_v = torso.number("k_v", ValueRange::positive());  // eq. (4)

  const YamlSection zmp = root.section("zmp");
  c.zmp.horizon_s = zmp.number("horizon_s", ValueRange::positive());
  c.zmp.support_margin_m = zmp.number("support_margin_m", ValueRange::nonNegative());
  c.zmp.line_tolerance_m = zmp.number("line_tolerance_m", ValueRange::positive());
  c.zmp.samples_per_phase = zmp.integer("samples_per_phase", ValueRange::atLeast(1));
  c.zmp.acceleration_weight = zmp.number("acceleration_weight", ValueRange::nonNegative());
  c.zmp.path_weight = zmp.number("path_weight", ValueRange::nonNegative());
  c.zmp.max_iterations = zmp.integer("max_iterations", ValueRange::atLeast(1));
  c.zmp.max_wall_time_s = zmp.number("max_wall_time_s", ValueRange::positive());

  file.checkNoUnknownKeys();
  return c;
}

}  // namespace perceptive
