// Tests of ElevationMapping (src/map/elevation_mapping.cpp) on synthetic clouds from a sensor 1 m above
// the ground looking straight down (points on an analytic terrain, height noise of the configured sensor
// model): flat ground, a 0.17 m step, point rejection (non-finite, range, robot feet), the paper's drift
// compensation against a constant z drift of the sensor pose, a new obstacle, and no allocation.
#include "perceptive/map/elevation_mapping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/map/terrain_layers.hpp"

namespace {

using namespace perceptive;

MappingConfig config() { return loadMappingConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/mapping.yaml"); }

// Sensor 1 m above (cx, cy, 0), optical axis (S z) pointing down (W -z), S x along W x.
struct Sensor {
  Eigen::Vector3d p_WS;
  Eigen::Quaterniond q_WS;
};
Sensor downward(const Eigen::Vector2d& c, double height = 1.0) {
  return {Eigen::Vector3d(c.x(), c.y(), height), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))};
}

// n points on z = terrain(x, y) uniformly over [lo, hi]^2, in S, with height noise of the sensor model.
std::vector<float> cloud(const Sensor& s, const std::function<double(double, double)>& terrain, const Eigen::Vector2d& lo,
                         const Eigen::Vector2d& hi, int n, const ElevationMapping& m, std::mt19937& rng,
                         double z_bias = 0.0) {
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<float> pts;
  const Eigen::Matrix3d R_SW = s.q_WS.toRotationMatrix().transpose();
  for (int k = 0; k < n; ++k) {
    const double x = ux(rng), y = uy(rng);
    Eigen::Vector3d p_W(x, y, terrain(x, y));
    const double depth = (R_SW * (p_W - s.p_WS)).z();
    p_W.z() += m.pointSigma(depth) * gauss(rng) + z_bias;
    const Eigen::Vector3d p_S = R_SW * (p_W - s.p_WS);
    pts.insert(pts.end(), {static_cast<float>(p_S.x()), static_cast<float>(p_S.y()), static_cast<float>(p_S.z())});
  }
  return pts;
}

ElevationUpdateStats integrate(ElevationMapping& m, const Sensor& s, const std::vector<float>& pts, double t,
                               const std::vector<Eigen::Vector3d>& body = {}) {
  PointCloudInput in;
  in.t_s = t;
  in.p_WS = s.p_WS;
  in.q_WS = s.q_WS;
  in.points_S = pts.data();
  in.num_points = pts.size() / 3;
  in.p_W_body = body.data();
  in.num_body = body.size();
  return m.update(in);
}

// 95th percentile of |map − truth| over the known cells whose whole square lies on one side of x_edge
// (all cells if x_edge is NaN); also the fraction of cells known.
struct MapError {
  double p95 = 0.0;
  double known = 0.0;
};
MapError mapError(const ElevationMapping& m, const std::function<double(double, double)>& truth, double x_edge = NAN) {
  const GridMap& g = m.map();
  const int e = g.layerIndex(ElevationMapping::kElevation);
  std::vector<double> err;
  int known = 0, all = 0;
  for (int iy = 0; iy < g.sizeY(); ++iy) {
    for (int ix = 0; ix < g.sizeX(); ++ix) {
      const Eigen::Vector2d p = g.position({ix, iy});
      if (std::isfinite(x_edge) && std::abs(p.x() - x_edge) < 0.5 * g.resolution() + 1e-9) continue;
      ++all;
      const float h = g.at(e, {ix, iy});
      if (std::isnan(h)) continue;
      ++known;
      err.push_back(std::abs(h - truth(p.x(), p.y())));
    }
  }
  MapError out;
  out.known = static_cast<double>(known) / all;
  if (!err.empty()) {
    std::sort(err.begin(), err.end());
    out.p95 = err[static_cast<std::size_t>(0.95 * (err.size() - 1))];
  }
  return out;
}

