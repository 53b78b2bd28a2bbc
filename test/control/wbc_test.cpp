// Tests of perceptive::WholeBodyController (src/control/wbc.cpp).
//
// Independent references:
//  - MuJoCo (models/anymal_c/anymal_c.xml, a second reading of the robot compiled by MuJoCo): mass matrix
//    (mj_fullM), bias forces (qfrc_bias), foot-site Jacobians (mj_jacSite) and site accelerations
//    (mj_rnePostConstraint + mj_objectAcceleration) for "the output satisfies M v̇ + h = Sᵀτ + J_cᵀ f"
//    and "stance feet do not accelerate";
//  - Ipopt (interior point) on each level's QP written in the full space x = [v̇; f], with the
//    higher levels as explicit equality constraints A_j x = A_j x_j* (no null-space basis involved);
//  - statics by hand: Σf = m g and Σ (p_F − p_com) × f = 0 for a robot standing still;
//  - friction pyramids rebuilt in the test from the slope frame (R_WB e_x, R_WB e_y, R_WB e_z).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "ipopt_qp_reference.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/wbc.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using perceptive::kNumJoints;
using perceptive::kNumLegs;
using perceptive::RobotModel;
using perceptive::RobotModelOptions;
using perceptive::WbcInput;
using perceptive::WbcOutput;
using perceptive::WbcParams;
using perceptive::WbcStatus;
using perceptive::WholeBodyController;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;
constexpr double kG = 9.81;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Fixture {
  perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  perceptive::ControllerConfig controller = perceptive::loadControllerConfig(kRoot + "/config/controller.yaml");
  RobotModel model = RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, [this] {
    RobotModelOptions o;
    o.armature = perceptive::JointArmature::fromPerType(robot.armature_kgm2);
    return o;
  }());
  WbcParams params() const { return perceptive::makeWbcParams(controller, robot); }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// Standing pose of config/robot.yaml, base rotated about y by `pitch` (the feet then lie on a plane of
// that slope, normal R_WB e_z), desired torso = current pose, zero velocities and accelerations.
WbcInput standingInput(double pitch) {
  const Fixture& f = fixture();
  WbcInput in;
  const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  in.q.head<3>() = Eigen::Vector3d(0.1, -0.2, f.robot.nominal_base_height_m);
  in.q.segment<4>(3) << q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z();
  in.q.tail<12>() = f.robot.q_j_stand;
  in.v.setZero();
  in.stance.fill(true);
  for (auto& n : in.n_W) n = q_WB * Eigen::Vector3d::UnitZ();
  in.p_WB_des = in.q.head<3>();
  in.q_WB_des = q_WB;
  return in;
}

// Trot phase: LF and RH in stance, RF and LH swinging toward targets 6 cm above and 3 cm ahead of their
// current position; the robot moves (v ≠ 0) so Coriolis terms and J̇v matter.
WbcInput trotInput() {
  const Fixture& f = fixture();
  WbcInput in = standingInput(0.0);
  in.v << 0.2, -0.05, 0.03, 0.05, -0.1, 0.08, 0.3, -0.2, 0.4, -0.5, 0.6, -0.3, 0.2, 0.1, -0.4, 0.1, -0.2, 0.3;
  in.stance = {true, false, false, true};
  perceptive::RobotData d(f.model);
  perceptive::forwardKinematics(f.model, d, in.q, in.v);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    in.p_WF_des[i] = d.p_WF[i] + Eigen::Vector3d(0.03, 0.0, 0.06);
    in.v_WF_des[i] = Eigen::Vector3d(0.3, 0.0, 0.2);
    in.a_WF_des[i] = Eigen::Vector3d(0.0, 0.0, -1.0);
  }
  in.p_WB_des = in.q.head<3>() + Eigen::Vector3d(0.01, 0.0, 0.0);
  in.v_WB_des = Eigen::Vector3d(0.3, 0.0, 0.0);
  return in;
}

// ---------------------------------------------------------------------------------------------------
// MuJoCo reference.
struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

