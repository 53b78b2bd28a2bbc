// Tests of GridMap (src/map/grid_map.cpp): geometry and index conversion, recentring of the circular
// buffer by any whole number of cells (values kept, new cells unknown, nothing allocated), the region
// iterators against brute force (disc, submap) and against exact geometry (the supercover line), and the
// Terrain queries against analytic terrains sampled into the grid.
#include "perceptive/map/grid_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace {

using perceptive::GridIndex;
using perceptive::GridMap;

// Value stored for global lattice cell (gx, gy): distinct per cell and exact in float.
float cellValue(int gx, int gy) { return static_cast<float>(gx * 1000 + gy); }

void fillByGlobalCell(GridMap& m, int layer) {
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(layer, {ix, iy}) = cellValue(m.cornerCellX() + ix, m.cornerCellY() + iy);
  }
}

TEST(GridMapTest, GeometryFromTheConfiguredSizeAndIndexConversion) {
  GridMap m(1.6, 1.6, 0.035, {"elevation"}, Eigen::Vector2d(2.0, -1.0));
  EXPECT_EQ(m.sizeX(), 46);  // 1.6 / 0.035 = 45.7 -> 46 cells (1.61 m)
  EXPECT_EQ(m.sizeY(), 46);
  EXPECT_NEAR(m.lengthX(), 1.61, 1e-12);
  EXPECT_LE((m.center() - Eigen::Vector2d(2.0, -1.0)).cwiseAbs().maxCoeff(), 0.5 * 0.035 + 1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int on = 0, off = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d p = m.center() + Eigen::Vector2d(u(rng), u(rng));
    GridIndex i{-7, -7};
    const bool inside = (p.array() >= m.corner().array()).all() &&
                        (p.array() < (m.corner() + Eigen::Vector2d(m.lengthX(), m.lengthY())).array()).all();
    ASSERT_EQ(m.index(p, i), inside) << p.transpose();
    if (!inside) {
      EXPECT_EQ(i, (GridIndex{-7, -7}));  // untouched
      ++off;
      continue;
    }
    ++on;
    EXPECT_TRUE(m.contains(i));
    EXPECT_LE((m.position(i) - p).cwiseAbs().maxCoeff(), 0.5 * m.resolution() + 1e-12);
  }
  EXPECT_GT(on, 5000);
  EXPECT_GT(off, 5000);
  GridIndex i;
  EXPECT_FALSE(m.index(Eigen::Vector2d(std::nan(""), 0.0), i));
  EXPECT_FALSE(m.index(Eigen::Vector2d(1e300, 0.0), i));
  // Half-open cells: a point on a lattice line belongs to the cell above it.
  ASSERT_TRUE(m.index(m.corner() + Eigen::Vector2d(3 * 0.035, 0.0), i));
  EXPECT_EQ(i, (GridIndex{3, 0}));
  // From config/mapping.yaml's grid section (1.6 m, 0.035 m).
  const GridMap from_config(perceptive::loadMappingConfig(std::string(PERCEPTIVE_SOURCE_DIR) + "/config/mapping.yaml").grid,
                            {"elevation"});
  EXPECT_EQ(from_config.sizeX(), 46);
  EXPECT_EQ(from_config.resolution(), 0.035);
  EXPECT_THROW(GridMap(1.0, 1.0, 0.0, {"a"}), std::invalid_argument);
  EXPECT_THROW(GridMap(1.0, 1.0, 0.1, {"a", "a"}), std::invalid_argument);
  EXPECT_THROW(GridMap(-1.0, 1.0, 0.1, {"a"}), std::invalid_argument);
}

