#pragma once
/// \file
/// The paper's batch foothold search (Jenelten et al., RA-L 2020, Sec. IV-B..IV-F), one independent
/// search per leg over the cells of a GridMap within search_radius_m of the nominal foothold.
///
/// Per leg i, with p = (x, y, h) a candidate cell's centre and map height (world frame W):
///   targets (eqs. (3), (4), (12)):  p̃_lo = p_thigh,lo + k_v e,  p̃_td = p_thigh,td + k_v e,
///       e = horizontal part of v̂_thigh − v_thigh,des,  d = −l_nom (κ e_z + (1 − κ) n_plane),
///       p_nom = ½ (p̃_lo + p̃_td) + d (the search space S_i is the disc about p_nom.xy).
///   constraints (Sec. IV-D), a violating cell is discarded:
///       eq. (10)  h_obs − h < h_max  and  h_obs − p_stance,z < h_max,  h_obs the highest known cell on the
///                 segment candidate – stance foot (supercover line, endpoints included);
///       eq. (11)  ‖p̂_j − p‖ > d_min for every other foot j.
///   objectives (Sec. IV-C), all ≥ 0, cost = Σ w_k J_k:
///       eq. (2)  J_dlc  = ‖p̃_lo + d − p‖_γ + ‖p̃_td + d − p‖_γ,  ‖(x, y, z)‖_γ = ‖(x, y, γ z)‖, γ =
///                dlc_vertical_scale (1: the paper's distance; the ring bound below holds for any γ ≥ 0)
///       eq. (5)  J_score = s_f(p) (the map's "score" layer; an unknown score counts as 1)
///       eq. (6)  J_push = max s_f on the segment p*_prev – p if the leg swings and has a previous optimum,
///                else 0
///       eq. (7)  J_support = (Σ_{j≠i} ‖p̂_j − p‖)^−1
///       eq. (8)  J_prev = ‖p*_prev − p‖ (0 without a previous optimum)
///       eq. (9)  J_ext = ‖p̃_lo − p‖ + ‖p̃_td − p‖
///   Cells with unknown (NaN) height are not candidates. Result: the feasible cell of least cost; ties go to
///   the cell with the smaller lattice key, so the result does not depend on the visiting order.
///
/// Pruning (search()) — every rule keeps the optimum identical to bruteForce():
///   1. Sec. IV-F early exit: the terms are added cheapest first (eq. (11), eq. (2), score, eqs. (8), (9),
///      (7), then the line walks of eq. (10) and eq. (6)), and a cell is abandoned as soon as its partial
///      cost can no longer beat the best so far (floating-point sums of non-negative terms never decrease).
///   2. Beyond the paper, a lower bound per distance ring: ‖A − p‖ + ‖B − p‖ ≥ 2 ‖½(A + B) − p‖ (triangle
///      inequality) with ½(A + B) = p_nom for eq. (2), so every cell at horizontal distance ρ from p_nom
///      costs at least 2 w_dlc ρ. Cells are visited in order of increasing ρ (offsets sorted once at
///      construction) and the search stops when 2 w_dlc ρ exceeds the best cost (with a relative margin
///      of 1e-9 for rounding).
/// Optional constraints (config `constraints`, off by default; checked last): with the analytic leg IK
/// (model/leg_kinematics.hpp) of the foot point p + foot_point_height_m e_z from the predicted base pose
/// at touch-down, `reachability` rejects a candidate the leg cannot reach within its joint limits, and
/// `shank_clearance` rejects one whose shank touches the map: each collision capsule of the shank
/// (LegGeometry::shank_capsules, from the URDF; sampled every half cell, points within shank_skip_m of the
/// foot skipped) must have the map below it by its radius + collision_margin_m, and below the four points
/// of its equator (±radius along x and y) by collision_margin_m; a leg without capsules uses its KFE–foot
/// segment and shank_clearance_m. With `check_liftoff` the clearance is checked
/// a second time with the base at the predicted pose of the lift-off that ends the stance: translated by
/// p̃_thigh,lo − p̃_thigh,td (the thigh's predicted motion over the stance, eq. (1)), same orientation.
/// The pit and drop checks (`pit_radius_m`, `drop_radius_m` > 0) reject a candidate with a known cell within
/// the radius higher (pit) or lower (drop) than it by more than pit_depth_m / drop_depth_m.
/// Fallbacks (Sec. IV-F): nominal foothold off the map, no map, or no known cell in S_i → kNoTerrain, the
/// nominal is the result; known cells but none feasible → kNoFeasibleCell, the nominal is the result.
///
/// After construction nothing allocates and nothing throws.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/foothold/foothold_provider.hpp"
#include "perceptive/map/grid_map.hpp"
#include "perceptive/model/leg_geometry.hpp"

