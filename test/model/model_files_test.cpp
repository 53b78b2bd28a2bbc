// Agreement of the two ANYmal C model files, models/anymal_c/anymal_c.urdf (controller model, read with
// urdfdom) and models/anymal_c/anymal_c.xml (simulator model, read with MuJoCo), and a physical check of
// the MJCF: the robot stands on flat ground under a joint PD in the "standing" keyframe.
//
// Independent references: urdfdom's parse + our own small forward kinematics over the URDF joint
// origins on one side, MuJoCo's compiler (which diagonalises inertias) and mj_kinematics on the other.
// MuJoCo's own URDF importer is a third reader of the URDF numbers.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "perceptive/common/legs.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using perceptive::kJointSuffixes;
using perceptive::kLegNames;
using perceptive::kNumJoints;
using perceptive::kNumLegs;

const std::string kModelDir = std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/";
const std::string kUrdfPath = kModelDir + "anymal_c.urdf";
const std::string kMjcfPath = kModelDir + "anymal_c.xml";
const std::string kScenePath = kModelDir + "scene_flat.xml";

constexpr double kTol = 1e-9;
constexpr double kTotalMass = 52.13485;  // parameters file §2.3 (S1)
constexpr double kFootRadius = 0.03;
constexpr double kFootSphereOffsetZ = 0.0225;
constexpr double kArmature = 0.01;      // project choice, README
constexpr double kDamping = 1.0;        // S2
constexpr double kFrictionLoss = 0.1;   // S2
constexpr double kTorqueLimit = 80.0;
constexpr double kVelocityLimit = 7.5;
constexpr double kFreeLimit = 9.42478;

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Loads an MJCF or URDF with MuJoCo; fails the test (with MuJoCo's error buffer) on error or warning.
MjModelPtr loadMujoco(const std::string& path) {
  char error[1024] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  EXPECT_NE(m, nullptr) << "mj_loadXML(" << path << ") failed: " << error;
  EXPECT_STREQ(error, "") << "mj_loadXML(" << path << ") reported: " << error;
  return m;
}

void expectNoMujocoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) {
    EXPECT_EQ(d->warning[i].number, 0) << "MuJoCo warning " << i << " raised " << d->warning[i].number
                                       << " times";
  }
}

std::string jointName(std::size_t leg, std::size_t j) {
  return std::string(kLegNames[leg]) + "_" + std::string(kJointSuffixes[j]);
}
std::string linkName(std::size_t leg, const char* part) { return std::string(kLegNames[leg]) + "_" + part; }
bool isLeftLeg(std::size_t leg) { return leg == 0 || leg == 2; }

Vector3d toEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }
Quaterniond toEigen(const urdf::Rotation& r) { return Quaterniond(r.w, r.x, r.y, r.z); }
// Rigid transform (rotation R, translation p); a plain struct rather than Eigen::Frame, whose
// partially initialised 4x4 storage trips GCC 12's -Wmaybe-uninitialized under -Werror.
struct Frame {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  const Vector3d& translation() const { return p; }
  const Matrix3d& linear() const { return R; }
  Frame operator*(const Frame& b) const { return {R * b.R, R * b.p + p}; }
  Vector3d operator*(const Vector3d& v) const { return R * v + p; }
};
Frame toEigen(const urdf::Pose& p) {
  return {toEigen(p.rotation).normalized().toRotationMatrix(), toEigen(p.position)};
}
Vector3d mjVec(const mjtNum* v) { return {v[0], v[1], v[2]}; }
Matrix3d mjMat(const mjtNum* m) {  // MuJoCo stores 3x3 matrices row-major
  Matrix3d R;
  R << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return R;
}
Matrix3d mjQuatToMat(const mjtNum* q) {
  mjtNum R[9];
  mju_quat2Mat(R, q);
  return mjMat(R);
}
// URDF inertia tensor (about the COM, in the inertial frame) expressed in the link frame.
Matrix3d urdfInertiaInLink(const urdf::Inertial& in) {
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Matrix3d R = toEigen(in.origin.rotation).normalized().toRotationMatrix();
  return R * I * R.transpose();
}
// MuJoCo body inertia (diagonal in the frame body_iquat) rotated back to the body frame.
Matrix3d mjInertiaInBody(const mjModel* m, int body) {
  const Matrix3d R = mjQuatToMat(m->body_iquat + 4 * body);
  return R * mjVec(m->body_inertia + 3 * body).asDiagonal() * R.transpose();
}

std::string sci(double x) {
  std::ostringstream os;
  os.precision(3);
  os << std::scientific << x;
  return os.str();
}