TEST(GridMapTest, RecentringByAnyWholeNumberOfCellsKeepsEveryCoveredValueAndCopiesNothing) {
  GridMap m(1.6, 1.2, 0.035, {"elevation", "variance"});
  const int e = m.layerIndex("elevation"), v = m.layerIndex("variance");
  fillByGlobalCell(m, e);
  m.fill(v, 2.0f);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> shift(-60, 60);
  std::size_t allocations = 0;
  const float* storage = m.data(e);
  for (int trial = 0; trial < 300; ++trial) {
    const int ox = m.cornerCellX(), oy = m.cornerCellY();
    const int dx = trial < 4 ? std::array<int, 4>{1, -1, 0, 45}[trial] : shift(rng), dy = trial < 4 ? 0 : shift(rng);
    const Eigen::Vector2d target = m.center() + m.resolution() * Eigen::Vector2d(dx, dy);
    Eigen::Vector2i moved;
    {
      perceptive::test::AllocationCounter counter;
      moved = m.moveTo(target);
      allocations += counter.count();
    }
    ASSERT_EQ(moved, Eigen::Vector2i(dx, dy));
    ASSERT_EQ(m.cornerCellX(), ox + dx);
    ASSERT_EQ(m.data(e), storage);  // the same buffer
    int kept = 0;
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        const int gx = m.cornerCellX() + ix, gy = m.cornerCellY() + iy;
        const bool was_covered = gx >= ox && gx < ox + m.sizeX() && gy >= oy && gy < oy + m.sizeY();
        const float h = m.at(e, {ix, iy});
        // Every cell is known before the move (refilled below), so a covered one must keep its value.
        if (was_covered) {
          ASSERT_EQ(h, cellValue(gx, gy)) << ix << "," << iy;
          ASSERT_EQ(m.at(v, {ix, iy}), 2.0f);
          ++kept;
        } else {
          ASSERT_TRUE(std::isnan(h)) << "a cell that came into view must be unknown";
          ASSERT_TRUE(std::isnan(m.at(v, {ix, iy})));
        }
      }
    }
    const int expected_kept = std::max(0, m.sizeX() - std::abs(dx)) * std::max(0, m.sizeY() - std::abs(dy));
    ASSERT_EQ(kept, expected_kept);
    // Refill what came into view so the next move checks every cell again.
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        if (std::isnan(m.at(e, {ix, iy}))) {
          m.at(e, {ix, iy}) = cellValue(m.cornerCellX() + ix, m.cornerCellY() + iy);
          m.at(v, {ix, iy}) = 2.0f;
        }
      }
    }
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(GridMapTest, CircleAndSubmapVisitExactlyTheCellsOfBruteForce) {
  GridMap m(1.6, 1.6, 0.035, {"elevation"}, Eigen::Vector2d(0.3, 0.2));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ur(0.0, 0.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d c = m.center() + Eigen::Vector2d(u(rng), u(rng));
    const double r = ur(rng);
    std::set<std::pair<int, int>> got, want;
    m.forEachInCircle(c, r, [&](const GridIndex& i) { ASSERT_TRUE(got.insert({i.ix, i.iy}).second); });
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        if ((m.position({ix, iy}) - c).norm() <= r) want.insert({ix, iy});
      }
    }
    ASSERT_EQ(got, want) << "disc " << c.transpose() << " r " << r;
    const Eigen::Vector2d lo = c, hi = c + Eigen::Vector2d(ur(rng), ur(rng));
    got.clear();
    want.clear();
    m.forEachInSubmap(lo, hi, [&](const GridIndex& i) { ASSERT_TRUE(got.insert({i.ix, i.iy}).second); });
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        const Eigen::Vector2d c0 = m.position({ix, iy}) - Eigen::Vector2d::Constant(0.5 * m.resolution());
        const Eigen::Vector2d c1 = c0 + Eigen::Vector2d::Constant(m.resolution());
        // The cell [c0, c1) holds a point of the closed rectangle [lo, hi].
        if ((hi.array() >= c0.array()).all() && (lo.array() < c1.array()).all()) want.insert({ix, iy});
      }
    }
    ASSERT_EQ(got, want) << "submap " << lo.transpose() << " .. " << hi.transpose();
  }
}

// Distance from the closed segment a-b to the closed square [c0, c0 + r]^2 (0 if they intersect).
double segmentSquareDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c0, double r) {
  double best = 1e9;
  for (int k = 0; k <= 20000; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (k / 20000.0);
    const Eigen::Vector2d q = p.cwiseMax(c0).cwiseMin(c0 + Eigen::Vector2d::Constant(r));
    best = std::min(best, (p - q).norm());
  }
  return best;
}

