// RobotModel: URDF loading and validation (every error message), lumping of fixed links, finite-difference
// checks of every Jacobian and of J̇·v, dynamics identities (rnea = M a + h, energy balance, momentum
// conservation in free fall) and the no-allocation guarantee of every hot call.
// The MuJoCo cross-check lives in robot_model_mujoco_test.cpp.
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/model/robot_model.hpp"
#include "perceptive/model/sincos.hpp"
#include "robot_model_test_urdf.hpp"

namespace perceptive {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

const std::string kAnymalUrdf = std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/anymal_c.urdf";
const double kSqrtEps = std::sqrt(std::numeric_limits<double>::epsilon());

// q ⊕ δ: base position += δ_lin (world), quat ← quat ⊗ exp(δ_ang) (base frame), joints += δ_j.
Vector19d integrate(const Vector19d& q, const Vector18d& dq) {
  Vector19d out = q;
  out.head<3>() += dq.head<3>();
  const Eigen::Quaterniond quat(q[3], q[4], q[5], q[6]);
  const Vector3d w = dq.segment<3>(3);
  const double angle = w.norm();
  const Eigen::Quaterniond dquat =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond r = (quat * dquat).normalized();
  out[3] = r.w();
  out[4] = r.x();
  out[5] = r.y();
  out[6] = r.z();
  out.tail<12>() += dq.tail<12>();
  return out;
}

Vector3d rotationLog(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct Sampler {
  std::mt19937 rng{12345};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  Vector19d q() {
    Vector19d x;
    for (int i = 0; i < 3; ++i) x[i] = u(rng);
    Eigen::Vector4d quat(u(rng), u(rng), u(rng), u(rng));
    x.segment<4>(3) = quat.normalized();
    for (int i = 7; i < 19; ++i) x[i] = M_PI * u(rng);
    return x;
  }
  Vector18d v(double scale = 2.0) {
    Vector18d x;
    for (int i = 0; i < 18; ++i) x[i] = scale * u(rng);
    return x;
  }
};

class RobotModelTest : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::fromUrdfString(test::makeTestUrdf(), "asymmetric.urdf");
};

RobotModel loadString(const std::string& xml) { return RobotModel::fromUrdfString(xml, "mutated.urdf"); }

// Loads `xml` and expects a ModelError whose message holds every one of `parts`.
void expectModelError(const std::string& xml, std::initializer_list<std::string> parts) {
  try {
    loadString(xml);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("mutated.urdf: ", 0), 0u) << what;
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "missing '" << p << "' in: " << what;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Loading

TEST_F(RobotModelTest, MassesNamesLimitsAndGeometryComeFromTheUrdf) {
  // Sum of every <mass> written by makeTestUrdf (payload and LF_KFE_DRIVE are lumped, FOOTs massless).
  double expected_total = 20.3 + 3.2 + 2.04;
  for (int l = 0; l < 4; ++l) expected_total += (2.7 + 0.05 * l) + (3.07 - 0.03 * l) + (0.588 + 0.02 * l);
  EXPECT_NEAR(model.totalMass(), expected_total, 1e-12);
  EXPECT_EQ(model.bodyName(kBaseBody), "base");
  EXPECT_EQ(model.bodyName(bodyIndex(Leg::RH, 2)), "RH_SHANK");
  EXPECT_EQ(model.jointName(jointIndex(Leg::LH, 1)), "LH_HFE");
  EXPECT_NEAR(model.bodyInertia(bodyIndex(Leg::RF, 0)).mass, 2.75, 1e-12);
  EXPECT_NEAR(model.bodyInertia(bodyIndex(Leg::LF, 1)).mass, 3.07 + 2.04, 1e-12);

  const JointLimits& lim = model.jointLimits(jointIndex(Leg::LH, 0));  // d = 0.02
  EXPECT_DOUBLE_EQ(lim.lower, -0.74);
  EXPECT_DOUBLE_EQ(lim.upper, 0.51);
  EXPECT_DOUBLE_EQ(lim.velocity, 7.5);
  EXPECT_DOUBLE_EQ(lim.effort, 80.0);

  const LegGeometry& rh = model.legGeometry(Leg::RH);  // sx = −1, sy = −1, d = 0.03
  EXPECT_TRUE(rh.p_B_HAA.isApprox(Vector3d(-0.3 + 0.03, -0.104 - 0.009, 0.006), 1e-14));
  EXPECT_TRUE(rh.p_HAA_HFE.isApprox(Vector3d(-0.06 - 0.015, -0.084 + 0.03, 0.009), 1e-14));
  EXPECT_TRUE(rh.p_HFE_KFE.isApprox(Vector3d(0.006, -0.1003 - 0.03, -0.285 - 0.015), 1e-14));
  EXPECT_TRUE(rh.p_KFE_FOOT.isApprox(Vector3d(-0.088 + 0.015, -0.013 + 0.006, -0.338 - 0.03), 1e-14));
  EXPECT_DOUBLE_EQ(rh.q_min[2], -9.42478 + 0.03);
  EXPECT_DOUBLE_EQ(rh.q_max[1], 9.42478);
}

TEST_F(RobotModelTest, FixedLinksAreLumpedWithParallelAxisTheorem) {
  // Base + payload (rotated fixed joint, rotated inertial origin), computed here independently.
  const Matrix3d R_jp = test::rpyToMatrix(0.3, 0.2, -0.1);
  const Matrix3d R_pi = test::rpyToMatrix(0.2, 0.0, 0.1);
  const Vector3d c_base(0.011, -0.007, 0.021);
  const Vector3d c_pay = Vector3d(-0.1, 0.02, 0.08) + R_jp * Vector3d(0.02, -0.01, 0.03);
  const double m1 = 20.3, m2 = 3.2;
  const Vector3d com = (m1 * c_base + m2 * c_pay) / (m1 + m2);
  auto tensor = [](const Vector3d& principal, const Vector3d& rpy) {
    const Matrix3d R = test::rpyToMatrix(rpy.x(), rpy.y(), rpy.z());
    return Matrix3d(R * principal.asDiagonal() * R.transpose());
  };
  auto steiner = [](double m, const Vector3d& d) {
    return Matrix3d(m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  const Matrix3d I_base = tensor(Vector3d(0.35, 1.1, 1.25), Vector3d(0.1, -0.05, 0.2));
  const Matrix3d I_pay = (R_jp * R_pi) * tensor(Vector3d(0.02, 0.03, 0.04), Vector3d(0.5, 0.1, -0.3)) *
                         (R_jp * R_pi).transpose();
  const Matrix3d expected = I_base + steiner(m1, c_base - com) + I_pay + steiner(m2, c_pay - com);
  const BodyInertia& base = model.bodyInertia(kBaseBody);
  EXPECT_NEAR(base.mass, m1 + m2, 1e-12);
  EXPECT_LT((base.com - com).norm(), 1e-15);
  EXPECT_LT((base.inertia - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(RobotModelAnymal, ProjectUrdfMatchesParameterTables) {
  const RobotModel m = RobotModel::fromUrdfFile(kAnymalUrdf);
  // anymal_c_parameters.md §2.3: S1 total 52.13485 = base 26.37317 + 4 × 6.44042.
  EXPECT_NEAR(m.totalMass(), 52.13485, 5e-5);
  EXPECT_NEAR(m.bodyInertia(kBaseBody).mass, 26.37317, 1e-9);
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Leg leg = static_cast<Leg>(l);
    const double sx = isFront(leg) ? 1.0 : -1.0;
    const double sy = isLeft(leg) ? 1.0 : -1.0;
    const LegGeometry& g = m.legGeometry(leg);  // §1.2
    EXPECT_TRUE(g.p_B_HAA.isApprox(Vector3d(sx * 0.2999, sy * 0.104, 0), 1e-12)) << l;
    EXPECT_TRUE(g.p_HAA_HFE.isApprox(Vector3d(sx * 0.0599, sy * 0.08381, 0), 1e-12)) << l;
    EXPECT_TRUE(g.p_HFE_KFE.isApprox(Vector3d(0, sy * 0.1003, -0.285), 1e-12)) << l;
    EXPECT_TRUE(g.p_KFE_FOOT.isApprox(Vector3d(sx * 0.08795, sy * 0.01305, -0.33797), 1e-12)) << l;
    EXPECT_NEAR(m.bodyInertia(bodyIndex(leg, 0)).mass + m.bodyInertia(bodyIndex(leg, 1)).mass +
                    m.bodyInertia(bodyIndex(leg, 2)).mass,
                6.44042, 1e-9);
    EXPECT_DOUBLE_EQ(m.jointLimits(jointIndex(leg, 0)).effort, 80.0);
    EXPECT_DOUBLE_EQ(m.jointLimits(jointIndex(leg, 2)).velocity, 7.5);
  }
  // §4.4: at q = 0 the feet are at (±0.44775, ±0.30116).
  RobotData d(m);
  forwardKinematics(m, d, m.neutralConfiguration());
  EXPECT_NEAR(d.p_WF[index(Leg::RH)].x(), -0.44775, 1e-5);
  EXPECT_NEAR(d.p_WF[index(Leg::RH)].y(), -0.30116, 1e-5);
  EXPECT_NEAR(d.p_WF[index(Leg::LF)].z(), -0.285 - 0.33797, 1e-12);
}

// A capsule's segment is a–b in either order.
bool sameSegment(const ShankCapsule& c, const Vector3d& a, const Vector3d& b) {
  return ((c.a - a).norm() < 1e-9 && (c.b - b).norm() < 1e-9) || ((c.a - b).norm() < 1e-9 && (c.b - a).norm() < 1e-9);
}

// The shank's collision model (LegGeometry::shank_capsules) from the URDF's <collision> shapes of the
// shank link, the foot's sphere excluded: the KFE flange (cylinder r 0.06 along y), the link box (along x,
// its cross-section's half-diagonal as radius) and the adapter (cylinder r 0.0175 down to the foot).
TEST(RobotModelAnymal, ShankCapsulesBoundTheCollisionShapesOfTheShank) {
  const RobotModel m = RobotModel::fromUrdfFile(kAnymalUrdf);
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Leg leg = static_cast<Leg>(l);
    const double sx = isFront(leg) ? 1.0 : -1.0;
    const double sy = isLeft(leg) ? 1.0 : -1.0;
    const LegGeometry& g = m.legGeometry(leg);
    ASSERT_EQ(g.num_shank_capsules, 3u) << l;
    const ShankCapsule &flange = g.shank_capsules[0], &link = g.shank_capsules[1], &adapter = g.shank_capsules[2];
    EXPECT_TRUE(sameSegment(flange, Vector3d(0, 0, 0), Vector3d(0, sy * 0.04, 0))) << l;
    EXPECT_DOUBLE_EQ(flange.radius, 0.06);
    EXPECT_TRUE(sameSegment(link, Vector3d(0, sy * 0.02, 0), Vector3d(sx * 0.115, sy * 0.02, 0))) << l;
    EXPECT_NEAR(link.radius, std::hypot(0.02, 0.03375), 1e-12);
    EXPECT_TRUE(sameSegment(adapter, Vector3d(sx * 0.08795, sy * 0.01305, -0.168985 + 0.141252),
                            Vector3d(sx * 0.08795, sy * 0.01305, -0.168985 - 0.141252)))
        << l;
    EXPECT_DOUBLE_EQ(adapter.radius, 0.0175);
    // The adapter ends 2.8 cm above the foot point, straight above it.
    EXPECT_NEAR((adapter.b - g.p_KFE_FOOT).head<2>().norm() + (adapter.a - g.p_KFE_FOOT).head<2>().norm(), 0.0, 1e-9);
  }
}

// The thigh's, the same way (the mapper rejects depth points on them): the HFE flange (cylinder r 0.065
// along y), the link box (along z) and the KFE drive (cylinder r 0.05 along y at the knee).
TEST(RobotModelAnymal, ThighCapsulesBoundTheCollisionShapesOfTheThigh) {
  const RobotModel m = RobotModel::fromUrdfFile(kAnymalUrdf);
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Leg leg = static_cast<Leg>(l);
    const double sy = isLeft(leg) ? 1.0 : -1.0;
    const LegGeometry& g = m.legGeometry(leg);
    ASSERT_EQ(g.num_thigh_capsules, 3u) << l;
    const ShankCapsule &flange = g.thigh_capsules[0], &link = g.thigh_capsules[1], &drive = g.thigh_capsules[2];
    EXPECT_TRUE(sameSegment(flange, Vector3d(0, 0, 0), Vector3d(0, sy * 0.08, 0))) << l;
    EXPECT_DOUBLE_EQ(flange.radius, 0.065);
    EXPECT_TRUE(sameSegment(link, Vector3d(0, sy * 0.03, -0.1413135 + 0.1413135), Vector3d(0, sy * 0.03, -0.1413135 - 0.1413135)))
        << l;
    EXPECT_NEAR(link.radius, std::hypot(0.0375, 0.03), 1e-12);
    EXPECT_TRUE(sameSegment(drive, Vector3d(0, sy * 0.0303 - 0.07, -0.285), Vector3d(0, sy * 0.0303 + 0.07, -0.285))) << l;
    EXPECT_DOUBLE_EQ(drive.radius, 0.05);
    // The thigh's shapes end at the knee: its body frame's KFE joint offset lies on the drive's axis.
    EXPECT_NEAR(std::abs(g.p_HFE_KFE.z() - drive.a.z()), 0.0, 1e-9) << l;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Errors: each names the file and the problem.

TEST(RobotModelErrors, MissingFile) {
  try {
    RobotModel::fromUrdfFile("/nonexistent/robot.urdf");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/robot.urdf: cannot open URDF file for reading");
  }
}

TEST(RobotModelErrors, MalformedXml) {
  expectModelError("<robot name=\"x\"><link name=\"base\"></robot", {"not a valid URDF", "urdfdom could not parse"});
  expectModelError("", {"not a valid URDF"});
}

TEST(RobotModelErrors, WrongLegCount) {
  expectModelError(test::removeLines(test::makeTestUrdf(), "RH_"),
                   {"expected 12 movable joints", "found 9", "missing joint(s): RH_HAA RH_HFE RH_KFE"});
}

TEST(RobotModelErrors, UnknownJointName) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"LF_KFE\"", "LF_KFE", "LF_KNEE");
  expectModelError(xml, {"found 12", "unknown joint(s): LF_KNEE (revolute)", "missing joint(s): LF_KFE"});
}

TEST(RobotModelErrors, ExtraMovableJoint) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"base_to_payload\"", "type=\"fixed\"",
                                         "type=\"continuous\"");
  expectModelError(xml, {"found 13", "unknown joint(s): base_to_payload (continuous)"});
}

TEST(RobotModelErrors, WrongJointType) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"RF_HFE\"", "type=\"revolute\"",
                                         "type=\"prismatic\"");
  expectModelError(xml, {"joint RF_HFE: expected type revolute or continuous, got prismatic"});
}