// The configured process noise (1e-4 m²/s, 1.7e-5 m² per scan at 6 Hz) dominates one scan's variance
// (~3e-7 m² for ~9 points of σ ≈ 1.7 mm per cell), so the map follows the latest scan: its error stays at
// the level of one scan's, it does not keep averaging down.
TEST(ElevationMappingTest, FlatGroundIsMappedToItsHeightWithinTheSensorNoise) {
  ElevationMapping m(config());
  std::mt19937 rng(1);
  const auto flat = [](double, double) { return 0.1; };
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
  const ElevationUpdateStats first = integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), 0.0);
  EXPECT_EQ(first.used, 20000u);
  const MapError e1 = mapError(m, flat);
  EXPECT_EQ(static_cast<double>(first.cells_new), std::round(e1.known * m.map().sizeX() * m.map().sizeY()));
  EXPECT_EQ(first.cells_fused + first.cells_replaced + first.cells_kept, 0u);  // an empty map only gains cells
  EXPECT_GT(e1.known, 0.99);
  EXPECT_LT(e1.p95, 3.0 * m.pointSigma(0.9) / std::sqrt(3.0));  // ~9 points per cell
  for (int k = 1; k <= 4; ++k) integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), k / 6.0);
  const MapError e5 = mapError(m, flat);
  EXPECT_LT(e5.p95, 3.0 * m.pointSigma(0.9) / std::sqrt(3.0));
  EXPECT_LT(e5.p95, 0.002);
  const int v = m.map().layerIndex("variance");
  for (int iy = 0; iy < m.map().sizeY(); ++iy) {
    for (int ix = 0; ix < m.map().sizeX(); ++ix) {
      const float var = m.map().at(v, {ix, iy});
      if (std::isnan(var)) continue;
      ASSERT_GE(var, static_cast<float>(m.config().variance.min_m2));
      ASSERT_LE(var, 1e-5f);  // a just-seen cell is far from max_m2
    }
  }
  std::printf("flat: p95 %.2f mm after 1 scan, %.2f mm after 5\n", 1e3 * e1.p95, 1e3 * e5.p95);
}

TEST(ElevationMappingTest, StepHeightsAreRightOnBothSidesAndEdgeCellsTakeTheTop) {
  ElevationMapping m(config(), Eigen::Vector2d(0.5, 0.0));
  const double edge = m.map().corner().x() + 20 * m.map().resolution() + 0.01;  // inside column 20
  const auto step = [edge](double x, double) { return x < edge ? 0.0 : 0.17; };
  std::mt19937 rng(2);
  const Sensor s = downward(Eigen::Vector2d(0.5, 0.0), 1.2);
  const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
  for (int k = 0; k < 3; ++k) integrate(m, s, cloud(s, step, lo, hi, 30000, m, rng), k / 6.0);
  const MapError e = mapError(m, step, edge);
  EXPECT_GT(e.known, 0.99);
  EXPECT_LT(e.p95, 0.003);
  // The column holding the edge: its cells saw both levels and keep the higher one.
  const int el = m.map().layerIndex("elevation");
  int top = 0;
  for (int iy = 0; iy < m.map().sizeY(); ++iy) top += std::abs(m.map().at(el, {20, iy}) - 0.17f) < 0.01f ? 1 : 0;
  EXPECT_GT(top, m.map().sizeY() - 3);
}

