// Tests of TerrainLayers (src/map/terrain_layers.cpp): flat ground, a 20° slope, a 0.17 m step and an
// occluded strip, sampled into a GridMap; normals, slope, the foothold score of eq. (5) and in-painting.
#include "perceptive/map/terrain_layers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace {

using namespace perceptive;

FootholdConfig foothold() { return loadFootholdConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/foothold.yaml"); }

GridMap sampled(const std::function<double(const Eigen::Vector2d&)>& h) {
  GridMap m(1.6, 1.6, 0.035, {"elevation"});
  const int e = m.layerIndex("elevation");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = static_cast<float>(h(m.position({ix, iy})));
  }
  return m;
}

TEST(TerrainLayersTest, FlatGroundHasScoreZeroAndVerticalNormals) {
  GridMap m = sampled([](const Eigen::Vector2d&) { return 0.3; });
  TerrainLayers layers(m, foothold());
  EXPECT_EQ(layers.windowCells(), 5);  // window radius 0.07 m = 2 cells
  layers.compute(m);
  const int s = m.layerIndex("score"), nz = m.layerIndex("normal_z"), sl = m.layerIndex("slope");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      ASSERT_NEAR(m.at(s, {ix, iy}), 0.0f, 1e-6f);
      ASSERT_NEAR(m.at(nz, {ix, iy}), 1.0f, 1e-6f);
      ASSERT_NEAR(m.at(sl, {ix, iy}), 0.0f, 1e-6f);
    }
  }
  EXPECT_NEAR((m.normal(m.center()) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-6);
}

TEST(TerrainLayersTest, SlopeOfTwentyDegreesGivesItsNormalAndAngleWithinOneDegree) {
  const SlopeTerrain slope(20.0 * M_PI / 180.0, Eigen::Vector2d(1.0, 0.5));
  GridMap m = sampled([&](const Eigen::Vector2d& p) { return slope.height(p); });
  TerrainLayers layers(m, foothold());
  layers.compute(m);
  const Eigen::Vector3d n_true = slope.normal(Eigen::Vector2d::Zero());
  const int sl = m.layerIndex("slope"), s = m.layerIndex("score");
  double worst_normal = 0.0, worst_slope = 0.0;
  for (int iy = 1; iy + 1 < m.sizeY(); ++iy) {
    for (int ix = 1; ix + 1 < m.sizeX(); ++ix) {
      const Eigen::Vector3d n = m.normal(m.position({ix, iy}));
      worst_normal = std::max(worst_normal, std::acos(std::min(1.0, n.dot(n_true))));
      worst_slope = std::max(worst_slope, std::abs(m.at(sl, {ix, iy}) - 20.0 * M_PI / 180.0));
    }
  }
  EXPECT_LT(worst_normal * 180.0 / M_PI, 1.0);
  EXPECT_LT(worst_slope * 180.0 / M_PI, 1.0);
  std::printf("20 deg slope: worst normal error %.4f deg, slope error %.4f deg, score %.4f\n",
              worst_normal * 180.0 / M_PI, worst_slope * 180.0 / M_PI, m.at(s, {20, 20}));
  // Eq. (5) on a plane: no edges, no roughness, the slope term λ2 (20/90)² only, times the scale that
  // makes a max-step edge score 1.
  const double expected = foothold().score.lambda_slope * std::pow(20.0 / 90.0, 2) * layers.scoreScale();
  EXPECT_NEAR(m.at(s, {20, 20}), expected, 2e-3);
}