double maxAbs(const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

// MuJoCo's compiler diagonalises every inertia with a Jacobi iteration (mju_eig3) that stops once the
// cosine of the next rotation exceeds 1 - 1000*mjMINVAL, i.e. once that rotation's tangent is below
// sqrt(2e-12). Its principal moments are then exact to rounding, but body_iquat can be off by up to that
// angle, which leaves an off-diagonal residual of at most sqrt(2e-12) * (largest - smallest moment) in
// the principal frame; the rotated-back tensor differs from the input by at most sqrt(6) times that
// (Frobenius bound over the 6 off-diagonal entries).
double eig3AxisTolerance(const Eigen::Vector3d& principal) {
  return std::sqrt(6.0) * std::sqrt(2.0 * 1000.0 * mjMINVAL) * (principal.maxCoeff() - principal.minCoeff());
}

// Asserts that MuJoCo body `b` holds the inertia tensor I (about the COM, body frame):
//  * principal moments (body_inertia) equal the eigenvalues of I to kTol;
//  * I expressed in MuJoCo's principal frame (body_iquat) has body_inertia on its diagonal to kTol;
//  * the tensor rebuilt from body_iquat/body_inertia equals I within MuJoCo's Jacobi bound above.
void expectSameInertia(const mjModel* m, int b, const Matrix3d& I, const std::string& name, double* worst) {
  Vector3d expected = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues();
  Vector3d actual = mjVec(m->body_inertia + 3 * b);
  std::sort(expected.data(), expected.data() + 3);
  std::sort(actual.data(), actual.data() + 3);
  EXPECT_LT((expected - actual).cwiseAbs().maxCoeff(), kTol) << name << ": principal moments";
  const Matrix3d R = mjQuatToMat(m->body_iquat + 4 * b);
  const Matrix3d D = R.transpose() * I * R;
  EXPECT_LT((D.diagonal() - mjVec(m->body_inertia + 3 * b)).cwiseAbs().maxCoeff(), kTol) << name;
  const double e = maxAbs(mjInertiaInBody(m, b) - I);
  EXPECT_LT(e, eig3AxisTolerance(expected)) << name << ": full tensor";
  if (worst) *worst = std::max(*worst, e);
}

// Our own forward kinematics over the urdfdom tree, MuJoCo free-joint convention for q (dim 19):
// world pose of `link` = T_WB(q[0..6]) * prod over the chain of (joint origin * rotation about axis).
Frame urdfLinkPose(const urdf::ModelInterface& model, const std::string& link, const double* qpos) {
  std::vector<urdf::JointConstSharedPtr> chain;
  for (urdf::LinkConstSharedPtr l = model.getLink(link); l && l->parent_joint; l = l->getParent()) {
    chain.push_back(l->parent_joint);
  }
  Frame T{Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized().toRotationMatrix(),
          Vector3d(qpos[0], qpos[1], qpos[2])};
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const urdf::Joint& j = **it;
    T = T * toEigen(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
      std::size_t index = kNumJoints;
      for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
        for (std::size_t k = 0; k < 3; ++k) {
          if (jointName(leg, k) == j.name) index = 3 * leg + k;
        }
      }
      EXPECT_LT(index, kNumJoints) << "unexpected revolute joint " << j.name;
      if (index >= kNumJoints) return T;
      T = T * Frame{Eigen::AngleAxisd(qpos[7 + index], toEigen(j.axis).normalized()).toRotationMatrix(),
                    Vector3d::Zero()};
    }
  }
  return T;
}

class ModelFilesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    urdf_ = urdf::parseURDFFile(kUrdfPath);
    char error[1024] = "";
    mj_ = mj_loadXML(kMjcfPath.c_str(), nullptr, error, sizeof(error));
    mjError_ = error;
  }
  static void TearDownTestSuite() {
    if (mj_) mj_deleteModel(mj_);
    mj_ = nullptr;
    urdf_.reset();
  }
  void SetUp() override {
    ASSERT_NE(urdf_, nullptr) << "urdf::parseURDFFile(" << kUrdfPath << ") failed";
    ASSERT_NE(mj_, nullptr) << "mj_loadXML(" << kMjcfPath << ") failed: " << mjError_;
    ASSERT_EQ(mjError_, "") << "mj_loadXML(" << kMjcfPath << ") reported: " << mjError_;
  }

  static int mjId(mjtObj type, const std::string& name) { return mj_name2id(mj_, type, name.c_str()); }

  static urdf::ModelInterfaceSharedPtr urdf_;
  static mjModel* mj_;
  static std::string mjError_;
};
urdf::ModelInterfaceSharedPtr ModelFilesTest::urdf_;
mjModel* ModelFilesTest::mj_ = nullptr;
std::string ModelFilesTest::mjError_;

