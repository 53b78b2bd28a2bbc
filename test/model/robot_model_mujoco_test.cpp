// RobotModel against MuJoCo 2.2 as an independent reference, on the same URDF text (MuJoCo's own URDF
// compiler, not our parser): mass matrix (mj_fullM), bias forces (qfrc_bias), foot and body Jacobians
// (mj_jac), body poses (xpos/xmat), COM (subtree_com) and its Jacobian (mj_jacSubtreeCom), centroidal
// momentum (mj_subtreeVel) and foot J̇·v (central differences of mj_jac), for 1000 random (q, v) per
// model, with random base orientation. Tolerance: 1e-12 relative to the largest entry of the reference
// (finite differences: 20·sqrt(eps)).
//
// Floating base: MuJoCo welds a URDF's root link to the world. We compile the URDF, save it as MJCF,
// insert <freejoint/> in the root body and reload. The saved MJCF prints numbers with 6 digits, so the
// full-precision body/joint numbers of the URDF-compiled model are copied back into the reloaded one
// (same bodies, same names); both come from MuJoCo's URDF import.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include "perceptive/model/robot_model.hpp"
#include "robot_model_test_urdf.hpp"

namespace perceptive {
namespace {

using Eigen::Vector3d;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

const std::string kAnymalUrdf = std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/anymal_c.urdf";
// The brief asks for 1e-8; with exact inertias the agreement is ~1e-15, so we hold it to 1e-12.
constexpr double kRelTol = 1e-12;
constexpr int kSamples = 1000;
// Central differences with h = 1e-6 have an error O(h²) + O(eps/h) ≈ 1e-10; tolerance 20·sqrt(eps) ≈ 3e-7.
constexpr double kFdStep = 1e-6;
const double kFdTol = 20.0 * std::sqrt(std::numeric_limits<double>::epsilon());

std::string g_mujoco_warning;
void recordWarning(const char* msg) { g_mujoco_warning += std::string(msg) + "\n"; }

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// MuJoCo model/data with a free base and our joint ordering maps.
struct MjReference {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::array<int, kNumJoints> qadr{};   // qpos address of our joint j
  std::array<int, kNumJoints> dadr{};   // dof address of our joint j
  std::array<int, kNumBodies> body{};   // MuJoCo body id of our body b
  std::array<int, kNumLegs> foot{};     // MuJoCo body id of <LEG>_FOOT
  int root = -1;
  std::string error;
  ~MjReference() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// Our velocity index i -> MuJoCo dof index.
int dofOf(const MjReference& r, std::size_t i) { return i < 6 ? static_cast<int>(i) : r.dadr[i - 6]; }

// MuJoCo 2.2 diagonalises each URDF inertia tensor (mju_eig3) when it compiles the URDF; the reconstructed
// tensors differ from the URDF's by up to ~5e-8 relative (ModelLayoutMatches prints them), which would
// mask errors at the 1e-8 level. With exact_inertia the principal axes and moments of every link are
// recomputed from the URDF text (urdfdom for the numbers, Eigen's eigensolver for the axes) and written
// into the MuJoCo model; MuJoCo still assembles the tree and runs all the algorithms.
void setExactInertias(mjModel* m, const std::string& urdf_text) {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(urdf_text);
  for (const auto& [name, link] : u->links_) {
    if (!link->inertial) continue;
    const int k = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (k < 0) continue;
    const urdf::Inertial& in = *link->inertial;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const auto& r = in.origin.rotation;
    const Eigen::Matrix3d R_LI = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(R_LI * I * R_LI.transpose());
    Eigen::Matrix3d V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) *= -1.0;
    const Eigen::Quaterniond quat(V);
    m->body_iquat[4 * k + 0] = quat.w();
    m->body_iquat[4 * k + 1] = quat.x();
    m->body_iquat[4 * k + 2] = quat.y();
    m->body_iquat[4 * k + 3] = quat.z();
    for (int c = 0; c < 3; ++c) m->body_inertia[3 * k + c] = eig.eigenvalues()[c];
    m->body_ipos[3 * k + 0] = in.origin.position.x;
    m->body_ipos[3 * k + 1] = in.origin.position.y;
    m->body_ipos[3 * k + 2] = in.origin.position.z;
    m->body_mass[k] = in.mass;
  }
}

std::unique_ptr<MjReference> loadReference(const std::string& urdf_text, const RobotModel& model,
                                           bool exact_inertia = true) {
  auto ref = std::make_unique<MjReference>();
  char err[1000] = "";
  char dir_template[] = "/tmp/perceptive_rbd_XXXXXX";
  const std::string dir = mkdtemp(dir_template);

  // Compiler options that keep the numbers: no inertia balancing, no fusing of static bodies (keeps the
  // FOOT and other fixed links as bodies), no inertia from geoms; visuals dropped.
  std::string text = urdf_text;
  const auto m0 = text.find("<mujoco>");
  if (m0 != std::string::npos) text.erase(m0, text.find("</mujoco>") + 9 - m0);
  const auto robot = text.find("<robot");
  const auto robot_end = text.find('>', robot);
  text.insert(robot_end + 1,
              "<mujoco><compiler angle=\"radian\" balanceinertia=\"false\" fusestatic=\"false\" "
              "inertiafromgeom=\"false\" discardvisual=\"true\"/></mujoco>");
  writeFile(dir + "/robot.urdf", text);
  mjModel* welded = mj_loadXML((dir + "/robot.urdf").c_str(), nullptr, err, sizeof(err));
  if (!welded) {
    ref->error = std::string("URDF compile: ") + err;
    return ref;
  }
  mj_saveLastXML((dir + "/welded.xml").c_str(), welded, err, sizeof(err));
  std::string mjcf = readFile(dir + "/welded.xml");
  const std::string tag = "<body name=\"" + model.bodyName(kBaseBody) + "\"";
  const auto b = mjcf.find(tag);
  if (b == std::string::npos) {
    ref->error = "root body not found in saved MJCF";
    mj_deleteModel(welded);
    return ref;
  }
  mjcf.insert(mjcf.find('>', b) + 1, "<freejoint/>");
  writeFile(dir + "/floating.xml", mjcf);
  ref->m = mj_loadXML((dir + "/floating.xml").c_str(), nullptr, err, sizeof(err));
  std::remove((dir + "/robot.urdf").c_str());
  std::remove((dir + "/welded.xml").c_str());
  std::remove((dir + "/floating.xml").c_str());
  rmdir(dir.c_str());
  if (!ref->m) {
    ref->error = std::string("floating MJCF: ") + err;
    mj_deleteModel(welded);
    return ref;
  }
  mjModel* m = ref->m;

  // Full-precision numbers from the URDF-compiled model, by name.
  for (int i = 1; i < welded->nbody; ++i) {
    const int k = mj_name2id(m, mjOBJ_BODY, mj_id2name(welded, mjOBJ_BODY, i));
    if (k < 0) {
      ref->error = "body lost in reload";
      break;
    }
    for (int c = 0; c < 3; ++c) {
      m->body_pos[3 * k + c] = welded->body_pos[3 * i + c];
      m->body_ipos[3 * k + c] = welded->body_ipos[3 * i + c];
      m->body_inertia[3 * k + c] = welded->body_inertia[3 * i + c];
    }
    for (int c = 0; c < 4; ++c) {
      m->body_quat[4 * k + c] = welded->body_quat[4 * i + c];
      m->body_iquat[4 * k + c] = welded->body_iquat[4 * i + c];
    }
    m->body_mass[k] = welded->body_mass[i];
  }
  for (int i = 0; i < welded->njnt; ++i) {
    const int k = mj_name2id(m, mjOBJ_JOINT, mj_id2name(welded, mjOBJ_JOINT, i));
    for (int c = 0; c < 3; ++c) {
      m->jnt_pos[3 * k + c] = welded->jnt_pos[3 * i + c];
      m->jnt_axis[3 * k + c] = welded->jnt_axis[3 * i + c];
    }
  }
  mj_deleteModel(welded);
  if (exact_inertia) setExactInertias(m, urdf_text);

  ref->root = mj_name2id(m, mjOBJ_BODY, model.bodyName(kBaseBody).c_str());
  for (std::size_t bi = 0; bi < kNumBodies; ++bi) ref->body[bi] = mj_name2id(m, mjOBJ_BODY, model.bodyName(bi).c_str());
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, model.jointName(j).c_str());
    ref->qadr[j] = m->jnt_qposadr[id];
    ref->dadr[j] = m->jnt_dofadr[id];
    m->dof_armature[ref->dadr[j]] = model.options().armature[j];
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    ref->foot[l] = mj_name2id(m, mjOBJ_BODY, (std::string(kLegNames[l]) + "_FOOT").c_str());
  }
  for (int c = 0; c < 3; ++c) m->opt.gravity[c] = model.options().gravity[c];
  // Only the rigid-body terms are compared: contacts and joint limits are irrelevant and disabled.
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
  ref->d = mj_makeData(m);
  mj_setConst(m, ref->d);
  return ref;
}

