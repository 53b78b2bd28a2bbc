// config/mapping.yaml loads with the paper's grid, optional keys default as documented, and malformed
// copies fail with exact messages.
#include "perceptive/config/mapping_config.hpp"

#include <gtest/gtest.h>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

TEST(MappingConfig, ShippedFileLoads) {
  const MappingConfig c = loadMappingConfig(test::repoPath("config/mapping.yaml"));
  EXPECT_EQ(c.grid.length_x_m, 1.6);  // paper Sec. IV-B
  EXPECT_EQ(c.grid.length_y_m, 1.6);
  EXPECT_EQ(c.grid.resolution_m, 0.035);
  EXPECT_EQ(c.sensor.min_range_m, 0.3);
  EXPECT_EQ(c.sensor.max_range_m, 3.0);
  EXPECT_EQ(c.sensor.update_rate_hz, 6.0);  // paper Sec. VI
  EXPECT_EQ(c.sensor.sigma_const_m, 0.0012);
  EXPECT_EQ(c.sensor.sigma_quad_per_m, 0.0019);
  EXPECT_EQ(c.sensor.quad_offset_m, 0.4);
  EXPECT_EQ(c.sensor.sigma_lateral, 0.0014);
  EXPECT_EQ(c.sensor.foot_rejection_radius_m, 0.1);
  EXPECT_EQ(c.variance.min_m2, 1e-6);
  EXPECT_EQ(c.variance.max_m2, 0.01);
  EXPECT_EQ(c.variance.process_noise_m2_per_s, 1e-4);
  EXPECT_EQ(c.variance.mahalanobis_threshold, 2.5);
  EXPECT_TRUE(c.drift_compensation.enabled);
  EXPECT_EQ(c.drift_compensation.gain, 1.0);
  EXPECT_TRUE(c.visibility_cleanup.enabled);
  EXPECT_EQ(c.visibility_cleanup.clearance_m, 0.03);
  EXPECT_EQ(c.visibility_cleanup.ray_stride, 8);
  EXPECT_EQ(c.visibility_cleanup.skip_cells, 2);
  EXPECT_TRUE(c.visibility_cleanup.upper_bound);
  EXPECT_EQ(c.visibility_cleanup.upper_bound_margin_m, 0.01);
  EXPECT_TRUE(c.edge_sharpening.enabled);
  EXPECT_EQ(c.edge_sharpening.laplacian_threshold_m, 0.005);
  EXPECT_EQ(c.edge_sharpening.blur_sigma_cells, 1.0);
  EXPECT_EQ(c.edge_sharpening.window_radius_cells, 3);
  EXPECT_EQ(c.grid.center_ahead_m, 0.3);
  EXPECT_TRUE(c.normals.slope_limited);
}

TEST(MappingConfig, NormalsSectionIsOptionalAndChecked) {
  const std::string absent = mutatedConfig("mapping.yaml", "normals:\n  slope_limited: true\n", "");
  EXPECT_TRUE(loadMappingConfig(absent).normals.slope_limited);  // the default
  const std::string off = mutatedConfig("mapping.yaml", "  slope_limited: true\n", "  slope_limited: false\n");
  EXPECT_FALSE(loadMappingConfig(off).normals.slope_limited);
  const std::string bad = mutatedConfig("mapping.yaml", "  slope_limited: true\n", "  slope_limited: 1\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(bad); }),
            bad + ": key 'normals.slope_limited': expected a boolean (true or false), got 1");
  const std::string unknown = mutatedConfig("mapping.yaml", "  slope_limited: true\n",
                                            "  slope_limited: true\n  method: sobel\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(unknown); }),
            unknown + ": key 'normals.method': unknown key (allowed: slope_limited)");
}

TEST(MappingConfig, EdgeSharpeningWindowMustBeAtLeastOneCell) {
  const std::string p = test::mutatedConfig("mapping.yaml", "  window_radius_cells: 3", "  window_radius_cells: 0");
  EXPECT_NE(test::configError([&] { loadMappingConfig(p); }).find("key 'edge_sharpening.window_radius_cells'"),
            std::string::npos);
}

