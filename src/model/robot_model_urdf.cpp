// RobotModel construction from a URDF (urdfdom): validation of the expected 4 × (HAA, HFE, KFE) tree and
// lumping of links attached through fixed joints into their moving body. Load time only: may allocate
// and throw ModelError; nothing here runs in a real-time path.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

#include "perceptive/common/errors.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive {
namespace {

constexpr double kRotationTolerance = 1e-9;  // |R - I| allowed for "unrotated" joint origins
constexpr double kAxisTolerance = 1e-9;      // |axis - expected| allowed after normalisation

std::string fmt(const Eigen::Vector3d& x) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << x.x() + 0.0 << ", " << x.y() + 0.0 << ", " << x.z() + 0.0 << ")";  // + 0.0 prints -0 as 0
  return s.str();
}

struct Transform {  // X_PC: child frame C in parent frame P
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Transform operator*(const Transform& o) const { return {R * o.R, p + R * o.p}; }
};

Transform toTransform(const urdf::Pose& pose) {
  Transform t;
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  t.R = quat.normalized().toRotationMatrix();
  t.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

Eigen::Matrix3d skewSquaredInertia(const Eigen::Vector3d& c) {  // m = 1 parallel-axis term |c|²I − c cᵀ
  return c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose();
}

const std::array<Eigen::Vector3d, kJointsPerLeg> kExpectedAxes = {
    Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};

std::string expectedJointName(std::size_t j) {
  return std::string(kLegNames[j / kJointsPerLeg]) + "_" + std::string(kJointSuffixes[j % kJointsPerLeg]);
}

std::string jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

}  // namespace

/// Builds a RobotModel (friend of RobotModel).
class RobotModelBuilder {
 public:
  static RobotModel build(const std::string& xml, const std::string& src, const RobotModelOptions& options);
};