// The angle [deg] between the map's normal at a cell and the vertical.
double tiltDeg(const GridMap& m, const GridIndex& i) {
  const Eigen::Vector3d n(m.at(m.layerIndex("normal_x"), i), m.at(m.layerIndex("normal_y"), i),
                          m.at(m.layerIndex("normal_z"), i));
  return std::acos(std::clamp(n.normalized().z(), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(TerrainLayersTest, SlopeLimitedNormalsAreVerticalOnBothSidesOfAStepEdgeAndSobelOnesTilt) {
  // A 0.17 m step (the steep stairs' rise) with the edge between two columns: the cells right and left of
  // it are on flat ground; Sobel tilts each by atan(0.17 / (2 · 0.035)) = 67.6 deg, the slope limiter
  // (the shipped NormalsConfig) by nothing. The slope layer keeps Sobel's gradient (eq. (5)'s edge term).
  GridIndex low, high;
  const GridMap lattice = sampled([](const Eigen::Vector2d&) { return 0.0; });
  ASSERT_TRUE(lattice.index(Eigen::Vector2d::Zero(), low));
  const double edge = lattice.position(low).x() + 0.0175;  // half-way between two cell centres
  GridMap m = sampled([&](const Eigen::Vector2d& p) { return p.x() < edge ? 0.0 : 0.17; });
  ASSERT_TRUE(m.index(Eigen::Vector2d(edge + 0.0175, 0.0), high));
  ASSERT_EQ(std::abs(high.ix - low.ix), 1);  // neighbours (the index runs against x, as grid_map's)
  TerrainLayers limited(m, foothold());
  limited.compute(m);
  EXPECT_NEAR(tiltDeg(m, low), 0.0, 1e-6);
  EXPECT_NEAR(tiltDeg(m, high), 0.0, 1e-6);
  const double slope_deg = m.at(m.layerIndex("slope"), high) * 180.0 / M_PI;
  EXPECT_NEAR(slope_deg, std::atan(0.17 / 0.07) * 180.0 / M_PI, 0.1);
  NormalsConfig sobel;
  sobel.slope_limited = false;
  TerrainLayers plain(m, foothold(), EdgeSharpeningConfig{}, sobel);
  plain.compute(m);
  EXPECT_NEAR(tiltDeg(m, low), std::atan(0.17 / 0.07) * 180.0 / M_PI, 0.1);
  EXPECT_NEAR(tiltDeg(m, high), std::atan(0.17 / 0.07) * 180.0 / M_PI, 0.1);
}

TEST(TerrainLayersTest, SlopeLimitedNormalsOnANarrowBeamAreTheBeamsOnEveryCell) {
  // A 0.12 m beam (the stair gap's) 0.05 m above the floor in front and 0.25 m above a gap behind it,
  // tilted 10 deg about x so that its top is a plane with a normal of its own: every beam cell (3-4 cells
  // at 0.035 m) has that normal with the limiter; with Sobel the cells at both edges tilt far off it.
  const double tilt = 10.0 * M_PI / 180.0, x0 = -0.06 + 0.0175 * 0.0, x1 = 0.06;
  const auto top = [&](const Eigen::Vector2d& p) { return 0.3 + std::tan(tilt) * p.y(); };
  GridMap m = sampled([&](const Eigen::Vector2d& p) {
    if (p.x() < x0) return top(p) - 0.05;
    if (p.x() <= x1) return top(p);
    return top(p) - 0.25;
  });
  const Eigen::Vector3d n_true = Eigen::Vector3d(0.0, -std::tan(tilt), 1.0).normalized();
  const auto worstOnBeam = [&](const GridMap& g) {
    double worst = 0.0;
    int cells = 0;
    for (int ix = 0; ix < g.sizeX(); ++ix) {
      for (int iy = 1; iy + 1 < g.sizeY(); ++iy) {
        const Eigen::Vector2d p = g.position({ix, iy});
        if (p.x() < x0 || p.x() > x1) continue;
        const GridIndex i{ix, iy};
        const Eigen::Vector3d n(g.at(g.layerIndex("normal_x"), i), g.at(g.layerIndex("normal_y"), i),
                                g.at(g.layerIndex("normal_z"), i));
        worst = std::max(worst, std::acos(std::min(1.0, n.normalized().dot(n_true))) * 180.0 / M_PI);
        if (iy == g.sizeY() / 2) ++cells;
      }
    }
    EXPECT_GE(cells, 3);
    return worst;
  };
  TerrainLayers limited(m, foothold());
  limited.compute(m);
  const double worst_limited = worstOnBeam(m);
  EXPECT_LT(worst_limited, 0.5);
  NormalsConfig sobel;
  sobel.slope_limited = false;
  TerrainLayers plain(m, foothold(), EdgeSharpeningConfig{}, sobel);
  plain.compute(m);
  const double worst_sobel = worstOnBeam(m);
  EXPECT_GT(worst_sobel, 30.0);
  std::printf("0.12 m beam: worst normal error on the beam %.3f deg slope-limited, %.1f deg Sobel\n", worst_limited,
              worst_sobel);
}

TEST(TerrainLayersTest, SlopeLimitedNormalsAreExactOnATwentyDegreeSlopeUpToTheMapBorder) {
  // Sobel with a replicated border halves the slope in the border cells; the limiter takes the one side
  // inside the map there.
  const SlopeTerrain slope(20.0 * M_PI / 180.0, Eigen::Vector2d(1.0, 0.5));
  GridMap m = sampled([&](const Eigen::Vector2d& p) { return slope.height(p); });
  TerrainLayers layers(m, foothold());
  layers.compute(m);
  const Eigen::Vector3d n_true = slope.normal(Eigen::Vector2d::Zero());
  double worst = 0.0;
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      const GridIndex i{ix, iy};
      const Eigen::Vector3d n(m.at(m.layerIndex("normal_x"), i), m.at(m.layerIndex("normal_y"), i),
                              m.at(m.layerIndex("normal_z"), i));
      worst = std::max(worst, std::acos(std::min(1.0, n.normalized().dot(n_true))));
    }
  }
  EXPECT_LT(worst * 180.0 / M_PI, 0.01);
}

// The score at a straight step edge (between two columns) of height `step`, the map's highest score, and
// the scores one window away on either side.
struct StepScores {
  float edge, best, away_low, away_high;
  double scale;
};
StepScores stepScores(double step, const FootholdConfig& f) {
  const double edge = 0.0175;  // on a lattice line between two columns
  GridMap m = sampled([&](const Eigen::Vector2d& p) { return p.x() < edge ? 0.0 : step; });
  TerrainLayers layers(m, f);
  layers.compute(m);
  const int s = m.layerIndex("score");
  GridIndex at_edge, away_low, away_high;
  EXPECT_TRUE(m.index(Eigen::Vector2d(edge + 0.001, 0.0), at_edge));
  EXPECT_TRUE(m.index(Eigen::Vector2d(edge - 0.035 * 5.5, 0.0), away_low));  // beyond the window
  EXPECT_TRUE(m.index(Eigen::Vector2d(edge + 0.035 * 5.5, 0.0), away_high));
  float best = 0.0f;
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) best = std::max(best, m.at(s, {ix, iy}));
  }
  return {m.at(s, at_edge), best, m.at(s, away_low), m.at(s, away_high), layers.scoreScale()};
}

