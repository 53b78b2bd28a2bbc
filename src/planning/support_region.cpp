#include "perceptive/planning/support_region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace perceptive {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Band about segment AB plus end caps; plane through the segment tilted like the terrain across it.
bool segmentRegion(const Eigen::Vector3d& A, const Eigen::Vector3d& B, double margin_m,
                   double line_tolerance_m, double terrain_a, double terrain_b,
                   SupportRegion& region) {
  const Eigen::Vector2d a = A.head<2>(), bxy = B.head<2>();
  const double length = (bxy - a).norm();
  if (!(length > 1e-6)) return false;
  const Eigen::Vector2d u = (bxy - a) / length;
  const Eigen::Vector2d nrm(-u.y(), u.x());
  // Support plane: normal of the terrain plane with its component along the 3-D segment removed.
  const Eigen::Vector3d seg = (B - A).normalized();
  const Eigen::Vector3d n_terrain(-terrain_a, -terrain_b, 1.0);
  const Eigen::Vector3d n_plane = n_terrain - n_terrain.dot(seg) * seg;
  if (!(std::abs(n_plane.z()) > 1e-6 * n_plane.norm())) return false;
  region.kind = SupportRegion::Kind::kSegment;
  region.num_rows = 2;
  region.n = {nrm, u, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  region.lo = {nrm.dot(a) - line_tolerance_m, u.dot(a) + margin_m, 0.0, 0.0};
  region.b = {nrm.dot(a) + line_tolerance_m, u.dot(bxy) - margin_m, 0.0, 0.0};
  region.plane_a = -n_plane.x() / n_plane.z();
  region.plane_b = -n_plane.y() / n_plane.z();
  region.plane_c = A.z() - region.plane_a * A.x() - region.plane_b * A.y();
  return true;
}

}  // namespace

bool computeSupportRegion(const SupportPhase& phase, double margin_m, double line_tolerance_m,
                          double terrain_a, double terrain_b, SupportRegion& region) noexcept {
  std::array<Eigen::Vector3d, kNumLegs> feet{};
  std::size_t count = 0;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (phase.in_contact[i]) feet[count++] = phase.p_W_foot[i];
  }
  if (count < 2) {
    region = SupportRegion{};
    return true;
  }
  if (count == 2) {
    return segmentRegion(feet[0], feet[1], margin_m, line_tolerance_m, terrain_a, terrain_b, region);
  }
  // Convex hull of 3-4 points, counter-clockwise (Andrew's monotone chain; collinear points dropped).
  std::array<std::size_t, kNumLegs> order{};
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  // Insertion sort by (x, y): at most 4 points.
  auto before = [&](std::size_t i, std::size_t j) {
    return feet[i].x() < feet[j].x() || (feet[i].x() == feet[j].x() && feet[i].y() < feet[j].y());
  };
  for (std::size_t i = 1; i < count; ++i) {
    for (std::size_t j = i; j > 0 && before(order[j], order[j - 1]); --j) {
      std::swap(order[j], order[j - 1]);
    }
  }
  std::array<Eigen::Vector2d, 2 * kNumLegs> hull{};
  std::size_t h = 0;
  for (std::size_t k = 0; k < count; ++k) {  // lower hull
    const Eigen::Vector2d p = feet[order[k]].head<2>();
    while (h >= 2 && cross(hull[h - 2], hull[h - 1], p) <= 1e-12) --h;
    hull[h++] = p;
  }
  for (std::size_t k = count - 1, lower = h + 1; k-- > 0;) {  // upper hull
    const Eigen::Vector2d p = feet[order[k]].head<2>();
    while (h >= lower && cross(hull[h - 2], hull[h - 1], p) <= 1e-12) --h;
    hull[h++] = p;
  }
  --h;  // the last point repeats the first
  if (h < 3) {
    // Collinear stance feet: the segment between the two extreme ones.
    return segmentRegion(feet[order[0]], feet[order[count - 1]], margin_m, line_tolerance_m,
                         terrain_a, terrain_b, region);
  }
  region.kind = SupportRegion::Kind::kPolygon;
  region.num_rows = h;
  for (std::size_t i = 0; i < h; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % h] - hull[i];
    const Eigen::Vector2d n_out = Eigen::Vector2d(e.y(), -e.x()).normalized();  // CCW -> outward
    region.n[i] = n_out;
    region.b[i] = n_out.dot(hull[i]) - margin_m;
    region.lo[i] = -std::numeric_limits<double>::infinity();
  }
  // Least-squares support plane z = a x + b y + c through the stance feet.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d row(feet[i].x(), feet[i].y(), 1.0);
    M += row * row.transpose();
    r += row * feet[i].z();
  }
  const Eigen::Vector3d abc = M.ldlt().solve(r);
  region.plane_a = abc.x();
  region.plane_b = abc.y();
  region.plane_c = abc.z();
  return true;
}

}  // namespace perceptive