TEST(RobotModelErrors, WrongAxis) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"LH_KFE\"", "xyz=\"0 1 0\"", "xyz=\"1 0 0\"");
  expectModelError(xml, {"joint LH_KFE: expected axis (0, 1, 0), got (1, 0, 0)"});
}

TEST(RobotModelErrors, RotatedJointOrigin) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"RF_HAA\"", "rpy=\"0 0 0\"", "rpy=\"0 0 0.5\"");
  expectModelError(xml, {"joint RF_HAA: expected an unrotated origin", "relative to body base",
                         "found rpy (0, 0, 0.5)"});
}

TEST(RobotModelErrors, WrongTree) {
  // HFE hung on the base instead of the hip.
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"LF_HFE\"", "<parent link=\"LF_HIP\"/>",
                                         "<parent link=\"base\"/>");
  expectModelError(xml, {"joint LF_HFE: expected its parent link to be (rigidly attached to) the child link of LF_HAA",
                         "found link base"});
}

TEST(RobotModelErrors, NegativeMass) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"RF_THIGH\"", "mass value=\"", "mass value=\"-");
  expectModelError(xml, {"link RF_THIGH: expected a finite mass >= 0", "got mass -3.04"});
}

// Replaces the <link> line named `name` by `replacement`.
std::string replaceLink(const std::string& name, const std::string& replacement) {
  const std::string xml = test::removeLines(test::makeTestUrdf(), "<link name=\"" + name + "\">");
  return test::editLine(xml, "</robot>", "</robot>", replacement + "\n</robot>");
}