TEST(TerrainLayersTest, StepEdgeScoresNearOneAndTheGroundOneWindowAwayScoresZero) {
  const FootholdConfig f = foothold();
  ASSERT_TRUE(f.score.scale_to_max_step_edge);
  ASSERT_DOUBLE_EQ(f.max_step_height_m, 0.25);
  // The 0.17 m step of issue #11 (the steep stairs' rise): near 1 at the edge, 0 one window away, and the
  // edge is the map's maximum.
  const StepScores s17 = stepScores(0.17, f);
  EXPECT_GT(s17.edge, 0.8f);
  EXPECT_LT(s17.edge, 1.0f);  // below a step of h_max: the ranking of eq. (5) is kept below 1
  EXPECT_NEAR(s17.best, s17.edge, 0.05f);
  EXPECT_NEAR(s17.away_low, 0.0f, 1e-6f);
  EXPECT_NEAR(s17.away_high, 0.0f, 1e-6f);
  // A step of h_max scores 1 at its edge (the definition of the scale), a higher one too (clamped), a
  // lower one less, in the order of the heights.
  const StepScores s25 = stepScores(0.25, f), s30 = stepScores(0.30, f), s05 = stepScores(0.05, f);
  EXPECT_NEAR(s25.best, 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(s30.best, 1.0f);
  EXPECT_LT(s05.edge, s17.edge);
  EXPECT_GT(s05.edge, 0.3f);
  // Unscaled (the literal eq. (5), every term normalised to [0, 1]): 0.403 at the 0.17 m edge, which is
  // the scaled figure times the reference λ1 · 2σ + λ2 s̄² + λ3 |h − h̄| / h_max of the h_max edge.
  FootholdConfig raw = f;
  raw.score.scale_to_max_step_edge = false;
  const StepScores r17 = stepScores(0.17, raw);
  EXPECT_DOUBLE_EQ(r17.scale, 1.0);
  EXPECT_NEAR(r17.edge, 0.403f, 0.005f);
  EXPECT_NEAR(r17.edge * s17.scale, s17.edge, 1e-5);
  EXPECT_GT(s17.scale, 2.0);  // the reference: 0.47
  EXPECT_LT(s17.scale, 2.3);
  std::printf("step edge scores (scaled by %.4f = 1 / %.4f): 0.05 m %.3f, 0.17 m %.3f (unscaled %.3f), 0.25 m %.3f, "
              "0.30 m %.3f; 0.17 m one window away %.3g / %.3g\n",
              s17.scale, 1.0 / s17.scale, s05.edge, s17.edge, r17.edge, s25.best, s30.best, s17.away_low,
              s17.away_high);
}

TEST(TerrainLayersTest, AnOccludedStripIsInpaintedFromItsSurroundings) {
  // Ground at 0.1 m with a 0.3 m box far away (a height range for the image) and a 3-cell strip of
  // unknown cells (the shadow behind an edge).
  GridMap m = sampled([](const Eigen::Vector2d& p) { return p.x() > 0.6 && p.y() > 0.6 ? 0.4 : 0.1; });
  const int e = m.layerIndex("elevation");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 20; ix < 23; ++ix) m.at(e, {ix, iy}) = std::numeric_limits<float>::quiet_NaN();
  }
  TerrainLayers layers(m, foothold());
  layers.compute(m);
  const int ip = m.layerIndex("elevation_inpainted");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    if (m.position({0, iy}).y() > 0.45) continue;  // the box's neighbourhood
    for (int ix = 18; ix < 25; ++ix) ASSERT_NEAR(m.at(ip, {ix, iy}), 0.1f, 1e-3f) << ix << "," << iy;
  }
  EXPECT_TRUE(std::isnan(m.at(e, {21, 10})));  // the measured layer stays as it was
  // A map without any known cell gives unknown layers.
  m.fill(e, std::numeric_limits<float>::quiet_NaN());
  layers.compute(m);
  EXPECT_TRUE(std::isnan(m.at(m.layerIndex("score"), {5, 5})));
}