struct MuJoCoRef {
  MjModelPtr m;
  MjDataPtr d;
  MuJoCoRef() {
    char err[1000] = "";
    m.reset(mj_loadXML((kRoot + "/models/anymal_c/anymal_c.xml").c_str(), nullptr, err, sizeof err));
    if (!m) throw std::runtime_error(err);
    d.reset(mj_makeData(m.get()));
  }
  void set(const WbcInput& in) {
    for (int i = 0; i < 19; ++i) d->qpos[i] = in.q(i);
    for (int i = 0; i < 18; ++i) d->qvel[i] = in.v(i);
    mj_forward(m.get(), d.get());
  }
  Eigen::MatrixXd massMatrix() {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m->nv, m->nv);
    mj_fullM(m.get(), M.data(), d->qM);
    return M;
  }
  Eigen::VectorXd bias() const { return Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv); }
  Eigen::MatrixXd footJacobian(std::size_t leg) {
    const std::string site = std::string(perceptive::kLegNames[leg]) + "_FOOT";
    const int id = mj_name2id(m.get(), mjOBJ_SITE, site.c_str());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(3, m->nv);
    mj_jacSite(m.get(), d.get(), J.data(), nullptr, id);
    return J;
  }
  // Classical world acceleration of a foot site for generalised accelerations qacc (after set()).
  Eigen::Vector3d footAcceleration(std::size_t leg, const Eigen::VectorXd& qacc) {
    const std::string site = std::string(perceptive::kLegNames[leg]) + "_FOOT";
    const int id = mj_name2id(m.get(), mjOBJ_SITE, site.c_str());
    for (int i = 0; i < m->nv; ++i) d->qacc[i] = qacc(i);
    mj_rnePostConstraint(m.get(), d.get());
    mjtNum res[6];
    mj_objectAcceleration(m.get(), d.get(), mjOBJ_SITE, id, res, 0);
    return Eigen::Vector3d(res[3], res[4], res[5]);
  }
};

// Stance foot acceleration from MuJoCo minus its value at rest (q, v = 0, qacc = 0), which is MuJoCo's
// gravity offset of cacc (−g) whatever the convention.
Eigen::Vector3d mujocoFootAcceleration(MuJoCoRef& mj, const WbcInput& in, std::size_t leg, const Eigen::VectorXd& qacc) {
  WbcInput rest = in;
  rest.v.setZero();
  mj.set(rest);
  const Eigen::Vector3d offset = mj.footAcceleration(leg, Eigen::VectorXd::Zero(18));
  mj.set(in);
  return mj.footAcceleration(leg, qacc) - offset;
}

// M v̇ + h − Sᵀτ − Σ J_iᵀ f_i with MuJoCo's M, h and J, divided by the scale of the terms
// (1 + ‖M v̇‖_∞ + ‖h‖_∞): MuJoCo re-derives the body inertias from the MJCF (principal axes), which
// agree with the URDF to ~1e-9 (test/model/model_files_test), so the check is relative.
double eomResidualMuJoCo(const WbcInput& in, const WbcOutput& out) {
  MuJoCoRef mj;
  mj.set(in);
  const Eigen::VectorXd Mv = mj.massMatrix() * out.vdot;
  Eigen::VectorXd r = Mv + mj.bias();
  r.tail(12) -= out.tau;
  for (std::size_t i = 0; i < kNumLegs; ++i) r -= mj.footJacobian(i).transpose() * out.f_W[i];
  return r.cwiseAbs().maxCoeff() / (1.0 + Mv.cwiseAbs().maxCoeff() + mj.bias().cwiseAbs().maxCoeff());
}

// The same residual with RobotModel's M, h and J (absolute [N, N·m]).
double eomResidualModel(const WbcInput& in, const WbcOutput& out) {
  const Fixture& f = fixture();
  perceptive::RobotData d(f.model);
  perceptive::computeAllTerms(f.model, d, in.q, in.v);
  Eigen::VectorXd r = d.M * out.vdot + d.h;
  r.tail(12) -= out.tau;
  for (std::size_t i = 0; i < kNumLegs; ++i) r -= d.J_WF[i].topRows<3>().transpose() * out.f_W[i];
  return r.cwiseAbs().maxCoeff();
}

void expectEquationsOfMotion(const WbcInput& in, const WbcOutput& out) {
  EXPECT_LT(eomResidualModel(in, out), 1e-8);
  EXPECT_LT(eomResidualMuJoCo(in, out), 1e-9);
}

// Net force and net moment about the COM of the contact forces plus gravity (robot at rest: both 0).
void staticBalance(const WbcInput& in, const WbcOutput& out, Eigen::Vector3d& force, Eigen::Vector3d& moment) {
  const Fixture& f = fixture();
  perceptive::RobotData d(f.model);
  perceptive::forwardKinematics(f.model, d, in.q);
  const Eigen::Vector3d com = perceptive::centerOfMass(f.model, d, in.q);
  force = Eigen::Vector3d(0, 0, -f.model.totalMass() * kG);
  moment.setZero();
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    force += out.f_W[i];
    moment += (d.p_WF[i] - com).cross(out.f_W[i]);
  }
}

// Pyramid rows for a slope frame (t1, t2, n): returns the max violation of |f·t| ≤ μ' f·n and f·n ≥ f_min.
double pyramidViolation(const Eigen::Vector3d& f, const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
                        const Eigen::Vector3d& n, double mu_eff, double fmin) {
  const double fn = f.dot(n);
  return std::max({std::abs(f.dot(t1)) - mu_eff * fn, std::abs(f.dot(t2)) - mu_eff * fn, fmin - fn});
}

// ---------------------------------------------------------------------------------------------------
// Ipopt reference for one level in the full space (test/support/ipopt_qp_reference.hpp).
using FullQp = perceptive::test::Qp;