RobotModel RobotModelBuilder::build(const std::string& xml, const std::string& src,
                                    const RobotModelOptions& options) {
  auto fail = [&src](const std::string& what) -> ModelError { return ModelError(src + ": " + what); };

  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const double a = options.armature[j];
    if (!(a >= 0.0) || !std::isfinite(a)) {
      throw fail("option armature of joint " + expectedJointName(j) + " must be finite and >= 0, got " +
                 std::to_string(a));
    }
  }
  if (!options.gravity.allFinite()) throw fail("option gravity must be finite, got " + fmt(options.gravity));

  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) {
    throw fail("not a valid URDF: urdfdom could not parse it (malformed XML, a missing <robot> element, "
               "or an invalid link/joint; urdfdom logs the details)");
  }
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw fail("URDF has no root link");

  // Movable joints: exactly the 12 expected names, all revolute or continuous.
  std::map<std::string, std::size_t> expected;
  for (std::size_t j = 0; j < kNumJoints; ++j) expected[expectedJointName(j)] = j;
  std::array<urdf::JointConstSharedPtr, kNumJoints> joints{};
  std::vector<std::string> unknown;
  std::size_t movable = 0;
  for (const auto& [name, joint] : urdf_model->joints_) {
    if (joint->type == urdf::Joint::FIXED) continue;
    ++movable;
    const auto it = expected.find(name);
    if (it == expected.end()) {
      unknown.push_back(name + " (" + jointTypeName(joint->type) + ")");
    } else {
      joints[it->second] = joint;
    }
  }
  std::vector<std::string> missing;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (!joints[j]) missing.push_back(expectedJointName(j));
  }
  if (!unknown.empty() || !missing.empty()) {
    std::string msg = "expected 12 movable joints (LF, RF, LH, RH x HAA, HFE, KFE), found " +
                      std::to_string(movable);
    if (!unknown.empty()) {
      msg += "; unknown joint(s):";
      for (const auto& n : unknown) msg += " " + n;
    }
    if (!missing.empty()) {
      msg += "; missing joint(s):";
      for (const auto& n : missing) msg += " " + n;
    }
    throw fail(msg);
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int type = joints[j]->type;
    if (type != urdf::Joint::REVOLUTE && type != urdf::Joint::CONTINUOUS) {
      throw fail("joint " + expectedJointName(j) + ": expected type revolute or continuous, got " +
                 jointTypeName(type));
    }
  }

  // Walk the tree from the root. Each link gets its moving body (0 base, 1 + j for the child of joint j)
  // and its pose in that body's frame; fixed joints compose, movable joints start a new body.
  RobotModel model;
  model.options_ = options;
  model.source_name_ = src;
  struct LinkInfo {
    std::size_t body;
    Transform X_BodyLink;
  };
  std::map<std::string, LinkInfo> links;
  std::map<std::string, std::size_t> joint_index;
  for (std::size_t j = 0; j < kNumJoints; ++j) joint_index[expectedJointName(j)] = j;

  std::vector<urdf::LinkConstSharedPtr> stack = {root};
  links[root->name] = {kBaseBody, Transform{}};
  model.body_names_[kBaseBody] = root->name;
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    const LinkInfo parent = links.at(link->name);
    for (const auto& joint : link->child_joints) {
      const Transform X_ParentBody_Joint = parent.X_BodyLink * toTransform(joint->parent_to_joint_origin_transform);
      LinkInfo child{parent.body, X_ParentBody_Joint};
      if (joint->type != urdf::Joint::FIXED) {
        const std::size_t j = joint_index.at(joint->name);
        const std::size_t k = j % kJointsPerLeg;
        const std::size_t expected_parent = (k == 0) ? kBaseBody : j;  // body of the previous joint is 1 + (j-1)
        if (parent.body != expected_parent) {
          throw fail("joint " + joint->name + ": expected its parent link to be (rigidly attached to) " +
                     (k == 0 ? std::string("the root link ") + root->name
                             : "the child link of " + expectedJointName(j - 1)) +
                     ", found link " + link->name + " on body " + model.body_names_[parent.body]);
        }
        if ((X_ParentBody_Joint.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kRotationTolerance) {
          const Eigen::Matrix3d& R = X_ParentBody_Joint.R;  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll)
          const Eigen::Vector3d rpy(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                                    std::atan2(R(1, 0), R(0, 0)));
          throw fail("joint " + joint->name + ": expected an unrotated origin (rpy 0 0 0 relative to body " +
                     model.body_names_[parent.body] + "), found rpy " + fmt(rpy));
        }
        const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
        if (!(axis.norm() > 0.0) || (axis.normalized() - kExpectedAxes[k]).norm() > kAxisTolerance) {
          throw fail("joint " + joint->name + ": expected axis " + fmt(kExpectedAxes[k]) + ", got " + fmt(axis));
        }
        model.joint_offset_[1 + j] = X_ParentBody_Joint.p;
        model.body_names_[1 + j] = joint->child_link_name;
        child = LinkInfo{1 + j, Transform{}};

        JointLimits& lim = model.limits_[j];
        constexpr double inf = std::numeric_limits<double>::infinity();
        lim = JointLimits{-inf, inf, inf, inf};
        if (joint->limits) {
          if (joint->type == urdf::Joint::REVOLUTE) {
            lim.lower = joint->limits->lower;
            lim.upper = joint->limits->upper;
            if (!(lim.lower <= lim.upper)) {
              throw fail("joint " + joint->name + ": expected limit lower <= upper, got lower " +
                         std::to_string(lim.lower) + " upper " + std::to_string(lim.upper));
            }
          }
          if (joint->limits->velocity > 0.0) lim.velocity = joint->limits->velocity;
          if (joint->limits->effort > 0.0) lim.effort = joint->limits->effort;
        }
      }
      const urdf::LinkConstSharedPtr child_link = urdf_model->getLink(joint->child_link_name);
      links[child_link->name] = child;
      stack.push_back(child_link);
    }
  }

  // Lump every link's inertial into its body: accumulate mass, first moment and inertia about the body
  // origin, then shift back to the COM.
  std::array<double, kNumBodies> mass{};
  std::array<Eigen::Vector3d, kNumBodies> first_moment;
  std::array<Eigen::Matrix3d, kNumBodies> inertia_O;
  std::array<std::string, kNumBodies> lumped_links;
  for (std::size_t b = 0; b < kNumBodies; ++b) {
    first_moment[b].setZero();
    inertia_O[b].setZero();
  }
  for (const auto& [name, info] : links) {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
    lumped_links[info.body] += (lumped_links[info.body].empty() ? "" : ", ") + name;
    if (!link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    Eigen::Matrix3d I_in;
    I_in << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!std::isfinite(in.mass) || in.mass < 0.0 || !I_in.allFinite()) {
      throw fail("link " + name + ": expected a finite mass >= 0 and a finite inertia, got mass " +
                 std::to_string(in.mass));
    }
    if (in.mass == 0.0) {
      if (I_in.cwiseAbs().maxCoeff() != 0.0) {
        throw fail("link " + name + ": mass 0 with a non-zero inertia tensor; a massless frame needs zero inertia");
      }
      continue;
    }
    const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I_in).eigenvalues();
    if (!(eig.minCoeff() > 0.0)) {
      throw fail("link " + name + ": inertia tensor is not positive definite (eigenvalues " + fmt(eig) + ")");
    }
    const Transform X_BodyInertial = info.X_BodyLink * toTransform(in.origin);
    const Eigen::Vector3d c = X_BodyInertial.p;
    mass[info.body] += in.mass;
    first_moment[info.body] += in.mass * c;
    inertia_O[info.body] += X_BodyInertial.R * I_in * X_BodyInertial.R.transpose() + in.mass * skewSquaredInertia(c);
  }
  model.total_mass_ = 0.0;
  for (std::size_t b = 0; b < kNumBodies; ++b) {
    if (!(mass[b] > 0.0)) {
      throw fail("body " + model.body_names_[b] + " (links: " + lumped_links[b] + "): expected a total mass > 0, got " +
                 std::to_string(mass[b]));
    }
    BodyInertia& body = model.bodies_[b];
    body.mass = mass[b];
    body.com = first_moment[b] / mass[b];
    body.inertia = inertia_O[b] - mass[b] * skewSquaredInertia(body.com);
    body.inertia = 0.5 * (body.inertia + body.inertia.transpose()).eval();
    model.total_mass_ += mass[b];
  }

  // Legs: joint offsets, foot point (origin of <LEG>_FOOT, rigidly attached to the shank), limits.
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Leg leg = static_cast<Leg>(l);
    LegGeometry& geo = model.legs_[l];
    geo.p_B_HAA = model.joint_offset_[bodyIndex(leg, 0)];
    geo.p_HAA_HFE = model.joint_offset_[bodyIndex(leg, 1)];
    geo.p_HFE_KFE = model.joint_offset_[bodyIndex(leg, 2)];
    const std::string foot = std::string(kLegNames[l]) + "_FOOT";
    const auto it = links.find(foot);
    if (it == links.end()) throw fail("link " + foot + " not found; expected a foot frame fixed to the shank");
    if (it->second.body != bodyIndex(leg, 2)) {
      throw fail("link " + foot + ": expected it rigidly attached (fixed joints) to " +
                 model.body_names_[bodyIndex(leg, 2)] + ", found it on body " + model.body_names_[it->second.body]);
    }
    geo.p_KFE_FOOT = it->second.X_BodyLink.p;
    // Collision models of the shank (foot excluded) and the thigh: bounding capsules of the collision
    // shapes of the links on each body.
    const auto addCapsules = [&](std::size_t body, const char* what, std::array<ShankCapsule, LegGeometry::kMaxShankCapsules>& out,
                                 std::size_t& count) {
      for (const auto& [name, info] : links) {
        if (info.body != body || name == foot) continue;
        const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
        for (const urdf::CollisionSharedPtr& col : link->collision_array) {
          if (!col || !col->geometry) continue;
          const Transform X = info.X_BodyLink * toTransform(col->origin);
          ShankCapsule c;
          const urdf::Geometry& g = *col->geometry;
          if (g.type == urdf::Geometry::CYLINDER) {
            const auto& cyl = static_cast<const urdf::Cylinder&>(g);
            const Eigen::Vector3d half = X.R.col(2) * (0.5 * cyl.length);
            c = {X.p - half, X.p + half, cyl.radius};
          } else if (g.type == urdf::Geometry::BOX) {
            const auto& box = static_cast<const urdf::Box&>(g);
            const Eigen::Vector3d size(box.dim.x, box.dim.y, box.dim.z);
            Eigen::Index k = 0;
            size.maxCoeff(&k);
            // Segment along the longest side; the radius covers the cross-section's corners.
            const Eigen::Vector3d half = X.R.col(k) * (0.5 * size(k));
            Eigen::Vector3d rest = 0.5 * size;
            rest(k) = 0.0;
            c = {X.p - half, X.p + half, rest.norm()};
          } else if (g.type == urdf::Geometry::SPHERE) {
            c = {X.p, X.p, static_cast<const urdf::Sphere&>(g).radius};
          } else {
            continue;  // meshes: no primitive bound here
          }
          if (count == LegGeometry::kMaxShankCapsules) {
            throw fail("link " + name + ": more than " + std::to_string(LegGeometry::kMaxShankCapsules) +
                       " collision shapes on the " + what + " body " + model.body_names_[body]);
          }
          out[count++] = c;
        }
      }
    };
    addCapsules(bodyIndex(leg, 2), "shank", geo.shank_capsules, geo.num_shank_capsules);
    addCapsules(bodyIndex(leg, 1), "thigh", geo.thigh_capsules, geo.num_thigh_capsules);
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const JointLimits& lim = model.limits_[jointIndex(leg, k)];
      if (std::isfinite(lim.lower)) geo.q_min[k] = lim.lower;
      if (std::isfinite(lim.upper)) geo.q_max[k] = lim.upper;
    }
  }
  return model;
}

RobotModel RobotModel::fromUrdfString(const std::string& urdf_xml, const std::string& source_name,
                                      const RobotModelOptions& options) {
  return RobotModelBuilder::build(urdf_xml, source_name, options);
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotModelOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open URDF file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelError(path + ": error while reading URDF file");
  return RobotModelBuilder::build(text.str(), path, options);
}

std::string RobotModel::jointName(std::size_t joint) const { return expectedJointName(joint); }

Vector19d RobotModel::neutralConfiguration() const {
  Vector19d q = Vector19d::Zero();
  q[3] = 1.0;
  return q;
}

}  // namespace perceptive
