#pragma once
/// \file
/// Nominal (blind) footholds, paper Sec. IV-A, IV-C.1 and IV-E:
///
///   thigh prediction (Sec. IV-A):  p_thigh(t_x) = p̂_thigh moved along the path regulariser of [13],
///       i.e. the rigid planar motion of the control frame under the desired twist (R_WC v_des^C, ω_z)
///       for the eq. (1) durations t_x = t_lift-off, t_touch-down. For ω_z = 0 this is exactly the
///       paper's velocity projection p̂_thigh + R_WC v_des^C t_x; for ω_z ≠ 0 the thigh also swings
///       about the base origin (closed form, see predictThigh()).
///   eq. (4):  p̃_thigh,x = p_thigh(t_x) + k_v (v̂_thigh − v_thigh,des),   applied to both predictions
///       ("the same applies also for the predicted limb touch-down location"); v_thigh,des is the
///       velocity the thigh has under the desired twist, R_WC v_des^C + ω_z e_z × (p̂_thigh − p̂_WB).
///       Only the horizontal part of the error is fed back (a foothold is a point on the terrain).
///   eq. (3):  p_thigh→foot = −l_nom (κ e_z + (1 − κ) n_plane)
///   eq. (12): p_nom = ½ (p̃_thigh,lift-off + p̃_thigh,touch-down) + p_thigh→foot.
///
/// The height of the result is then replaced by the terrain height at its xy position when the terrain is
/// valid there (blind mode: a FlatTerrain at the start height); otherwise the eq. (12) height is kept.
/// All functions are allocation free and never throw.
#include <Eigen/Core>

#include "perceptive/config/controller_config.hpp"
#include "perceptive/foothold/default_foot_vector.hpp"  // eq. (3)
#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// Parameters of the nominal foothold (immutable). From TorsoConfig: l_nom, κ, k_v.
struct NominalFootholdParams {
  double l_nom_m = 0.52;  ///< l_nom of eq. (3) [m], > 0
  double kappa = 0.5;     ///< κ of eq. (3) [-], in [0, 1], uphill and level (kappaForHeading())
  double kappa_downhill = 0.5;  ///< κ of eq. (3) where the plane falls along the heading [-], in [0, 1]
  double k_v_s = 0.1;     ///< k_v of eq. (4) [s], >= 0
  /// Upper bound on each eq. (1) duration used for the prediction [s], > 0: a stance without a scheduled
  /// end (stopping) has t_lift-off = ∞; it is then clamped so the foothold stays bounded.
  double max_prediction_s = 1.0;
};

/// Parameters from config/controller.yaml (torso.l_nom_m, torso.kappa, torso.kappa_downhill, torso.k_v).
NominalFootholdParams makeNominalFootholdParams(const TorsoConfig& torso);

/// Throws ConfigError naming the member if a parameter is out of range or not finite.
void validateNominalFootholdParams(const NominalFootholdParams& params);

/// Inputs of one leg's nominal foothold. World frame W unless named otherwise.
struct NominalFootholdInput {
  Eigen::Vector3d p_W_thigh = Eigen::Vector3d::Zero();  ///< measured thigh (HFE centre) p̂_thigh [m]
  Eigen::Vector3d v_W_thigh = Eigen::Vector3d::Zero();  ///< measured thigh velocity v̂_thigh [m/s]
  Eigen::Vector3d p_W_base = Eigen::Vector3d::Zero();   ///< measured base origin (centre of the ω_z turn) [m]
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();   ///< control frame orientation
  Eigen::Vector2d v_C_des = Eigen::Vector2d::Zero();    ///< desired (v_x, v_y) in C [m/s]
  double wz_des_radps = 0.0;                            ///< desired yaw rate [rad/s]
  double t_liftoff_s = 0.0;    ///< eq. (1) t_lift-off [s], >= 0 (+∞ allowed: clamped)
  double t_touchdown_s = 0.0;  ///< eq. (1) t_touch-down [s], >= 0 (+∞ allowed: clamped)
  Eigen::Vector3d n_plane_W = Eigen::Vector3d::UnitZ();  ///< unit terrain-plane normal (eq. 3)
};

/// The parts of eq. (12) (for tests and debugging).
struct NominalFoothold {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< p_nom (height from the terrain if valid) [m]
  Eigen::Vector3d p_W_thigh_liftoff = Eigen::Vector3d::Zero();    ///< p̃_thigh,lift-off, eq. (4) [m]
  Eigen::Vector3d p_W_thigh_touchdown = Eigen::Vector3d::Zero();  ///< p̃_thigh,touch-down, eq. (4) [m]
  Eigen::Vector3d p_thigh_to_foot = Eigen::Vector3d::Zero();      ///< eq. (3) [m]
  Eigen::Vector3d e_W = Eigen::Vector3d::Zero();  ///< horizontal thigh velocity error e_i of eq. (4) [m/s]
  /// The Sec. IV-A predictions before the eq. (4) feedback, and the velocities of eq. (4), for a foothold
  /// search that applies eqs. (3), (4), (12) itself (foothold_optimizer.hpp).
  Eigen::Vector3d p_W_thigh_liftoff_predicted = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_thigh_touchdown_predicted = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_thigh_measured = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_thigh_desired = Eigen::Vector3d::Zero();
  bool height_from_terrain = false;               ///< p_W.z is the terrain height at p_W.xy
};

/// Position at time t_s ahead of a point p_W_point rigidly attached to the control frame, which moves with
/// constant planar twist (R_WC v_C_des, ω_z) about p_W_base (Sec. IV-A velocity projection along the path
/// regulariser). z is carried along with the linear velocity's z component (R_WC may be tilted).
/// Exact for any ω_z (the ω_z → 0 limit is taken for |ω_z t| < 1e-9). t_s >= 0 (not clamped here).
Eigen::Vector3d predictThigh(const Eigen::Vector3d& p_W_point, const Eigen::Vector3d& p_W_base,
                             const Eigen::Matrix3d& R_WC, const Eigen::Vector2d& v_C_des,
                             double wz_des_radps, double t_s);

/// Velocity of p_W_point under the desired twist: R_WC [v_C_des; 0] + ω_z e_z × (p_W_point − p_W_base).
Eigen::Vector3d desiredPointVelocity(const Eigen::Vector3d& p_W_point, const Eigen::Vector3d& p_W_base,
                                     const Eigen::Matrix3d& R_WC, const Eigen::Vector2d& v_C_des,
                                     double wz_des_radps);

/// Eq. (12) with eqs. (1), (3), (4) (see the file comment). `terrain` may be null (height of eq. (12)
/// kept). Non-finite inputs give non-finite outputs (the caller checks).
NominalFoothold computeNominalFoothold(const NominalFootholdParams& params, const NominalFootholdInput& in,
                                       const Terrain* terrain);

}  // namespace perceptive