bool solveWithIpopt(const FullQp& qp, Eigen::VectorXd& x) {
  static perceptive::test::IpoptReference ipopt;
  const perceptive::test::IpoptResult r = ipopt.solve(qp);
  x = r.x;
  return r.ok && x.size() == qp.H.rows();
}

// Runs the WBC with 1, 2 and 3 levels (each level's optimum x_k*) and returns them.
std::vector<Eigen::VectorXd> levelSolutions(const WbcParams& base, const WbcInput& in,
                                            perceptive::WbcProblem* problem = nullptr) {
  std::vector<Eigen::VectorXd> xs;
  for (int k = 1; k <= 3; ++k) {
    WbcParams p = base;
    p.num_levels = k;
    WholeBodyController wbc(fixture().model, p);
    WbcOutput out;
    EXPECT_EQ(wbc.solve(in, out), WbcStatus::kOk) << "levels " << k;
    xs.push_back(wbc.solution());
    if (problem != nullptr) *problem = wbc.problem();
  }
  return xs;
}

// Compares each level's optimum with Ipopt on the full-space QP of that level:
//   level 1:  min ½‖x‖²                                s.t. A1 x = b1, l1 ≤ C1 x ≤ u1
//   level k:  min ½‖W^½(A_k x − b_k)‖² + ½δ‖x − x_{k−1}*‖²  s.t. A1 x = b1, A_j x = A_j x_j* (1<j<k), l1 ≤ C1 x ≤ u1
// with δ = 1e-9 max diag(A_kᵀ W A_k) (the WBC's ε acts only on the null directions of the level; both
// leave those directions at x_{k−1}*, so the optima agree to O(δ)).
void compareWithIpopt(const WbcParams& params, const WbcInput& in, const char* what) {
  perceptive::WbcProblem pr;
  const std::vector<Eigen::VectorXd> xs = levelSolutions(params, in, &pr);
  const int n = pr.n;
  const Eigen::MatrixXd A1 = pr.A1, C1 = pr.C1, A2 = pr.A2, A3 = pr.A3;
  const Eigen::VectorXd b1 = pr.b1, l1 = pr.l1, u1 = pr.u1, b2 = pr.b2, w2 = pr.w2, b3 = pr.b3, w3 = pr.w3;

  FullQp qp;
  qp.C = C1;
  qp.l = l1;
  qp.u = u1;
  // Level 1.
  qp.H = Eigen::MatrixXd::Identity(n, n);
  qp.g = Eigen::VectorXd::Zero(n);
  qp.A = A1;
  qp.b = b1;
  Eigen::VectorXd x;
  ASSERT_TRUE(solveWithIpopt(qp, x)) << what;
  EXPECT_LT((x - xs[0]).cwiseAbs().maxCoeff(), 1e-6) << what << " level 1\n" << x.transpose() << "\n" << xs[0].transpose();
  // Level 2. Its optimum is unique only in the image A2 x (the directions level 2 cannot see are left to
  // level 3, and Ipopt resolves directions of curvature δ only to tol/δ), so compare the optimal objective
  // (unique) and the image; Ipopt's image is accurate to about sqrt(tol · scale) here.
  qp.H = A2.transpose() * w2.asDiagonal() * A2;
  double scale = 1.0 / qp.H.diagonal().maxCoeff();  // objective of order 1 for Ipopt's tolerances
  const double delta = 1e-9;
  qp.H = scale * qp.H + delta * Eigen::MatrixXd::Identity(n, n);
  qp.g = -scale * A2.transpose() * w2.asDiagonal() * b2 - delta * xs[0];
  ASSERT_TRUE(solveWithIpopt(qp, x)) << what;
  const auto objective2 = [&](const Eigen::VectorXd& xx) {
    return 0.5 * scale * (A2 * xx - b2).dot(w2.asDiagonal() * (A2 * xx - b2));
  };
  EXPECT_NEAR(objective2(x), objective2(xs[1]), 1e-8 * (1.0 + objective2(xs[1]))) << what << " level 2";
  EXPECT_LE(objective2(xs[1]), objective2(x) + 1e-12 * (1.0 + objective2(x))) << what;  // Ipopt's point is feasible: cannot beat the optimum
  // Level 3 with level 2 held at its optimal image: the final x is unique (strictly convex in f, v̇ fixed
  // by the level-1 and level-2 rows). The objective must agree and the WBC must attain it at least as
  // well as Ipopt's feasible point.
  qp.H = A3.transpose() * w3.asDiagonal() * A3;
  scale = 1.0 / qp.H.diagonal().maxCoeff();
  qp.H = scale * qp.H + delta * Eigen::MatrixXd::Identity(n, n);
  qp.g = -scale * A3.transpose() * w3.asDiagonal() * b3 - delta * xs[1];
  {
    // [A1; A2] x = [b1; A2 x2*] is rank deficient in the trot case (squeeze direction); give Ipopt an
    // equivalent full-rank system from the SVD: V_kᵀ x = S_k⁻¹ U_kᵀ b.
    Eigen::MatrixXd Aeq(A1.rows() + A2.rows(), n);
    Eigen::VectorXd beq(A1.rows() + A2.rows());
    Aeq << A1, A2;
    beq << b1, A2 * xs[1];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Aeq, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-10);
    const int k = static_cast<int>(svd.rank());
    qp.A = svd.matrixV().leftCols(k).transpose();
    qp.b = svd.singularValues().head(k).cwiseInverse().asDiagonal() * (svd.matrixU().leftCols(k).transpose() * beq);
  }
  ASSERT_TRUE(solveWithIpopt(qp, x)) << what;
  const auto objective3 = [&](const Eigen::VectorXd& xx) {
    return 0.5 * scale * (A3 * xx - b3).dot(w3.asDiagonal() * (A3 * xx - b3));
  };
  EXPECT_NEAR(objective3(x), objective3(xs[2]), 1e-8 * (1.0 + objective3(xs[2]))) << what << " level 3";
  EXPECT_LE(objective3(xs[2]), objective3(x) + 1e-12 * (1.0 + objective3(x))) << what;
  EXPECT_LT((qp.A * x - qp.b).cwiseAbs().maxCoeff(), 1e-6) << what;  // Ipopt's point is feasible
  EXPECT_LT((x - xs[2]).cwiseAbs().maxCoeff(), 1e-5) << what << " level 3\n" << x.transpose() << "\n" << xs[2].transpose();
}