TEST_F(ModelFilesTest, UrdfTreeFollowsProjectConventions) {
  EXPECT_EQ(urdf_->getRoot()->name, "base");
  EXPECT_EQ(urdf_->links_.size(), 1u + 4u * kNumLegs);
  EXPECT_EQ(urdf_->joints_.size(), 4u * kNumLegs);
  const std::array<const char*, 4> links = {"HIP", "THIGH", "SHANK", "FOOT"};
  const std::array<Vector3d, 3> axes = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitY()};
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    for (std::size_t k = 0; k < 4; ++k) {
      const auto link = urdf_->getLink(linkName(leg, links[k]));
      ASSERT_NE(link, nullptr) << linkName(leg, links[k]);
      const auto joint = link->parent_joint;
      ASSERT_NE(joint, nullptr);
      EXPECT_EQ(joint->parent_link_name, k == 0 ? std::string("base") : linkName(leg, links[k - 1]));
      // Decision: no rotation in any joint origin.
      const Quaterniond rot = toEigen(joint->parent_to_joint_origin_transform.rotation);
      EXPECT_NEAR(std::abs(rot.w()), 1.0, 1e-15) << joint->name;
      if (k == 3) {
        EXPECT_EQ(joint->name, linkName(leg, "FOOT_FIXED"));
        EXPECT_EQ(joint->type, urdf::Joint::FIXED);
        EXPECT_EQ(link->inertial, nullptr) << "FOOT links are massless";
        ASSERT_EQ(link->collision_array.size(), 1u);
        const auto& c = *link->collision_array.front();
        ASSERT_EQ(c.geometry->type, urdf::Geometry::SPHERE);
        EXPECT_EQ(std::static_pointer_cast<urdf::Sphere>(c.geometry)->radius, kFootRadius);
        EXPECT_LT((toEigen(c.origin.position) - Vector3d(0, 0, kFootSphereOffsetZ)).norm(), 1e-15);
        continue;
      }
      EXPECT_EQ(joint->name, jointName(leg, k));
      EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE);
      EXPECT_EQ(toEigen(joint->axis), axes[k]) << joint->name;
      ASSERT_NE(joint->limits, nullptr);
      EXPECT_EQ(joint->limits->effort, kTorqueLimit);
      EXPECT_EQ(joint->limits->velocity, kVelocityLimit);
      const double lo = k > 0 ? -kFreeLimit : (isLeftLeg(leg) ? -0.72 : -0.49);
      const double hi = k > 0 ? kFreeLimit : (isLeftLeg(leg) ? 0.49 : 0.72);
      EXPECT_EQ(joint->limits->lower, lo) << joint->name;
      EXPECT_EQ(joint->limits->upper, hi) << joint->name;
    }
  }
}

TEST_F(ModelFilesTest, InertiasArePhysical) {
  for (const auto& [name, link] : urdf_->links_) {
    if (!link->inertial) continue;
    const Matrix3d I = urdfInertiaInLink(*link->inertial);
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
    const Vector3d p = eig.eigenvalues();
    EXPECT_GT(link->inertial->mass, 0.0) << name;
    EXPECT_GT(p.minCoeff(), 0.0) << name << ": inertia not positive definite";
    // Triangle inequality on the principal moments (what MuJoCo's compiler checks).
    EXPECT_GE(p(0) + p(1), p(2)) << name;
    EXPECT_GE(p(0) + p(2), p(1)) << name;
    EXPECT_GE(p(1) + p(2), p(0)) << name;
  }
  // Base principal moments of the S1 lumped base, parameters file §2.2: 0.2146, 1.7852, 1.8358.
  const Vector3d pb =
      Eigen::SelfAdjointEigenSolver<Matrix3d>(urdfInertiaInLink(*urdf_->getLink("base")->inertial)).eigenvalues();
  EXPECT_NEAR(pb(0), 0.2146, 5e-5);
  EXPECT_NEAR(pb(1), 1.7852, 5e-5);
  EXPECT_NEAR(pb(2), 1.8358, 5e-5);
}

TEST_F(ModelFilesTest, TotalMassAgrees) {
  double urdfMass = 0.0;
  for (const auto& [name, link] : urdf_->links_) {
    if (link->inertial) urdfMass += link->inertial->mass;
  }
  double mjMass = 0.0;
  for (int b = 0; b < mj_->nbody; ++b) mjMass += mj_->body_mass[b];
  EXPECT_NEAR(urdfMass, mjMass, kTol);
  EXPECT_NEAR(urdfMass, kTotalMass, 1e-4);
  EXPECT_NEAR(mjMass, kTotalMass, 1e-4);
}

TEST_F(ModelFilesTest, EveryLinkMassComAndInertiaAgree) {
  // world + base + 3 moving bodies per leg; FOOT is a site, not a body.
  EXPECT_EQ(mj_->nbody, 2 + 3 * static_cast<int>(kNumLegs));
  int compared = 0;
  double worstTensor = 0.0;
  for (const auto& [name, link] : urdf_->links_) {
    const int b = mjId(mjOBJ_BODY, name);
    if (!link->inertial) {
      EXPECT_EQ(b, -1) << name << " is massless in the URDF and must not be a MuJoCo body";
      continue;
    }
    ASSERT_GE(b, 0) << "MJCF has no body " << name;
    // Body frames are unrotated, so URDF link frame == MuJoCo body frame.
    EXPECT_LT(maxAbs(mjQuatToMat(mj_->body_quat + 4 * b) - Matrix3d::Identity()), 1e-15) << name;
    EXPECT_NEAR(mj_->body_mass[b], link->inertial->mass, kTol) << name;
    EXPECT_LT((mjVec(mj_->body_ipos + 3 * b) - toEigen(link->inertial->origin.position)).norm(), kTol) << name;
    expectSameInertia(mj_, b, urdfInertiaInLink(*link->inertial), name, &worstTensor);
    ++compared;
  }
  EXPECT_EQ(compared, 1 + 3 * static_cast<int>(kNumLegs));
  RecordProperty("worst_inertia_tensor_error_kgm2", sci(worstTensor));
}