TEST(RobotModelErrors, ZeroMassMovingBody) {
  const std::string xml = replaceLink("LH_SHANK",
      "<link name=\"LH_SHANK\"><inertial><mass value=\"0\"/>"
      "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>");
  expectModelError(xml, {"body LH_SHANK (links: LH_FOOT, LH_SHANK): expected a total mass > 0, got 0"});
}

TEST(RobotModelErrors, ZeroMassWithInertia) {
  const std::string xml = replaceLink("LH_SHANK",
      "<link name=\"LH_SHANK\"><inertial><mass value=\"0\"/>"
      "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>");
  expectModelError(xml, {"link LH_SHANK: mass 0 with a non-zero inertia tensor"});
}

TEST(RobotModelErrors, NonPositiveDefiniteInertia) {
  // the singular all-0.001 tensor of ANYmal's hatch (anymal_c_parameters.md §2.2)
  const std::string xml = replaceLink("RH_HIP",
      "<link name=\"RH_HIP\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"2\"/>"
      "<inertia ixx=\"0.001\" ixy=\"0.001\" ixz=\"0.001\" iyy=\"0.001\" iyz=\"0.001\" izz=\"0.001\"/>"
      "</inertial></link>");
  expectModelError(xml, {"link RH_HIP: inertia tensor is not positive definite (eigenvalues"});
}