// Ipopt in place of the Goldfarb–Idnani solver for every level's reduced QP (the issue's "swapping in
// Ipopt for each level gives the same result").
class IpoptBackend : public perceptive::WbcQpBackend {
 public:
  perceptive::QpStatus solve(int, const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                             const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                             const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> z) override {
    FullQp qp;
    const double scale = 1.0 / H.diagonal().maxCoeff();  // same minimiser, objective of order 1
    qp.H = scale * H;
    qp.g = scale * g;
    qp.A.resize(0, H.cols());
    qp.b.resize(0);
    qp.C = C;
    qp.l = l;
    qp.u = u;
    Eigen::VectorXd x;
    ++calls;
    if (!solveWithIpopt(qp, x)) return perceptive::QpStatus::kInfeasible;
    z = x;
    return perceptive::QpStatus::kOptimal;
  }
  int calls = 0;
};

// ---------------------------------------------------------------------------------------------------

TEST(WbcTest, FlatStanceBalancesGravityInsideTheCones) {
  const Fixture& f = fixture();
  const WbcParams params = f.params();
  WholeBodyController wbc(f.model, params);
  const WbcInput in = standingInput(0.0);
  WbcOutput out;
  ASSERT_EQ(wbc.solve(in, out), WbcStatus::kOk);

  Eigen::Vector3d force, moment;
  staticBalance(in, out, force, moment);
  EXPECT_LT(force.cwiseAbs().maxCoeff(), 1e-6) << force.transpose();
  EXPECT_LT(moment.cwiseAbs().maxCoeff(), 1e-6) << moment.transpose();
  EXPECT_LT(out.vdot.cwiseAbs().maxCoeff(), 1e-9) << out.vdot.transpose();
  const double mu_eff = params.friction_coefficient / std::sqrt(2.0);
  double sum_fz = 0.0;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    EXPECT_LE(pyramidViolation(out.f_W[i], Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                               mu_eff, params.min_normal_force_N),
              1e-9)
        << "leg " << i << ": " << out.f_W[i].transpose();
    EXPECT_LE(out.f_W[i].head<2>().norm(), params.friction_coefficient * out.f_W[i].z());  // inside the cone
    // Each leg carries a plausible share of the weight (COM near the centre of the feet).
    EXPECT_GT(out.f_W[i].z(), 0.15 * f.model.totalMass() * kG);
    sum_fz += out.f_W[i].z();
  }
  EXPECT_NEAR(sum_fz, f.model.totalMass() * kG, 1e-6);
  EXPECT_LT(out.tau.cwiseAbs().maxCoeff(), params.torque_limit_Nm.maxCoeff());
  // Level 2 is met exactly, the hard constraints hold, level 3 sees the 6 internal-force directions.
  EXPECT_LT(out.levels[0].residual, 1e-9);
  EXPECT_LT(out.levels[0].violation, 1e-9);
  EXPECT_LT(out.levels[1].residual, 1e-9);
  EXPECT_EQ(out.levels[0].num_vars, 12);
  EXPECT_EQ(out.levels[1].num_vars, 12);
  EXPECT_EQ(out.levels[2].num_vars, 6);
  // Equations of motion with RobotModel's and with MuJoCo's M, h and J.
  expectEquationsOfMotion(in, out);
}