TEST_F(ModelFilesTest, JointsAxesPositionsLimitsAndDynamicsAgree) {
  ASSERT_EQ(mj_->nq, 19);
  ASSERT_EQ(mj_->nv, 18);
  ASSERT_EQ(mj_->njnt, 13);
  ASSERT_EQ(mj_->nu, static_cast<int>(kNumJoints));
  EXPECT_EQ(mj_->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(mjId(mjOBJ_JOINT, "base_free"), 0);
  EXPECT_EQ(mj_->body_parentid[mjId(mjOBJ_BODY, "base")], 0);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string name = jointName(leg, k);
      const int jid = mjId(mjOBJ_JOINT, name);
      ASSERT_GE(jid, 0) << name;
      const auto uj = urdf_->getJoint(name);
      ASSERT_NE(uj, nullptr) << name;
      const int i = static_cast<int>(3 * leg + k);
      EXPECT_EQ(mj_->jnt_qposadr[jid], 7 + i) << name;
      EXPECT_EQ(mj_->jnt_dofadr[jid], 6 + i) << name;
      EXPECT_EQ(mj_->jnt_type[jid], mjJNT_HINGE);
      EXPECT_LT((mjVec(mj_->jnt_axis + 3 * jid) - toEigen(uj->axis)).norm(), kTol) << name;
      // Joint at the body origin; body placed at the URDF joint origin; parent bodies match.
      const int body = mj_->jnt_bodyid[jid];
      EXPECT_EQ(std::string(mj_id2name(mj_, mjOBJ_BODY, body)), uj->child_link_name);
      EXPECT_EQ(std::string(mj_id2name(mj_, mjOBJ_BODY, mj_->body_parentid[body])), uj->parent_link_name);
      EXPECT_LT(mjVec(mj_->jnt_pos + 3 * jid).norm(), kTol) << name;
      EXPECT_LT((mjVec(mj_->body_pos + 3 * body) - toEigen(uj->parent_to_joint_origin_transform.position)).norm(),
                kTol)
          << name;
      EXPECT_TRUE(mj_->jnt_limited[jid]) << name;
      EXPECT_NEAR(mj_->jnt_range[2 * jid], uj->limits->lower, kTol) << name;
      EXPECT_NEAR(mj_->jnt_range[2 * jid + 1], uj->limits->upper, kTol) << name;
      const int dof = mj_->jnt_dofadr[jid];
      EXPECT_EQ(mj_->dof_armature[dof], kArmature) << name;
      EXPECT_EQ(mj_->dof_damping[dof], kDamping) << name;
      EXPECT_EQ(mj_->dof_frictionloss[dof], kFrictionLoss) << name;
      // Torque motor number i drives joint i, at the URDF effort limit.
      EXPECT_EQ(std::string(mj_id2name(mj_, mjOBJ_ACTUATOR, i)), name);
      EXPECT_EQ(mj_->actuator_trntype[i], mjTRN_JOINT);
      EXPECT_EQ(mj_->actuator_trnid[2 * i], jid);
      EXPECT_EQ(mj_->actuator_gear[6 * i], 1.0);
      EXPECT_EQ(mj_->actuator_gaintype[i], mjGAIN_FIXED);
      EXPECT_EQ(mj_->actuator_gainprm[mjNGAIN * i], 1.0);
      EXPECT_EQ(mj_->actuator_biastype[i], mjBIAS_NONE);
      EXPECT_TRUE(mj_->actuator_ctrllimited[i]);
      EXPECT_EQ(mj_->actuator_ctrlrange[2 * i], -uj->limits->effort);
      EXPECT_EQ(mj_->actuator_ctrlrange[2 * i + 1], uj->limits->effort);
    }
  }
}