TEST(RobotModelErrors, MissingFoot) {
  const std::string xml = test::removeLines(test::makeTestUrdf(), "LH_FOOT");
  expectModelError(xml, {"link LH_FOOT not found"});
}

TEST(RobotModelErrors, FootOnWrongBody) {
  const std::string xml = test::editLine(test::makeTestUrdf(), "name=\"RF_FOOT_FIXED\"", "<parent link=\"RF_SHANK\"/>",
                                         "<parent link=\"RF_THIGH\"/>");
  expectModelError(xml, {"link RF_FOOT: expected it rigidly attached (fixed joints) to RF_SHANK",
                         "found it on body RF_THIGH"});
}

TEST(RobotModelErrors, BadOptions) {
  RobotModelOptions opt;
  opt.armature = -0.01;
  try {
    RobotModel::fromUrdfString(test::makeTestUrdf(), "opts.urdf", opt);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("opts.urdf: option armature of joint LF_HAA must be finite and >= 0"),
              std::string::npos)
        << e.what();
  }
  // One bad entry among valid ones: the error names that joint.
  for (const double bad : {-1e-6, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    RobotModelOptions one;
    one.armature = JointArmature::fromPerType({0.01, 0.02, 0.03});
    one.armature[jointIndex(Leg::RH, 1)] = bad;
    try {
      RobotModel::fromUrdfString(test::makeTestUrdf(), "opts.urdf", one);
      FAIL() << "expected ModelError for " << bad;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("opts.urdf: option armature of joint RH_HFE must be finite and >= 0"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(JointArmature, PerTypeScalarAndPerJointConstruction) {
  const JointArmature per_type = JointArmature::fromPerType({0.01, 0.02, 0.03});
  for (Leg leg : {Leg::LF, Leg::RF, Leg::LH, Leg::RH}) {
    EXPECT_EQ(per_type[jointIndex(leg, 0)], 0.01);
    EXPECT_EQ(per_type[jointIndex(leg, 1)], 0.02);
    EXPECT_EQ(per_type[jointIndex(leg, 2)], 0.03);
  }
  const JointArmature scalar = 0.05;  // the former scalar option: the same on every joint
  for (std::size_t j = 0; j < kNumJoints; ++j) EXPECT_EQ(scalar[j], 0.05);
  std::array<double, kNumJoints> values{};
  for (std::size_t j = 0; j < kNumJoints; ++j) values[j] = 0.1 * static_cast<double>(j);
  EXPECT_EQ(JointArmature(values).kgm2, values);
  EXPECT_EQ(JointArmature().kgm2, (std::array<double, kNumJoints>{}));
}

// ---------------------------------------------------------------------------------------------------------
// Finite differences. Central differences with step h = 1e-6; their error is O(h²) + O(eps/h) ≈ 1e-10,
// checked against a tolerance of 20·sqrt(eps) ≈ 3e-7 relative to the largest entry.

constexpr double kStep = 1e-6;
const double kFdTol = 20.0 * kSqrtEps;

// Twist of point p_L on `body` by FD of its pose along δ = e_i: [Δp; log(ΔR)] / h, world frame.
Vector6d fdPointTwist(const RobotModel& m, RobotData& d, const Vector19d& q, const Vector18d& dir, std::size_t body,
                      const Vector3d& p_L) {
  forwardKinematics(m, d, integrate(q, kStep * dir));
  const Vector3d p_plus = d.p_WL[body] + d.R_WL[body] * p_L;
  const Matrix3d R_plus = d.R_WL[body];
  forwardKinematics(m, d, integrate(q, -kStep * dir));
  const Vector3d p_minus = d.p_WL[body] + d.R_WL[body] * p_L;
  const Matrix3d R_minus = d.R_WL[body];
  Vector6d t;
  t.head<3>() = (p_plus - p_minus) / (2 * kStep);
  t.tail<3>() = rotationLog(R_plus * R_minus.transpose()) / (2 * kStep);
  return t;
}

TEST_F(RobotModelTest, FrameJacobiansMatchFiniteDifferences) {
  Sampler s;
  RobotData d(model);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector19d q = s.q();
    for (std::size_t body = 0; body < kNumBodies; ++body) {
      const Vector3d p_L(s.u(s.rng) * 0.2, s.u(s.rng) * 0.2, s.u(s.rng) * 0.2);
      forwardKinematics(model, d, q);
      Matrix6x18d J;
      computeFrameJacobian(model, d, body, p_L, J);
      Matrix6x18d J_fd;
      for (std::size_t i = 0; i < kNv; ++i) J_fd.col(i) = fdPointTwist(model, d, q, Vector18d::Unit(i), body, p_L);
      const double err = (J - J_fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      ASSERT_LT(err, kFdTol) << "body " << body << "\nJ=\n" << J << "\nJ_fd=\n" << J_fd;
    }
  }
  std::cout << "[ frame Jacobian vs FD ] worst relative error " << worst << "\n";
}

TEST_F(RobotModelTest, FootJacobiansEqualFrameJacobiansAtFootAndMatchFd) {
  Sampler s;
  RobotData d(model);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector19d q = s.q();
    forwardKinematics(model, d, q);
    computeFootJacobians(model, d);
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      const Leg leg = static_cast<Leg>(l);
      Matrix6x18d J;
      computeFrameJacobian(model, d, bodyIndex(leg, 2), model.footOffset(leg), J);
      EXPECT_LT((J - d.J_WF[l]).cwiseAbs().maxCoeff(), 1e-15);
      // the foot point itself, from p_WF
      Matrix6x18d J_fd;
      for (std::size_t i = 0; i < kNv; ++i) {
        forwardKinematics(model, d, integrate(q, kStep * Vector18d::Unit(i)));
        const Vector3d p_plus = d.p_WF[l];
        forwardKinematics(model, d, integrate(q, -kStep * Vector18d::Unit(i)));
        J_fd.block<3, 1>(0, i) = (p_plus - d.p_WF[l]) / (2 * kStep);
      }
      forwardKinematics(model, d, q);
      computeFootJacobians(model, d);
      EXPECT_LT((d.J_WF[l].topRows<3>() - J_fd.topRows<3>()).cwiseAbs().maxCoeff(), kFdTol) << l;
    }
  }
}

TEST_F(RobotModelTest, FootVelocitiesAreJacobianTimesV) {
  Sampler s;
  RobotData d(model);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    forwardKinematics(model, d, q, v);
    computeFootJacobians(model, d);
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      const Vector3d Jv = d.J_WF[l].topRows<3>() * v;
      EXPECT_LT((d.v_WF[l] - Jv).norm(), 1e-13 * (1.0 + Jv.norm()));
    }
  }
}

