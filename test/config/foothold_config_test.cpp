// config/foothold.yaml loads with the paper's search radius and a valid eq. (5) weighting, and malformed
// copies (λ sum, unknown key, negative weight) fail with exact messages.
#include "perceptive/config/foothold_config.hpp"

#include <gtest/gtest.h>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

TEST(FootholdConfig, ShippedFileLoads) {
  const FootholdConfig c = loadFootholdConfig(test::repoPath("config/foothold.yaml"));
  EXPECT_EQ(c.search_radius_m, 0.35);  // paper Sec. IV-B
  EXPECT_EQ(c.weights.default_leg_configuration, 10.0);
  EXPECT_EQ(c.weights.foothold_score, 3.8);
  EXPECT_EQ(c.weights.push_over, 1.1);
  EXPECT_EQ(c.weights.support_area, 1.0);
  EXPECT_EQ(c.weights.previous_foothold, 0.5);
  EXPECT_EQ(c.weights.leg_over_extension, 0.1);
  EXPECT_EQ(c.score.lambda_edges, 0.4);
  EXPECT_EQ(c.score.lambda_slope, 0.3);
  EXPECT_EQ(c.score.lambda_roughness, 0.3);
  EXPECT_EQ(c.score.window_radius_m, 0.07);
  EXPECT_EQ(c.score.unobserved_score, 0.0);
  EXPECT_TRUE(c.score.scale_to_max_step_edge);
  EXPECT_EQ(c.max_step_height_m, 0.25);
  EXPECT_EQ(c.min_foot_distance_m, 0.10);
  EXPECT_EQ(c.k_o, 0.5);
  EXPECT_FALSE(c.constraints.reachability);
  EXPECT_TRUE(c.constraints.shank_clearance);  // on in the shipped config (#13, seventh round)
  EXPECT_EQ(c.constraints.shank_clearance_m, 0.03);
  EXPECT_EQ(c.constraints.shank_skip_m, 0.05);
  EXPECT_EQ(c.constraints.collision_margin_m, 0.01);
  EXPECT_TRUE(c.constraints.check_liftoff);
  EXPECT_FALSE(c.constraints.liftoff_base_rises);
  EXPECT_EQ(c.constraints.pit_radius_m, 0.07);  // the pit and drop checks are on in the shipped config
  EXPECT_EQ(c.constraints.pit_depth_m, 0.03);
  EXPECT_EQ(c.constraints.drop_radius_m, 0.04);
  EXPECT_EQ(c.constraints.drop_depth_m, 0.03);
  EXPECT_EQ(c.constraints.late_swing_window_s, 0.15);
  EXPECT_EQ(c.constraints.late_swing_max_height_change_m, 0.05);
  EXPECT_EQ(c.dlc_vertical_scale, 0.0);
}

TEST(FootholdConfig, OptionalConstraintsSectionIsOptionalAndStrict) {
  // Without the section: the defaults (all off).
  const std::string without = mutatedConfig(
      "foothold.yaml",
      "constraints:\n  reachability: false      # the candidate within the joint limits\n"
      "  shank_clearance: true    # the knee-foot segment above the map ...\n"
      "  shank_clearance_m: 0.03  # ... by this much (shank radius 0.0175 m + margin)\n"
      "  shank_skip_m: 0.05       # the part next to the foot that is not checked\n"
      "  collision_margin_m: 0.01 # with the URDF's shank collision capsules: clearance beyond their radius\n"
      "  check_liftoff: true      # also at the predicted base pose of the lift-off that ends the stance\n"
      "  liftoff_base_rises: false # ... where that pose may lie higher than touch-down (false: the climb is not the "
      "hip's)\n"
      "  pit_radius_m: 0.07       # pit check: no map cell within this radius higher than the candidate ... (0 = off)\n"
      "  pit_depth_m: 0.03        # ... by more than this (a trench between beams, the foot of a riser)\n"
      "  drop_radius_m: 0.04      # drop check: no map cell within this radius lower than the candidate ... (0 = off)\n"
      "  drop_depth_m: 0.03       # ... by more than this (a cell straddling the top edge of a step or beam)\n"
      "  late_swing_window_s: 0.15 # late-swing commitment: this close to touch-down a swinging foot keeps ... (0 = "
      "off)\n"
      "  late_swing_max_height_change_m: 0.05 # ... its target's height within this (no retarget onto another "
      "tread)",
      "");
  const FootholdConfig c = loadFootholdConfig(without);
  EXPECT_FALSE(c.constraints.reachability);
  EXPECT_FALSE(c.constraints.shank_clearance);
  EXPECT_FALSE(c.constraints.check_liftoff);
  EXPECT_EQ(c.constraints.late_swing_window_s, 0.0);
  EXPECT_EQ(c.constraints.shank_clearance_m, 0.03);
  EXPECT_FALSE(c.constraints.liftoff_base_rises);
  const std::string rises = mutatedConfig("foothold.yaml", "  liftoff_base_rises: false", "  liftoff_base_rises: true");
  EXPECT_TRUE(loadFootholdConfig(rises).constraints.liftoff_base_rises);
  // Inside it, unknown keys and out-of-range values fail loudly.
  const std::string unknown = mutatedConfig("foothold.yaml", "  reachability: false", "  reachable: false");
  EXPECT_NE(configError([&] { loadFootholdConfig(unknown); }).find("key 'constraints.reachable': unknown key"),
            std::string::npos);
  const std::string pit = mutatedConfig("foothold.yaml", "  pit_radius_m: 0.07 ", "  pit_radius_m: 0.6 ");
  EXPECT_EQ(configError([&] { loadFootholdConfig(pit); }),
            pit + ": key 'constraints.pit_radius_m': expected a number in [0, 0.5], got 0.6");
  const std::string bad = mutatedConfig("foothold.yaml", "  shank_clearance_m: 0.03", "  shank_clearance_m: -0.01");
  EXPECT_EQ(configError([&] { loadFootholdConfig(bad); }),
            bad + ": key 'constraints.shank_clearance_m': expected a number >= 0, got -0.01");
}