namespace perceptive {

struct LegIkResult;  // model/leg_kinematics.hpp

/// One leg's part of the query; a plain struct another controller fills without the rest of the library.
/// World frame W, foot positions are terrain points (the foot's contact point on the surface).
struct FootholdLegQuery {
  bool search = false;    ///< compute a foothold for this leg
  bool swinging = false;  ///< the leg swings now (eq. (6)); else the foothold is for its next swing
  Eigen::Vector3d p_thigh_liftoff = Eigen::Vector3d::Zero();    ///< predicted thigh at lift-off (eq. (1)) [m]
  Eigen::Vector3d p_thigh_touchdown = Eigen::Vector3d::Zero();  ///< predicted thigh at touch-down [m]
  Eigen::Vector3d v_thigh_measured = Eigen::Vector3d::Zero();   ///< v̂_thigh of eq. (4) [m/s]
  Eigen::Vector3d v_thigh_desired = Eigen::Vector3d::Zero();    ///< v_des at the thigh, eq. (4) [m/s]
  Eigen::Vector3d p_stance = Eigen::Vector3d::Zero();  ///< current or previous stance foot (eq. (10)) [m]
  Eigen::Vector3d p_previous = Eigen::Vector3d::Zero();  ///< previous optimum p*_prev (eqs. (6), (8)) [m]
  bool has_previous = false;
  /// Time to this swing's touch-down (eq. (1)) [s], for the late-swing height commitment only
  /// (constraints.late_swing_window_s); +∞: not known.
  double t_touchdown_s = std::numeric_limits<double>::infinity();
  /// For the optional constraints only (FootholdConfig::constraints): the predicted base pose at
  /// touch-down and the leg's current joint angles (HAA, HFE, KFE) [rad] (the IK keeps their knee branch).
  Eigen::Vector3d p_base_touchdown = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_base_touchdown = Eigen::Matrix3d::Identity();
  Eigen::Vector3d q_leg = Eigen::Vector3d::Zero();
};

/// The four-leg query of one search.
struct FootholdQuery {
  std::array<FootholdLegQuery, kNumLegs> legs{};
  std::array<Eigen::Vector3d, kNumLegs> p_feet_measured{};  ///< p̂_j, eqs. (7), (11) [m]
  Eigen::Vector3d n_plane = Eigen::Vector3d::UnitZ();       ///< terrain-plane normal, eq. (3)
  Eigen::Vector3d heading = Eigen::Vector3d::UnitX();       ///< horizontal heading (x of C), eq. (3)'s κ
};

/// Weighted objective values of a foothold (the weights applied), eqs. (2), (5)–(9).
struct FootholdCost {
  double default_leg_configuration = 0.0;
  double foothold_score = 0.0;
  double push_over = 0.0;
  double support_area = 0.0;
  double previous_foothold = 0.0;
  double leg_over_extension = 0.0;
  double total() const {
    return default_leg_configuration + foothold_score + push_over + support_area + previous_foothold +
           leg_over_extension;
  }
};

/// One leg's answer.
struct FootholdLegResult {
  FootholdStatus status = FootholdStatus::kNotRequested;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< the foothold (cell centre, map height) [m]
  Eigen::Vector3d p_nom = Eigen::Vector3d::Zero();  ///< eq. (12) (height from the map where known) [m]
  FootholdCost cost;        ///< of p (kOk only)
  /// Cells of S_i with a known height whose cost was started (brute force: all of them; pruned: the rest
  /// fell to the ring bound).
  std::uint32_t cells_visited = 0;
  std::uint32_t cells_pruned = 0;    ///< visited cells abandoned by the early exit
  std::uint32_t cells_infeasible = 0;  ///< visited cells rejected by eq. (10), (11) or an optional constraint
  /// kOk with p = p*_prev: within the late-swing window no cell was feasible, so the swing keeps the
  /// foothold it is committed to (the nominal would be a retarget no swing can follow that late).
  bool kept_previous = false;
};

struct FootholdSearchResult {
  std::array<FootholdLegResult, kNumLegs> legs{};
};

/// Parameters: config/foothold.yaml plus the eq. (3)/(4) constants of config/controller.yaml's torso.
struct FootholdOptimizerParams {
  FootholdConfig foothold;
  double l_nom_m = 0.52;  ///< eq. (3)
  double kappa = 0.5;     ///< eq. (3), uphill and level (kappaForHeading())
  double kappa_downhill = 0.5;  ///< eq. (3) where the plane falls along FootholdQuery::heading
  double k_v_s = 0.1;     ///< eq. (4)
  /// For the optional constraints: the legs (RobotModel::legGeometry) and the foot point's height above
  /// the surface it stands on [m].
  std::array<LegGeometry, kNumLegs> legs{};
  double foot_point_height_m = 0.0075;
};

/// The parameters from config/foothold.yaml and controller.yaml's torso (l_nom_m, kappa, kappa_downhill,
/// k_v); `legs` keeps its default (set it from RobotModel::legGeometry for the optional IK constraints).
FootholdOptimizerParams makeFootholdOptimizerParams(const FootholdConfig& foothold, const TorsoConfig& torso);

class FootholdOptimizer {
 public:
  /// `map_resolution_m`: the resolution of the maps it will search (sizes the sorted disc offsets).
  /// \throws ConfigError on invalid parameters.
  FootholdOptimizer(const FootholdOptimizerParams& params, double map_resolution_m);

