#pragma once
/// \file
/// Swing paths that clear the terrain next to the lift-off point and the foothold, not only under the
/// apex. Eq. (13) sets the apex above the highest point between the two footholds, but the conjoined
/// splines of Sec. II move the foot horizontally from the first instant to the last: a foot lifting off
/// in front of a riser slides up its face, and a foot stepping down past an edge descends while the
/// shank above it (leaning back over the edge on ANYmal's front legs, forward on the hind legs) still
/// sweeps that edge. Both were the falls we saw on steps and blocks (a shank on a step's edge).
///
/// The remedy is a shaped swing (SwingShape): lift first, then move, and/or stop moving, then land.
/// chooseSwingShape picks the least shaped of a family between the nominal shape and a "box" (rise,
/// move at the apex, descend) whose sampled foot path keeps the foot's lowest point path_clearance_m
/// above the terrain within window_m of the foot centre, over a corridor as wide as the foot. Terrain
/// next to an end point that is no higher than that end point's own ground (+ endpoint_tolerance_m) is
/// the ground the foot stands on, not an obstacle. The terrain is sampled once per call along the
/// lift-off → foothold segment (SwingEnvelope). All functions are allocation free and never throw.
#include <array>

#include <Eigen/Core>

#include "perceptive/gait/swing_trajectory.hpp"
#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// Parameters of the clearance check and of the shape family (config/controller.yaml `swing`).
struct SwingClearanceParams {
  double path_clearance_m = 0.03;      ///< foot's lowest point above nearby terrain [m], >= 0
  double window_m = 0.06;              ///< terrain within this horizontal distance of the foot centre counts [m], > 0
  double lateral_m = 0.03;             ///< half-width of the sampled corridor (the foot radius) [m], >= 0
  double endpoint_tolerance_m = 0.02;  ///< near an end point, terrain this little above its ground is ground [m], >= 0
  double foot_bottom_m = 0.0075;       ///< foot point above the foot's lowest point [m], >= 0
  /// The boxiest shape: horizontal motion from xy_begin_max to xy_end_min, apex reached at
  /// apex_begin_min and left at apex_end_max (fractions of the swing). The family interpolates
  /// linearly from the nominal shape, lift side and landing side independently, in `levels` steps.
  double xy_begin_max = 0.2;
  double apex_begin_min = 0.3;
  double xy_end_min = 0.8;
  double apex_end_max = 0.7;
  int levels = 4;  ///< steps per side, >= 1 ((levels + 1)^2 candidate shapes)
};

/// Throws ConfigError (naming the key) if a parameter is out of range, or if the boxiest shape is not
/// a valid SwingShape for a nominal apex fraction `apex_fraction`.
void validateSwingClearanceParams(const SwingClearanceParams& params, double apex_fraction);

/// The terrain along a swing: h[k] is the highest terrain point within window_m (along the segment)
/// and lateral_m (across it) of the point lift-off + k/(kSamples − 1) · (foothold − lift-off);
/// -infinity where none is known.
struct SwingEnvelope {
  static constexpr int kSamples = 16;
  std::array<double, kSamples> h{};
  double length_m = 0.0;  ///< horizontal lift-off → foothold distance [m]
};

/// Samples the envelope between the horizontal lift-off point xy_liftoff and foothold xy_foothold
/// (dim 2 each, W, [m]).
void sampleSwingEnvelope(const Terrain& terrain, const Eigen::Vector2d& xy_liftoff,
                         const Eigen::Vector2d& xy_foothold, const SwingClearanceParams& params,
                         SwingEnvelope& envelope) noexcept;

/// Result of chooseSwingShape.
struct SwingShapeChoice {
  SwingShape shape;
  double min_margin_m = 0.0;  ///< smallest clearance margin over the sampled path of that shape [m]
  bool clear = false;         ///< min_margin_m >= 0 (otherwise the shape with the largest margin)
  int lift_level = 0;         ///< 0 = nominal lift-off side ... levels = boxiest
  int land_level = 0;         ///< the same on the landing side
};

/// Smallest clearance margin [m] of a swing of shape `shape` (heights of the foot point: z_liftoff at
/// lift-off, z_apex, z_target at touch-down; ground_liftoff / ground_target: terrain heights under the
/// two end points) over the envelope: min over sampled instants at which the foot moves horizontally
/// of (foot's lowest point − terrain near it − path_clearance_m), +infinity if nothing constrains it.
/// The vertical and horizontal profiles are the rest-to-rest minimum-jerk curves of SwingTrajectory.
double swingClearanceMargin(const SwingEnvelope& envelope, const SwingShape& shape, double z_liftoff,
                            double z_apex, double z_target, double ground_liftoff, double ground_target,
                            const SwingClearanceParams& params) noexcept;

/// The least shaped swing of the family (ordered by lift level + land level, then lift level) whose
/// margin is >= 0; if none, the one with the largest margin. `apex_fraction` is the nominal shape's.
SwingShapeChoice chooseSwingShape(const SwingEnvelope& envelope, double apex_fraction, double z_liftoff,
                                  double z_apex, double z_target, double ground_liftoff, double ground_target,
                                  const SwingClearanceParams& params) noexcept;

}  // namespace perceptive
