#pragma once
/// \file
/// Rigid-body model of the floating-base quadruped (base + 4 legs × HAA, HFE, KFE), read from a URDF, and
/// the real-time kinematics and dynamics algorithms on it (Pinocchio-style Model/Data split).
///
/// ## Coordinates (MuJoCo free-joint convention, so MuJoCo results compare entry by entry)
///   q ∈ R^19 = [p_WB (3), quat_WB (w, x, y, z) (4), 12 joint angles LF, RF, LH, RH × HAA, HFE, KFE]
///   v ∈ R^18 = [v_WB_W: linear velocity of the base origin, world frame (3),
///               ω_WB_B: angular velocity of the base, BASE frame (3), 12 joint rates]
/// Velocity index of joint j (0..11) is 6 + j; its configuration index is 7 + j.
/// The quaternion must be unit (precondition). Every hot call builds R_WB from quat/|quat|, exactly as
/// MuJoCo does, so a non-unit quaternion acts as its normalised version; a zero (or non-finite)
/// quaternion yields NaN results. No call throws.
///
/// ## Frame Jacobians
/// A 6×18 frame Jacobian J maps v to [linear velocity of the point, world frame; angular velocity of the
/// body, world frame] (the rows of MuJoCo's mj_jac jacp, then jacr): J·v is the point's world twist.
/// J̇·v is the matching bias: the world-frame classical acceleration of the point (and the angular
/// acceleration of the body) when v̇ = 0, i.e. [a_P; α] = J·v̇ + J̇·v.
///
/// ## Dynamics
///   M(q) v̇ + h(q, v) = τ,   h = C(q, v) v + g(q),   τ ∈ R^18 (base force in world, base moment in base
///   frame, 12 joint torques) — the generalized forces dual to v, i.e. MuJoCo's qfrc_* layout.
/// M includes `RobotModelOptions::armature[j]` on joint j's diagonal entry (MuJoCo's dof_armature).
///
/// ## Bodies
/// Body 0 is the base; body 1 + 3·leg + k (k = 0 HIP, 1 THIGH, 2 SHANK) is the body moved by joint
/// 3·leg + k. Each body frame is the URDF frame of its joint (parallel to the base at q = 0); links
/// attached through fixed joints (e.g. the massless <LEG>_FOOT frames) are lumped into their moving body.
///
/// Implementation: all algorithms run in base coordinates, with spatial quantities expressed at the base
/// origin in an inertial frame instantaneously aligned with the base; results are rotated to the world
/// frame at the end. Spatial algebra after Featherstone, "Rigid Body Dynamics Algorithms" (2008),
/// ch. 5 (RNEA) and 6 (CRBA).
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "perceptive/common/legs.hpp"
#include "perceptive/model/leg_geometry.hpp"

namespace perceptive {

inline constexpr std::size_t kNq = 19;                         ///< configuration dimension
inline constexpr std::size_t kNv = 18;                         ///< velocity dimension
inline constexpr std::size_t kNumBodies = 1 + kNumJoints;      ///< base + 12 leg bodies
inline constexpr std::size_t kBaseBody = 0;                    ///< body index of the base

using Vector19d = Eigen::Matrix<double, 19, 1>;
using Vector18d = Eigen::Matrix<double, 18, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix18d = Eigen::Matrix<double, 18, 18>;
using Matrix6x18d = Eigen::Matrix<double, 6, 18>;
using Matrix3x18d = Eigen::Matrix<double, 3, 18>;

/// Body index (1..12) of segment k (0 HIP, 1 THIGH, 2 SHANK) of a leg.
constexpr std::size_t bodyIndex(Leg leg, std::size_t k) { return 1 + kJointsPerLeg * index(leg) + k; }
/// Joint index (0..11) of joint k (0 HAA, 1 HFE, 2 KFE) of a leg; velocity index is 6 + this.
constexpr std::size_t jointIndex(Leg leg, std::size_t k) { return kJointsPerLeg * index(leg) + k; }

/// Reflected rotor inertia of each joint [kg·m²] (MuJoCo's dof_armature), entry jointIndex(leg, k) for
/// legs LF, RF, LH, RH × k = 0 HAA, 1 HFE, 2 KFE (the q/v joint order). The robot config gives one value
/// per joint type (RobotConfig::armature_kgm2, HAA/HFE/KFE); fromPerType() spreads it over the four legs.
///
/// Converts implicitly from one double (the same armature on every joint) so that code written when the
/// option was a single scalar, `options.armature = 0.01`, keeps its meaning.
struct JointArmature {
  std::array<double, kNumJoints> kgm2{};  ///< per joint [kg·m²], each >= 0 and finite