TEST(ElevationMappingTest, InvalidOutOfRangeAndFootPointsAreRejected) {
  ElevationMapping m(config());
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // In S (z = depth): 2 non-finite, 1 too close (0.1 m), 1 too far (5 m), 3 near a foot at (0.3, 0.2, 0.03)
  // in W (S: x = 0.3, y = -0.2, z = 0.97), 2 valid ones elsewhere, 1 off the map.
  std::vector<float> pts = {nan, 0.f, 1.f,   0.f, inf, 1.f,   0.f, 0.f, 0.1f,  0.f, 0.f, 5.f,
                            0.3f, -0.2f, 0.97f, 0.32f, -0.21f, 0.96f, 0.29f, -0.19f, 0.99f,
                            -0.3f, 0.1f, 1.0f, 0.1f, 0.3f, 1.0f,  2.0f, 0.0f, 1.0f};
  const std::vector<Eigen::Vector3d> feet = {Eigen::Vector3d(0.3, 0.2, 0.03), Eigen::Vector3d(-0.3, -0.5, 0.0)};
  const ElevationUpdateStats st = integrate(m, s, pts, 0.0, feet);
  EXPECT_EQ(st.points, 10u);
  EXPECT_EQ(st.rejected_invalid, 2u);
  EXPECT_EQ(st.rejected_range, 2u);
  EXPECT_EQ(st.rejected_body, 3u);
  EXPECT_EQ(st.off_map, 1u);
  EXPECT_EQ(st.used, 2u);
  EXPECT_EQ(st.cells_new, 2u);
  EXPECT_FALSE(m.map().isValid(Eigen::Vector2d(0.3, 0.2)));  // the foot is not mapped
  EXPECT_TRUE(m.map().isValid(Eigen::Vector2d(-0.3, -0.1)));
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(-0.3, -0.1)), 0.0, 1e-6);
  // A bad pose rejects the whole cloud.
  PointCloudInput bad;
  bad.p_WS = Eigen::Vector3d(std::nan(""), 0, 1);
  bad.points_S = pts.data();
  bad.num_points = pts.size() / 3;
  EXPECT_EQ(m.update(bad).rejected_invalid, 10u);
}

// Issue #15, bad input: an empty cloud, an all-NaN cloud, absurd points (1e30) and corrupt sensor poses
// (the fuzzer's pose at 1e300 m wrote an infinite height; a zero or 1e30 quaternion) change nothing and are
// counted; a good cloud after them is mapped as usual.
TEST(ElevationMappingTest, EmptyAllNanAbsurdCloudsAndCorruptPosesLeaveTheMapUnchanged) {
  ElevationMapping m(config());
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const auto known = [&] {
    int n = 0;
    const GridMap& g = m.map();
    const int h = g.layerIndex(ElevationMapping::kElevation);
    for (int ix = 0; ix < g.sizeX(); ++ix) {
      for (int iy = 0; iy < g.sizeY(); ++iy) n += std::isfinite(g.at(h, {ix, iy})) ? 1 : 0;
    }
    return n;
  };
  // Empty: no points at all (and a null pointer with it).
  PointCloudInput empty;
  empty.p_WS = s.p_WS;
  empty.q_WS = s.q_WS;
  ElevationUpdateStats st = m.update(empty);
  EXPECT_EQ(st.points, 0u);
  EXPECT_EQ(st.used, 0u);
  EXPECT_EQ(known(), 0);
  // All NaN, and absurd but finite points (beyond max_range_m).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> all_nan(3 * 500, nan);
  st = integrate(m, s, all_nan, 0.1);
  EXPECT_EQ(st.rejected_invalid, 500u);
  EXPECT_EQ(known(), 0);
  std::vector<float> absurd;
  for (int k = 0; k < 100; ++k) absurd.insert(absurd.end(), {1e30f, -1e30f, 1e30f});
  st = integrate(m, s, absurd, 0.2);
  EXPECT_EQ(st.rejected_range, 100u);
  EXPECT_EQ(known(), 0);
  // Corrupt poses: the whole cloud is rejected, even though its points are good.
  std::mt19937 rng(3);
  const std::vector<float> good = cloud(s, [](double, double) { return 0.1; }, {-0.5, -0.5}, {0.5, 0.5}, 2000, m, rng);
  const double huge = 1e300;
  for (const Sensor& bad : {Sensor{Eigen::Vector3d(0.0, 0.0, huge), s.q_WS},
                            Sensor{Eigen::Vector3d(2e4, 0.0, 1.0), s.q_WS},
                            Sensor{s.p_WS, Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0)},
                            Sensor{s.p_WS, Eigen::Quaterniond(1e30, 0.0, 0.0, 0.0)},
                            Sensor{s.p_WS, Eigen::Quaterniond(huge, huge, huge, huge)}}) {
    st = integrate(m, bad, good, 0.3);
    EXPECT_EQ(st.rejected_invalid, 2000u) << bad.p_WS.transpose() << " / " << bad.q_WS.coeffs().transpose();
    EXPECT_EQ(known(), 0);
  }
  // A slightly non-unit quaternion (norm 1.5) is a rotation as before: the cloud is used.
  Sensor scaled = s;
  scaled.q_WS.coeffs() *= 1.5;
  st = integrate(m, scaled, good, 0.4);
  EXPECT_EQ(st.rejected_invalid, 0u);
  EXPECT_GT(known(), 500);
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(0.1, 0.1)), 0.1, 0.02);
}

