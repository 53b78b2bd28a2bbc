#include "perceptive/config/foothold_config.hpp"

#include <cmath>

#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

namespace {
constexpr double kLambdaSumTolerance = 1e-6;
}  // namespace

FootholdConfig loadFootholdConfig(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  FootholdConfig c;
  c.search_radius_m = root.number("search_radius_m", ValueRange::positive());

  const YamlSection w = root.section("weights");
  c.weights.default_leg_configuration = w.number("default_leg_configuration", ValueRange::nonNegative());
  c.weights.foothold_score = w.number("foothold_score", ValueRange::nonNegative());
  c.weights.push_over = w.number("push_over", ValueRange::nonNegative());
  c.weights.support_area = w.number("support_area", ValueRange::nonNegative());
  c.weights.previous_foothold = w.number("previous_foothold", ValueRange::nonNegative());
  c.weights.leg_over_extension = w.number("leg_over_extension", ValueRange::nonNegative());

  // eq. (5)
  const YamlSection s = root.section("score");
  c.score.lambda_edges = s.number("lambda_edges", ValueRange::unitInterval());
  c.score.lambda_slope = s.number("lambda_slope", ValueRange::unitInterval());
  c.score.lambda_roughness = s.number("lambda_roughness", ValueRange::unitInterval());
  const double sum = c.score.lambda_edges + c.score.lambda_slope + c.score.lambda_roughness;
  if (std::abs(sum - 1.0) > kLambdaSumTolerance) {
    s.fail("", "lambda_edges + lambda_slope + lambda_roughness = 1 (within " +
                   YamlSection::formatNumber(kLambdaSumTolerance) + ")",
           YamlSection::formatNumber(sum));
  }
  c.score.window_radius_m = s.number("window_radius_m", ValueRange::positive());
  c.score.unobserved_score = s.numberOr("unobserved_score", c.score.unobserved_score, ValueRange::unitInterval());
  c.score.scale_to_max_step_edge = s.booleanOr("scale_to_max_step_edge", c.score.scale_to_max_step_edge);

  c.max_step_height_m = root.number("max_step_height_m", ValueRange::positive());      // eq. (10)
  c.min_foot_distance_m = root.number("min_foot_distance_m", ValueRange::positive());  // eq. (11)
  c.k_o = root.number("k_o", ValueRange::nonNegative());  // eq. (14)
  c.dlc_vertical_scale = root.numberOr("dlc_vertical_scale", c.dlc_vertical_scale, ValueRange::unitInterval());
  if (root.has("constraints")) {  // optional: the search's optional constraints, all off by default
    const YamlSection k = root.section("constraints");
    FootholdOptionalConstraints& o = c.constraints;
    o.reachability = k.booleanOr("reachability", o.reachability);
    o.shank_clearance = k.booleanOr("shank_clearance", o.shank_clearance);
    o.shank_clearance_m = k.numberOr("shank_clearance_m", o.shank_clearance_m, ValueRange::nonNegative());
    o.shank_skip_m = k.numberOr("shank_skip_m", o.shank_skip_m, ValueRange::nonNegative());
    o.collision_margin_m = k.numberOr("collision_margin_m", o.collision_margin_m, ValueRange::nonNegative());
    o.check_liftoff = k.booleanOr("check_liftoff", o.check_liftoff);
    o.liftoff_base_rises = k.booleanOr("liftoff_base_rises", o.liftoff_base_rises);
    o.pit_radius_m = k.numberOr("pit_radius_m", o.pit_radius_m, ValueRange::closed(0.0, 0.5));
    o.pit_depth_m = k.numberOr("pit_depth_m", o.pit_depth_m, ValueRange::nonNegative());
    o.drop_radius_m = k.numberOr("drop_radius_m", o.drop_radius_m, ValueRange::closed(0.0, 0.5));
    o.drop_depth_m = k.numberOr("drop_depth_m", o.drop_depth_m, ValueRange::nonNegative());
    o.late_swing_window_s = k.numberOr("late_swing_window_s", o.late_swing_window_s, ValueRange::closed(0.0, 1.0));
    o.late_swing_max_height_change_m =
        k.numberOr("late_swing_max_height_change_m", o.late_swing_max_height_change_m, ValueRange::nonNegative());
  }

  file.checkNoUnknownKeys();
  return c;
}

}  // namespace perceptive