TEST(GridMapTest, LineVisitsEveryCellTheSegmentCrossesAndNoOther) {
  GridMap m(1.05, 1.05, 0.035, {"elevation"});
  const double r = m.resolution();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segs;
  for (int k = 0; k < 150; ++k) segs.push_back({Eigen::Vector2d(u(rng), u(rng)), Eigen::Vector2d(u(rng), u(rng))});
  // Special cases: axis-aligned, on lattice lines, exactly through lattice corners, a point, off the map.
  const Eigen::Vector2d c = m.corner();
  segs.push_back({c + Eigen::Vector2d(2 * r, 3.5 * r), c + Eigen::Vector2d(20 * r, 3.5 * r)});
  segs.push_back({c + Eigen::Vector2d(2 * r, 3 * r), c + Eigen::Vector2d(20 * r, 3 * r)});
  segs.push_back({c + Eigen::Vector2d(2 * r, 2 * r), c + Eigen::Vector2d(12 * r, 12 * r)});
  segs.push_back({c + Eigen::Vector2d(12 * r, 2 * r), c + Eigen::Vector2d(2 * r, 12 * r)});
  segs.push_back({c + Eigen::Vector2d(5.5 * r, 5.5 * r), c + Eigen::Vector2d(5.5 * r, 5.5 * r)});
  segs.push_back({c + Eigen::Vector2d(-10 * r, 4.2 * r), c + Eigen::Vector2d(50 * r, 9.7 * r)});
  for (const auto& [a, b] : segs) {
    std::set<std::pair<int, int>> got;
    int visits = 0;
    m.forEachOnLine(a, b, [&](const GridIndex& i) {
      ++visits;
      got.insert({i.ix, i.iy});
    });
    ASSERT_EQ(static_cast<std::size_t>(visits), got.size()) << "a cell visited twice";
    // Every cell holding a point of the segment is visited ...
    for (int k = 0; k <= 4000; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (k / 4000.0);
      GridIndex i;
      if (m.index(p, i)) {
        ASSERT_TRUE(got.count({i.ix, i.iy})) << "missed cell " << i.ix << "," << i.iy;
      }
    }
    // ... and every visited cell touches the segment (its closed square).
    for (const auto& [ix, iy] : got) {
      const Eigen::Vector2d c0 = m.position({ix, iy}) - Eigen::Vector2d::Constant(0.5 * r);
      ASSERT_LT(segmentSquareDistance(a, b, c0, r), 1e-4 * r) << "visited cell " << ix << "," << iy << " off the segment";
    }
  }
}

// Issue #15 (found by fuzz_map_handoff): far finite positions (1e60 m, +-1.7e308 m) once overflowed the
// int cell of the line walk (undefined behaviour) and would have walked ~1e61 cells. The line is now
// clipped to the map first, the circle's and submap's cells clamped: a far end point gives the cells of
// the same segment ending just beyond the map, a region far away visits nothing, one that covers the
// map visits every cell once.
TEST(GridMapTest, FarQueriesAreClippedToTheMapAndVisitTheSameCells) {
  GridMap m(1.05, 1.05, 0.035, {"elevation"});
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-0.5, 0.5), ang(-M_PI, M_PI);
  const auto cells = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    std::set<std::pair<int, int>> got;
    int visits = 0;
    m.forEachOnLine(a, b, [&](const GridIndex& i) {
      ++visits;
      got.insert({i.ix, i.iy});
    });
    EXPECT_EQ(static_cast<std::size_t>(visits), got.size());
    return got;
  };
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d a(u(rng), u(rng));
    const double t = ang(rng);
    const Eigen::Vector2d dir(std::cos(t), std::sin(t));
    // The far end 1e60 m away along dir, the near one 3 m away (beyond the 1.05 m map): same cells.
    const Eigen::Vector2d far = a + 1e60 * dir, near = a + 3.0 * dir;
    EXPECT_EQ(cells(a, far), cells(a, near)) << "k = " << k;
    EXPECT_EQ(cells(far, a), cells(near, a)) << "k = " << k;
  }
  // Through the map from one end of the doubles to the other (the difference overflows a double).
  const double big = std::numeric_limits<double>::max();
  const auto through = cells(Eigen::Vector2d(-big, 0.01), Eigen::Vector2d(big, 0.01));
  EXPECT_EQ(static_cast<int>(through.size()), m.sizeX());  // one row of cells (0.01 lost in -big + 0.01: y = 0)
  EXPECT_TRUE(cells(Eigen::Vector2d(1e60, 1e60), Eigen::Vector2d(2e60, 1e60)).empty());
  EXPECT_TRUE(cells(Eigen::Vector2d(1e60, -big), Eigen::Vector2d(1e60, big)).empty());

  int n = 0;
  m.forEachInCircle(Eigen::Vector2d(1e60, 0.0), 0.2, [&](const GridIndex&) { ++n; });
  EXPECT_EQ(n, 0);
  m.forEachInCircle(Eigen::Vector2d(0.0, 0.0), 1e60, [&](const GridIndex&) { ++n; });
  EXPECT_EQ(n, m.sizeX() * m.sizeY());
  n = 0;
  m.forEachInSubmap(Eigen::Vector2d(-big, -big), Eigen::Vector2d(big, big), [&](const GridIndex&) { ++n; });
  EXPECT_EQ(n, m.sizeX() * m.sizeY());
  n = 0;
  m.forEachInSubmap(Eigen::Vector2d(1e60, 1e60), Eigen::Vector2d(2e60, 2e60), [&](const GridIndex&) { ++n; });
  EXPECT_EQ(n, 0);
  // The Terrain query on the line: -inf (nothing valid on a far segment), finite through the map.
  m.fill(m.layerIndex("elevation"), 0.25f);
  EXPECT_EQ(m.maxHeightAlongSegment(Eigen::Vector2d(1e60, 1e60), Eigen::Vector2d(2e60, 1e60)),
            -std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(m.maxHeightAlongSegment(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1e300, 1e300)), 0.25);
}