TEST(WbcTest, InclineForcesLieInTheRotatedPyramids) {
  const Fixture& f = fixture();
  const WbcParams params = f.params();
  WholeBodyController wbc(f.model, params);
  const double slope = 20.0 * M_PI / 180.0;
  const WbcInput in = standingInput(slope);
  WbcOutput out;
  ASSERT_EQ(wbc.solve(in, out), WbcStatus::kOk);
  Eigen::Vector3d force, moment;
  staticBalance(in, out, force, moment);
  EXPECT_LT(force.cwiseAbs().maxCoeff(), 1e-6) << force.transpose();
  EXPECT_LT(moment.cwiseAbs().maxCoeff(), 1e-6) << moment.transpose();
  EXPECT_LT(out.vdot.cwiseAbs().maxCoeff(), 1e-9);

  const Eigen::Matrix3d R = Eigen::AngleAxisd(slope, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d t1 = R.col(0), t2 = R.col(1), n = R.col(2);
  const double mu_eff = params.friction_coefficient / std::sqrt(2.0);
  double sum_t1 = 0.0, sum_n = 0.0;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    EXPECT_LE(pyramidViolation(out.f_W[i], t1, t2, n, mu_eff, params.min_normal_force_N), 1e-9) << "leg " << i;
    sum_t1 += out.f_W[i].dot(t1);
    sum_n += out.f_W[i].dot(n);
  }
  // The feet hold the robot against sliding down the slope: tangential support m g sin θ along −t1
  // (t1 = R e_x points down-slope for this rotation), normal load m g cos θ.
  const double mg = f.model.totalMass() * kG;
  EXPECT_NEAR(sum_t1, -mg * std::sin(slope), 1e-6);
  EXPECT_NEAR(sum_n, mg * std::cos(slope), 1e-6);
  // The pyramids the WBC used are those of the slope frame.
  Eigen::Vector3d a, b;
  WholeBodyController::pyramidTangents(n, a, b);
  EXPECT_LT((a - t1).norm(), 1e-12);
  EXPECT_LT((b - t2).norm(), 1e-12);
  expectEquationsOfMotion(in, out);
}

TEST(WbcTest, BindingFrictionLimitsTheTorsoTask) {
  // μ' = 0.45/√2 = 0.318 < tan 20° = 0.364: no force distribution can hold the robot still; level 1 stays
  // feasible (the base may accelerate), the torso task keeps a residual and the pyramid edge is reached.
  const Fixture& f = fixture();
  WbcParams params = f.params();
  params.friction_coefficient = 0.45;
  WholeBodyController wbc(f.model, params);
  const double slope = 20.0 * M_PI / 180.0;
  const WbcInput in = standingInput(slope);
  WbcOutput out;
  ASSERT_EQ(wbc.solve(in, out), WbcStatus::kOk);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(slope, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double mu_eff = params.friction_coefficient / std::sqrt(2.0);
  double sum_t1 = 0.0, sum_n = 0.0;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    EXPECT_LE(pyramidViolation(out.f_W[i], R.col(0), R.col(1), R.col(2), mu_eff, params.min_normal_force_N), 1e-9);
    // Every foot pushes up-slope as hard as its pyramid allows.
    EXPECT_NEAR(out.f_W[i].dot(R.col(0)), -mu_eff * out.f_W[i].dot(R.col(2)), 1e-7) << "leg " << i;
    sum_t1 += out.f_W[i].dot(R.col(0));
    sum_n += out.f_W[i].dot(R.col(2));
  }
  EXPECT_NEAR(sum_t1 / sum_n, -mu_eff, 1e-9);
  EXPECT_GT(out.levels[1].residual, 0.1);
  EXPECT_LT(out.levels[0].residual, 1e-9);
  EXPECT_LT(out.levels[0].violation, 1e-9);
  // The base accelerates down the slope (along +t1).
  EXPECT_GT(out.vdot.head<3>().dot(R.col(0)), 0.1);
  expectEquationsOfMotion(in, out);
}

