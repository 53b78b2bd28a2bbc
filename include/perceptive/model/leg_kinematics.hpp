#pragma once
/// \file
/// Per-leg kinematics of an HAA–HFE–KFE leg described by perceptive::LegGeometry: forward kinematics,
/// the 3x3 foot Jacobian, analytic inverse kinematics that preserves the current knee configuration,
/// and damped-least-squares (DLS) differential inverse kinematics.
///
/// These produce the joint references q_des and q̇_des of the joint impedance law of the paper,
/// Sec. V-B, eq. (15):  τ_des = τ_wbc + K_p (q − q_des) + K_d (q̇ − q̇_des).  As in the paper, the position
/// IK is analytic and "selects the solution that preserves the leg configuration", and the differential IK
/// uses a damped least-squares pseudo-inverse so that it stays bounded at the stretched-leg singularity
/// (over-extension is then absorbed by the impedance law instead of producing unbounded rates).
///
/// Conventions (anymal_c_parameters.md §1.2): all leg frames are parallel to the base frame at q = 0;
/// joint axes are HAA = +x, HFE = +y, KFE = +y. With a = p_HAA_HFE, b = p_HFE_KFE, c = p_KFE_FOOT,
///   p_B_foot(q) = p_B_HAA + R_x(q_HAA) · ( a + R_y(q_HFE) · ( b + R_y(q_KFE) · c ) ).
/// q_leg is ordered (HAA, HFE, KFE) [rad].
///
/// Everything here is real-time safe: fixed-size Eigen only, no heap allocation, no exceptions.
#include <Eigen/Core>
#include <cstdint>

#include "perceptive/model/leg_geometry.hpp"

