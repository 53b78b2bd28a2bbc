#include "perceptive/config/mapping_config.hpp"

#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

MappingConfig loadMappingConfig(const std::string& path) {
  const YamlFile file(path);
  const YamlSection root = file.root();
  MappingConfig c;

  const YamlSection grid = root.section("grid");
  c.grid.length_x_m = grid.number("length_x_m", ValueRange::positive());
  c.grid.length_y_m = grid.number("length_y_m", ValueRange::positive());
  c.grid.resolution_m = grid.number("resolution_m", ValueRange::positive());
  c.grid.center_ahead_m = grid.numberOr("center_ahead_m", c.grid.center_ahead_m, ValueRange::closed(-0.5 * c.grid.length_x_m, 0.5 * c.grid.length_x_m));

  const YamlSection sensor = root.section("sensor");
  c.sensor.min_range_m = sensor.number("min_range_m", ValueRange::nonNegative());
  c.sensor.max_range_m = sensor.number("max_range_m", ValueRange::above(c.sensor.min_range_m));
  c.sensor.update_rate_hz = sensor.number("update_rate_hz", ValueRange::positive());
  c.sensor.sigma_const_m = sensor.number("sigma_const_m", ValueRange::nonNegative());
  c.sensor.sigma_quad_per_m = sensor.number("sigma_quad_per_m", ValueRange::nonNegative());
  c.sensor.quad_offset_m = sensor.number("quad_offset_m", ValueRange::nonNegative());
  c.sensor.sigma_lateral = sensor.number("sigma_lateral", ValueRange::nonNegative());
  c.sensor.foot_rejection_radius_m = sensor.number("foot_rejection_radius_m", ValueRange::nonNegative());
  c.sensor.body_margin_m = sensor.numberOr("body_margin_m", c.sensor.body_margin_m, ValueRange::nonNegative());

  const YamlSection var = root.section("variance");
  c.variance.min_m2 = var.number("min_m2", ValueRange::positive());
  c.variance.max_m2 = var.number("max_m2", ValueRange::above(c.variance.min_m2));
  c.variance.process_noise_m2_per_s = var.number("process_noise_m2_per_s", ValueRange::nonNegative());
  c.variance.mahalanobis_threshold = var.number("mahalanobis_threshold", ValueRange::positive());

  const YamlSection drift = root.section("drift_compensation");
  c.drift_compensation.enabled = drift.booleanOr("enabled", c.drift_compensation.enabled);
  c.drift_compensation.gain = drift.number("gain", ValueRange::unitInterval());
  c.drift_compensation.min_cells = drift.integerOr("min_cells", c.drift_compensation.min_cells, ValueRange::atLeast(1));
  c.drift_compensation.max_offset_m = drift.numberOr("max_offset_m", c.drift_compensation.max_offset_m, ValueRange::positive());

  const YamlSection vis = root.section("visibility_cleanup");
  c.visibility_cleanup.enabled = vis.boolean("enabled");
  c.visibility_cleanup.clearance_m = vis.number("clearance_m", ValueRange::nonNegative());
  c.visibility_cleanup.ray_stride = vis.integer("ray_stride", ValueRange::atLeast(1));
  c.visibility_cleanup.skip_cells = vis.integer("skip_cells", ValueRange::atLeast(0));
  c.visibility_cleanup.upper_bound = vis.booleanOr("upper_bound", c.visibility_cleanup.upper_bound);
  c.visibility_cleanup.upper_bound_margin_m =
      vis.numberOr("upper_bound_margin_m", c.visibility_cleanup.upper_bound_margin_m, ValueRange::nonNegative());

  if (root.has("edge_sharpening")) {
    const YamlSection es = root.section("edge_sharpening");
    auto& e = c.edge_sharpening;
    e.enabled = es.booleanOr("enabled", e.enabled);
    e.laplacian_threshold_m = es.numberOr("laplacian_threshold_m", e.laplacian_threshold_m, ValueRange::positive());
    e.blur_sigma_cells = es.numberOr("blur_sigma_cells", e.blur_sigma_cells, ValueRange::closed(0.1, 5.0));
    e.window_radius_cells = es.integerOr("window_radius_cells", e.window_radius_cells, ValueRange::closed(1, 20));
  }

  if (root.has("normals")) {
    const YamlSection ns = root.section("normals");
    c.normals.slope_limited = ns.booleanOr("slope_limited", c.normals.slope_limited);
  }

  file.checkNoUnknownKeys();
  return c;
}

}  // namespace perceptive