  constexpr JointArmature() = default;
  /// Every joint `every_joint_kgm2` [kg·m²].
  constexpr JointArmature(double every_joint_kgm2) {  // NOLINT(google-explicit-constructor): see above
    for (double& a : kgm2) a = every_joint_kgm2;
  }
  /// One value per joint, in jointIndex() order.
  constexpr JointArmature(const std::array<double, kNumJoints>& per_joint_kgm2)  // NOLINT: as above
      : kgm2(per_joint_kgm2) {}
  /// Per joint type (HAA, HFE, KFE), the same on every leg, e.g. RobotConfig::armature_kgm2.
  static constexpr JointArmature fromPerType(const std::array<double, kJointsPerLeg>& haa_hfe_kfe_kgm2) {
    JointArmature a;
    for (std::size_t j = 0; j < kNumJoints; ++j) a.kgm2[j] = haa_hfe_kfe_kgm2[j % kJointsPerLeg];
    return a;
  }
  /// Armature of joint `joint` (0..11) [kg·m²]. Precondition: joint < kNumJoints.
  constexpr double operator[](std::size_t joint) const { return kgm2[joint]; }
  constexpr double& operator[](std::size_t joint) { return kgm2[joint]; }
};

/// Options of RobotModel, fixed at construction.
struct RobotModelOptions {
  /// Reflected rotor inertia [kg·m²] added to each joint's own diagonal entry M(6 + j, 6 + j)
  /// (MuJoCo's dof_armature; the simulator's MJCF uses 0.01 on every joint). Each must be >= 0 and
  /// finite. Set per type from the robot config with
  /// `options.armature = JointArmature::fromPerType(robot_config.armature_kgm2)`.
  JointArmature armature;
  /// Gravity acceleration in the world frame [m/s²].
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
};

/// Mass properties of one (lumped) body, in its body frame.
struct BodyInertia {
  double mass = 0.0;                                   ///< [kg], > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       ///< centre of mass in the body frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< rotational inertia about the COM, body axes [kg·m²]
};

/// Limits of one joint as given by the URDF <limit> element (±infinity where the URDF gives none).
struct JointLimits {
  double lower = 0.0;     ///< position lower limit [rad]
  double upper = 0.0;     ///< position upper limit [rad]
  double velocity = 0.0;  ///< velocity limit [rad/s]
  double effort = 0.0;    ///< torque limit [N·m]
};

/// Immutable rigid-body model of the quadruped. Construct with fromUrdfFile / fromUrdfString.
class RobotModel {
 public:
  /// Reads and validates the URDF at `path` (see fromUrdfString for what is validated).
  /// \throws ModelError if the file cannot be read or the URDF is invalid; what() names `path`.
  static RobotModel fromUrdfFile(const std::string& path, const RobotModelOptions& options = {});