namespace perceptive {

/// Outcome flags of solveLegIk(). A result may carry both flags (combine with |, test with hasFlag()).
enum class LegIkStatus : std::uint8_t {
  kOk = 0,                ///< target reached exactly, all joints within limits
  kUnreachable = 1u << 0, ///< target outside the leg workspace; q reaches the closest workspace point
  kJointLimit = 1u << 1,  ///< the solution violated a joint limit; the offending joints were clamped
};

constexpr LegIkStatus operator|(LegIkStatus a, LegIkStatus b) {
  return static_cast<LegIkStatus>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
/// True if every bit of `flag` is set in `status`. hasFlag(s, LegIkStatus::kOk) is true only for kOk.
constexpr bool hasFlag(LegIkStatus status, LegIkStatus flag) {
  return flag == LegIkStatus::kOk
             ? status == LegIkStatus::kOk
             : (static_cast<std::uint8_t>(status) & static_cast<std::uint8_t>(flag)) ==
                   static_cast<std::uint8_t>(flag);
}

/// Result of solveLegIk(). `q` is always a usable, limit-respecting joint command.
struct LegIkResult {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< joint angles (HAA, HFE, KFE) [rad], within limits
  Eigen::Vector3d p_B_foot_reached = Eigen::Vector3d::Zero();  ///< legForwardKinematics(q), base frame [m]
  LegIkStatus status = LegIkStatus::kOk;
};

/// Foot position in the base frame, p_B_foot (3) [m], for leg joint angles q_leg (3) [rad].
Eigen::Vector3d legForwardKinematics(const LegGeometry& geometry, const Eigen::Vector3d& q_leg);

/// Foot Jacobian J = ∂p_B_foot/∂q_leg (3x3) [m/rad] at q_leg (3), in the base frame.
/// Column i is axis_i × (p_B_foot − p_B_joint_i) with the joint axes rotated by the parent joints.
Eigen::Matrix3d legJacobian(const LegGeometry& geometry, const Eigen::Vector3d& q_leg);

/// Analytic inverse kinematics of one leg.
///
/// Computes joint angles q (3) [rad] with legForwardKinematics(q) = p_B_foot (3, base frame [m]).
/// Derivation: in the hip frame the foot's y coordinate is the constant lateral offset
/// d = a_y + b_y + c_y (HFE/KFE rotate about y), so the HAA angle follows from the target's distance
/// ρ from the HAA x-axis in the y-z plane: the hip-frame height is r_z = ±sqrt(ρ² − d²) (two HAA
/// branches). HFE/KFE then solve the planar 2-link problem in the leg's x-z plane with the exact x-z
/// components of b and c; the knee angle at which the leg is fully stretched is
/// φ = atan2(b_x c_z − b_z c_x, b_x c_x + b_z c_z) (ANYmal C: +0.25458 front, −0.25458 hind).
///
/// Branch selection, using q_current (3) [rad] (normally the measured or previous joint angles):
///  - knee: KFE = φ + σ·acos(·) with σ = sign(wrap(q_current_KFE − φ)) (σ = +1 if exactly stretched),
///    i.e. the knee stays on the side ("knee forward/backward") it is currently on;
///  - HAA: of the (up to two) branches that reach the target, the one nearest q_current_HAA (even if it
///    violates the HAA limits and the other branch does not: no jumps between branches);
///  - every angle is shifted by multiples of 2π to the equivalent nearest q_current that lies within
///    [q_min, q_max] (if none lies within, the equivalent nearest q_current is used).
///
/// Unreachable targets (status kUnreachable): q is the configuration whose foot point is the point of
/// the workspace (joint limits ignored) closest to the target: the leg stretched (or fully folded)
/// toward it, or, for targets within |d| of the HAA axis, the foot level with the HAA axis at the
/// target's x when the leg can put it there. With the HAA angle eliminated analytically this is a
/// 1-D search per workspace-boundary circle (64 samples, golden section, Newton polish), about ten
/// times the cost of the reachable case. Ties between mirror-image closest points (distances within
/// 1e-12 m, e.g. foot below or above the hip when a_z = 0) are broken toward q_current's HAA.
///
/// Joint limits (status kJointLimit): each joint outside [q_min, q_max] is clamped to the violated
/// bound; p_B_foot_reached then differs from the target.
///
/// Preconditions: the x-z parts of b and c are non-zero. Never throws, never allocates.
LegIkResult solveLegIk(const LegGeometry& geometry, const Eigen::Vector3d& p_B_foot,
                       const Eigen::Vector3d& q_current);

/// Damped-least-squares differential IK (Sec. V-B): joint rates (3) [rad/s]
///   q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ v_B_foot
/// for a desired foot velocity v_B_foot (3) [m/s] relative to the base, expressed in the base frame,
/// at q_leg (3). `damping` is λ [m] (J is in m/rad, so λ² adds to J Jᵀ in m²); λ ≥ 0.
/// Evaluated through the SVD J = U Σ Vᵀ as Σ_i σ_i/(σ_i² + λ²) v_i u_iᵀ v, so λ = 0 gives the exact
/// inverse for regular J and the Moore–Penrose pseudo-inverse at singular J (zero singular values
/// contribute nothing). For λ > 0, ‖q̇‖ ≤ ‖v_B_foot‖ / (2λ) for every q_leg, including the stretched
/// singularity; directions with σ_i ≫ λ are tracked almost exactly. Typical λ: 0.01–0.05 m.
/// (For λ² > 1e-8·trace(JJᵀ) the same value is computed with a 3x3 Cholesky solve of JJᵀ + λ²I.)
Eigen::Vector3d legDifferentialIk(const LegGeometry& geometry, const Eigen::Vector3d& q_leg,
                                  const Eigen::Vector3d& v_B_foot, double damping);

/// Foot velocity relative to the base, in the base frame (3) [m/s], that a world-frame foot velocity
/// implies. From p_W_foot = p_WB + R_WB p_B_foot(q):
///   v_W_foot = v_WB_W + R_WB (ω_WB_B × p_B_foot + J q̇),   hence
///   J q̇ = R_WBᵀ (v_W_foot − v_WB_W) − ω_WB_B × p_B_foot.
/// R_WB (3x3) base orientation; v_WB_W (3) [m/s] base-origin velocity in world; w_WB_B (3) [rad/s] base
/// angular velocity in the base frame (the generalised-velocity convention of the project);
/// p_B_foot (3) [m] current foot position in the base frame; v_W_foot (3) [m/s] desired foot velocity.
Eigen::Vector3d footVelocityRelativeToBase(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W,
                                           const Eigen::Vector3d& w_WB_B,
                                           const Eigen::Vector3d& p_B_foot,
                                           const Eigen::Vector3d& v_W_foot);

/// Joint rates (3) [rad/s] that move the foot with world-frame velocity v_W_foot (3) [m/s] while the
/// base moves with (v_WB_W, w_WB_B) at orientation R_WB:
///   q̇ = DLS_λ(J(q_leg)) · ( R_WBᵀ (v_W_foot − v_WB_W) − ω_WB_B × p_B_foot(q_leg) ),
/// i.e. legDifferentialIk() applied to footVelocityRelativeToBase(). Arguments as documented there and
/// at legDifferentialIk(). Never throws, never allocates.
Eigen::Vector3d legDifferentialIkWorld(const LegGeometry& geometry, const Eigen::Vector3d& q_leg,
                                       const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W,
                                       const Eigen::Vector3d& w_WB_B, const Eigen::Vector3d& v_W_foot,
                                       double damping);

}  // namespace perceptive
