#pragma once
/// \file
/// Foothold batch-search parameters (config/foothold.yaml), paper Sec. IV and eq. (14) of Sec. V-A.
#include <string>

namespace perceptive {

/// Weights of the objectives of Sec. IV-C, which the paper lists in descending order of weight.
/// Each >= 0 [-]; the objectives have their own units (m, score, 1/m), the weights make them comparable.
struct FootholdWeights {
  double default_leg_configuration = 10.0;  ///< eq. (2), distance to the default foothold pattern
  /// Foothold score s_f of eq. (5) at the cell. 3.8 with s_f scaled to a max-step edge = 1
  /// (FootholdScoreConfig::scale_to_max_step_edge): the costs of 8.0 on the unscaled eq. (5).
  double foothold_score = 3.8;
  double push_over = 1.1;  ///< eq. (6), max score between consecutive footholds (≈ 2.0 unscaled)
  double support_area = 1.0;                ///< eq. (7), inverse distance sum to the other feet
  double previous_foothold = 0.5;           ///< eq. (8), distance to the previous optimum
  double leg_over_extension = 0.1;          ///< eq. (9), distance to the predicted thigh positions
};

/// Foothold score of eq. (5): s_f = λ1 σ(s) + λ2 s̄² + λ3 |h − h̄|, λ1 + λ2 + λ3 = 1 (checked to 1e-6).
struct FootholdScoreConfig {
  double lambda_edges = 0.4;      ///< λ1, weight of the slope standard deviation [-], in [0, 1]
  double lambda_slope = 0.3;      ///< λ2, weight of the squared mean slope [-], in [0, 1]
  double lambda_roughness = 0.3;  ///< λ3, weight of the height deviation [-], in [0, 1]
  /// Radius of the neighbourhood over which σ(s), s̄ and h̄ are taken [m], > 0.
  double window_radius_m = 0.07;
  /// The score of a cell the map has never measured (its height in-painted: an occlusion behind an edge,
  /// the bottom of a narrow gap between beams) is at least this [-], in [0, 1]. Not in the paper (its
  /// map in-paints occlusions, its eq. (5) then scores them like the surface around). 0: off. Optional
  /// key, default 0.
  double unobserved_score = 0.0;
  /// Sec. IV-C.2: "a value close to 1 indicates edges, slopes, or roughness". With each term normalised
  /// to [0, 1], the convex combination of eq. (5) scores a sharp step edge only ~0.4 (0.47 at a step of
  /// max_step_height_m), since its slope term is small there. true: s_f is divided by the value eq. (5)
  /// takes at the edge of a step of max_step_height_m (same map resolution and window, computed once
  /// when the layers are set up) and clamped to [0, 1], so 1 = the edge of the highest step the robot may
  /// take (eq. (10)'s h_max) and everything at least as hostile; the ranking of cells below it is eq. (5)'s.
  /// false: the unscaled eq. (5). Optional key, default true.
  bool scale_to_max_step_edge = true;
};

/// Immutable foothold optimisation parameters.
/// Optional constraints of the search, off by default (the paper's stated failure causes, Sec. VI-E:
/// knee collisions going up, leg over-extension going down). Both use the analytic leg IK from the
/// predicted base pose at touch-down.
struct FootholdOptionalConstraints {
  bool reachability = false;     ///< the candidate must be reachable within the joint limits
  bool shank_clearance = false;  ///< the knee–foot segment must stay clearance_m above the map
  double shank_clearance_m = 0.03;  ///< [m], >= 0 (shank radius 0.0175 + margin)
  /// Part of the shank next to the foot that is not checked (the foot itself touches the ground) [m].
  double shank_skip_m = 0.05;
  /// With the shank's collision capsules of the URDF (LegGeometry::shank_capsules), each capsule must stay
  /// this far from the map (beyond its radius) [m], >= 0; shank_clearance_m is then not used (it is the
  /// clearance of the KFE–foot segment of a leg without a collision model).
  double collision_margin_m = 0.01;
  /// Also check the shank and knee at the predicted base pose of the lift-off that ends the stance, not
  /// only at touch-down: the body moves on over the foot, and a front shank tilts forward over an edge
  /// ahead of the foot late in stance.
  bool check_liftoff = false;
  /// With check_liftoff: whether the predicted lift-off pose may lie higher than the touch-down pose. The
  /// thigh prediction of Sec. IV-A moves along the control plane (eq. (3)), which climbs wherever the
  /// front feet stand higher than the hind feet; but a hind hip rises only once its own foot has climbed,
  /// so a hind knee in front of a platform stays as low as at touch-down while the body moves on. false
  /// (the default) keeps the touch-down height when the prediction climbs (a descent is kept): the
  /// conservative pose for a clearance check.
  bool liftoff_base_rises = false;
  /// Pit check: the candidate is infeasible if a known cell whose centre lies within pit_radius_m of it
  /// is higher than it by more than pit_depth_m: a trench between beams or the foot of a riser, where
  /// the foot fits but its shank meets the wall (a foot in a 0.12 m gap between beams scores like the
  /// beam tops next to it in eq. (5): every cell there is near an edge). 0 = off [m], >= 0.
  double pit_radius_m = 0.0;
  double pit_depth_m = 0.03;  ///< [m], >= 0
  /// Drop check, the pit check's mirror: the candidate is infeasible if a known cell whose centre lies
  /// within drop_radius_m of it is lower than it by more than drop_depth_m. A cell keeps the highest point
  /// that fell into it, so a cell straddling the top edge of a step, block or beam reads as the top: a
  /// foot there stands half over the drop and slides off it (the stair gap's 0.12 m beams, where every
  /// cell is near an edge and eq. (5) cannot tell the straddling cell from the middle). 0 = off [m], >= 0.
  double drop_radius_m = 0.0;
  double drop_depth_m = 0.03;  ///< [m], >= 0
  /// Late-swing height commitment: while a swinging leg is less than late_swing_window_s from its
  /// touch-down, a candidate must lie within late_swing_max_height_change_m (vertically) of the foothold it
  /// swings to now (p*_prev). The continuous updates during swing (Sec. IV) may still move the foot along
  /// its tread, but not onto another one: a swing retargeted from one stair tread to the next (0.17 m
  /// higher) in its last 0.1 s meets the riser below the new tread's edge and its shank the edge. 0 = off
  /// [s], >= 0.
  double late_swing_window_s = 0.0;
  double late_swing_max_height_change_m = 0.05;  ///< [m], >= 0
};

struct FootholdConfig {
  double search_radius_m = 0.35;  ///< radius of the search area S_i about the nominal foothold [m], > 0
  FootholdWeights weights;
  FootholdScoreConfig score;
  /// h_max of eq. (10): max step height, also normalises the roughness term of eq. (5) [m], > 0.
  double max_step_height_m = 0.25;
  double min_foot_distance_m = 0.1;  ///< d_min of eq. (11): min distance to another foot [m], > 0
  /// Scale of the vertical part of eq. (2)'s distances, in [0, 1]: ‖(Δx, Δy, γ Δz)‖. 1 is the paper's
  /// 3-D distance. The predicted thighs of eq. (1) keep today's height, while the torso will follow the
  /// terrain (Sec. V-C), so the vertical part measures the prediction's error rather than the leg's
  /// configuration: with γ = 1 the top of a 0.2 m step costs as much as a foothold 0.2 m short of it.
  /// Optional key `dlc_vertical_scale`, default 1.
  double dlc_vertical_scale = 1.0;
  double k_o = 0.5;                  ///< k_o of eq. (14): swing time added per metre of h_max [s/m], >= 0
  /// Optional section `constraints` {reachability, shank_clearance, shank_clearance_m, shank_skip_m}.
  FootholdOptionalConstraints constraints;
};

/// Loads config/foothold.yaml (or a file of the same layout):
/// ```
/// search_radius_m: 0.35
/// weights: {default_leg_configuration, foothold_score, push_over, support_area, previous_foothold,
///           leg_over_extension}
/// score: {lambda_edges, lambda_slope, lambda_roughness, window_radius_m}
/// max_step_height_m: 0.25     # eq. (10)
/// min_foot_distance_m: 0.1    # eq. (11)
/// k_o: 0.5                    # eq. (14), [s/m]
/// ```
/// All keys are required. \throws ConfigError (see yaml_reader.hpp for the message format) if the file is
/// missing or malformed, a key is missing, of the wrong type, out of range or unknown, or the λ do not sum
/// to 1 within 1e-6: `<file>: key 'score': expected lambda_edges + lambda_slope + lambda_roughness = 1
/// (within 1e-06), got <sum>`.
FootholdConfig loadFootholdConfig(const std::string& path);

}  // namespace perceptive