// score.unobserved_score: a cell never measured (in-painted) scores at least that value; measured cells
// keep their eq. (5) score. Off (0) as shipped, where the in-painted strip on flat ground scores ~0.
TEST(TerrainLayersTest, UnobservedCellsScoreAtLeastTheUnobservedScore) {
  for (const double u : {0.0, 0.7}) {
    GridMap m = sampled([](const Eigen::Vector2d&) { return 0.1; });
    const int e = m.layerIndex("elevation");
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 20; ix < 23; ++ix) m.at(e, {ix, iy}) = std::numeric_limits<float>::quiet_NaN();
    }
    FootholdConfig f = foothold();
    EXPECT_EQ(f.score.unobserved_score, 0.0);
    f.score.unobserved_score = u;
    TerrainLayers layers(m, f);
    layers.compute(m);
    const int s = m.layerIndex("score");
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 17; ix < 26; ++ix) {
        const bool unobserved = ix >= 20 && ix < 23;
        ASSERT_NEAR(m.at(s, {ix, iy}), unobserved ? u : 0.0, 1e-3) << ix << "," << iy << " u " << u;
      }
    }
  }
}

// Edge sharpening (Sec. III): a step whose edge lies in an occluded strip. In-painting alone leaves a ramp
// across the strip; the filter turns it into a step at the measured upper level's edge (every in-painted
// cell on the lower level: an occlusion shadow lies below the grazing ray), and leaves the measured cells,
// a sharp step and slopes as they were.
TEST(TerrainLayersTest, EdgeSharpeningTurnsTheInpaintedRampAcrossAnOccludedStepBackIntoAStep) {
  const double edge = 0.0175;  // between columns 23 and 24
  int ramp_cells = 0, strips = 0;
  // Occluded strips of 2 to 5 cells, the edge at each position inside them (the shadow behind a step
  // edge or of a leg), steps up of 0.08 and 0.17 m.
  for (const double rise : {0.08, 0.17}) {
    for (int width = 2; width <= 5; ++width) {
      for (int before = 0; before < width; ++before) {
        GridMap m = sampled([&](const Eigen::Vector2d& p) { return p.x() < edge ? 0.0 : rise; });
        const int e = m.layerIndex("elevation");
        GridIndex at;
        ASSERT_TRUE(m.index(Eigen::Vector2d(edge + 0.001, 0.0), at));  // first cell of the high side
        const int first = at.ix - 1 - before, last = first + width - 1;
        for (int iy = 0; iy < m.sizeY(); ++iy) {
          for (int ix = first; ix <= last; ++ix) m.at(e, {ix, iy}) = std::numeric_limits<float>::quiet_NaN();
        }
        EdgeSharpeningConfig off;
        off.enabled = false;
        GridMap ramp = m;
        TerrainLayers(ramp, foothold(), off).compute(ramp);
        const MappingConfig shipped = loadMappingConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/mapping.yaml");
        TerrainLayers layers(m, foothold(), shipped.edge_sharpening);
        layers.compute(m);
        const int ip = m.layerIndex("elevation_inpainted");
        const int iy = m.sizeY() / 2;
        ++strips;
        for (int ix = first; ix <= last; ++ix) {
          const float v_ramp = ramp.at(ip, {ix, iy}), v = m.at(ip, {ix, iy});
          if (v_ramp > 0.01f && v_ramp < rise - 0.01f) ++ramp_cells;
          EXPECT_NEAR(v, 0.0f, 1e-3f)
              << "rise " << rise << " strip " << first << ".." << last << " column " << ix << ": in-painted "
              << v_ramp << ", sharpened " << v;
        }
        // Away from the strip the map is unchanged.
        for (int ix = 0; ix < m.sizeX(); ++ix) {
          if (ix >= first && ix <= last) continue;
          ASSERT_NEAR(m.at(ip, {ix, iy}), m.at(e, {ix, iy}), 1e-6f) << ix;
        }
      }
    }
  }
  EXPECT_GE(ramp_cells, strips);  // without the filter every strip holds a ramp
  std::printf("edge sharpening: %d strips, %d ramp cells without the filter, all on the lower level with it\n", strips,
              ramp_cells);
  // Idempotent on a sharp step and on a 20° and a 30° slope.
  for (const auto& h : std::vector<std::function<double(const Eigen::Vector2d&)>>{
           [&](const Eigen::Vector2d& p) { return p.x() < edge ? 0.0 : 0.17; },
           [](const Eigen::Vector2d& p) { return std::tan(20.0 * M_PI / 180.0) * p.x(); },
           [](const Eigen::Vector2d& p) { return std::tan(30.0 * M_PI / 180.0) * (p.x() + 0.3 * p.y()); }}) {
    GridMap g = sampled(h);
    TerrainLayers(g, foothold(), EdgeSharpeningConfig{}).compute(g);
    const int gi = g.layerIndex("elevation_inpainted"), ge = g.layerIndex("elevation");
    float worst = 0.0f;
    for (int y = 0; y < g.sizeY(); ++y) {
      for (int x = 0; x < g.sizeX(); ++x) worst = std::max(worst, std::abs(g.at(gi, {x, y}) - g.at(ge, {x, y})));
    }
    EXPECT_LT(worst, 1e-6f);
  }
  // An occluded strip on a 20° slope is in-painted as the slope, not snapped into a step.
  {
    const double k = std::tan(20.0 * M_PI / 180.0);
    GridMap g = sampled([&](const Eigen::Vector2d& p) { return k * p.x(); });
    const int ge = g.layerIndex("elevation");
    for (int y = 0; y < g.sizeY(); ++y) {
      for (int x = 21; x <= 24; ++x) g.at(ge, {x, y}) = std::numeric_limits<float>::quiet_NaN();
    }
    GridMap g_off = g;
    EdgeSharpeningConfig off;
    off.enabled = false;
    TerrainLayers(g_off, foothold(), off).compute(g_off);
    TerrainLayers(g, foothold(), EdgeSharpeningConfig{}).compute(g);
    const int gi = g.layerIndex("elevation_inpainted");
    float worst = 0.0f, worst_off = 0.0f;
    for (int x = 21; x <= 24; ++x) {
      const float truth = static_cast<float>(k * g.position({x, 23}).x());
      worst = std::max(worst, std::abs(g.at(gi, {x, 23}) - truth));
      worst_off = std::max(worst_off, std::abs(g_off.at(gi, {x, 23}) - truth));
    }
    EXPECT_LE(worst, worst_off + 1e-6f);  // the filter does not make Telea's in-painting of a slope worse
    EXPECT_LT(worst, 0.02f);
    std::printf("in-painted 4-cell strip on a 20 deg slope: worst error %.4f m (%.4f without sharpening)\n", worst,
                worst_off);
  }
}

