#include "perceptive/config/controller_config.hpp"

#include <string>

#include "perceptive/common/errors.hpp"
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
  c.wbc.joint_damping_feedforward = wbc.booleanOr("joint_damping_feedforward", c.wbc.joint_damping_feedforward);
  c.wbc.joint_damping_feedforward_downhill_only =
      wbc.booleanOr("joint_damping_feedforward_downhill_only", c.wbc.joint_damping_feedforward_downhill_only);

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
  if (swing.has("path_clearance")) {
    const YamlSection pc = swing.section("path_clearance");
    auto& q = c.swing.path_clearance;
    q.clearance_m = pc.numberOr("clearance_m", q.clearance_m, ValueRange::nonNegative());
    q.window_m = pc.numberOr("window_m", q.window_m, ValueRange::positive());
    q.lateral_m = pc.numberOr("lateral_m", q.lateral_m, ValueRange::nonNegative());
    q.endpoint_tolerance_m = pc.numberOr("endpoint_tolerance_m", q.endpoint_tolerance_m, ValueRange::nonNegative());
    q.xy_begin_max = pc.numberOr("xy_begin_max", q.xy_begin_max, ValueRange{0.0, 1.0, true, false});
    q.apex_begin_min = pc.numberOr("apex_begin_min", q.apex_begin_min, ValueRange{0.0, 1.0, false, false});
    q.xy_end_min = pc.numberOr("xy_end_min", q.xy_end_min, ValueRange{0.0, 1.0, false, true});
    q.apex_end_max = pc.numberOr("apex_end_max", q.apex_end_max, ValueRange{0.0, 1.0, false, false});
    q.levels = static_cast<int>(pc.integerOr("levels", q.levels, ValueRange::closed(1, 20)));
  }

  const YamlSection torso = root.section("torso");
  c.torso.nominal_height_m = torso.number("nominal_height_m", ValueRange::positive());
  c.torso.kappa = torso.number("kappa", ValueRange::unitInterval());  // eq. (3)
  c.torso.kappa_downhill = torso.numberOr("kappa_downhill", c.torso.kappa, ValueRange::unitInterval());
  c.torso.l_nom_m = torso.number("l_nom_m", ValueRange::positive());  // eq. (3)
  c.torso.k_v = torso.number("k_v", ValueRange::positive());  // eq. (4)
  c.torso.max_leg_extension_m = torso.numberOr("max_leg_extension_m", c.torso.max_leg_extension_m, ValueRange::closed(0.0, 2.0));
  c.torso.height_rate_mps = torso.numberOr("height_rate_mps", c.torso.height_rate_mps, ValueRange::positive());
  c.torso.torso_plane_swing_blend = torso.booleanOr("torso_plane_swing_blend", c.torso.torso_plane_swing_blend);
  c.torso.torso_plane_swing_blend_downhill_only =
      torso.booleanOr("torso_plane_swing_blend_downhill_only", c.torso.torso_plane_swing_blend_downhill_only);
  c.torso.downhill_height_gain_m =
      torso.numberOr("downhill_height_gain_m", c.torso.downhill_height_gain_m, ValueRange::nonNegative());
  c.torso.downhill_pitch_scale =
      torso.numberOr("downhill_pitch_scale", c.torso.downhill_pitch_scale, ValueRange::unitInterval());
  c.torso.downhill_full_slope_deg = torso.numberOr("downhill_full_slope_deg", c.torso.downhill_full_slope_deg,
                                                   ValueRange::halfOpen(0.0, 90.0));

  const YamlSection zmp = root.section("zmp");
  c.zmp.horizon_s = zmp.number("horizon_s", ValueRange::positive());
  c.zmp.support_margin_m = zmp.number("support_margin_m", ValueRange::nonNegative());
  c.zmp.line_tolerance_m = zmp.number("line_tolerance_m", ValueRange::positive());
  c.zmp.samples_per_phase = zmp.integer("samples_per_phase", ValueRange::atLeast(1));
  c.zmp.acceleration_weight = zmp.number("acceleration_weight", ValueRange::nonNegative());
  c.zmp.path_weight = zmp.number("path_weight", ValueRange::nonNegative());
  c.zmp.max_iterations = zmp.integer("max_iterations", ValueRange::atLeast(1));
  c.zmp.max_wall_time_s = zmp.number("max_wall_time_s", ValueRange::positive());
  c.zmp.lockstep_latency_ticks = zmp.integer("lockstep_latency_ticks", ValueRange::atLeast(1));

  const YamlSection loco = root.section("locomotion");
  LocomotionConfig& l = c.locomotion;
  l.gait = loco.string("gait");
  l.stand_up_duration_s = loco.number("stand_up_duration_s", ValueRange::positive());
  l.settle_duration_s = loco.number("settle_duration_s", ValueRange::nonNegative());
  l.plan_every_n_ticks = loco.integer("plan_every_n_ticks", ValueRange::atLeast(1));
  l.max_plan_age_s = loco.number("max_plan_age_s", ValueRange::positive());
  l.max_map_age_s = loco.number("max_map_age_s", ValueRange::nonNegative());
  l.max_plan_deviation_m = loco.number("max_plan_deviation_m", ValueRange::positive());
  l.plan_merge_s = loco.number("plan_merge_s", ValueRange::positive());
  l.max_linear_acceleration_mps2 = loco.number("max_linear_acceleration_mps2", ValueRange::positive());
  l.max_yaw_acceleration_radps2 = loco.number("max_yaw_acceleration_radps2", ValueRange::positive());
  l.stop_threshold = loco.number("stop_threshold", ValueRange::nonNegative());
  l.fallback_time_constant_s = loco.number("fallback_time_constant_s", ValueRange::positive());
  l.max_yaw_lead_rad = loco.number("max_yaw_lead_rad", ValueRange::positive());
  l.terrain_normals = loco.boolean("terrain_normals");
  l.gait_adaptation = loco.boolean("gait_adaptation");
  l.swing_clearance = loco.booleanOr("swing_clearance", l.swing_clearance);
  l.reach_limit_m = loco.numberOr("reach_limit_m", l.reach_limit_m, ValueRange::nonNegative());
  l.reach_limit_min_speed_mps =
      loco.numberOr("reach_limit_min_speed_mps", l.reach_limit_min_speed_mps, ValueRange::nonNegative());
  l.early_touchdown = loco.boolean("early_touchdown");
  l.early_touchdown_min_phase = loco.number("early_touchdown_min_phase", ValueRange::unitInterval());
  l.late_touchdown = loco.boolean("late_touchdown");
  l.late_touchdown_max_s = loco.number("late_touchdown_max_s", ValueRange::nonNegative());
  l.late_touchdown_speed_mps = loco.number("late_touchdown_speed_mps", ValueRange::nonNegative());
  l.late_touchdown_min_drop_m =
      loco.numberOr("late_touchdown_min_drop_m", l.late_touchdown_min_drop_m, ValueRange::nonNegative());
  l.foot_point_height_m = loco.number("foot_point_height_m", ValueRange::closed(-0.1, 0.1));
  l.touchdown_penetration_m = loco.number("touchdown_penetration_m", ValueRange::nonNegative());
  l.blind_obstacle_height_m = loco.number("blind_obstacle_height_m", ValueRange::nonNegative());
  l.swing_apex_fraction = loco.number("swing_apex_fraction", ValueRange{0.0, 1.0, false, false});
  l.kd_damping = loco.number("kd_damping", ValueRange::nonNegative());

  file.checkNoUnknownKeys();
  if (c.zmp.lockstep_latency_ticks > l.plan_every_n_ticks) {
    throw ConfigError(path + ": key 'zmp.lockstep_latency_ticks': expected at most locomotion.plan_every_n_ticks (" +
                      std::to_string(l.plan_every_n_ticks) + "), got " + std::to_string(c.zmp.lockstep_latency_ticks));
  }
  return c;

}

}  // namespace perceptive