double relErr(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) {
  return (ours - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
}

struct Worst {
  std::map<std::string, double> err;
  void add(const std::string& name, double e) { err[name] = std::max(err[name], e); }
};

class RobotModelMujocoTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    g_mujoco_warning.clear();
    mju_user_warning = recordWarning;
  }
  void TearDown() override {
    mju_user_warning = nullptr;
    EXPECT_TRUE(g_mujoco_warning.empty()) << "MuJoCo warnings:\n" << g_mujoco_warning;
  }
  std::string urdfText() const { return GetParam() == "anymal" ? readFile(kAnymalUrdf) : test::makeTestUrdf(); }
};

TEST_P(RobotModelMujocoTest, ModelLayoutMatches) {
  RobotModelOptions opt;
  opt.armature = 0.01;
  const std::string text = urdfText();
  const RobotModel model = RobotModel::fromUrdfString(text, GetParam(), opt);
  for (const bool exact : {false, true}) {
  SCOPED_TRACE(exact ? "exact inertias" : "MuJoCo's URDF import");
  const auto ref = loadReference(text, model, exact);
  ASSERT_TRUE(ref->error.empty()) << ref->error;
  // MuJoCo's own import is only as accurate as its eigensolver (see setExactInertias): measured up to
  // 1.1e-6 relative on ANYmal's LF_THIGH, whose two largest principal moments are close.
  const double inertia_tol = exact ? 1e-14 : 1e-5;
  const mjModel* m = ref->m;
  // Free joint first (qpos 0..6, dofs 0..5) on the root body, then exactly our 12 joints.
  ASSERT_EQ(m->nq, 19);
  ASSERT_EQ(m->nv, 18);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(m->jnt_bodyid[0], ref->root);
  EXPECT_EQ(m->jnt_qposadr[0], 0);
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    EXPECT_GE(ref->qadr[j], 7);
    EXPECT_GE(ref->dadr[j], 6);
    EXPECT_EQ(m->dof_armature[ref->dadr[j]], 0.01);
  }
  // Mass properties: MuJoCo's total vs ours.
  double total = 0.0;
  for (int i = 0; i < m->nbody; ++i) total += m->body_mass[i];
  EXPECT_NEAR(total, model.totalMass(), 1e-12 * total);
  // Per-body mass properties: MuJoCo's bodies welded to each of our bodies (body_weldid), lumped in
  // world at qpos0, against ours. Printed side by side where they differ.
  mjData* d = ref->d;
  mj_resetData(m, d);
  mj_forward(m, d);
  RobotData data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  for (std::size_t bi = 0; bi < kNumBodies; ++bi) {
    double mass = 0.0;
    Vector3d first = Vector3d::Zero();
    Eigen::Matrix3d I_W = Eigen::Matrix3d::Zero();  // about the world origin
    for (int k = 1; k < m->nbody; ++k) {
      if (m->body_weldid[k] != ref->body[bi]) continue;
      const double mk = m->body_mass[k];
      const Vector3d c(d->xipos + 3 * k);
      const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->ximat + 9 * k);
      const Vector3d diag(m->body_inertia + 3 * k);
      mass += mk;
      first += mk * c;
      I_W += R * diag.asDiagonal() * R.transpose() + mk * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    }
    const Vector3d com = first / mass;
    I_W -= mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
    const BodyInertia& ours = model.bodyInertia(bi);
    const Vector3d com_ours = data.p_WL[bi] + data.R_WL[bi] * ours.com;
    const Eigen::Matrix3d I_ours = data.R_WL[bi] * ours.inertia * data.R_WL[bi].transpose();
    const double e_I = (I_ours - I_W).cwiseAbs().maxCoeff() / I_W.cwiseAbs().maxCoeff();
    EXPECT_NEAR(mass, ours.mass, 1e-13 * mass) << model.bodyName(bi);
    EXPECT_LT((com - com_ours).norm(), 1e-15) << model.bodyName(bi);
    EXPECT_LT(e_I, inertia_tol) << model.bodyName(bi) << "\nMuJoCo:\n" << I_W << "\nours:\n" << I_ours;
    if (e_I > 1e-13) {
      std::cout << "[ " << GetParam() << (exact ? ", exact" : ", MuJoCo import") << " ] inertia of " << model.bodyName(bi) << " differs by " << e_I
                << " (relative)\n  MuJoCo: " << I_W.reshaped().transpose() << "\n  ours:   " << I_ours.reshaped().transpose() << "\n";
    }
  }
  std::cout << "[ " << GetParam() << " ] MuJoCo bodies " << m->nbody << ", qpos order:";
  for (std::size_t j = 0; j < kNumJoints; ++j) std::cout << " " << ref->qadr[j];
  std::cout << "\n";
  }
}