// OpenCV allocates inside its filters (filter engines, inpaint's work images) on every call: this runs on
// the mapping thread, never in the 400 Hz loop (which reads the finished map through the terrain seam),
// and ElevationMapping::update itself is allocation free. What is required here: the count per call is
// the same on every call (no growth), and the output images are the preallocated ones.
TEST(TerrainLayersTest, AllocationsPerComputeStayConstant) {
  GridMap m = sampled([](const Eigen::Vector2d& p) { return p.x() < 0.0 ? 0.0 : 0.17; });
  const int e = m.layerIndex("elevation");
  for (int iy = 0; iy < m.sizeY(); ++iy) m.at(e, {10, iy}) = std::numeric_limits<float>::quiet_NaN();
  TerrainLayers layers(m, foothold());
  layers.compute(m);
  std::vector<std::size_t> counts;
  for (int k = 0; k < 5; ++k) {
    perceptive::test::AllocationCounter counter;
    layers.compute(m);
    counts.push_back(counter.count());
  }
  for (std::size_t k = 1; k < counts.size(); ++k) EXPECT_EQ(counts[k], counts[0]);
  EXPECT_LT(counts[0], 500u);
  std::printf("OpenCV allocations per compute (46 x 46 map, unknown cells): %zu\n", counts[0]);
}

}  // namespace