  /// The pruned search (see the file comment). The map needs the layers "elevation" and "score" (else
  /// every leg is kNoTerrain) and the resolution given at construction (else kFailed).
  void search(const FootholdQuery& query, const GridMap& map, FootholdSearchResult& result) const noexcept;
  /// The reference: every cell of S_i, every term, no pruning, in the paper's order (eq. (10) first).
  void bruteForce(const FootholdQuery& query, const GridMap& map, FootholdSearchResult& result) const noexcept;

  const FootholdOptimizerParams& params() const { return params_; }

 private:
  struct Offset {
    int dx, dy;
    double rho_lb;  // lower bound on the horizontal distance from p_nom of any cell at this offset
  };
  struct LegSetup;
  bool setup(const FootholdQuery& query, const GridMap& map, std::size_t leg, LegSetup& s,
             FootholdLegResult& out) const noexcept;
  void searchLeg(const FootholdQuery& query, const GridMap& map, std::size_t leg, bool prune,
                 FootholdLegResult& out) const noexcept;
  /// Leg query lq swings, has a previous optimum and is within constraints.late_swing_window_s of its
  /// touch-down: its height is committed.
  bool lateSwingCommitted(const FootholdLegQuery& lq) const noexcept;
  /// The optional constraints for candidate p (terrain point) of leg i (late-swing commitment, pit and
  /// drop checks, reachability, shank clearance); true if none is enabled.
  bool optionalConstraintsHold(const FootholdLegQuery& lq, const GridMap& map, const float* elev, std::size_t i,
                               const Eigen::Vector3d& p) const noexcept;
  /// The shank (and knee) clearance of a leg in the IK solution `ik` (base frame) with the base at (p_B, R).
  bool legClearsMap(const GridMap& map, const float* elev, const LegGeometry& g, const LegIkResult& ik,
                    const Eigen::Vector3d& p_B, const Eigen::Matrix3d& R) const noexcept;

  FootholdOptimizerParams params_;
  double resolution_;
  std::vector<Offset> offsets_;  // cells of the disc (radius + one cell) about the nominal's cell, by rho_lb
};

/// The FootholdProvider seam (foothold_provider.hpp) over a FootholdOptimizer: takes the GridMap from the
/// query's terrain (another Terrain → kNoTerrain), converts the controller's foot points to terrain points
/// (z − foot_point_height_m) and back, and keeps the last search's result for reporting.
class FootholdSearchProvider final : public FootholdProvider {
 public:
  FootholdSearchProvider(const FootholdOptimizerParams& params, double map_resolution_m,
                         double foot_point_height_m);
  void selectFootholds(const FootholdBatchQuery& query, FootholdBatchResult& result) noexcept override;
  const FootholdSearchResult& lastResult() const { return last_; }
  const FootholdOptimizer& optimizer() const { return optimizer_; }

 private:
  FootholdOptimizer optimizer_;
  double foot_point_height_m_;
  FootholdQuery q_;
  FootholdSearchResult last_;
};

}  // namespace perceptive