TEST_F(ModelFilesTest, FootAndLinkPosesAgreeInKeyframeAndRandomConfigurations) {
  MjDataPtr d(mj_makeData(mj_));
  const int key = mjId(mjOBJ_KEY, "standing");
  ASSERT_GE(key, 0);

  std::vector<std::vector<double>> configs;
  configs.emplace_back(mj_->key_qpos + mj_->nq * key, mj_->key_qpos + mj_->nq * (key + 1));
  configs.emplace_back(mj_->qpos0, mj_->qpos0 + mj_->nq);
  std::mt19937 rng(20200707);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    std::vector<double> q(mj_->nq);
    for (int i = 0; i < 3; ++i) q[i] = 2.0 * uni(rng);
    Eigen::Vector4d quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    quat.normalize();
    for (int i = 0; i < 4; ++i) q[3 + i] = quat(i);
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      for (std::size_t k = 0; k < 3; ++k) {
        const auto lim = urdf_->getJoint(jointName(leg, k))->limits;
        std::uniform_real_distribution<double> inRange(lim->lower, lim->upper);
        q[7 + 3 * leg + k] = inRange(rng);
      }
    }
    configs.push_back(q);
  }

  double worstFoot = 0.0;
  for (const auto& q : configs) {
    std::copy(q.begin(), q.end(), d->qpos);
    mj_kinematics(mj_, d.get());
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      // FOOT point: URDF FOOT frame origin vs MJCF site <LEG>_FOOT.
      const Frame T_WF = urdfLinkPose(*urdf_, linkName(leg, "FOOT"), q.data());
      const int site = mjId(mjOBJ_SITE, linkName(leg, "FOOT"));
      ASSERT_GE(site, 0);
      const double e = (T_WF.translation() - mjVec(d->site_xpos + 3 * site)).norm();
      worstFoot = std::max(worstFoot, e);
      EXPECT_LT(e, kTol) << linkName(leg, "FOOT");
      // Foot contact sphere: URDF collision on FOOT vs MJCF geom <LEG>_foot.
      const auto& col = *urdf_->getLink(linkName(leg, "FOOT"))->collision_array.front();
      const Vector3d p_WS = T_WF * toEigen(col.origin.position);
      const int geom = mjId(mjOBJ_GEOM, std::string(kLegNames[leg]) + "_foot");
      ASSERT_GE(geom, 0);
      EXPECT_LT((p_WS - mjVec(d->geom_xpos + 3 * geom)).norm(), kTol);
      EXPECT_EQ(mj_->geom_size[3 * geom], kFootRadius);
      // Every moving link frame: position and orientation.
      for (const char* part : {"HIP", "THIGH", "SHANK"}) {
        const Frame T = urdfLinkPose(*urdf_, linkName(leg, part), q.data());
        const int b = mjId(mjOBJ_BODY, linkName(leg, part));
        EXPECT_LT((T.translation() - mjVec(d->xpos + 3 * b)).norm(), kTol) << linkName(leg, part);
        EXPECT_LT(maxAbs(T.linear() - mjMat(d->xmat + 9 * b)), kTol) << linkName(leg, part);
      }
    }
  }
  expectNoMujocoWarnings(d.get());
  RecordProperty("worst_foot_error_m", sci(worstFoot));
}

TEST_F(ModelFilesTest, StandingKeyframeTouchesGroundAndSensorsArePlaced) {
  const int key = mjId(mjOBJ_KEY, "standing");
  ASSERT_GE(key, 0);
  const mjtNum* kq = mj_->key_qpos + mj_->nq * key;
  EXPECT_EQ(kq[0], 0.0);
  EXPECT_EQ(kq[1], 0.0);
  const std::array<double, 4> level = {1, 0, 0, 0};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(kq[3 + i], level[i]);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const double s = (leg < 2) ? 1.0 : -1.0;  // front +, hind -
    EXPECT_EQ(kq[7 + 3 * leg + 0], 0.0);
    EXPECT_EQ(kq[7 + 3 * leg + 1], s * 0.6);
    EXPECT_EQ(kq[7 + 3 * leg + 2], -s * 0.9);
  }
  // Lowest point of every foot sphere exactly on z = 0, computed from the URDF.
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const Frame T_WF = urdfLinkPose(*urdf_, linkName(leg, "FOOT"), kq);
    const Vector3d p_WS = T_WF * Vector3d(0, 0, kFootSphereOffsetZ);
    EXPECT_NEAR(p_WS.z() - kFootRadius, 0.0, kTol) << kLegNames[leg];
  }
  // Touch-down height for this pose (derived from §1.2 offsets, same method as §4.4 of the parameters file).
  EXPECT_NEAR(kq[2], 0.54061, 1e-5);

  MjDataPtr d(mj_makeData(mj_));
  mj_resetDataKeyframe(mj_, d.get(), key);
  mj_kinematics(mj_, d.get());
  mj_camlight(mj_, d.get());
  const Vector3d p_WB = mjVec(d->xpos + 3 * mjId(mjOBJ_BODY, "base"));
  // Depth camera: §4.5 position, viewing direction (-z of the MuJoCo camera) 30 deg below forward, +y up.
  const int cam = mjId(mjOBJ_CAMERA, "depth_camera");
  ASSERT_GE(cam, 0);
  EXPECT_EQ(mj_->cam_bodyid[cam], mjId(mjOBJ_BODY, "base"));
  EXPECT_NEAR(mj_->cam_fovy[cam], 58.0, 1e-12);
  EXPECT_LT((mjVec(d->cam_xpos + 3 * cam) - p_WB - Vector3d(0.48373, 0.0175, -0.04195)).norm(), 1e-12);
  const Matrix3d R_WC = mjMat(d->cam_xmat + 9 * cam);
  const double deg30 = M_PI / 6.0;
  EXPECT_LT((-R_WC.col(2) - Vector3d(std::cos(deg30), 0, -std::sin(deg30))).norm(), 1e-12);
  EXPECT_LT((R_WC.col(0) - Vector3d(0, -1, 0)).norm(), 1e-12);
  const int imu = mjId(mjOBJ_SITE, "imu");
  ASSERT_GE(imu, 0);
  EXPECT_LT((mjVec(d->site_xpos + 3 * imu) - p_WB - Vector3d(0.2488, 0.00835, 0.04628)).norm(), 1e-12);
  EXPECT_LT(maxAbs(mjMat(d->site_xmat + 9 * imu) - Matrix3d::Identity()), 1e-12);
  // Simulation settings relied on by the simulator and the depth renderer.
  EXPECT_EQ(mj_->opt.timestep, 0.001);
  EXPECT_EQ(mj_->vis.global.offwidth, 848);
  EXPECT_EQ(mj_->vis.global.offheight, 480);
  EXPECT_EQ(mj_->vis.quality.offsamples, 0);
  // No floor in the robot file.
  for (int g = 0; g < mj_->ngeom; ++g) EXPECT_NE(mj_->geom_bodyid[g], 0) << "world geom in the robot file";
  expectNoMujocoWarnings(d.get());
}