TEST(WbcTest, TrotPhaseTracksSwingFeetAndKeepsStanceFeetStill) {
  const Fixture& f = fixture();
  const WbcParams params = f.params();
  WholeBodyController wbc(f.model, params);
  const WbcInput in = trotInput();
  WbcOutput out;
  ASSERT_EQ(wbc.solve(in, out), WbcStatus::kOk);
  EXPECT_EQ(out.levels[0].num_vars, 12);
  EXPECT_EQ(out.levels[1].num_vars, 12);
  EXPECT_EQ(out.levels[2].num_vars, 1);  // squeezing force along the stance diagonal
  EXPECT_EQ(out.f_W[1], Eigen::Vector3d::Zero());
  EXPECT_EQ(out.f_W[2], Eigen::Vector3d::Zero());
  const double mu_eff = params.friction_coefficient / std::sqrt(2.0);
  for (std::size_t i : {0u, 3u}) {
    EXPECT_LE(pyramidViolation(out.f_W[i], Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                               mu_eff, params.min_normal_force_N),
              1e-9);
  }
  EXPECT_LE(out.tau.cwiseAbs().maxCoeff(), params.torque_limit_Nm.maxCoeff() + 1e-9);
  expectEquationsOfMotion(in, out);

  MuJoCoRef mj;
  // Stance feet: zero acceleration (MuJoCo's site acceleration for q̈ = v̇).
  for (std::size_t i : {0u, 3u}) {
    EXPECT_LT(mujocoFootAcceleration(mj, in, i, out.vdot).norm(), 1e-8) << "leg " << i;
  }
  // Swing feet: the commanded acceleration a_des + Kp e + Kd ė, up to the level-2 residual they share
  // with the torso task (the weight 10 of the swing rows makes the swing part small).
  perceptive::RobotData d(f.model);
  perceptive::forwardKinematics(f.model, d, in.q, in.v);
  double swing_err2 = 0.0;
  for (std::size_t i : {1u, 2u}) {
    const Eigen::Vector3d a_cmd = in.a_WF_des[i] + params.swing_foot.kp.cwiseProduct(in.p_WF_des[i] - d.p_WF[i]) +
                                  params.swing_foot.kd.cwiseProduct(in.v_WF_des[i] - d.v_WF[i]);
    const Eigen::Vector3d a = mujocoFootAcceleration(mj, in, i, out.vdot);
    swing_err2 += params.swing_foot.weight * (a - a_cmd).squaredNorm();
    EXPECT_LT((a - a_cmd).norm(), 0.05 * a_cmd.norm()) << "leg " << i << " a " << a.transpose() << " cmd " << a_cmd.transpose();
  }
  EXPECT_LE(std::sqrt(swing_err2), out.levels[1].residual + 1e-9);
}

TEST(WbcTest, LowerLevelsNeverWorsenHigherLevels) {
  const Fixture& f = fixture();
  struct Case {
    const char* name;
    WbcInput in;
  };
  std::vector<Case> cases = {{"flat", standingInput(0.0)}, {"incline", standingInput(0.35)}, {"trot", trotInput()}};
  // An aggressive request that runs into torque limits and friction: jump up and twist.
  Case hard{"aggressive", trotInput()};
  hard.in.a_WB_des = Eigen::Vector3d(3.0, -2.0, 25.0);
  hard.in.dw_WB_des_W = Eigen::Vector3d(5.0, 8.0, -6.0);
  cases.push_back(hard);
  for (const Case& c : cases) {
    std::array<WbcOutput, 3> out;
    for (int k = 1; k <= 3; ++k) {
      WbcParams p = f.params();
      p.num_levels = k;
      WholeBodyController wbc(f.model, p);
      ASSERT_EQ(wbc.solve(c.in, out[k - 1]), WbcStatus::kOk) << c.name << " levels " << k;
    }
    for (int k = 1; k < 3; ++k) {
      EXPECT_LE(out[k].levels[0].residual, out[0].levels[0].residual + 1e-9) << c.name;
      EXPECT_LE(out[k].levels[0].violation, 1e-9) << c.name;
    }
    EXPECT_LE(out[2].levels[1].residual, out[1].levels[1].residual + 1e-9) << c.name;
    EXPECT_GE(out[2].levels[1].residual, out[1].levels[1].residual - 1e-9) << c.name;
    // Level 3 improves its own objective over the level-2 solution (or keeps it).
    EXPECT_LE(out[2].levels[2].residual, out[1].levels[2].residual + 1e-12) << c.name;
  }
  // The Tikhonov term does not move the higher-level residuals: ε 1e-9 vs 1e-12 (relative).
  for (const Case& c : cases) {
    WbcParams p = f.params();
    WbcOutput a, b;
    WholeBodyController wa(f.model, p);
    p.tikhonov_relative = 1e-12;
    WholeBodyController wb(f.model, p);
    ASSERT_EQ(wa.solve(c.in, a), WbcStatus::kOk);
    ASSERT_EQ(wb.solve(c.in, b), WbcStatus::kOk);
    EXPECT_NEAR(a.levels[0].residual, b.levels[0].residual, 1e-9) << c.name;
    EXPECT_NEAR(a.levels[1].residual, b.levels[1].residual, 1e-9) << c.name;
  }
}

TEST(WbcTest, TorqueLimitsBoundATaskThatNeedsMore) {
  const Fixture& f = fixture();
  WbcInput in = standingInput(0.0);
  in.a_WB_des = Eigen::Vector3d(0.0, 0.0, 60.0);  // 6 g upward
  WbcParams params = f.params();
  params.max_normal_force_N = 1e4;  // only the torque limit differs between the two solves
  WbcParams loose = params;
  loose.torque_limit_Nm.setConstant(1000.0);
  WholeBodyController wl(f.model, loose);
  WbcOutput unlimited;
  ASSERT_EQ(wl.solve(in, unlimited), WbcStatus::kOk);
  EXPECT_LT(unlimited.levels[1].residual, 1e-9);
  EXPECT_GT(unlimited.tau.cwiseAbs().maxCoeff(), 80.0);  // the task alone would need more than the limit

  WholeBodyController wbc(f.model, params);
  WbcOutput out;
  ASSERT_EQ(wbc.solve(in, out), WbcStatus::kOk);
  EXPECT_LE(out.tau.cwiseAbs().maxCoeff(), 80.0 + 1e-9);
  EXPECT_NEAR(out.tau.cwiseAbs().maxCoeff(), 80.0, 1e-7);  // the limit is what stops it
  EXPECT_GT(out.levels[1].residual, 0.1);
  EXPECT_LT(out.levels[0].violation, 1e-9);
  EXPECT_GT(out.vdot(2), 1.0);  // still accelerates up, as much as the limit allows
  EXPECT_LT(out.vdot(2), 60.0);
  expectEquationsOfMotion(in, out);
}