TEST(ElevationMappingTest, PointsOnABodyCapsuleAreRejectedTheGroundBelowItIsKept) {
  // A leg link 0.3-0.6 m above the ground in view (a vertical capsule of radius 4 cm at (0.2, 0)): its
  // surface points are rejected (within radius + body_margin_m); the ground below it is mapped.
  const MappingConfig c = config();
  ASSERT_EQ(c.sensor.body_margin_m, 0.03);
  std::mt19937 rng(11);
  const Sensor s = downward(Eigen::Vector2d::Zero());
  BodyCapsule cap;
  cap.a = Eigen::Vector3d(0.2, 0.0, 0.3);
  cap.b = Eigen::Vector3d(0.2, 0.0, 0.6);
  cap.radius = 0.04;
  ElevationMapping probe(c);
  const Eigen::Vector2d lo = probe.map().corner(), hi = lo + Eigen::Vector2d(probe.map().lengthX(), probe.map().lengthY());
  std::vector<float> pts = cloud(s, [](double, double) { return 0.0; }, lo, hi, 20000, probe, rng);
  const Eigen::Matrix3d R_SW = s.q_WS.toRotationMatrix().transpose();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n_link = 500;
  for (int k = 0; k < n_link; ++k) {  // on the surface, radius 4-6 cm (inside radius + margin)
    const double z = 0.3 + 0.3 * u(rng), phi = 2.0 * M_PI * u(rng), r = 0.04 + 0.02 * u(rng);
    const Eigen::Vector3d p_S = R_SW * (Eigen::Vector3d(0.2 + r * std::cos(phi), r * std::sin(phi), z) - s.p_WS);
    pts.insert(pts.end(), {static_cast<float>(p_S.x()), static_cast<float>(p_S.y()), static_cast<float>(p_S.z())});
  }
  for (const bool with : {true, false}) {
    ElevationMapping m(c);
    PointCloudInput in;
    in.p_WS = s.p_WS;
    in.q_WS = s.q_WS;
    in.points_S = pts.data();
    in.num_points = pts.size() / 3;
    in.body_capsules = with ? &cap : nullptr;
    in.num_body_capsules = with ? 1 : 0;
    const ElevationUpdateStats st = m.update(in);
    const double h = m.map().height(Eigen::Vector2d(0.2, 0.0));
    if (with) {
      EXPECT_EQ(st.rejected_body, static_cast<std::size_t>(n_link));  // the ground is 0.23 m below the grown capsule
      EXPECT_NEAR(h, 0.0, 0.01);
    } else {
      EXPECT_EQ(st.rejected_body, 0u);
      EXPECT_GT(h, 0.3);  // the link would be a 0.3-0.6 m spike in the map
    }
  }
}

TEST(ElevationMappingTest, ConstantZDriftOfTheSensorPoseIsRemovedWithinAFewScans) {
  // The map is built with the true pose, then the pose estimate drifts 2 cm down (every measured height
  // 2 cm lower). Without compensation the lower scans are gated out (kept: the map might hide an occluded
  // part) and the map disagrees with the latest scan; with it the map follows the scan.
  std::mt19937 rng(4);
  const auto flat = [](double, double) { return 0.0; };
  const Sensor s = downward(Eigen::Vector2d::Zero());
  for (const bool enabled : {true, false}) {
    MappingConfig c = config();
    c.drift_compensation.enabled = enabled;
    ElevationMapping m(c);
    const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
    for (int k = 0; k < 3; ++k) integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), k / 6.0);
    std::vector<double> residual;
    for (int k = 0; k < 12; ++k) {
      const ElevationUpdateStats st = integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng, -0.02), (3 + k) / 6.0);
      EXPECT_GT(st.drift_cells, 1000u);
      // The map's offset from the drifted frame, over the known cells (the truth there is -0.02).
      residual.push_back(mapError(m, [](double, double) { return -0.02; }).p95);
    }
    // Without compensation the map catches up only once the process noise has widened the gate (the
    // unseen-but-kept cells' variance grows each scan); with it, within 3 scans (0.5 s at 6 Hz).
    if (enabled) {
      EXPECT_LT(residual[2], 0.005) << "3 scans";
      EXPECT_LT(residual.back(), 0.002) << "12 scans";
    } else {
      EXPECT_GT(residual[2], 0.015) << "3 scans";
    }
    std::printf("drift compensation %s: map vs scan p95 after 1/3/6/12 scans %.1f %.1f %.1f %.1f mm\n",
                enabled ? "on " : "off", 1e3 * residual[0], 1e3 * residual[2], 1e3 * residual[5], 1e3 * residual[11]);
  }
}