  /// Builds the model from URDF text. `source_name` (e.g. the file name) prefixes every error message.
  /// Validates: exactly 12 movable joints named <LEG>_HAA/HFE/KFE for LF, RF, LH, RH, all revolute or
  /// continuous; HAA child of the root link, HFE of the HAA link, KFE of the HFE link (fixed joints in
  /// between are allowed and lumped); joint axes +x, +y, +y and unrotated joint origins (both after
  /// composing preceding fixed joints); a link <LEG>_FOOT rigidly attached to the shank; every link mass
  /// >= 0 and positive-definite inertia for every link with mass > 0; every moving body mass > 0;
  /// every options.armature[j] finite and >= 0 (the error names the joint) and finite gravity.
  /// \throws ModelError naming `source_name`, the element and what was expected vs found.
  static RobotModel fromUrdfString(const std::string& urdf_xml, const std::string& source_name,
                                   const RobotModelOptions& options = {});

  /// Sum of all body masses [kg].
  double totalMass() const { return total_mass_; }
  /// Mass properties of body `body` (0..12), in its body frame. Precondition: body < kNumBodies.
  const BodyInertia& bodyInertia(std::size_t body) const { return bodies_[body]; }
  /// URDF link name of body `body` (the link whose frame is the body frame).
  const std::string& bodyName(std::size_t body) const { return body_names_[body]; }
  /// Limits of joint `joint` (0..11, leg order × HAA, HFE, KFE). Precondition: joint < kNumJoints.
  const JointLimits& jointLimits(std::size_t joint) const { return limits_[joint]; }
  /// URDF name of joint `joint` (e.g. "LF_HAA").
  std::string jointName(std::size_t joint) const;
  /// Kinematic description of one leg as read from the URDF (joint offsets, foot point, position limits).
  const LegGeometry& legGeometry(Leg leg) const { return legs_[index(leg)]; }
  /// Position of the joint of body `body` (1..12) in its parent body frame [m]; zero for the base.
  const Eigen::Vector3d& jointOffset(std::size_t body) const { return joint_offset_[body]; }
  /// Foot point of a leg in its shank frame [m] (= legGeometry(leg).p_KFE_FOOT).
  const Eigen::Vector3d& footOffset(Leg leg) const { return legs_[index(leg)].p_KFE_FOOT; }
  /// Options the model was built with.
  const RobotModelOptions& options() const { return options_; }
  /// Name given as source (file path) at construction.
  const std::string& sourceName() const { return source_name_; }
  /// Configuration with the base at the origin, identity orientation, all joints zero.
  Vector19d neutralConfiguration() const;

 private:
  RobotModel() = default;
  friend class RobotModelBuilder;

  std::array<BodyInertia, kNumBodies> bodies_{};
  std::array<std::string, kNumBodies> body_names_{};
  std::array<Eigen::Vector3d, kNumBodies> joint_offset_{};
  std::array<JointLimits, kNumJoints> limits_{};
  std::array<LegGeometry, kNumLegs> legs_{};
  RobotModelOptions options_{};
  std::string source_name_;
  double total_mass_ = 0.0;
};

/// Spatial inertia of a body about the base origin in base coordinates (internal workspace of RobotData).
struct SpatialInertia {
  double m = 0.0;                                   ///< mass [kg]
  Eigen::Vector3d h = Eigen::Vector3d::Zero();      ///< first moment m·c [kg·m]
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();      ///< rotational inertia about the base origin [kg·m²]
};

/// Mutable workspace and results of the algorithms. Every member is fixed-size, so RobotData lives on the
/// stack or inside its owner and no algorithm allocates. Each field is valid after the call named above it.
/// Every call that takes q (crba, rnea, ...) recomputes the base-frame kinematics it needs (p_WB, R_WB,
/// R_BL, p_BL, axis_B, p_BF) but only forwardKinematics and computeAllTerms update the world poses
/// (R_WL, p_WL, p_WF); calls without q (computeFootJacobians, computeFrameJacobian, ...) read the fields
/// left by the last call that took q.
struct RobotData {
  explicit RobotData(const RobotModel& model);