// J̇·v = d/dt (J(q) v) along q̇ = v with v̇ = 0, by central differences of J(q ⊕ ±h v) v.
TEST_F(RobotModelTest, JdotVMatchesFiniteDifferenceOfJv) {
  Sampler s;
  RobotData d(model);
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    computeAllTerms(model, d, q, v);
    for (std::size_t body = 0; body < kNumBodies; ++body) {
      const Vector3d p_L(0.1 * s.u(s.rng), 0.1 * s.u(s.rng), 0.1 * s.u(s.rng));
      const Vector6d dJv = frameJacobianTimeVariation(model, d, body, p_L);
      RobotData d2(model);
      Matrix6x18d Jp, Jm;
      forwardKinematics(model, d2, integrate(q, kStep * v));
      computeFrameJacobian(model, d2, body, p_L, Jp);
      forwardKinematics(model, d2, integrate(q, -kStep * v));
      computeFrameJacobian(model, d2, body, p_L, Jm);
      const Vector6d fd = (Jp * v - Jm * v) / (2 * kStep);
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      const double err = (dJv - fd).cwiseAbs().maxCoeff() / scale;
      worst = std::max(worst, err);
      ASSERT_LT(err, kFdTol) << "body " << body << "\nours " << dJv.transpose() << "\nfd   " << fd.transpose();
    }
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      const Leg leg = static_cast<Leg>(l);
      EXPECT_LT((d.dJv_WF[l] - frameJacobianTimeVariation(model, d, bodyIndex(leg, 2), model.footOffset(leg)))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-15);
    }
    // base origin: zero in the MuJoCo free-joint coordinates
    EXPECT_LT(frameJacobianTimeVariation(model, d, kBaseBody, Vector3d::Zero()).norm(), 1e-14);
  }
  std::cout << "[ J̇·v vs FD ] worst relative error " << worst << "\n";
}

