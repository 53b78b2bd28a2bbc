// Tests of the support regions of the ZMP criterion (src/planning/support_region.cpp).
#include "perceptive/planning/support_region.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace perceptive {
namespace {

SupportPhase phaseWith(std::array<bool, 4> contact, std::array<Eigen::Vector3d, 4> feet) {
  SupportPhase p;
  p.duration_s = 0.3;
  p.in_contact = contact;
  p.p_W_foot = feet;
  return p;
}

bool inside(const SupportRegion& r, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < r.num_rows; ++i) {
    const double v = r.n[i].dot(p);
    if (v > r.b[i] + 1e-12 || v < r.lo[i] - 1e-12) return false;
  }
  return true;
}

// A 0.8 x 0.4 rectangle of feet (given in leg order, not hull order) shrunk by 5 cm: the region
// is exactly the 0.7 x 0.3 rectangle.
TEST(SupportRegion, FourFeetGiveTheShrunkHull) {
  const SupportPhase ph = phaseWith({true, true, true, true},
                                    {Eigen::Vector3d(1.4, 0.2, 0.1), Eigen::Vector3d(1.4, -0.2, 0.1),
                                     Eigen::Vector3d(0.6, 0.2, 0.1), Eigen::Vector3d(0.6, -0.2, 0.1)});
  SupportRegion r;
  ASSERT_TRUE(computeSupportRegion(ph, 0.05, 0.01, 0.0, 0.0, r));
  EXPECT_EQ(r.kind, SupportRegion::Kind::kPolygon);
  ASSERT_EQ(r.num_rows, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.n[i].norm(), 1.0, 1e-15);
    EXPECT_EQ(r.lo[i], -std::numeric_limits<double>::infinity());
  }
  EXPECT_TRUE(inside(r, Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(inside(r, Eigen::Vector2d(1.35 - 1e-9, 0.15 - 1e-9)));
  EXPECT_FALSE(inside(r, Eigen::Vector2d(1.35 + 1e-6, 0.0)));
  EXPECT_FALSE(inside(r, Eigen::Vector2d(1.0, -0.15 - 1e-6)));
  EXPECT_FALSE(inside(r, Eigen::Vector2d(0.65 - 1e-6, 0.0)));
  EXPECT_NEAR(r.plane_a, 0.0, 1e-12);
  EXPECT_NEAR(r.plane_b, 0.0, 1e-12);
  EXPECT_NEAR(r.plane_c, 0.1, 1e-12);
}

// Three feet: triangle; the plane through three points is exact.
TEST(SupportRegion, ThreeFeetGiveATriangleAndTheirPlane) {
  const Eigen::Vector3d lf(0.4, 0.2, 0.4 * 0.3 - 0.2 * 0.1 + 0.05);
  const Eigen::Vector3d rf(0.4, -0.2, 0.4 * 0.3 + 0.2 * 0.1 + 0.05);
  const Eigen::Vector3d lh(-0.4, 0.2, -0.4 * 0.3 - 0.2 * 0.1 + 0.05);
  const SupportPhase ph = phaseWith({true, true, true, false}, {lf, rf, lh, Eigen::Vector3d(9, 9, 9)});
  SupportRegion r;
  ASSERT_TRUE(computeSupportRegion(ph, 0.0, 0.01, 0.0, 0.0, r));
  EXPECT_EQ(r.kind, SupportRegion::Kind::kPolygon);
  EXPECT_EQ(r.num_rows, 3u);
  EXPECT_TRUE(inside(r, Eigen::Vector2d(0.1, 0.1)));
  EXPECT_FALSE(inside(r, Eigen::Vector2d(0.0, -0.01)));  // beyond the RF-LH diagonal
  EXPECT_NEAR(r.plane_a, 0.3, 1e-12);
  EXPECT_NEAR(r.plane_b, -0.1, 1e-12);
  EXPECT_NEAR(r.plane_c, 0.05, 1e-12);
}

// Two feet: a band of half-width line_tolerance about the diagonal, end caps margin inside the feet.
TEST(SupportRegion, TwoFeetGiveABandWithEndCaps) {
  const Eigen::Vector3d lf(0.36, 0.22, 0.0), rh(-0.36, -0.22, 0.0);
  const SupportPhase ph = phaseWith({true, false, false, true}, {lf, Eigen::Vector3d::Zero(),
                                                                 Eigen::Vector3d::Zero(), rh});
  SupportRegion r;
  ASSERT_TRUE(computeSupportRegion(ph, 0.03, 0.01, 0.0, 0.0, r));
  EXPECT_EQ(r.kind, SupportRegion::Kind::kSegment);
  ASSERT_EQ(r.num_rows, 2u);  // two-sided rows: across the band, along the segment
  const Eigen::Vector2d u = (lf - rh).head<2>().normalized();
  const Eigen::Vector2d nrm(-u.y(), u.x());
  const double L = (lf - rh).head<2>().norm();
  const Eigen::Vector2d a = rh.head<2>();
  EXPECT_TRUE(inside(r, Eigen::Vector2d::Zero()));
  EXPECT_TRUE(inside(r, a + u * 0.5 * L + nrm * (0.01 - 1e-9)));
  EXPECT_FALSE(inside(r, a + u * 0.5 * L + nrm * (0.01 + 1e-6)));
  EXPECT_FALSE(inside(r, a + u * 0.5 * L - nrm * (0.01 + 1e-6)));
  EXPECT_TRUE(inside(r, a + u * (0.03 + 1e-9)));
  EXPECT_FALSE(inside(r, a + u * (0.03 - 1e-6)));
  EXPECT_FALSE(inside(r, a + u * (L - 0.03 + 1e-6)));
}

// A segment's support plane contains the segment and is as level across it as the terrain.
TEST(SupportRegion, SegmentPlaneContainsTheFeet) {
  const Eigen::Vector3d lf(0.36, 0.22, 0.25), rh(-0.36, -0.22, -0.05);
  const SupportPhase ph = phaseWith({true, false, false, true}, {lf, Eigen::Vector3d::Zero(),
                                                                 Eigen::Vector3d::Zero(), rh});
  SupportRegion r;
  const double ta = 0.3, tb = 0.1;
  ASSERT_TRUE(computeSupportRegion(ph, 0.02, 0.01, ta, tb, r));
  for (const Eigen::Vector3d& f : {lf, rh}) {
    EXPECT_NEAR(r.plane_a * f.x() + r.plane_b * f.y() + r.plane_c, f.z(), 1e-12);
  }
  // Its normal is the terrain normal with the segment direction removed: orthogonal to both the
  // segment and to (terrain normal x segment).
  const Eigen::Vector3d n(-r.plane_a, -r.plane_b, 1.0);
  const Eigen::Vector3d u = (lf - rh).normalized();
  const Eigen::Vector3d side = Eigen::Vector3d(-ta, -tb, 1.0).cross(u);
  EXPECT_NEAR(n.dot(u), 0.0, 1e-12);
  EXPECT_NEAR(n.dot(side), 0.0, 1e-12);
}

TEST(SupportRegion, CollinearFeetBecomeASegment) {
  const SupportPhase ph = phaseWith({true, true, true, false},
                                    {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0, 0),
                                     Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::Zero()});
  SupportRegion r;
  ASSERT_TRUE(computeSupportRegion(ph, 0.02, 0.01, 0.0, 0.0, r));
  EXPECT_EQ(r.kind, SupportRegion::Kind::kSegment);
  EXPECT_TRUE(inside(r, Eigen::Vector2d(0.48 - 1e-9, 0.0)));
  EXPECT_FALSE(inside(r, Eigen::Vector2d(0.48 + 1e-6, 0.0)));
  EXPECT_TRUE(inside(r, Eigen::Vector2d(0.02 + 1e-9, 0.0)));
}

TEST(SupportRegion, OneOrNoFootHasNoConstraintAndCoincidentFeetAreRejected) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  SupportRegion r;
  r.num_rows = 3;
  ASSERT_TRUE(computeSupportRegion(phaseWith({false, true, false, false}, {z, z, z, z}), 0.02, 0.01, 0, 0, r));
  EXPECT_EQ(r.kind, SupportRegion::Kind::kNone);
  EXPECT_EQ(r.num_rows, 0u);
  ASSERT_TRUE(computeSupportRegion(phaseWith({false, false, false, false}, {z, z, z, z}), 0.02, 0.01, 0, 0, r));
  EXPECT_EQ(r.num_rows, 0u);
  const Eigen::Vector3d f(0.3, 0.1, 0.0);
  EXPECT_FALSE(computeSupportRegion(phaseWith({true, false, false, true}, {f, f, f, f}), 0.02, 0.01,
                                    0, 0, r));
}

}  // namespace
}  // namespace perceptive