TEST(WbcTest, EachLevelMatchesIpopt) {
  const Fixture& f = fixture();
  compareWithIpopt(f.params(), standingInput(0.0), "flat");
  compareWithIpopt(f.params(), standingInput(20.0 * M_PI / 180.0), "incline");
  compareWithIpopt(f.params(), trotInput(), "trot");
  WbcInput jump = standingInput(0.0);
  jump.a_WB_des = Eigen::Vector3d(0.0, 0.0, 60.0);
  compareWithIpopt(f.params(), jump, "torque-limited");
}

TEST(WbcTest, SwappingInIpoptForEachLevelGivesTheSameResult) {
  const Fixture& f = fixture();
  WbcInput jump = standingInput(0.0);
  jump.a_WB_des = Eigen::Vector3d(0.0, 0.0, 60.0);
  const std::vector<std::pair<const char*, WbcInput>> cases = {
      {"flat", standingInput(0.0)}, {"incline", standingInput(20.0 * M_PI / 180.0)}, {"trot", trotInput()},
      {"torque-limited", jump}};
  for (const auto& [name, in] : cases) {
    for (int k = 1; k <= 3; ++k) {
      WbcParams p = f.params();
      p.num_levels = k;
      WholeBodyController gi(f.model, p), ip(f.model, p);
      IpoptBackend backend;
      ip.setQpBackend(&backend);
      WbcOutput a, b;
      ASSERT_EQ(gi.solve(in, a), WbcStatus::kOk) << name;
      ASSERT_EQ(ip.solve(in, b), WbcStatus::kOk) << name;
      EXPECT_GE(backend.calls, k) << name;
      const Eigen::VectorXd xa = gi.solution(), xb = ip.solution();
      if (k == 2) {
        // Level 2 leaves the directions it cannot see (internal forces) to level 3; they carry only the
        // ε-curvature, which Ipopt resolves to tol/ε. Compare what level 2 decides: its task image, v̇.
        const Eigen::MatrixXd A2 = gi.problem().A2;
        EXPECT_LT((A2 * xa - A2 * xb).cwiseAbs().maxCoeff(), 1e-6) << name;
        EXPECT_LT((xa.head(18) - xb.head(18)).cwiseAbs().maxCoeff(), 1e-6) << name;
        EXPECT_NEAR(a.levels[1].residual, b.levels[1].residual, 1e-6) << name;
      } else {
        EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 1e-6) << name << " levels " << k << "\n"
                                                         << xa.transpose() << "\n" << xb.transpose();
      }
    }
  }
}

// Built-in solver for every level except `failing_level`, which reports an iteration limit.
class FailingBackend : public perceptive::WbcQpBackend {
 public:
  explicit FailingBackend(int failing_level) : failing_level_(failing_level) {}
  perceptive::QpStatus solve(int level, const Eigen::Ref<const Eigen::MatrixXd>& H,
                             const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& C,
                             const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::VectorXd> z) override {
    if (level == failing_level_) return perceptive::QpStatus::kIterationLimit;
    const Eigen::MatrixXd A(0, H.cols());
    const Eigen::VectorXd b(0);
    const perceptive::QpStatus s = qp_.solve(H, g, A, b, C, l, u);
    z = qp_.x();
    return s;
  }

 private:
  int failing_level_;
  perceptive::QpSolver qp_{30, 0, 32};
};