// Issue #15: a slow drift of the pose estimate (0.005 m/s, 0.83 mm per scan at 6 Hz) while the sensor sees
// only half of the map. The cells out of view (where the hind feet step, seen seconds earlier) must follow
// the drifted frame too: the paper's filter makes the map "consistent with the latest sensor scan", i.e.
// the whole map shifts by the full offset each scan. With a gain of 0.2 they lagged by 80 % of the drift
// since they were last seen: 1.3 cm after 3 s, the footholds' heights of the drift trials.
TEST(ElevationMappingTest, SlowDriftKeepsTheCellsOutOfViewAlignedWithTheLatestScan) {
  std::mt19937 rng(6);
  const auto flat = [](double, double) { return 0.0; };
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const MappingConfig c = config();
  ASSERT_EQ(c.drift_compensation.gain, 1.0);  // config/mapping.yaml
  ElevationMapping m(c);
  const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
  for (int k = 0; k < 3; ++k) integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), k / 6.0);
  const double drift_per_scan = 0.005 / 6.0;
  const Eigen::Vector2d half_lo(0.05, lo.y());  // the sensor sees x > 0.05 only from now on
  double drift = 0.0;
  for (int k = 0; k < 18; ++k) {  // 3 s
    drift += drift_per_scan;
    integrate(m, s, cloud(s, flat, half_lo, hi, 10000, m, rng, drift), (3 + k) / 6.0);
  }
  // The cells of x < -0.05, last seen 3 s (15 mm of drift) ago, against the drifted frame.
  const GridMap& g = m.map();
  const int e = g.layerIndex(ElevationMapping::kElevation);
  std::vector<double> err;
  for (int ix = 0; ix < g.sizeX(); ++ix)
    for (int iy = 0; iy < g.sizeY(); ++iy) {
      const Eigen::Vector2d p = g.position({ix, iy});
      const float h = g.at(e, {ix, iy});
      if (p.x() < -0.05 && std::isfinite(h)) err.push_back(std::abs(h - drift));
    }
  ASSERT_GT(err.size(), 200u);
  std::sort(err.begin(), err.end());
  const double p95 = err[static_cast<std::size_t>(0.95 * (err.size() - 1))];
  EXPECT_LT(p95, 0.003) << "out-of-view cells lag the drift of " << drift << " m";
  std::printf("slow drift %.1f mm over 3 s: out-of-view cells p95 %.2f mm from the latest scan's frame\n",
              1e3 * drift, 1e3 * p95);
}

