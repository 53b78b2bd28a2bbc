// Analytic terrains: heights, normals and the closed-form h_obstacle (eqs. (10), (13)) against an
// independent dense-sampling reference.
#include "perceptive/map/analytic_terrain.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace perceptive {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Reference: maximum of height() over n + 1 equally spaced points of the segment.
double sampledMax(const Terrain& terrain, const Vector2d& a, const Vector2d& b, int n) {
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    best = std::max(best, terrain.height(a + s * (b - a)));
  }
  return best;
}

TEST(FlatTerrain, HeightNormalAndSegment) {
  const FlatTerrain flat(0.37);
  EXPECT_TRUE(flat.isValid(Vector2d(10.0, -3.0)));
  EXPECT_DOUBLE_EQ(flat.height(Vector2d(1.0, 2.0)), 0.37);
  EXPECT_DOUBLE_EQ(flat.maxHeightAlongSegment(Vector2d(-1, 0), Vector2d(4, 5)), 0.37);
  EXPECT_EQ(flat.normal(Vector2d(0, 0)), Vector3d::UnitZ());
}

TEST(StepTerrain, HeightsAndSegmentCases) {
  const StepTerrain up(0.5, 0.0, 0.2);
  EXPECT_DOUBLE_EQ(up.height(Vector2d(0.4999, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(up.height(Vector2d(0.5, 0.0)), 0.2);  // edge belongs to the high side
  EXPECT_DOUBLE_EQ(up.maxHeightAlongSegment(Vector2d(0.0, 0.0), Vector2d(0.4, 1.0)), 0.0);
  EXPECT_DOUBLE_EQ(up.maxHeightAlongSegment(Vector2d(0.0, 0.0), Vector2d(0.5, 1.0)), 0.2);
  EXPECT_DOUBLE_EQ(up.maxHeightAlongSegment(Vector2d(0.9, 0.0), Vector2d(0.6, 1.0)), 0.2);
  // A step down: crossing the edge in either direction sees the upper (low-x) side.
  const StepTerrain down(0.5, 0.3, -0.1);
  EXPECT_DOUBLE_EQ(down.maxHeightAlongSegment(Vector2d(0.8, 0.0), Vector2d(0.2, 0.0)), 0.3);
  EXPECT_DOUBLE_EQ(down.maxHeightAlongSegment(Vector2d(0.8, 0.0), Vector2d(0.6, 0.0)), -0.1);
  EXPECT_EQ(up.normal(Vector2d(0.5, 0.0)), Vector3d::UnitZ());
}

TEST(BoxTerrain, HeightsAndSpecialSegments) {
  // Dyadic coordinates so that the corner-grazing cases are exact in floating point.
  const BoxTerrain box(0.125, Vector2d(0.25, -0.125), Vector2d(0.375, 0.125), 0.25);
  EXPECT_DOUBLE_EQ(box.height(Vector2d(0.3, 0.0)), 0.25);
  EXPECT_DOUBLE_EQ(box.height(Vector2d(0.25, 0.125)), 0.25);  // closed footprint
  EXPECT_DOUBLE_EQ(box.height(Vector2d(0.38, 0.0)), 0.125);
  // Passes straight over the box.
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.0, 0.0), Vector2d(0.5, 0.0)), 0.25);
  // Passes beside it, parallel to its edge.
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.0, 0.13), Vector2d(0.5, 0.13)), 0.125);
  // Runs along its edge y = 0.125 (closed footprint: touches the top).
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.0, 0.125), Vector2d(0.5, 0.125)), 0.25);
  // Grazes the corner (0.375, 0.125) exactly, at the segment's midpoint.
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.25, 0.25), Vector2d(0.5, 0.0)), 0.25);
  // Just misses the same corner.
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.25, 0.2501), Vector2d(0.5, 0.0001)),
                   0.125);
  // Entirely on the box; degenerate segment on and off the box.
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.26, 0.0), Vector2d(0.37, 0.05)), 0.25);
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.3, 0.0), Vector2d(0.3, 0.0)), 0.25);
  EXPECT_DOUBLE_EQ(box.maxHeightAlongSegment(Vector2d(0.0, 0.0), Vector2d(0.0, 0.0)), 0.125);
  // A pit (top below the ground): h_obstacle is the ground whenever an endpoint is outside.
  const BoxTerrain pit(0.0, Vector2d(0.25, -0.125), Vector2d(0.375, 0.125), -0.2);
  EXPECT_DOUBLE_EQ(pit.maxHeightAlongSegment(Vector2d(0.0, 0.0), Vector2d(0.3, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(pit.maxHeightAlongSegment(Vector2d(0.26, 0.0), Vector2d(0.3, 0.0)), -0.2);
}

TEST(SlopeTerrain, HeightNormalAndSegment) {
  const double angle = 0.3;
  const SlopeTerrain slope(angle, Vector2d(1.0, 1.0), 0.05);
  const Vector2d d = Vector2d(1.0, 1.0).normalized();
  const Vector2d p(0.7, -0.2);
  EXPECT_NEAR(slope.height(p), 0.05 + std::tan(angle) * d.dot(p), 1e-15);
  // The normal is perpendicular to two in-plane directions and tilted by `angle` from vertical.
  const Vector3d n = slope.normal(p);
  const Vector3d uphill(d.x(), d.y(), std::tan(angle));
  const Vector3d level(-d.y(), d.x(), 0.0);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.dot(uphill), 0.0, 1e-15);
  EXPECT_NEAR(n.dot(level), 0.0, 1e-15);
  EXPECT_NEAR(std::acos(n.z()), angle, 1e-14);
  EXPECT_DOUBLE_EQ(slope.maxHeightAlongSegment(Vector2d(1, 1), Vector2d(-1, 0)),
                   slope.height(Vector2d(1, 1)));
}

// Closed form versus dense sampling on random segments. For piecewise-constant terrains the two agree
// exactly unless the segment clips a region by less than the sampling step; that probability is
// negligible at 2e5 samples, and the closed form is never below the samples.
TEST(AnalyticTerrain, ClosedFormMatchesDenseSampling) {
  const StepTerrain step(0.1, -0.05, 0.22);
  const BoxTerrain box(0.0, Vector2d(-0.15, -0.1), Vector2d(0.2, 0.25), 0.18);
  const SlopeTerrain slope(-0.2, Vector2d(0.3, -1.0), 0.1);
  const Terrain* terrains[] = {&step, &box, &slope};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int crossings = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector2d a(u(rng), u(rng));
    const Vector2d b(u(rng), u(rng));
    for (const Terrain* t : terrains) {
      const double exact = t->maxHeightAlongSegment(a, b);
      const double sampled = sampledMax(*t, a, b, 200000);
      EXPECT_GE(exact, sampled - 1e-15);
      EXPECT_NEAR(exact, sampled, 1e-12) << "trial " << trial;
    }
    crossings += (box.maxHeightAlongSegment(a, b) == 0.18 && !box.inFootprint(a)) ? 1 : 0;
  }
  EXPECT_GT(crossings, 30);  // the sample exercises segments entering the box from outside
}

TEST(AnalyticTerrain, QueriesDoNotAllocate) {
  const BoxTerrain box(0.0, Vector2d(-0.1, -0.1), Vector2d(0.1, 0.1), 0.2);
  const SlopeTerrain slope(0.2, Vector2d(1.0, 0.0));
  const Terrain& t1 = box;
  const Terrain& t2 = slope;
  double sum = 0.0;
  std::size_t allocations = 1;
  {
    perceptive::test::AllocationCounter c;
    for (int k = 0; k < 100; ++k) {
      const Vector2d a(-0.3 + 0.001 * k, 0.05), b(0.3, -0.02 * k);
      sum += t1.maxHeightAlongSegment(a, b) + t2.maxHeightAlongSegment(a, b) + t1.height(a) +
             t2.normal(b).z();
    }
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace perceptive