TEST(MappingConfig, DriftCompensationEnabledDefaultsToTrue) {
  const std::string p = mutatedConfig("mapping.yaml", "  enabled: true\n", "");
  EXPECT_TRUE(loadMappingConfig(p).drift_compensation.enabled);
  const std::string q = mutatedConfig("mapping.yaml", "  enabled: true\n", "  enabled: false\n");
  EXPECT_FALSE(loadMappingConfig(q).drift_compensation.enabled);
}

TEST(MappingConfig, DriftCompensationGatesAreOptionalAndChecked) {
  const MappingConfig shipped = loadMappingConfig(test::repoPath("config/mapping.yaml"));
  EXPECT_EQ(shipped.drift_compensation.min_cells, 50);
  EXPECT_EQ(shipped.drift_compensation.max_offset_m, 0.1);
  const std::string absent =
      mutatedConfig("mapping.yaml", "  min_cells: 50 ", "  # min_cells: 50 ");
  EXPECT_EQ(loadMappingConfig(absent).drift_compensation.min_cells, DriftCompensationConfig{}.min_cells);
  const std::string zero = mutatedConfig("mapping.yaml", "  min_cells: 50 ", "  min_cells: 0 ");
  EXPECT_NE(configError([&] { loadMappingConfig(zero); }).find(zero + ": key 'drift_compensation.min_cells'"),
            std::string::npos);
  const std::string neg = mutatedConfig("mapping.yaml", "  max_offset_m: 0.1 ", "  max_offset_m: -0.1 ");
  EXPECT_NE(configError([&] { loadMappingConfig(neg); }).find(neg + ": key 'drift_compensation.max_offset_m'"),
            std::string::npos);
}

TEST(MappingConfig, NonBooleanSwitch) {
  const std::string p = mutatedConfig("mapping.yaml", "  enabled: true\n", "  enabled: yes\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'drift_compensation.enabled': expected a boolean (true or false), got 'yes'");
}

TEST(MappingConfig, UnknownNestedKey) {
  const std::string p = mutatedConfig("mapping.yaml", "  resolution_m: 0.035\n",
                                      "  resolution_m: 0.035\n  extra: 1\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'grid.extra': unknown key (allowed: length_x_m, length_y_m, resolution_m, center_ahead_m)");
}

TEST(MappingConfig, MaxRangeMustExceedMinRange) {
  const std::string p = mutatedConfig("mapping.yaml", "max_range_m: 3.0", "max_range_m: 0.2");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'sensor.max_range_m': expected a number > 0.3, got 0.2");
}

TEST(MappingConfig, MissingNestedKey) {
  const std::string p = mutatedConfig("mapping.yaml", "  resolution_m: 0.035\n", "");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'grid.resolution_m': missing (expected a number > 0)");
}

TEST(MappingConfig, UpperBoundKeysAreOptionalAndChecked) {
  const std::string without = mutatedConfig("mapping.yaml", "  upper_bound_margin_m: 0.01\n", "");
  const MappingConfig c = loadMappingConfig(without);
  EXPECT_EQ(c.visibility_cleanup.upper_bound_margin_m, 0.01);  // the default
  const std::string p = mutatedConfig("mapping.yaml", "  upper_bound_margin_m: 0.01\n", "  upper_bound_margin_m: -0.01\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'visibility_cleanup.upper_bound_margin_m': expected a number >= 0, got -0.01");
  const std::string q = mutatedConfig("mapping.yaml", "  upper_bound: ", "  upper_bounds: ");
  EXPECT_NE(configError([&] { loadMappingConfig(q); }).find("key 'visibility_cleanup.upper_bounds': unknown key"),
            std::string::npos);
}

TEST(MappingConfig, VisibilityCleanupStrideMustBePositive) {
  const std::string p = mutatedConfig("mapping.yaml", "  ray_stride: 8\n", "  ray_stride: 0\n");
  EXPECT_EQ(configError([&] { loadMappingConfig(p); }),
            p + ": key 'visibility_cleanup.ray_stride': expected an integer >= 1, got 0");
}

}  // namespace
}  // namespace perceptive