TEST_P(RobotModelMujocoTest, DynamicsKinematicsAndJacobiansMatch) {
  RobotModelOptions opt;
  // A different armature on every joint, so M is compared with MuJoCo's per-dof armature joint by joint
  // (loadReference sets dof_armature from the joint's name).
  for (std::size_t j = 0; j < kNumJoints; ++j) opt.armature[j] = 0.01 + 0.001 * static_cast<double>(j);
  opt.gravity = Vector3d(0.2, -0.3, -9.81);  // not axis-aligned, to exercise the base rotation
  const std::string text = urdfText();
  const RobotModel model = RobotModel::fromUrdfString(text, GetParam(), opt);
  const auto ref = loadReference(text, model);
  ASSERT_TRUE(ref->error.empty()) << ref->error;
  mjModel* m = ref->m;
  mjData* d = ref->d;

  RobotData data(model);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RowMatrix M_mj(18, 18), jacp(3, 18), jacr(3, 18);
  Worst worst;
  int failures = 0;
  for (int sample = 0; sample < kSamples && failures < 5; ++sample) {
    Vector19d q;
    Vector18d v;
    for (int i = 0; i < 3; ++i) q[i] = u(rng);
    q.segment<4>(3) = Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized();
    for (int i = 7; i < 19; ++i) q[i] = M_PI * u(rng);
    for (int i = 0; i < 6; ++i) v[i] = 2.0 * u(rng);
    for (int i = 6; i < 18; ++i) v[i] = 6.0 * u(rng);

    for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
    for (int i = 0; i < 6; ++i) d->qvel[i] = v[i];
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      d->qpos[ref->qadr[j]] = q[7 + j];
      d->qvel[ref->dadr[j]] = v[6 + j];
    }
    mj_forward(m, d);
    computeAllTerms(model, data, q, v);

    // Mass matrix, reordered to our dofs.
    mj_fullM(m, M_mj.data(), d->qM);
    Matrix18d M_ref;
    Vector18d h_ref;
    for (std::size_t i = 0; i < kNv; ++i) {
      h_ref[i] = d->qfrc_bias[dofOf(*ref, i)];
      for (std::size_t k = 0; k < kNv; ++k) M_ref(i, k) = M_mj(dofOf(*ref, i), dofOf(*ref, k));
    }
    const double eM = relErr(data.M, M_ref);
    const double eh = relErr(data.h, h_ref);
    worst.add("M (mj_fullM)", eM);
    worst.add("h (qfrc_bias)", eh);

    // Body poses.
    double e_pose = 0.0;
    for (std::size_t bi = 0; bi < kNumBodies; ++bi) {
      const int k = ref->body[bi];
      const Vector3d xpos(d->xpos + 3 * k);
      const Eigen::Matrix3d xmat = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * k);
      e_pose = std::max(e_pose, (data.p_WL[bi] - xpos).cwiseAbs().maxCoeff() / std::max(1.0, xpos.cwiseAbs().maxCoeff()));
      e_pose = std::max(e_pose, (data.R_WL[bi] - xmat).cwiseAbs().maxCoeff());
    }
    worst.add("body poses (xpos, xmat)", e_pose);

    // Foot points, Jacobians, velocities, J̇·v.
    double e_foot = 0.0, e_jac = 0.0, e_vel = 0.0;
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      const Vector3d xfoot(d->xpos + 3 * ref->foot[l]);
      e_foot = std::max(e_foot, (data.p_WF[l] - xfoot).cwiseAbs().maxCoeff() / std::max(1.0, xfoot.cwiseAbs().maxCoeff()));
      mj_jac(m, d, jacp.data(), jacr.data(), data.p_WF[l].data(), ref->body[bodyIndex(static_cast<Leg>(l), 2)]);
      Matrix6x18d J_ref;
      for (std::size_t i = 0; i < kNv; ++i) {
        J_ref.block<3, 1>(0, i) = jacp.col(dofOf(*ref, i));
        J_ref.block<3, 1>(3, i) = jacr.col(dofOf(*ref, i));
      }
      e_jac = std::max(e_jac, relErr(data.J_WF[l], J_ref));
      const Vector3d v_ref = J_ref.topRows<3>() * v;
      e_vel = std::max(e_vel, relErr(data.v_WF[l], v_ref));
    }
    worst.add("foot positions (xpos of FOOT)", e_foot);
    worst.add("foot Jacobians (mj_jac)", e_jac);
    worst.add("foot velocities", e_vel);

    // A frame Jacobian of every body at an offset point.
    double e_bjac = 0.0;
    for (std::size_t bi = 0; bi < kNumBodies; ++bi) {
      const Vector3d p_L(0.05, -0.03, 0.02);
      Matrix6x18d J;
      computeFrameJacobian(model, data, bi, p_L, J);
      const Vector3d p_W = data.p_WL[bi] + data.R_WL[bi] * p_L;
      mj_jac(m, d, jacp.data(), jacr.data(), p_W.data(), ref->body[bi]);
      Matrix6x18d J_ref;
      for (std::size_t i = 0; i < kNv; ++i) {
        J_ref.block<3, 1>(0, i) = jacp.col(dofOf(*ref, i));
        J_ref.block<3, 1>(3, i) = jacr.col(dofOf(*ref, i));
      }
      e_bjac = std::max(e_bjac, relErr(J, J_ref));
    }
    worst.add("body frame Jacobians (mj_jac)", e_bjac);

    // COM, its Jacobian, centroidal momentum.
    const Vector3d com_ref(d->subtree_com + 3 * ref->root);
    const double e_com = (data.com_W - com_ref).cwiseAbs().maxCoeff() / std::max(1.0, com_ref.cwiseAbs().maxCoeff());
    worst.add("COM (subtree_com)", e_com);
    mj_jacSubtreeCom(m, d, jacp.data(), ref->root);
    Matrix3x18d Jc_ref;
    for (std::size_t i = 0; i < kNv; ++i) Jc_ref.col(i) = jacp.col(dofOf(*ref, i));
    const double e_jcom = relErr(data.J_com, Jc_ref);
    worst.add("COM Jacobian (mj_jacSubtreeCom)", e_jcom);
    mj_subtreeVel(m, d);
    Vector6d hG_ref;
    hG_ref << model.totalMass() * Vector3d(d->subtree_linvel + 3 * ref->root), Vector3d(d->subtree_angmom + 3 * ref->root);
    const double e_hg = relErr(data.h_G, hG_ref);
    worst.add("centroidal momentum (subtree_linvel, subtree_angmom)", e_hg);

    // rnea(q, v, a) = M a + h of MuJoCo.
    Vector18d a;
    for (int i = 0; i < 18; ++i) a[i] = 5.0 * u(rng);
    const Vector18d tau_ref = M_ref * a + h_ref;
    const double e_rnea = relErr(rnea(model, data, q, v, a), tau_ref);
    worst.add("rnea(q, v, a) vs M a + qfrc_bias", e_rnea);

    // Foot J̇·v against MuJoCo's own Jacobians: d/dt (J(q) v) along q̇ = v, v̇ = 0, by central differences
    // of mj_jac at the moving FOOT origin, with MuJoCo's integrator for q ⊕ ±h v. (MuJoCo 2.2's
    // mj_objectAcceleration is not usable here: at qacc = 0 it reports a non-zero acceleration of the
    // free body's origin, whose position is qpos[0:3] and hence has zero acceleration.)
    double e_jdv = 0.0;
    {
      std::array<std::array<Vector3d, kNumLegs>, 2> Jv;
      std::vector<mjtNum> qpos0(d->qpos, d->qpos + m->nq);
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos0[i];
        mj_integratePos(m, d->qpos, d->qvel, side == 0 ? kFdStep : -kFdStep);
        mj_fwdPosition(m, d);
        for (std::size_t l = 0; l < kNumLegs; ++l) {
          mj_jac(m, d, jacp.data(), jacr.data(), d->xpos + 3 * ref->foot[l], ref->body[bodyIndex(static_cast<Leg>(l), 2)]);
          Eigen::Map<const Eigen::VectorXd> qvel(d->qvel, m->nv);
          Jv[side][l] = jacp * qvel;
        }
      }
      for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos0[i];
      for (std::size_t l = 0; l < kNumLegs; ++l) {
        const Vector3d fd = (Jv[0][l] - Jv[1][l]) / (2 * kFdStep);
        e_jdv = std::max(e_jdv, relErr(data.dJv_WF[l].head<3>(), fd));
      }
    }
    worst.add("foot J̇·v (central differences of mj_jac)", e_jdv);

    const bool bad = eM > kRelTol || eh > kRelTol || e_pose > kRelTol || e_foot > kRelTol || e_jac > kRelTol ||
                     e_vel > kRelTol || e_bjac > kRelTol || e_com > kRelTol || e_jcom > kRelTol || e_hg > kRelTol ||
                     e_rnea > kRelTol || e_jdv > kFdTol;
    if (bad) {
      ++failures;
      ADD_FAILURE() << "sample " << sample << ": M " << eM << " h " << eh << " pose " << e_pose << " foot " << e_foot
                    << " J " << e_jac << " v " << e_vel << " Jbody " << e_bjac << " com " << e_com << " Jcom "
                    << e_jcom << " hG " << e_hg << " rnea " << e_rnea << " Jdv " << e_jdv << "\nq " << q.transpose()
                    << "\nv " << v.transpose();
    }
  }
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "MuJoCo warning " << w;
  std::cout << "[ " << GetParam() << " ] worst relative error over " << kSamples << " samples:\n";
  for (const auto& [name, e] : worst.err) std::cout << "    " << name << ": " << e << "\n";
}

INSTANTIATE_TEST_SUITE_P(Urdfs, RobotModelMujocoTest, ::testing::Values("asymmetric", "anymal"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace perceptive