TEST_F(RobotModelTest, ComJacobianMatchesFiniteDifferencesAndComVelocity) {
  Sampler s;
  RobotData d(model);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    const Matrix3x18d J = jacobianCenterOfMass(model, d, q);
    const Vector3d com_crba = d.com_W;
    EXPECT_LT((centerOfMass(model, d, q) - com_crba).norm(), 1e-14);
    Matrix3x18d J_fd;
    for (std::size_t i = 0; i < kNv; ++i) {
      const Vector3d cp = centerOfMass(model, d, integrate(q, kStep * Vector18d::Unit(i)));
      const Vector3d cm = centerOfMass(model, d, integrate(q, -kStep * Vector18d::Unit(i)));
      J_fd.col(i) = (cp - cm) / (2 * kStep);
    }
    EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), kFdTol * J.cwiseAbs().maxCoeff());
    centerOfMass(model, d, q, v);
    EXPECT_LT((d.vcom_W - J * v).norm(), 1e-13 * (1.0 + d.vcom_W.norm()));
    EXPECT_LT((d.com_W - com_crba).norm(), 1e-14);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Dynamics identities

TEST_F(RobotModelTest, MassMatrixIsSymmetricPositiveDefiniteWithArmature) {
  RobotModelOptions opt;
  opt.armature = 0.01;
  const RobotModel with_arm = RobotModel::fromUrdfString(test::makeTestUrdf(), "a.urdf", opt);
  RobotData d(model), da(with_arm);
  Sampler s;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector19d q = s.q();
    const Matrix18d M = crba(model, d, q);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(Eigen::LLT<Matrix18d>(M).info(), Eigen::Success);
    EXPECT_NEAR(M(0, 0), model.totalMass(), 1e-12);
    const Matrix18d Ma = crba(with_arm, da, q);
    Matrix18d diff = Ma - M;
    EXPECT_LT((diff.diagonal().tail<12>().array() - 0.01).abs().maxCoeff(), 1e-15);
    diff.diagonal().tail<12>().setZero();
    EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-15);
  }
}

