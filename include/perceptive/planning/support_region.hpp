#pragma once
/// \file
/// Support regions for the ZMP criterion of the COM planner: the stance feet of one support phase
/// become up to four half-planes n.p <= b in the world xy plane, plus the support plane on which the
/// ZMP is taken when the inclined-plane option is on.
#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"

namespace perceptive {

/// One phase of the contact schedule as the COM planner sees it (plain data; the contact schedule
/// produces it). Leg order LF, RF, LH, RH.
struct SupportPhase {
  double duration_s = 0.0;                               ///< phase duration [s], > 0
  std::array<bool, kNumLegs> in_contact{};               ///< stance legs during the whole phase
  std::array<Eigen::Vector3d, kNumLegs> p_W_foot{};      ///< foot positions [m] (only stance ones used)
};

/// The region in which the ZMP must lie during one support phase.
struct SupportRegion {
  enum class Kind {
    kNone,     ///< 0 or 1 stance foot: no ZMP constraint in this phase (flight / single support)
    kSegment,  ///< 2 stance feet (or collinear 3-4): band around the segment, inside its end caps
    kPolygon,  ///< 3-4 stance feet: convex hull of the stance feet shrunk by the margin
  };
  Kind kind = Kind::kNone;
  std::size_t num_rows = 0;                              ///< number of valid rows (0..4)
  std::array<Eigen::Vector2d, 4> n{};                    ///< unit normals (world xy)
  std::array<double, 4> b{};                             ///< upper offsets
  /// Lower offsets: the region is lo_i <= n_i . p <= b_i. -infinity for the half-planes of a
  /// polygon; finite for a segment, whose two rows are two-sided (across the band, along it).
  std::array<double, 4> lo{};
  /// Support plane z = a x + b y + c of the stance feet (least-squares plane for 3-4 feet; for a
  /// segment, the plane through it whose slope across the segment is that of the terrain plane).
  double plane_a = 0.0, plane_b = 0.0, plane_c = 0.0;
};

/// Computes the support region of one phase.
///  - 3-4 stance feet not collinear in xy: convex hull, each edge moved inwards by margin_m.
///  - 2 stance feet (or 3-4 collinear ones, using the two extreme feet): the band of half-width
///    line_tolerance_m about the segment, with end caps margin_m inside its end points, as two
///    two-sided rows (normal across the segment, then along it from the first to the second foot).
///  - 0-1 stance foot: Kind::kNone (no ZMP constraint).
/// terrain_a, terrain_b: slopes of the terrain plane, used only to tilt a segment's support plane.
/// Returns false (region untouched) if two stance feet defining a segment coincide (closer than
/// 1e-6 m), or if a segment's support plane would be vertical. Never allocates, never throws.
bool computeSupportRegion(const SupportPhase& phase, double margin_m, double line_tolerance_m,
                          double terrain_a, double terrain_b, SupportRegion& region) noexcept;

}  // namespace perceptive
