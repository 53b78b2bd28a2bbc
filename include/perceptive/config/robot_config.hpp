#pragma once
/// \file
/// Robot-level parameters of ANYmal C (config/robot.yaml): model file, actuator limits and the standing pose.
/// Figures after /work/shared/anymal_c_parameters.md (S1 URDF; §3.2 limits; §4.4 standing poses).
#include <array>
#include <string>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"

namespace perceptive {

/// Immutable robot parameters. Per-joint-type arrays are indexed HAA = 0, HFE = 1, KFE = 2.
struct RobotConfig {
  /// URDF of the robot, relative to the repository root (callers resolve it), non-empty.
  std::string urdf = "models/anymal_c/anymal_c.urdf";
  /// Reflected rotor inertia added to each joint's diagonal of the mass matrix, per joint type
  /// [kg·m²], each >= 0. Must equal the MJCF's armature so that model and simulator agree.
  std::array<double, kJointsPerLeg> armature_kgm2{0.01, 0.01, 0.01};
  /// Viscous damping of each joint type's actuator [N·m·s/rad], each >= 0 (the MJCF's joint damping,
  /// anymal_c_parameters.md S2). Optional key `joint_damping_Nms_per_rad`, default 0 (none known).
  std::array<double, kJointsPerLeg> joint_damping_Nms_per_rad{0.0, 0.0, 0.0};
  /// Symmetric joint torque limit |τ| <= torque_limit_Nm [N·m], > 0 (ANYdrive: 80).
  double torque_limit_Nm = 80.0;
  /// Symmetric joint velocity limit |q̇| <= velocity_limit_rad_s [rad/s], > 0 (ANYdrive: 7.5).
  double velocity_limit_rad_s = 7.5;
  /// Standing joint angles (dim 12) in leg order LF, RF, LH, RH × (HAA, HFE, KFE) [rad]; built from the
  /// file's `front` and `hind` triples (left and right legs share them). Each in [-π, π].
  Eigen::Matrix<double, kNumJoints, 1> q_j_stand = Eigen::Matrix<double, kNumJoints, 1>::Zero();
  /// Base height above flat ground in the standing pose, base level [m], > 0.
  double nominal_base_height_m = 0.54;
};

/// Loads config/robot.yaml (or a file of the same layout):
/// ```
/// urdf: models/anymal_c/anymal_c.urdf
/// armature_kgm2: {HAA: 0.01, HFE: 0.01, KFE: 0.01}
/// torque_limit_Nm: 80.0
/// velocity_limit_rad_s: 7.5
/// standing_pose_rad:
///   front: {HAA: 0.0, HFE: 0.6, KFE: -0.9}
///   hind:  {HAA: 0.0, HFE: -0.6, KFE: 0.9}
/// nominal_base_height_m: 0.54
/// ```
/// All keys are required. \throws ConfigError (see yaml_reader.hpp for the message format) if the file is
/// missing or malformed, a key is missing, of the wrong type, out of range or unknown.
RobotConfig loadRobotConfig(const std::string& path);

}  // namespace perceptive