// Distinct armatures per joint: M and the RNEA torque differ from the armature-free model exactly by each
// joint's own armature on its own diagonal entry M(6 + j, 6 + j) (times a_j), nowhere else.
TEST_F(RobotModelTest, PerJointArmatureLandsOnItsOwnDiagonalEntry) {
  RobotModelOptions opt;
  std::array<double, kNumJoints> expected{};
  for (std::size_t j = 0; j < kNumJoints; ++j) expected[j] = 0.001 * static_cast<double>(j + 1);
  opt.armature = expected;
  // and as RobotConfig gives it: one value per type, spread over the legs in jointIndex order
  RobotModelOptions per_type;
  per_type.armature = JointArmature::fromPerType({0.004, 0.02, 0.1});
  const RobotModel with_arm = RobotModel::fromUrdfString(test::makeTestUrdf(), "a.urdf", opt);
  const RobotModel with_type = RobotModel::fromUrdfString(test::makeTestUrdf(), "a.urdf", per_type);
  RobotData d(model), da(with_arm), dt(with_type);
  Sampler s;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    const Vector18d a = s.v(5.0);
    const Matrix18d M = crba(model, d, q);
    Matrix18d M_expected = M;
    Vector18d tau_expected = rnea(model, d, q, v, a);
    Matrix18d M_type_expected = M;
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      M_expected(6 + j, 6 + j) += expected[j];
      tau_expected[6 + j] += expected[j] * a[6 + j];
    }
    for (Leg leg : {Leg::LF, Leg::RF, Leg::LH, Leg::RH}) {
      M_type_expected(6 + jointIndex(leg, 0), 6 + jointIndex(leg, 0)) += 0.004;  // HAA
      M_type_expected(6 + jointIndex(leg, 1), 6 + jointIndex(leg, 1)) += 0.02;   // HFE
      M_type_expected(6 + jointIndex(leg, 2), 6 + jointIndex(leg, 2)) += 0.1;    // KFE
    }
    EXPECT_LT((crba(with_arm, da, q) - M_expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((crba(with_type, dt, q) - M_type_expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((rnea(with_arm, da, q, v, a) - tau_expected).cwiseAbs().maxCoeff(),
              1e-12 * tau_expected.cwiseAbs().maxCoeff());
  }
}

// Also: computeAllTerms, which shares the kinematics, equals the individual calls on every output.
TEST_F(RobotModelTest, RneaEqualsMassMatrixTimesAccelerationPlusBias) {
  RobotModelOptions opt;
  opt.armature = 0.01;
  opt.gravity = Vector3d(0.3, -0.2, -9.7);
  const RobotModel m = RobotModel::fromUrdfString(test::makeTestUrdf(), "a.urdf", opt);
  RobotData d(m);
  Sampler s;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    const Vector18d a = s.v(5.0);
    const Vector18d tau = rnea(m, d, q, v, a);
    const Matrix18d M = crba(m, d, q);
    const Vector18d h = nonLinearEffects(m, d, q, v);
    const Vector18d expected = M * a + h;
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
    const Vector18d g = computeGeneralizedGravity(m, d, q);
    const Vector18d h0 = nonLinearEffects(m, d, q, Vector18d::Zero());
    EXPECT_LT((g - h0).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
    // the base rows of g are the weight: force m·(−g_W) in world
    EXPECT_LT((g.head<3>() + m.totalMass() * opt.gravity).norm(), 1e-11);
    // computeAllTerms shares the kinematics and must give the same M and h
    RobotData d_all(m);
    computeAllTerms(m, d_all, q, v);
    EXPECT_LT((d_all.M - M).cwiseAbs().maxCoeff(), 1e-15 * M.cwiseAbs().maxCoeff() * 10);
    EXPECT_LT((d_all.h - h).cwiseAbs().maxCoeff(), 1e-13 * h.cwiseAbs().maxCoeff());
    RobotData d_sep(m);
    const Vector6d hG = computeCentroidalMomentum(m, d_sep, q, v);
    EXPECT_LT((d_all.h_G - hG).cwiseAbs().maxCoeff(), 1e-13 * hG.cwiseAbs().maxCoeff());
    EXPECT_LT((d_all.vcom_W - d_sep.vcom_W).norm(), 1e-14 * (1.0 + d_sep.vcom_W.norm()));
    const Matrix3x18d Jc = jacobianCenterOfMass(m, d_sep, q);
    EXPECT_LT((d_all.J_com - Jc).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((d_all.com_W - d_sep.com_W).norm(), 1e-15);
    forwardKinematics(m, d_sep, q, v);
    computeFootJacobians(m, d_sep);
    computeFootJacobiansTimeVariation(m, d_sep);
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      EXPECT_LT((d_all.J_WF[l] - d_sep.J_WF[l]).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((d_all.dJv_WF[l] - d_sep.dJv_WF[l]).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_LT((d_all.p_WF[l] - d_sep.p_WF[l]).norm(), 1e-15);
      EXPECT_LT((d_all.v_WF[l] - d_sep.v_WF[l]).norm(), 1e-14);
    }
  }
}

// Free motion (τ = 0): the total energy ½vᵀMv − m g·com is conserved, checked by central differences
// along the exact state derivative (q̇ = v, v̇ = −M⁻¹h). Tests h independently of any reference.
TEST_F(RobotModelTest, FreeMotionConservesEnergy) {
  RobotData d(model);
  Sampler s;
  double worst = 0.0;
  auto energy = [&](const Vector19d& q, const Vector18d& v) {
    const Matrix18d M = crba(model, d, q);
    return 0.5 * v.dot(M * v) - model.totalMass() * model.options().gravity.dot(d.com_W);
  };
  for (int trial = 0; trial < 30; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    const Matrix18d M = crba(model, d, q);
    const Vector18d vdot = -M.llt().solve(nonLinearEffects(model, d, q, v));
    const double h = 1e-5;
    const double dE = (energy(integrate(q, h * v), v + h * vdot) - energy(integrate(q, -h * v), v - h * vdot)) / (2 * h);
    const double power_scale = std::abs(vdot.dot(M * v));  // size of the individual terms
    worst = std::max(worst, std::abs(dE) / (1.0 + power_scale));
    EXPECT_LT(std::abs(dE), 1e-7 * (1.0 + power_scale)) << "trial " << trial;
  }
  std::cout << "[ energy rate in free motion ] worst |dE/dt| / (1 + |power|) " << worst << "\n";
}

// Free fall: ḣ_G = [m g; 0] (no external force but gravity, which exerts no moment about the COM).
TEST_F(RobotModelTest, FreeFallCentroidalMomentumRate) {
  RobotData d(model);
  double worst = 0.0;
  Sampler s;
  for (int trial = 0; trial < 30; ++trial) {
    const Vector19d q = s.q();
    const Vector18d v = s.v();
    const Matrix18d M = crba(model, d, q);
    const Vector18d vdot = -M.llt().solve(nonLinearEffects(model, d, q, v));
    const double h = 1e-5;
    const Vector6d hp = computeCentroidalMomentum(model, d, integrate(q, h * v), v + h * vdot);
    const Vector6d hm = computeCentroidalMomentum(model, d, integrate(q, -h * v), v - h * vdot);
    const Vector6d rate = (hp - hm) / (2 * h);
    Vector6d expected;
    expected << model.totalMass() * model.options().gravity, Vector3d::Zero();
    worst = std::max(worst, (rate - expected).cwiseAbs().maxCoeff());
    EXPECT_LT((rate - expected).cwiseAbs().maxCoeff(), 3e-7) << rate.transpose();
    // linear part is m·J_com·v
    const Vector6d hg = computeCentroidalMomentum(model, d, q, v);
    const Matrix3x18d J = jacobianCenterOfMass(model, d, q);
    EXPECT_LT((hg.head<3>() - model.totalMass() * J * v).norm(), 1e-12 * (1.0 + hg.head<3>().norm()));
  }
  std::cout << "[ free-fall momentum rate ] worst |ḣ_G − (m g, 0)| " << worst << " (m|g| = "
            << model.totalMass() * model.options().gravity.norm() << ")\n";
}

TEST_F(RobotModelTest, NonUnitQuaternionActsAsNormalised) {
  Sampler s;
  RobotData d1(model), d2(model);
  const Vector19d q = s.q();
  Vector19d q_scaled = q;
  q_scaled.segment<4>(3) *= 3.7;
  const Vector18d v = s.v();
  computeAllTerms(model, d1, q, v);
  computeAllTerms(model, d2, q_scaled, v);
  EXPECT_LT((d1.M - d2.M).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((d1.h - d2.h).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((d1.p_WF[2] - d2.p_WF[2]).norm(), 1e-15);
}

// ---------------------------------------------------------------------------------------------------------
// sinCos against the C library: within 1 ulp of 1 (2.3e-16) everywhere up to |x| = 1e5, including the
// multiples of π/2 where the reduction cancels, and the library fallback beyond.

TEST(SinCos, MatchesLibmToOneUlp) {
  std::mt19937 rng(99);
  double worst = 0.0;
  auto check = [&](double x) {
    double s, c;
    sinCos(x, s, c);
    const double e = std::max(std::abs(s - std::sin(x)), std::abs(c - std::cos(x)));
    worst = std::max(worst, e);
    ASSERT_LE(e, 2.3e-16) << "x = " << x;
  };
  for (double range : {1.0, 4.0, 10.0, 100.0, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) check(u(rng));
  }
  for (int k = -1000; k <= 1000; ++k) {
    const double x = k * M_PI_2;
    check(x);
    check(std::nextafter(x, 1e9));
    check(std::nextafter(x, -1e9));
  }
  for (double x : {0.0, -0.0, 1e-300, 5e-324, M_PI_4, -M_PI_4, 1e5, -1e5}) check(x);
  double s, c;
  sinCos(3e7, s, c);  // library fallback
  EXPECT_EQ(s, std::sin(3e7));
  EXPECT_EQ(c, std::cos(3e7));
  sinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  std::cout << "[ sinCos ] worst |error| vs libm " << worst << "\n";
}

// ---------------------------------------------------------------------------------------------------------
// No allocation in any hot call (after one warm-up).

TEST_F(RobotModelTest, HotCallsDoNotAllocate) {
  Sampler s;
  RobotData d(model);
  const Vector19d q = s.q();
  const Vector18d v = s.v();
  const Vector18d a = s.v();
  const Eigen::VectorXd q_dyn = q;  // dynamic-size inputs bind to the fixed-size Ref parameters too
  const Eigen::VectorXd v_dyn = v;
  Matrix6x18d J;
  const std::vector<std::pair<std::string, std::function<void()>>> calls = {
      {"forwardKinematics(q)", [&] { forwardKinematics(model, d, q); }},
      {"forwardKinematics(q, v) with VectorXd", [&] { forwardKinematics(model, d, q_dyn, v_dyn); }},
      {"computeFootJacobians", [&] { computeFootJacobians(model, d); }},
      {"computeFrameJacobian",
       [&] { computeFrameJacobian(model, d, bodyIndex(Leg::LH, 1), Vector3d(0.1, 0, 0), J); }},
      {"computeFootJacobiansTimeVariation", [&] { computeFootJacobiansTimeVariation(model, d); }},
      {"frameJacobianTimeVariation",
       [&] { J.col(0) = frameJacobianTimeVariation(model, d, bodyIndex(Leg::RF, 2), Vector3d(0, 0.1, 0)); }},
      {"crba", [&] { crba(model, d, q); }},
      {"rnea", [&] { rnea(model, d, q, v, a); }},
      {"nonLinearEffects with VectorXd", [&] { nonLinearEffects(model, d, q_dyn, v_dyn); }},
      {"computeGeneralizedGravity", [&] { computeGeneralizedGravity(model, d, q); }},
      {"centerOfMass(q)", [&] { centerOfMass(model, d, q); }},
      {"centerOfMass(q, v)", [&] { centerOfMass(model, d, q, v); }},
      {"jacobianCenterOfMass", [&] { jacobianCenterOfMass(model, d, q); }},
      {"computeCentroidalMomentum", [&] { computeCentroidalMomentum(model, d, q, v); }},
      {"computeAllTerms", [&] { computeAllTerms(model, d, q, v); }},
      {"RobotData construction", [&] { RobotData on_stack(model); J(0, 0) = on_stack.M(0, 0); }},
  };
  for (const auto& [name, call] : calls) {
    call();  // warm-up
    std::size_t allocations = 0;
    {
      test::AllocationCounter counter;
      call();
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0u) << name;
  }
  // negative control: the counter sees an allocation (Eigen's dynamic-size matrix, malloc-backed)
  std::size_t control = 0;
  {
    test::AllocationCounter counter;
    Eigen::MatrixXd dynamic_M = d.M;
    control = counter.count();
    J(0, 0) = dynamic_M(0, 0);
  }
  EXPECT_GE(control, 1u);
}

}  // namespace
}  // namespace perceptive
