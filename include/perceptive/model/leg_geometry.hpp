#pragma once
/// \file
/// Kinematic description of one HAA–HFE–KFE leg, as read from the URDF by RobotModel.
/// All frames are parallel to the base frame at q = 0 (anymal_c_parameters.md §1.2); joint axes are
/// HAA = +x, HFE = +y, KFE = +y expressed in the parent frame.
#include <array>
#include <cstddef>

#include <Eigen/Core>

namespace perceptive {

/// A capsule (segment a–b swept by a sphere of `radius`) bounding one collision shape of a leg link, in
/// that link's body frame (shank: origin at KFE; thigh: origin at HFE) [m].
struct ShankCapsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct LegGeometry {
  static constexpr std::size_t kMaxShankCapsules = 8;
  Eigen::Vector3d p_B_HAA = Eigen::Vector3d::Zero();     ///< base origin -> HAA joint, base frame [m]
  Eigen::Vector3d p_HAA_HFE = Eigen::Vector3d::Zero();   ///< HAA joint -> HFE joint, hip frame [m]
  Eigen::Vector3d p_HFE_KFE = Eigen::Vector3d::Zero();   ///< HFE joint -> KFE joint, thigh frame [m]
  Eigen::Vector3d p_KFE_FOOT = Eigen::Vector3d::Zero();  ///< KFE joint -> foot point, shank frame [m]
  Eigen::Vector3d q_min = Eigen::Vector3d::Constant(-1e9);  ///< joint lower limits (HAA, HFE, KFE) [rad]
  Eigen::Vector3d q_max = Eigen::Vector3d::Constant(1e9);   ///< joint upper limits [rad]
  /// The shank's collision model (RobotModel: every <collision> cylinder, box and sphere of the links on
  /// the shank body except the foot link, each bounded by a capsule; meshes are skipped; at most
  /// kMaxShankCapsules). Empty: only the KFE–foot segment is known.
  std::array<ShankCapsule, kMaxShankCapsules> shank_capsules{};
  std::size_t num_shank_capsules = 0;
  /// The thigh's collision model, the same way (the shapes of the links on the thigh body; at most
  /// kMaxShankCapsules). Used to reject the robot's own thighs from depth clouds.
  std::array<ShankCapsule, kMaxShankCapsules> thigh_capsules{};
  std::size_t num_thigh_capsules = 0;
};

}  // namespace perceptive