TEST(FootholdConfig, ScoreScaleIsAnOptionalStrictBoolean) {
  const std::string off = mutatedConfig("foothold.yaml", "  scale_to_max_step_edge: true",
                                        "  scale_to_max_step_edge: false");
  EXPECT_FALSE(loadFootholdConfig(off).score.scale_to_max_step_edge);
  const std::string absent = mutatedConfig("foothold.yaml", "  scale_to_max_step_edge: true", "");
  EXPECT_TRUE(loadFootholdConfig(absent).score.scale_to_max_step_edge);  // the default
  const std::string bad = mutatedConfig("foothold.yaml", "  scale_to_max_step_edge: true",
                                        "  scale_to_max_step_edge: 2");
  const std::string e = configError([&] { loadFootholdConfig(bad); });
  EXPECT_NE(e.find(bad + ": key 'score.scale_to_max_step_edge': expected a boolean (true or false)"), std::string::npos)
      << e;
}

TEST(FootholdConfig, ShippedWeightsFollowThePapersOrder) {
  // Sec. IV-C lists the objectives (2), (5), (6), (7), (8), (9) in descending order of weight.
  const FootholdConfig c = loadFootholdConfig(test::repoPath("config/foothold.yaml"));
  const FootholdWeights& w = c.weights;
  EXPECT_GT(w.default_leg_configuration, w.foothold_score);
  EXPECT_GT(w.foothold_score, w.push_over);
  EXPECT_GT(w.push_over, w.support_area);
  EXPECT_GT(w.support_area, w.previous_foothold);
  EXPECT_GT(w.previous_foothold, w.leg_over_extension);
  EXPECT_GT(w.leg_over_extension, 0.0);
  EXPECT_NEAR(c.score.lambda_edges + c.score.lambda_slope + c.score.lambda_roughness, 1.0, 1e-15);
}

TEST(FootholdConfig, LambdaSumViolation) {
  const std::string p = mutatedConfig("foothold.yaml", "lambda_roughness: 0.3", "lambda_roughness: 0.4");
  EXPECT_EQ(configError([&] { loadFootholdConfig(p); }),
            p + ": key 'score': expected lambda_edges + lambda_slope + lambda_roughness = 1 (within 1e-06), "
                "got 1.1");
}

TEST(FootholdConfig, LambdaSumToleranceIs1e6) {
  const std::string inside = mutatedConfig("foothold.yaml", "lambda_roughness: 0.3",
                                           "lambda_roughness: 0.3000009");
  EXPECT_NEAR(loadFootholdConfig(inside).score.lambda_roughness, 0.3000009, 1e-15);
  const std::string outside = mutatedConfig("foothold.yaml", "lambda_roughness: 0.3",
                                            "lambda_roughness: 0.299998");
  EXPECT_EQ(configError([&] { loadFootholdConfig(outside); }),
            outside + ": key 'score': expected lambda_edges + lambda_slope + lambda_roughness = 1 (within "
                      "1e-06), got 0.999998");
}

TEST(FootholdConfig, UnknownTopLevelKey) {
  const std::string p = mutatedConfig("foothold.yaml", "search_radius_m: 0.35",
                                      "search_radius: 0.35\nsearch_radius_m: 0.35");
  EXPECT_EQ(configError([&] { loadFootholdConfig(p); }),
            p + ": key 'search_radius': unknown key (allowed: search_radius_m, weights, score, "
                "max_step_height_m, min_foot_distance_m, k_o, dlc_vertical_scale, constraints)");
}

TEST(FootholdConfig, NegativeWeight) {
  const std::string p = mutatedConfig("foothold.yaml", "push_over: 1.1", "push_over: -2.0");
  EXPECT_EQ(configError([&] { loadFootholdConfig(p); }),
            p + ": key 'weights.push_over': expected a number >= 0, got -2.0");
}

TEST(FootholdConfig, MissingSection) {
  const std::string text = test::readText(test::repoPath("config/foothold.yaml"));
  const std::size_t from = text.find("weights:");
  const std::size_t to = text.find("# Foothold score");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const std::string p = test::writeFixture("foothold.yaml", text.substr(0, from) + text.substr(to));
  EXPECT_EQ(configError([&] { loadFootholdConfig(p); }), p + ": key 'weights': missing (expected a map)");
}

}  // namespace
}  // namespace perceptive