// The parameters file also lists figures its author derived with separate scripts from the original S1
// files (zero-configuration positions, touch-down heights of published poses, reach, principal moments).
// Our files must reproduce them to their printed precision: this catches transcription errors that
// URDF/MJCF agreement alone cannot, since both files carry the same numbers.
TEST_F(ModelFilesTest, ReproducesDerivedFiguresOfTheParametersFile) {
  constexpr double kPrinted = 6e-6;  // figures printed with 5 decimals
  std::array<double, 19> q{};
  q[3] = 1.0;  // base at the origin, level
  const auto pos = [&](std::size_t leg, const char* part) {
    return urdfLinkPose(*urdf_, linkName(leg, part), q.data()).translation();
  };
  const auto sphereCentre = [&](std::size_t leg) {
    return urdfLinkPose(*urdf_, linkName(leg, "FOOT"), q.data()) * Vector3d(0, 0, kFootSphereOffsetZ);
  };
  const auto setPose = [&](const std::array<double, 4>& haa, double hfeFront, double kfeFront) {
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      const double s = leg < 2 ? 1.0 : -1.0;
      q[7 + 3 * leg] = haa[leg];
      q[8 + 3 * leg] = s * hfeFront;
      q[9 + 3 * leg] = s * kfeFront;
    }
  };
  const auto touchDownHeight = [&]() {
    double lowest = 0.0;
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) lowest = std::min(lowest, sphereCentre(leg).z() - kFootRadius);
    return -lowest;
  };

  // §1.4, zero configuration (LF row; other legs mirrored by the signs of x and y).
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const Vector3d m(leg < 2 ? 1.0 : -1.0, isLeftLeg(leg) ? 1.0 : -1.0, 1.0);
    EXPECT_LT((pos(leg, "HIP") - Vector3d(0.2999, 0.104, 0).cwiseProduct(m)).norm(), kPrinted);
    EXPECT_LT((pos(leg, "THIGH") - Vector3d(0.3598, 0.18781, 0).cwiseProduct(m)).norm(), kPrinted);
    EXPECT_LT((pos(leg, "SHANK") - Vector3d(0.3598, 0.28811, -0.285).cwiseProduct(m)).norm(), kPrinted);
    EXPECT_LT((pos(leg, "FOOT") - Vector3d(0.44775, 0.30116, -0.62297).cwiseProduct(m)).norm(), kPrinted);
    EXPECT_LT((sphereCentre(leg) - Vector3d(0.44775, 0.30116, -0.60047).cwiseProduct(m)).norm(), kPrinted);
  }
  EXPECT_NEAR(touchDownHeight(), 0.63047, kPrinted);

  // §4.4, touch-down heights and FOOT (x, y) of published standing poses.
  struct Pose {
    std::array<double, 4> haa;
    double hfe, kfe, height, footX, footY;
  };
  const std::array<Pose, 3> poses = {{
      {{0, 0, 0, 0}, 0.5236, -0.7854, 0.55877, 0.38973, 0.30116},      // S2 mjx keyframe
      {{0, 0, 0, 0}, 0.4, -0.8, 0.54882, 0.46143, 0.30116},            // S4 / S5 default pose
      {{-0.1, 0.1, -0.1, 0.1}, 0.7, -1.0, 0.54059, 0.36010, 0.24877},  // S3 SRDF "standing"
  }};
  for (const Pose& p : poses) {
    setPose(p.haa, p.hfe, p.kfe);
    EXPECT_NEAR(touchDownHeight(), p.height, kPrinted) << "HFE " << p.hfe;
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      const Vector3d f = pos(leg, "FOOT");
      EXPECT_NEAR(std::abs(f.x()), p.footX, kPrinted) << "HFE " << p.hfe << " " << kLegNames[leg];
      EXPECT_NEAR(std::abs(f.y()), p.footY, kPrinted) << "HFE " << p.hfe << " " << kLegNames[leg];
    }
  }

  // §4.3, fully stretched leg (KFE = ±0.25458, HFE = 0): FOOT straight below the HFE, 0.64428 from it in
  // 3D, and the sphere's lowest point 0.64245 below it.
  setPose({0, 0, 0, 0}, 0.0, 0.25458);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const Vector3d hfe = pos(leg, "THIGH");
    const Vector3d foot = pos(leg, "FOOT");
    EXPECT_NEAR(foot.x() - hfe.x(), 0.0, kPrinted) << kLegNames[leg];
    EXPECT_NEAR((foot - hfe).norm(), 0.64428, kPrinted) << kLegNames[leg];
    EXPECT_NEAR(hfe.z() - (sphereCentre(leg).z() - kFootRadius), 0.64245, kPrinted) << kLegNames[leg];
  }

  // §2.1, one leg weighs 6.44042 kg, and the principal moments of each lumped body (printed with
  // 6 decimals, computed from S1's unrounded data; our tensors carry the 6-decimal table values).
  const std::array<std::array<double, 3>, 3> principalLF = {{{0.003291, 0.004919, 0.005857},
                                                             {0.004185, 0.029894, 0.030250},
                                                             {0.001119, 0.009238, 0.010164}}};
  const std::array<const char*, 3> parts = {"HIP", "THIGH", "SHANK"};
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    double legMass = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& in = *urdf_->getLink(linkName(leg, parts[k]))->inertial;
      legMass += in.mass;
      const Vector3d pm = Eigen::SelfAdjointEigenSolver<Matrix3d>(urdfInertiaInLink(in)).eigenvalues();
      for (int i = 0; i < 3; ++i) {
        // The RF/LH hips and thighs differ from LF/RH by at most 2e-6 in the table.
        EXPECT_NEAR(pm(i), principalLF[k][i], 3e-6) << linkName(leg, parts[k]) << " moment " << i;
      }
    }
    EXPECT_NEAR(legMass, 6.44042, kTol) << kLegNames[leg];
  }
}