TEST(ElevationMappingTest, DriftEstimatesFromFewCellsOrBeyondTheOutlierBoundAreNotApplied) {
  // Seen in a steep-stairs trial: at the top, the pitched-up camera had 1 of 32 571 points on the map, its
  // one cell 0.41 m above the map; the median of that one difference shifted the whole map up 8 cm.
  const MappingConfig c = config();
  ASSERT_EQ(c.drift_compensation.min_cells, 50);
  ASSERT_EQ(c.drift_compensation.max_offset_m, 0.1);
  ElevationMapping m(c);
  std::mt19937 rng(9);
  const auto flat = [](double, double) { return 0.0; };
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
  integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), 0.0);
  // A few points 0.4 m up in one small patch (a handful of cells in common): estimated, not applied.
  const Eigen::Vector2d patch(0.2, 0.2);
  const ElevationUpdateStats few =
      integrate(m, s, cloud(s, [](double, double) { return 0.4; }, patch, patch + Eigen::Vector2d(0.1, 0.1), 40, m, rng),
                1.0 / 6.0);
  EXPECT_GT(few.drift_cells, 0u);
  EXPECT_LT(few.drift_cells, 50u);
  EXPECT_NEAR(few.drift_offset_m, 0.4, 0.01);
  EXPECT_TRUE(few.drift_rejected);
  EXPECT_EQ(few.drift_correction_m, 0.0);
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(-0.5, -0.5)), 0.0, 0.01);  // applied, it would be 0.08 up
  // A whole scan 0.2 m up (beyond max_offset_m 0.1): an outlier, not applied.
  const ElevationUpdateStats high = integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng, 0.2), 2.0 / 6.0);
  EXPECT_GT(high.drift_cells, 1000u);
  EXPECT_NEAR(high.drift_offset_m, 0.2, 0.01);
  EXPECT_TRUE(high.drift_rejected);
  EXPECT_EQ(high.drift_correction_m, 0.0);
  // Higher beyond the gate, the scan replaced the cells (a new obstacle), so the map is at 0.2 now.
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(-0.5, -0.5)), 0.2, 0.01);
  // A whole scan 2 cm below that: drift, applied with the gain.
  const ElevationUpdateStats low = integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng, 0.18), 3.0 / 6.0);
  EXPECT_FALSE(low.drift_rejected);
  EXPECT_NEAR(low.drift_offset_m, -0.02, 0.005);
  EXPECT_NEAR(low.drift_correction_m, c.drift_compensation.gain * low.drift_offset_m, 1e-9);
}

TEST(ElevationMappingTest, ANewObstacleReplacesTheGroundAndUnseenCellsExpire) {
  ElevationMapping m(config());
  std::mt19937 rng(6);
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
  const auto flat = [](double, double) { return 0.0; };
  const auto box = [](double x, double y) { return std::abs(x - 0.2) < 0.1 && std::abs(y) < 0.1 ? 0.12 : 0.0; };
  integrate(m, s, cloud(s, flat, lo, hi, 20000, m, rng), 0.0);
  const ElevationUpdateStats st = integrate(m, s, cloud(s, box, lo, hi, 20000, m, rng), 1.0 / 6.0);
  EXPECT_GT(st.cells_replaced, 25u);  // the box covers ~33 cells
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(0.2, 0.0)), 0.12, 0.005);
  EXPECT_NEAR(m.map().height(Eigen::Vector2d(-0.4, 0.0)), 0.0, 0.005);
  // Unseen for long enough, the variance passes max_m2 and the cells become unknown.
  const double t_expire = m.config().variance.max_m2 / m.config().variance.process_noise_m2_per_s;
  const std::vector<float> none;
  const ElevationUpdateStats later = integrate(m, s, none, 1.0 + t_expire);
  EXPECT_EQ(later.cells_expired, static_cast<std::size_t>(m.map().sizeX() * m.map().sizeY()));
  EXPECT_FALSE(m.map().isValid(Eigen::Vector2d(0.2, 0.0)));
}