  // --- forwardKinematics(q) -------------------------------------------------------------------------
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();                 ///< base position, world [m]
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();             ///< base orientation (from normalised quat)
  std::array<Eigen::Matrix3d, kNumBodies> R_BL{};                 ///< body orientations in the base frame
  std::array<Eigen::Vector3d, kNumBodies> p_BL{};                 ///< body origins (joint points), base frame
  std::array<Eigen::Vector3d, kNumJoints> axis_B{};               ///< joint axes in the base frame
  std::array<Eigen::Vector3d, kNumLegs> p_BF{};                   ///< foot points, base frame [m]
  std::array<Eigen::Matrix3d, kNumBodies> R_WL{};                 ///< body orientations, world
  std::array<Eigen::Vector3d, kNumBodies> p_WL{};                 ///< body origins, world [m]
  std::array<Eigen::Vector3d, kNumLegs> p_WF{};                   ///< foot points, world [m]

  // --- forwardKinematics(q, v) ----------------------------------------------------------------------
  /// Body twists [ω; v at base origin] in base coordinates (inertial frame aligned with the base).
  std::array<Vector6d, kNumBodies> twist_B{};
  std::array<Eigen::Vector3d, kNumLegs> v_WF{};                   ///< foot point velocities, world [m/s]

  // --- computeFootJacobians / computeFootJacobiansTimeVariation --------------------------------------
  std::array<Matrix6x18d, kNumLegs> J_WF{};                       ///< foot frame Jacobians (6×18)
  std::array<Vector6d, kNumLegs> dJv_WF{};                        ///< foot J̇·v [a_F; α_SHANK], world
  std::array<Vector6d, kNumBodies> acc_B{};                       ///< body spatial accelerations at v̇ = 0

  // --- crba / rnea / nonLinearEffects / computeGeneralizedGravity -------------------------------------
  Matrix18d M = Matrix18d::Zero();                                ///< joint-space inertia matrix (symmetric)
  Vector18d tau = Vector18d::Zero();                              ///< rnea result
  Vector18d h = Vector18d::Zero();                                ///< nonLinearEffects result C v + g
  Vector18d g = Vector18d::Zero();                                ///< computeGeneralizedGravity result

  // --- centerOfMass / jacobianCenterOfMass / computeCentroidalMomentum -------------------------------
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();                ///< centre of mass, world [m]
  Eigen::Vector3d vcom_W = Eigen::Vector3d::Zero();               ///< its velocity, world [m/s]
  Matrix3x18d J_com = Matrix3x18d::Zero();                        ///< COM Jacobian (3×18), world
  Vector6d h_G = Vector6d::Zero();  ///< centroidal momentum [linear; angular about the COM], world

  // --- internal workspace ---------------------------------------------------------------------------
  std::array<SpatialInertia, kNumBodies> inertia_B{};             ///< body inertias about base origin
  std::array<SpatialInertia, kNumJoints> composite_B{};           ///< composite inertia of each joint
  SpatialInertia composite_base{};                                ///< whole robot
  std::array<Vector6d, kNumJoints> S_B{};                         ///< joint motion subspaces [a; p × a]
  std::array<Vector6d, kNumJoints> F_B{};                         ///< composite inertia × S (CRBA)
  Vector6d momentum_B = Vector6d::Zero();                         ///< Σ I_b V_b [L_O; p], base coords
  Eigen::Matrix3d R_BW = Eigen::Matrix3d::Identity();             ///< R_WB^T
  std::array<double, kNumJoints> sin_q{};                         ///< sin of the joint angles
  std::array<double, kNumJoints> cos_q{};                         ///< cos of the joint angles
};

/// Forward kinematics: pose of every body and every foot point (fields under "forwardKinematics(q)").
/// q: (19) configuration, unit quaternion (see file comment). Never throws, never allocates.
void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q);

/// forwardKinematics(q) plus body twists and foot point velocities in world. v: (18).
void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                       const Eigen::Ref<const Vector18d>& v);

