#pragma once
/// \file
/// Kinematic description of one HAA–HFE–KFE leg, as read from the URDF by RobotModel.
/// All frames are parallel to the base frame at q = 0 (anymal_c_parameters.md §1.2); joint axes are
/// HAA = +x, HFE = +y, KFE = +y expressed in the parent frame.
#include <Eigen/Core>

namespace perceptive {

struct LegGeometry {
  Eigen::Vector3d p_B_HAA = Eigen::Vector3d::Zero();     ///< base origin -> HAA joint, base frame [m]
  Eigen::Vector3d p_HAA_HFE = Eigen::Vector3d::Zero();   ///< HAA joint -> HFE joint, hip frame [m]
  Eigen::Vector3d p_HFE_KFE = Eigen::Vector3d::Zero();   ///< HFE joint -> KFE joint, thigh frame [m]
  Eigen::Vector3d p_KFE_FOOT = Eigen::Vector3d::Zero();  ///< KFE joint -> foot point, shank frame [m]
  Eigen::Vector3d q_min = Eigen::Vector3d::Constant(-1e9);  ///< joint lower limits (HAA, HFE, KFE) [rad]
  Eigen::Vector3d q_max = Eigen::Vector3d::Constant(1e9);   ///< joint upper limits [rad]
};

}  // namespace perceptive