// MuJoCo's URDF importer is a second, independent reader of the URDF: it must load the file (with the
// <mujoco> extension block) and produce the same inertials, joints and foot positions as the MJCF.
TEST_F(ModelFilesTest, MujocoReadsTheUrdfToTheSameModel) {
  MjModelPtr mu = loadMujoco(kUrdfPath);
  ASSERT_NE(mu, nullptr);
  // The URDF has no floating joint: MuJoCo welds the root link to the world.
  ASSERT_EQ(mu->nq, static_cast<int>(kNumJoints));
  for (int b = 1; b < mj_->nbody; ++b) {
    const char* name = mj_id2name(mj_, mjOBJ_BODY, b);
    const int ub = mj_name2id(mu.get(), mjOBJ_BODY, name);
    ASSERT_GE(ub, 0) << name;
    EXPECT_NEAR(mu->body_mass[ub], mj_->body_mass[b], kTol) << name;
    EXPECT_LT((mjVec(mu->body_ipos + 3 * ub) - mjVec(mj_->body_ipos + 3 * b)).norm(), kTol) << name;
    // Same numbers through the same MuJoCo compiler path: identical to rounding.
    EXPECT_LT(maxAbs(mjInertiaInBody(mu.get(), ub) - mjInertiaInBody(mj_, b)), 1e-15) << name;
  }
  double total = 0.0;
  for (int b = 0; b < mu->nbody; ++b) total += mu->body_mass[b];
  EXPECT_NEAR(total, kTotalMass, 1e-4);
  for (int j = 1; j < mj_->njnt; ++j) {
    const char* name = mj_id2name(mj_, mjOBJ_JOINT, j);
    const int uj = mj_name2id(mu.get(), mjOBJ_JOINT, name);
    ASSERT_GE(uj, 0) << name;
    EXPECT_EQ(mu->jnt_qposadr[uj], mj_->jnt_qposadr[j] - 7) << name;
    EXPECT_LT((mjVec(mu->jnt_axis + 3 * uj) - mjVec(mj_->jnt_axis + 3 * j)).norm(), kTol) << name;
    EXPECT_NEAR(mu->jnt_range[2 * uj], mj_->jnt_range[2 * j], kTol) << name;
    EXPECT_NEAR(mu->jnt_range[2 * uj + 1], mj_->jnt_range[2 * j + 1], kTol) << name;
  }
  // FOOT bodies of the URDF import vs FOOT sites of the MJCF, base at the world origin.
  MjDataPtr du(mj_makeData(mu.get()));
  MjDataPtr d(mj_makeData(mj_));
  std::mt19937 rng(7);
  for (int n = 0; n < 50; ++n) {
    d->qpos[0] = d->qpos[1] = d->qpos[2] = 0.0;
    d->qpos[3] = 1.0;
    d->qpos[4] = d->qpos[5] = d->qpos[6] = 0.0;
    for (int j = 1; j < mj_->njnt; ++j) {
      std::uniform_real_distribution<double> inRange(mj_->jnt_range[2 * j], mj_->jnt_range[2 * j + 1]);
      d->qpos[mj_->jnt_qposadr[j]] = du->qpos[mj_->jnt_qposadr[j] - 7] = inRange(rng);
    }
    mj_kinematics(mj_, d.get());
    mj_kinematics(mu.get(), du.get());
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      const int ub = mj_name2id(mu.get(), mjOBJ_BODY, linkName(leg, "FOOT").c_str());
      ASSERT_GE(ub, 0);
      const int site = mjId(mjOBJ_SITE, linkName(leg, "FOOT"));
      EXPECT_LT((mjVec(du->xpos + 3 * ub) - mjVec(d->site_xpos + 3 * site)).norm(), kTol);
    }
  }
  expectNoMujocoWarnings(du.get());
  expectNoMujocoWarnings(d.get());
}