/// Fills data.J_WF with the 4 foot frame Jacobians (6×18; point = FOOT frame origin, angular rows = shank).
/// Precondition: forwardKinematics(model, data, q) was called for the q of interest.
void computeFootJacobians(const RobotModel& model, RobotData& data);

/// Frame Jacobian (6×18) of point p_L (body frame coordinates) on body `body` (0..12).
/// Precondition: forwardKinematics(q) was called; body < kNumBodies.
void computeFrameJacobian(const RobotModel& model, const RobotData& data, std::size_t body,
                          const Eigen::Vector3d& p_L, Matrix6x18d& J);

/// Fills data.dJv_WF (foot J̇·v, world) and data.acc_B.
/// Precondition: forwardKinematics(model, data, q, v) was called for the (q, v) of interest.
void computeFootJacobiansTimeVariation(const RobotModel& model, RobotData& data);

/// J̇·v (6) of point p_L on body `body`: [classical acceleration of the point; angular acceleration of the
/// body], world frame, at v̇ = 0. For the base origin it is zero in these coordinates.
/// Precondition: computeFootJacobiansTimeVariation (or computeAllTerms) was called for (q, v).
Vector6d frameJacobianTimeVariation(const RobotModel& model, const RobotData& data, std::size_t body,
                                    const Eigen::Vector3d& p_L);

/// Composite rigid-body algorithm: data.M (18×18, full symmetric, with armature). Also fills
/// data.com_W and data.J_com. Computes the kinematics it needs from q (19). Returns data.M.
const Matrix18d& crba(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q);

/// Recursive Newton–Euler: τ = M(q) a + h(q, v) into data.tau (18). q (19), v (18), a = v̇ (18, same
/// layout as v: base linear acceleration in world, base angular acceleration in base frame, joints).
const Vector18d& rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                      const Eigen::Ref<const Vector18d>& v, const Eigen::Ref<const Vector18d>& a);

/// Bias forces h(q, v) = C(q, v) v + g(q) (rnea with a = 0) into data.h (18) = MuJoCo's qfrc_bias.
const Vector18d& nonLinearEffects(const RobotModel& model, RobotData& data,
                                  const Eigen::Ref<const Vector19d>& q, const Eigen::Ref<const Vector18d>& v);

/// Generalized gravity g(q) (h with v = 0) into data.g (18).
const Vector18d& computeGeneralizedGravity(const RobotModel& model, RobotData& data,
                                           const Eigen::Ref<const Vector19d>& q);

/// Centre of mass in world into data.com_W. q (19).
const Eigen::Vector3d& centerOfMass(const RobotModel& model, RobotData& data,
                                    const Eigen::Ref<const Vector19d>& q);

/// Centre of mass and its world velocity (data.com_W, data.vcom_W). q (19), v (18).
const Eigen::Vector3d& centerOfMass(const RobotModel& model, RobotData& data,
                                    const Eigen::Ref<const Vector19d>& q, const Eigen::Ref<const Vector18d>& v);

/// COM Jacobian (3×18, world) into data.J_com (also sets data.com_W): v_com = J_com v.
const Matrix3x18d& jacobianCenterOfMass(const RobotModel& model, RobotData& data,
                                        const Eigen::Ref<const Vector19d>& q);

/// Centroidal momentum [m·v_com; angular momentum about the COM] (6, world) into data.h_G; also sets
/// data.com_W and data.vcom_W.
const Vector6d& computeCentroidalMomentum(const RobotModel& model, RobotData& data,
                                          const Eigen::Ref<const Vector19d>& q,
                                          const Eigen::Ref<const Vector18d>& v);

/// Everything at once, sharing the kinematics: forwardKinematics(q, v), computeFootJacobians,
/// computeFootJacobiansTimeVariation, crba (M, com_W, J_com), nonLinearEffects (h), vcom_W and h_G.
void computeAllTerms(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                     const Eigen::Ref<const Vector18d>& v);

}  // namespace perceptive