// The paper's loose bricks: a box that was mapped and then taken away. Seen from a sensor to its side,
// the rays to the ground behind it pass through its old cells below their stored height: they are
// cleared and then re-mapped from the ground points. Without the cleanup the box stays (the lower scan is
// gated out of the taller cells).
TEST(ElevationMappingTest, AnObstacleRemovedFromTheSceneDisappearsFromTheMap) {
  for (const bool cleanup : {true, false}) {
    MappingConfig c = config();
    c.visibility_cleanup.enabled = cleanup;
    ElevationMapping m(c);
    std::mt19937 rng(12);
    const Sensor side = downward(Eigen::Vector2d(-0.7, 0.0), 0.8);  // looking down from the map's -x edge
    const Eigen::Vector2d lo = m.map().corner(), hi = lo + Eigen::Vector2d(m.map().lengthX(), m.map().lengthY());
    const auto box = [](double x, double y) { return std::abs(x - 0.1) < 0.1 && std::abs(y) < 0.1 ? 0.2 : 0.0; };
    const auto flat = [](double, double) { return 0.0; };
    const Sensor above = downward(Eigen::Vector2d(0.1, 0.0), 1.0);
    for (int k = 0; k < 2; ++k) integrate(m, above, cloud(above, box, lo, hi, 20000, m, rng), k / 6.0);
    ASSERT_NEAR(m.map().height(Eigen::Vector2d(0.1, 0.0)), 0.2, 0.005);
    std::size_t cleared = 0;
    for (int k = 0; k < 3; ++k) {
      // Ground points beyond the box only (x > 0.25): every ray to them passes over the box's cells.
      cleared += integrate(m, side, cloud(side, flat, Eigen::Vector2d(0.25, -0.1), Eigen::Vector2d(0.8, 0.1), 20000, m, rng),
                           (2 + k) / 6.0).cells_cleared;
    }
    const double h = m.map().height(Eigen::Vector2d(0.1, 0.0));
    if (cleanup) {
      EXPECT_GT(cleared, 20u);
      EXPECT_TRUE(std::isnan(h) || std::abs(h) < 0.01) << h;  // cleared (the ground there unseen from the side)
      EXPECT_NEAR(m.map().height(Eigen::Vector2d(0.5, 0.0)), 0.0, 0.005);  // the ground behind it is kept
    } else {
      EXPECT_NEAR(h, 0.2, 0.005);
    }
  }
}

// A depth camera's cloud, ray-cast: from s.p_WS along the optical axis ±half_angle in both image axes
// (n × n rays), each marched in 2 mm steps until it falls below terrain(x, y) (occlusion included).
std::vector<float> rayCastCloud(const Sensor& s, const std::function<double(double, double)>& terrain, int n,
                                double half_angle) {
  const Eigen::Matrix3d R_WS = s.q_WS.toRotationMatrix();
  std::vector<float> pts;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double u = half_angle * (2.0 * a / (n - 1) - 1.0), v = half_angle * (2.0 * b / (n - 1) - 1.0);
      const Eigen::Vector3d d_S = Eigen::Vector3d(std::tan(u), std::tan(v), 1.0).normalized();
      const Eigen::Vector3d d_W = R_WS * d_S;
      for (double r = 0.3; r < 3.0; r += 0.002) {
        const Eigen::Vector3d p_W = s.p_WS + r * d_W;
        if (p_W.z() <= terrain(p_W.x(), p_W.y())) {
          const Eigen::Vector3d p_S = r * d_S;
          pts.insert(pts.end(), {static_cast<float>(p_S.x()), static_cast<float>(p_S.y()), static_cast<float>(p_S.z())});
          break;
        }
      }
    }
  }
  return pts;
}