// Physical check: from the standing keyframe on the flat scene, a joint PD on the keyframe angles holds
// the robot for 2 s; only the foot spheres touch anything; at rest the feet carry the weight.
TEST(ModelFilesSimulation, StandsOnFlatGroundUnderJointPd) {
  MjModelPtr m = loadMujoco(kScenePath);
  ASSERT_NE(m, nullptr);
  MjDataPtr d(mj_makeData(m.get()));
  const int key = mj_name2id(m.get(), mjOBJ_KEY, "standing");
  ASSERT_GE(key, 0);
  mj_resetDataKeyframe(m.get(), d.get(), key);
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  std::array<int, kNumLegs> feet{};
  std::array<int, kNumLegs> footSites{};
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    feet[leg] = mj_name2id(m.get(), mjOBJ_GEOM, (std::string(kLegNames[leg]) + "_foot").c_str());
    footSites[leg] = mj_name2id(m.get(), mjOBJ_SITE, linkName(leg, "FOOT").c_str());
    ASSERT_GE(feet[leg], 0);
    ASSERT_GE(footSites[leg], 0);
  }
  const auto isFoot = [&](int g) { return std::find(feet.begin(), feet.end(), g) != feet.end(); };

  const double kp = 400.0;  // N m/rad
  const double kd = 10.0;   // N m s/rad
  const std::vector<double> qRef(m->key_qpos + m->nq * key + 7, m->key_qpos + m->nq * (key + 1));
  const double z0 = d->qpos[2];
  mj_kinematics(m.get(), d.get());
  std::array<Vector3d, kNumLegs> p_WF0;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) p_WF0[leg] = mjVec(d->site_xpos + 3 * footSites[leg]);

  double zMin = z0, zMax = z0;
  int nonFootContacts = 0;
  const int steps = static_cast<int>(std::lround(2.0 / m->opt.timestep));
  for (int s = 0; s < steps; ++s) {
    for (int i = 0; i < m->nu; ++i) {
      d->ctrl[i] = kp * (qRef[i] - d->qpos[7 + i]) - kd * d->qvel[6 + i];
    }
    mj_step(m.get(), d.get());
    zMin = std::min(zMin, d->qpos[2]);
    zMax = std::max(zMax, d->qpos[2]);
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const bool footFloor = (isFoot(con.geom1) && con.geom2 == floor) || (isFoot(con.geom2) && con.geom1 == floor);
      if (!footFloor) {
        ++nonFootContacts;
        ADD_FAILURE() << "step " << s << ": contact between " << mj_id2name(m.get(), mjOBJ_GEOM, con.geom1)
                      << " and " << mj_id2name(m.get(), mjOBJ_GEOM, con.geom2);
        if (nonFootContacts > 5) return;
      }
    }
  }
  EXPECT_EQ(nonFootContacts, 0);
  // Base height stays within 3 cm of the keyframe height (rubber feet compress, knees yield under kp).
  EXPECT_GT(zMin, z0 - 0.03);
  EXPECT_LT(zMax, z0 + 0.01);
  // Base stays level and in place, feet do not slide.
  const Quaterniond q_WB(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  EXPECT_LT(Eigen::AngleAxisd(q_WB).angle(), 0.01);
  EXPECT_LT(std::hypot(d->qpos[0], d->qpos[1]), 0.005);
  mj_kinematics(m.get(), d.get());
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const Vector3d p = mjVec(d->site_xpos + 3 * footSites[leg]);
    EXPECT_LT((p - p_WF0[leg]).head<2>().norm(), 0.005) << kLegNames[leg];
  }
  // At rest (after 2 s), the four feet carry the robot's weight.
  EXPECT_LT(Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv).norm(), 1e-2);
  mj_forward(m.get(), d.get());
  double fz = 0.0;
  std::array<bool, kNumLegs> touching{};
  for (int c = 0; c < d->ncon; ++c) {
    mjtNum f[6];
    mj_contactForce(m.get(), d.get(), c, f);
    // Contact frame: first axis is the normal; world z component of the normal force.
    fz += f[0] * d->contact[c].frame[2];
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      if (d->contact[c].geom1 == feet[leg] || d->contact[c].geom2 == feet[leg]) touching[leg] = true;
    }
  }
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(touching[leg]) << kLegNames[leg];
  double mass = 0.0;
  for (int b = 0; b < m->nbody; ++b) mass += m->body_mass[b];
  const double weight = mass * -m->opt.gravity[2];
  EXPECT_NEAR(std::abs(fz), weight, 0.01 * weight);
  RecordProperty("base_z_min", sci(zMin));
  RecordProperty("vertical_contact_force_N", sci(std::abs(fz)));
  RecordProperty("weight_N", sci(weight));
  RecordProperty("base_z_final", sci(d->qpos[2]));
  expectNoMujocoWarnings(d.get());
}

}  // namespace