TEST(GridMapTest, TerrainQueriesMatchAnalyticTerrainsSampledIntoTheGrid) {
  GridMap m(1.6, 1.6, 0.035, {"elevation"}, Eigen::Vector2d(1.0, 0.0));
  const int e = m.layerIndex("elevation");
  // A 0.17 m step at x = 1.1 sampled at the cell centres.
  const perceptive::StepTerrain step(1.1, 0.05, 0.22);
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = static_cast<float>(step.height(m.position({ix, iy})));
  }
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.75, 0.75);
  std::size_t allocations = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector2d a = m.center() + Eigen::Vector2d(u(rng), u(rng)), b = m.center() + Eigen::Vector2d(u(rng), u(rng));
    GridIndex ia;
    ASSERT_TRUE(m.index(a, ia));
    double h_max, brute = -std::numeric_limits<double>::infinity();
    {
      perceptive::test::AllocationCounter counter;
      ASSERT_TRUE(m.isValid(a));
      EXPECT_EQ(m.height(a), static_cast<double>(static_cast<float>(step.height(m.position(ia)))));
      h_max = m.maxHeightAlongSegment(a, b);
      allocations += counter.count();
    }
    m.forEachOnLine(a, b, [&](const GridIndex& i) { brute = std::max(brute, static_cast<double>(m.at(e, i))); });
    EXPECT_EQ(h_max, brute);
    // The grid's maximum is the step top exactly when a crossed cell's centre is beyond the edge.
    EXPECT_TRUE(h_max == static_cast<double>(0.05f) || h_max == static_cast<double>(0.22f));
  }
  EXPECT_EQ(allocations, 0u);
  // Unknown cells are not valid and do not count; a segment over unknown cells only gives -inf.
  m.fill(e, std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(m.isValid(m.center()));
  EXPECT_TRUE(std::isnan(m.height(m.center())));
  EXPECT_EQ(m.maxHeightAlongSegment(m.center(), m.center() + Eigen::Vector2d(0.3, 0.1)),
            -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(m.isValid(m.center() + Eigen::Vector2d(5.0, 0.0)));  // off the map

  // A 20 deg slope: the differences of a plane give its normal; normal layers take precedence.
  const perceptive::SlopeTerrain slope(20.0 * M_PI / 180.0, Eigen::Vector2d(1.0, 1.0));
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = static_cast<float>(slope.height(m.position({ix, iy})));
  }
  const Eigen::Vector3d n_true = slope.normal(Eigen::Vector2d::Zero());
  const std::vector<Eigen::Vector2d> probes = {m.center(), m.corner() + Eigen::Vector2d(0.01, 0.01),
                                               m.center() + Eigen::Vector2d(0.79, 0.2)};
  for (const Eigen::Vector2d& p : probes) {
    const Eigen::Vector3d n = m.normal(p);
    EXPECT_LT(std::acos(std::min(1.0, n.dot(n_true))), 1e-3) << p.transpose();  // float heights: < 0.06 deg
  }
  // A 0.17 m step along x: both cells beside the edge keep their level's (vertical) normal.
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = ix < m.sizeX() / 2 ? 0.0f : 0.17f;
  }
  for (int ix : {m.sizeX() / 2 - 1, m.sizeX() / 2}) {
    EXPECT_NEAR((m.normal(m.position({ix, 5})) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12) << ix;
  }
  const int nx = m.addLayer("normal_x"), ny = m.addLayer("normal_y"), nz = m.addLayer("normal_z");
  m.fill(nx, 0.0f);
  m.fill(ny, 0.6f);
  m.fill(nz, 0.8f);
  EXPECT_NEAR((m.normal(m.center()) - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 0.0, 1e-7);
}

}  // namespace