TEST(ElevationMappingTest, RaysOverAnOccludedGapBoundItsInPaintingFromAbove) {
  // A platform (0.19 m) ends at x = 0; a 0.10 m gap 0.4 m deep; a beam (0.17 m) from x = 0.10. The camera,
  // 0.6 m above the platform and 0.45 m before the gap, looks down at 50°: the platform's edge hides the
  // gap's floor and the beam's face below ~0.07 m. Without the bound the gap is in-painted from the
  // platform and the beam (a foothold there fell in: random_gaps); with it, the cells under the grazing
  // rays read at most the rays' height + the margin.
  const auto terrain = [](double x, double) { return x < 0.0 ? 0.19 : (x < 0.10 ? -0.21 : 0.17); };
  Sensor cam;
  cam.p_WS = Eigen::Vector3d(-0.45, 0.0, 0.79);
  // Optical axis (S z) forward and 50° down; S x = -W y, S y = S z × S x.
  const Eigen::Vector3d z_S(std::cos(50.0 * M_PI / 180.0), 0.0, -std::sin(50.0 * M_PI / 180.0));
  const Eigen::Vector3d x_S(0.0, -1.0, 0.0);
  Eigen::Matrix3d R_WS;
  R_WS << x_S, z_S.cross(x_S), z_S;
  cam.q_WS = Eigen::Quaterniond(R_WS);
  const std::vector<float> pts = rayCastCloud(cam, terrain, 160, 0.5);
  ASSERT_GT(pts.size(), 3u * 10000u);
  const FootholdConfig fc = loadFootholdConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/foothold.yaml");
  double inpainted_gap[2] = {0.0, 0.0};
  for (const bool bound : {false, true}) {
    MappingConfig c = config();
    c.visibility_cleanup.upper_bound = bound;
    c.visibility_cleanup.upper_bound_margin_m = 0.01;
    ElevationMapping m(c);
    TerrainLayers layers(m.map(), fc, c.edge_sharpening, c.normals);
    for (int k = 0; k < 3; ++k) integrate(m, cam, pts, k / 6.0);
    layers.compute(m.map());
    const GridMap& g = m.map();
    const int e = g.layerIndex(ElevationMapping::kElevation), ub = g.layerIndex(ElevationMapping::kUpperBound);
    const int f = g.layerIndex("elevation_inpainted");
    ASSERT_GE(ub, 0);
    // The cell 0.035–0.07 m into the gap (y = 0): never measured, in-painted.
    GridIndex i;
    ASSERT_TRUE(g.index(Eigen::Vector2d(0.0525, 0.0), i));
    ASSERT_TRUE(std::isnan(g.at(e, i))) << g.at(e, i);
    // The platform and the beam top are measured.
    EXPECT_NEAR(g.height(Eigen::Vector2d(-0.1, 0.0)), 0.19, 0.01);
    EXPECT_NEAR(g.height(Eigen::Vector2d(0.2, 0.0)), 0.17, 0.01);
    inpainted_gap[bound] = g.at(f, i);
    if (!bound) {
      EXPECT_TRUE(std::isnan(g.at(ub, i)));  // the layer is there, but untouched
      continue;
    }
    // The grazing ray over the edge (0, 0.19) falls (0.79 - 0.19) / 0.45 per metre: at the cell's centre
    // it is 0.07 m below the edge; every ray into the gap is lower still (5 mm: the rays are sampled, every
    // ray_stride-th of a 6 mrad grid, and evaluated at the cell centre's projection).
    const double ray_over_edge = 0.19 - 0.0525 * (0.79 - 0.19) / 0.45;
    EXPECT_LE(g.at(ub, i), ray_over_edge + 0.01 + 0.005);
    EXPECT_LE(g.at(f, i), g.at(ub, i) + 1e-6);
    // Measured cells are never capped.
    EXPECT_NEAR(g.at(f, [&] { GridIndex j; g.index(Eigen::Vector2d(-0.1, 0.0), j); return j; }()), 0.19, 0.01);
  }
  EXPECT_GT(inpainted_gap[0], 0.165);                   // without: the gap reads as about the beam's top
  EXPECT_LT(inpainted_gap[1], inpainted_gap[0] - 0.04);  // with: at least 4 cm lower, a hole
}

TEST(ElevationMappingTest, UpdateDoesNotAllocateAfterConstruction) {
  MappingConfig c = config();
  c.visibility_cleanup.upper_bound = true;  // every optional stage on
  ElevationMapping m(c);
  std::mt19937 rng(8);
  const Sensor s = downward(Eigen::Vector2d::Zero());
  const Eigen::Vector2d lo = m.map().corner() - Eigen::Vector2d(0.3, 0.3),
                        hi = m.map().corner() + Eigen::Vector2d(m.map().lengthX() + 0.3, m.map().lengthY() + 0.3);
  const auto wavy = [](double x, double y) { return 0.05 * std::sin(5 * x) * std::cos(3 * y); };
  const std::vector<Eigen::Vector3d> feet = {Eigen::Vector3d(0.3, 0.2, 0.0)};
  std::vector<std::vector<float>> clouds;
  for (int k = 0; k < 5; ++k) clouds.push_back(cloud(s, wavy, lo, hi, 30000, m, rng, -0.002 * k));
  std::size_t allocations = 0;
  for (int k = 0; k < 5; ++k) {
    perceptive::test::AllocationCounter counter;
    integrate(m, s, clouds[static_cast<std::size_t>(k)], k / 6.0, feet);
    m.recenter(Eigen::Vector2d(0.035 * k, 0.0));
    allocations += counter.count();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