TEST(WbcTest, FailedLowerLevelKeepsTheLastFeasibleLevel) {
  const Fixture& f = fixture();
  const WbcInput in = trotInput();
  for (int failing = 1; failing <= 2; ++failing) {
    WbcParams p = f.params();
    WholeBodyController wbc(f.model, p);
    FailingBackend backend(failing);
    wbc.setQpBackend(&backend);
    WbcOutput out;
    const WbcStatus expected = failing == 1 ? WbcStatus::kLevel2Failed : WbcStatus::kLevel3Failed;
    ASSERT_EQ(wbc.solve(in, out), expected);
    EXPECT_FALSE(out.levels[failing].solved);
    EXPECT_EQ(out.levels[failing].qp_status, perceptive::QpStatus::kIterationLimit);
    // The output is the solution of the levels above the failed one, complete (τ, f) and consistent.
    p.num_levels = failing;
    WholeBodyController ref(f.model, p);
    WbcOutput expect;
    ASSERT_EQ(ref.solve(in, expect), WbcStatus::kOk);
    EXPECT_LT((wbc.solution() - ref.solution()).cwiseAbs().maxCoeff(), 1e-9) << "failing level " << failing + 1;
    EXPECT_LT((out.tau - expect.tau).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(out.levels[0].violation, 1e-9);
    expectEquationsOfMotion(in, out);
  }
}

TEST(WbcTest, InfeasibleHardConstraintsAndInvalidInputAreReported) {
  const Fixture& f = fixture();
  WbcParams params = f.params();
  params.min_normal_force_N = 3000.0;  // 4 × 3000 N with 80 N·m joints: impossible
  params.max_normal_force_N = 5000.0;
  WholeBodyController wbc(f.model, params);
  WbcOutput out;
  EXPECT_EQ(wbc.solve(standingInput(0.0), out), WbcStatus::kLevel1Infeasible);
  EXPECT_EQ(out.status, WbcStatus::kLevel1Infeasible);
  EXPECT_EQ(out.tau, perceptive::JointVector::Zero());
  EXPECT_EQ(out.levels[0].qp_status, perceptive::QpStatus::kInfeasible);
  EXPECT_FALSE(out.levels[0].solved);

  WholeBodyController ok(f.model, f.params());
  WbcInput bad = standingInput(0.0);
  bad.n_W[2].setZero();
  EXPECT_EQ(ok.solve(bad, out), WbcStatus::kInvalidInput);
  bad = standingInput(0.0);
  bad.q(9) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ok.solve(bad, out), WbcStatus::kInvalidInput);
  bad = standingInput(0.0);
  bad.p_WF_des[1].x() = kInf;
  EXPECT_EQ(ok.solve(bad, out), WbcStatus::kInvalidInput);
  // And it recovers on the next valid tick.
  EXPECT_EQ(ok.solve(standingInput(0.0), out), WbcStatus::kOk);
  EXPECT_STREQ(perceptive::toString(WbcStatus::kLevel1Infeasible), "level1_infeasible");
}

TEST(WbcTest, ParamsFromConfigAndValidation) {
  const Fixture& f = fixture();
  const WbcParams p = f.params();
  EXPECT_EQ(p.friction_coefficient, 0.6);
  EXPECT_EQ(p.min_normal_force_N, 5.0);
  EXPECT_EQ(p.force_regularization_weight, 1e-4);
  EXPECT_EQ(p.swing_foot.weight, 10.0);
  EXPECT_EQ(p.torso_position.kp, Eigen::Vector3d(100.0, 100.0, 200.0));
  EXPECT_EQ(p.torque_limit_Nm, perceptive::JointVector::Constant(80.0));
  WbcParams bad = p;
  bad.friction_coefficient = 0.0;
  try {
    WholeBodyController wbc(f.model, bad);
    FAIL() << "expected ConfigError";
  } catch (const perceptive::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("WbcParams.friction_coefficient: expected a finite number > 0, got 0"),
              std::string::npos)
        << e.what();
  }
  bad = p;
  bad.num_levels = 4;
  EXPECT_THROW(WholeBodyController(f.model, bad), perceptive::ConfigError);
  bad = p;
  bad.max_normal_force_N = 1.0;
  EXPECT_THROW(WholeBodyController(f.model, bad), perceptive::ConfigError);
}

TEST(WbcTest, WarmStartGivesTheColdSolutionAndNoAllocationPerSolve) {
  const Fixture& f = fixture();
  WbcParams cold_params = f.params();
  cold_params.warm_start = false;
  WholeBodyController warm(f.model, f.params()), cold(f.model, cold_params);
  WbcOutput a, b;
  perceptive::RobotData data(f.model);
  // Consecutive ticks with a slowly changing state and a stance change in the middle.
  std::vector<WbcInput> ticks;
  for (int k = 0; k < 40; ++k) {
    WbcInput in = k < 20 ? standingInput(0.002 * k) : trotInput();
    in.q(0) += 0.001 * k;
    in.q.tail<12>().array() += 0.002 * std::sin(0.3 * k);
    in.p_WB_des.z() += 0.01 * std::sin(0.2 * k);
    ticks.push_back(in);
  }
  for (const WbcInput& in : ticks) {
    ASSERT_EQ(warm.solve(in, a), WbcStatus::kOk);
    ASSERT_EQ(cold.solve(in, b), WbcStatus::kOk);
    EXPECT_LT((warm.solution() - cold.solution()).cwiseAbs().maxCoeff(), 1e-7);
  }
  // Armed after the warm-up above: both overloads, stance changes included.
  {
    perceptive::test::AllocationCounter counter;
    for (const WbcInput& in : ticks) {
      warm.solve(in, a);
      perceptive::computeAllTerms(f.model, data, in.q, in.v);
      cold.solve(data, in, b);
    }
    EXPECT_EQ(counter.count(), 0u);
  }
}

}  // namespace
