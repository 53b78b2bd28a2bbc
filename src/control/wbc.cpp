#include "perceptive/control/wbc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "perceptive/common/errors.hpp"

namespace perceptive {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void throwParam(const std::string& name, const std::string& expected, double found) {
  std::ostringstream os;
  os << "WbcParams." << name << ": expected " << expected << ", got " << found;
  throw ConfigError(os.str());
}

void checkTask(const WbcTaskGains& t, const std::string& name) {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(t.kp[a]) && t.kp[a] >= 0.0)) throwParam(name + ".kp[" + std::to_string(a) + "]", "a finite number >= 0", t.kp[a]);
    if (!(std::isfinite(t.kd[a]) && t.kd[a] >= 0.0)) throwParam(name + ".kd[" + std::to_string(a) + "]", "a finite number >= 0", t.kd[a]);
  }
  if (!(std::isfinite(t.weight) && t.weight > 0.0)) throwParam(name + ".weight", "a finite number > 0", t.weight);
}

void validate(const WbcParams& p) {
  checkTask(p.torso_position, "torso_position");
  checkTask(p.torso_orientation, "torso_orientation");
  checkTask(p.swing_foot, "swing_foot");
  if (!(std::isfinite(p.force_regularization_weight) && p.force_regularization_weight > 0.0)) {
    throwParam("force_regularization_weight", "a finite number > 0", p.force_regularization_weight);
  }
  if (!(std::isfinite(p.friction_coefficient) && p.friction_coefficient > 0.0)) {
    throwParam("friction_coefficient", "a finite number > 0", p.friction_coefficient);
  }
  if (!(std::isfinite(p.min_normal_force_N) && p.min_normal_force_N >= 0.0)) {
    throwParam("min_normal_force_N", "a finite number >= 0", p.min_normal_force_N);
  }
  if (!(p.max_normal_force_N > p.min_normal_force_N)) {
    throwParam("max_normal_force_N", "a number > min_normal_force_N (" + std::to_string(p.min_normal_force_N) + ")",
               p.max_normal_force_N);
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    if (!(std::isfinite(p.torque_limit_Nm(j)) && p.torque_limit_Nm(j) > 0.0)) {
      throwParam("torque_limit_Nm[" + std::to_string(j) + "]", "a finite number > 0", p.torque_limit_Nm(j));
    }
  }
  if (!(p.tikhonov_relative > 0.0 && p.tikhonov_relative <= 1e-4)) {
    throwParam("tikhonov_relative", "a number in (0, 1e-4]", p.tikhonov_relative);
  }
  if (!(p.rank_tolerance > 0.0 && p.rank_tolerance <= 1e-3)) {
    throwParam("rank_tolerance", "a number in (0, 1e-3]", p.rank_tolerance);
  }
  if (p.num_levels < 1 || p.num_levels > kWbcNumLevels) throwParam("num_levels", "1, 2 or 3", p.num_levels);
  if (p.refinement_steps < 0 || p.refinement_steps > 3) throwParam("refinement_steps", "0..3", p.refinement_steps);
}

bool finite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

bool finite3(const std::array<Eigen::Vector3d, kNumLegs>& a) {
  for (const auto& v : a) {
    if (!v.allFinite()) return false;
  }
  return true;
}

}  // namespace

const char* toString(WbcStatus status) {
  switch (status) {
    case WbcStatus::kOk: return "ok";
    case WbcStatus::kLevel2Failed: return "level2_failed";
    case WbcStatus::kLevel3Failed: return "level3_failed";
    case WbcStatus::kLevel1Infeasible: return "level1_infeasible";
    case WbcStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

WbcParams makeWbcParams(const ControllerConfig& controller, const RobotConfig& robot) {
  WbcParams p;
  p.torso_position = controller.wbc.torso_position;
  p.torso_orientation = controller.wbc.torso_orientation;
  p.swing_foot = controller.wbc.swing_foot;
  p.force_regularization_weight = controller.wbc.force_regularization_weight;
  p.friction_coefficient = controller.friction_coefficient;
  p.min_normal_force_N = controller.wbc.min_normal_force_N;
  p.torque_limit_Nm = JointVector::Constant(robot.torque_limit_Nm);
  return p;
}

void WholeBodyController::pyramidTangents(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  t1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (t1.norm() < 0.5) t1 = Eigen::Vector3d::UnitY() - n.y() * n;
  t1.normalize();
  t2 = n.cross(t1);
}

WholeBodyController::WholeBodyController(const RobotModel& model, const WbcParams& params)
    : model_(model),
      params_((validate(params), params)),
      data_(model),
      qp_{{QpSolver(kWbcMaxVars, 0, kWbcMaxLevel1Ineq, params.qp),
           QpSolver(kWbcMaxVars, 0, kWbcMaxLevel1Ineq, params.qp),
           QpSolver(kWbcMaxVars, 0, kWbcMaxLevel1Ineq, params.qp)}} {
  qr_.setThreshold(params_.rank_tolerance);
  for (auto& w : warm_) w.setZero(kWbcMaxLevel1Ineq);
  warm_valid_.fill(false);
  last_stance_.fill(false);
  stance_index_.fill(-1);
}

void WholeBodyController::assemble(const RobotData& d, const WbcInput& in) {
  int nc = 0;
  for (std::size_t i = 0; i < kNumLegs; ++i) stance_index_[i] = in.stance[i] ? nc++ : -1;
  const int n = 18 + 3 * nc;
  prob_.n = n;
  prob_.num_stance = nc;
  const double mu = params_.friction_coefficient / std::sqrt(2.0);  // pyramid inscribed in the cone

  // Level 1, equalities: floating-base EOM  M_b v̇ − J_c,bᵀ f = −h_b;  stance J_i v̇ = −J̇_i v.
  prob_.A1.setZero(6 + 3 * nc, n);
  prob_.b1.resize(6 + 3 * nc);
  prob_.A1.topLeftCorner<6, 18>() = d.M.topRows<6>();
  prob_.b1.head<6>() = -d.h.head<6>();
  // Level 1, inequalities: joint torques τ = M_j v̇ + h_j − J_c,jᵀ f within ±τ_max; friction pyramids.
  prob_.C1.setZero(12 + 5 * nc, n);
  prob_.l1.resize(12 + 5 * nc);
  prob_.u1.resize(12 + 5 * nc);
  prob_.C1.topLeftCorner<12, 18>() = d.M.bottomRows<12>();
  prob_.l1.head<12>() = -params_.torque_limit_Nm - d.h.tail<12>();
  prob_.u1.head<12>() = params_.torque_limit_Nm - d.h.tail<12>();
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const int k = stance_index_[i];
    if (k < 0) continue;
    const int c = 18 + 3 * k;
    const auto J = d.J_WF[i].topRows<3>();  // translational rows, 3 × 18
    prob_.A1.block<6, 3>(0, c) = -J.leftCols<6>().transpose();
    prob_.A1.block<3, 18>(6 + 3 * k, 0) = J;
    prob_.b1.segment<3>(6 + 3 * k) = -d.dJv_WF[i].head<3>();
    prob_.C1.block<12, 3>(0, c) = -J.rightCols<12>().transpose();
    const Eigen::Vector3d& nrm = n_W_[i];
    Eigen::Vector3d t1, t2;
    pyramidTangents(nrm, t1, t2);
    const int r = 12 + 5 * k;
    prob_.C1.block<1, 3>(r + 0, c) = (t1 - mu * nrm).transpose();
    prob_.C1.block<1, 3>(r + 1, c) = (t1 + mu * nrm).transpose();
    prob_.C1.block<1, 3>(r + 2, c) = (t2 - mu * nrm).transpose();
    prob_.C1.block<1, 3>(r + 3, c) = (t2 + mu * nrm).transpose();
    prob_.C1.block<1, 3>(r + 4, c) = nrm.transpose();
    prob_.l1(r + 0) = -kInf;
    prob_.u1(r + 0) = 0.0;
    prob_.l1(r + 1) = 0.0;
    prob_.u1(r + 1) = kInf;
    prob_.l1(r + 2) = -kInf;
    prob_.u1(r + 2) = 0.0;
    prob_.l1(r + 3) = 0.0;
    prob_.u1(r + 3) = kInf;
    prob_.l1(r + 4) = params_.min_normal_force_N;
    prob_.u1(r + 4) = params_.max_normal_force_N;
  }

  // Level 2: torso linear (world axes), torso angular (base axes), swing feet (world axes).
  const int ns = static_cast<int>(kNumLegs) - nc;
  prob_.A2.setZero(6 + 3 * ns, n);
  prob_.b2.resize(6 + 3 * ns);
  prob_.w2.resize(6 + 3 * ns);
  const WbcTaskGains& tp = params_.torso_position;
  const WbcTaskGains& to = params_.torso_orientation;
  const WbcTaskGains& sf = params_.swing_foot;
  prob_.A2.block<3, 3>(0, 0).setIdentity();
  prob_.b2.head<3>() = in.a_WB_des + tp.kp.cwiseProduct(in.p_WB_des - in.q.head<3>()) +
                       tp.kd.cwiseProduct(in.v_WB_des - in.v.head<3>());
  prob_.w2.head<3>().setConstant(tp.weight);
  const Eigen::Matrix3d& R_WB = d.R_WB;
  const Eigen::Matrix3d R_BBdes = R_WB.transpose() * in.q_WB_des.normalized().toRotationMatrix();
  const Eigen::AngleAxisd e_B(R_BBdes);  // rotation error, base frame: log(R_WBᵀ R_des)
  prob_.A2.block<3, 3>(3, 3).setIdentity();
  prob_.b2.segment<3>(3) = R_WB.transpose() * in.dw_WB_des_W + to.kp.cwiseProduct(e_B.angle() * e_B.axis()) +
                           to.kd.cwiseProduct(R_WB.transpose() * in.w_WB_des_W - in.v.segment<3>(3));
  prob_.w2.segment<3>(3).setConstant(to.weight);
  int row = 6;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (in.stance[i]) continue;
    prob_.A2.block<3, 18>(row, 0) = d.J_WF[i].topRows<3>();
    prob_.b2.segment<3>(row) = in.a_WF_des[i] + sf.kp.cwiseProduct(in.p_WF_des[i] - d.p_WF[i]) +
                               sf.kd.cwiseProduct(in.v_WF_des[i] - d.v_WF[i]) - d.dJv_WF[i].head<3>();
    prob_.w2.segment<3>(row).setConstant(sf.weight);
    row += 3;
  }

  // Level 3: contact-force regularisation.
  prob_.A3.setZero(3 * nc, n);
  prob_.A3.rightCols(3 * nc).setIdentity();
  prob_.b3.setZero(3 * nc);
  prob_.w3.setConstant(3 * nc, params_.force_regularization_weight);
}

bool WholeBodyController::solveLevel1() {
  WbcLevelInfo& info = info_[0];
  const int n = prob_.n;
  const int m = static_cast<int>(prob_.A1.rows());
  info.num_rows = m;
  info.num_vars = n;

  // x̂ = A₁⁺ b₁ and Z₁ = null(A₁) from A₁ᵀ P = Q R:  A₁ = P Rᵀ Qᵀ, so with x = Q₁ y: R₁₁ᵀ y = (Pᵀ b₁)₁.
  Bt_ = prob_.A1.transpose();
  qr_.compute(Bt_);
  const int rank = static_cast<int>(qr_.rank());
  Q_.setIdentity(n, n);
  Q_.applyOnTheLeft(qr_.householderQ());
  y_ = qr_.colsPermutation().transpose() * prob_.b1;
  qr_.matrixR().topLeftCorner(rank, rank).template triangularView<Eigen::Upper>().transpose().solveInPlace(
      y_.head(rank));
  x_.noalias() = Q_.leftCols(rank) * y_.head(rank);
  Z_ = Q_.rightCols(n - rank);
  const int r = n - rank;

  const int mi = static_cast<int>(prob_.C1.rows());
  if (r > 0) {
    CZ_.noalias() = prob_.C1 * Z_;
    Cx_.noalias() = prob_.C1 * x_;
    lo_ = prob_.l1 - Cx_;
    hi_ = prob_.u1 - Cx_;
    H_.setIdentity(r, r);
    g_.setZero(r);
    Aeq_empty_.resize(0, r);
    beq_empty_.resize(0);
    const QpStatus s = runQp(0, params_.warm_start && warm_valid_[0]);
    info.qp_status = s;
    info.iterations = backend_ != nullptr ? 0 : qp_[0].iterations();
    info.num_vars = r;
    warm_valid_[0] = s == QpStatus::kOptimal;
    if (s != QpStatus::kOptimal) return false;
    if (backend_ == nullptr) warm_[0].head(mi) = qp_[0].ineqStatus();
    x_.noalias() += Z_ * z_;
  } else {
    // No freedom left: x̂ itself must satisfy the inequalities.
    info.num_vars = 0;
    info.iterations = 0;
    Cx_.noalias() = prob_.C1 * x_;
    const double tol = 1e-9 * std::max(1.0, Cx_.cwiseAbs().maxCoeff());
    const bool ok = ((Cx_ - prob_.l1).minCoeff() >= -tol) && ((prob_.u1 - Cx_).minCoeff() >= -tol);
    info.qp_status = ok ? QpStatus::kOptimal : QpStatus::kInfeasible;
    if (!ok) return false;
  }
  info.solved = true;
  return true;
}

bool WholeBodyController::solveLowerLevel(int level, const WbcMatrix& A, const WbcVector& b, const WbcVector& w) {
  WbcLevelInfo& info = info_[level];
  const int r = static_cast<int>(Z_.cols());
  const int m = static_cast<int>(A.rows());
  info.num_rows = m;
  info.num_vars = r;
  if (r == 0 || m == 0) {  // nothing left to decide (or nothing to track): x and Z stay
    info.solved = true;
    info.qp_status = QpStatus::kOptimal;
    info.iterations = 0;
    return true;
  }
  // B = A Z and its null space from the QR of Bᵀ (r × m): Bᵀ P = Q R, null(B) = span(Q[:, rank:]).
  B_.noalias() = A * Z_;
  Bt_ = B_.transpose();
  qr_.compute(Bt_);
  const int rank = static_cast<int>(qr_.rank());
  Q_.setIdentity(r, r);
  Q_.applyOnTheLeft(qr_.householderQ());

  // min ½‖W^{1/2}(A (x + Z z) − b)‖² + ½ zᵀ E z   s.t.  l₁ − C₁x ≤ C₁Z z ≤ u₁ − C₁x,
  // E = ε (N Nᵀ + 1e-3 I), N = Q[:, rank:]: the Tikhonov term acts on the directions this level does not
  // see (left to the next level), plus a 1e-3 ε floor on all directions against near-singular pivots.
  r_.noalias() = A * x_;
  r_ -= b;
  Bt_ = B_.transpose() * w.asDiagonal();  // Bᵀ W  (r × m)
  H_.noalias() = Bt_ * B_;
  g_.noalias() = Bt_ * r_;
  const double eps = params_.tikhonov_relative * std::max(H_.diagonal().maxCoeff(), 1e-300);
  if (rank < r) H_.noalias() += eps * (Q_.rightCols(r - rank) * Q_.rightCols(r - rank).transpose());
  H_.diagonal().array() += 1e-3 * eps;
  CZ_.noalias() = prob_.C1 * Z_;
  Cx_.noalias() = prob_.C1 * x_;
  lo_ = prob_.l1 - Cx_;
  hi_ = prob_.u1 - Cx_;
  Aeq_empty_.resize(0, r);
  beq_empty_.resize(0);
  const int mi = static_cast<int>(prob_.C1.rows());
  const QpStatus s = runQp(level, params_.warm_start && warm_valid_[level]);
  info.qp_status = s;
  info.iterations = backend_ != nullptr ? 0 : qp_[level].iterations();
  warm_valid_[level] = s == QpStatus::kOptimal;
  if (s != QpStatus::kOptimal) return false;
  if (backend_ == nullptr) warm_[level].head(mi) = qp_[level].ineqStatus();
  x_.noalias() += Z_ * z_;
  // Iterative refinement (proximal-point steps): re-solve for the correction about the new x with the same
  // H, warm-started on the active set just found. It removes the rounding error that the ε-conditioned H
  // leaves relative to |z| (z can be large: x*_{k−1} need not be near level k's optimum) and the O(ε) bias.
  for (int it = 0; it < params_.refinement_steps; ++it) {
    r_.noalias() = A * x_;
    r_ -= b;
    g_.noalias() = Bt_ * r_;
    Cx_.noalias() = prob_.C1 * x_;
    lo_ = prob_.l1 - Cx_;
    hi_ = prob_.u1 - Cx_;
    const QpStatus sr = runQp(level, true);
    if (backend_ == nullptr) info.iterations += qp_[level].iterations();
    if (sr != QpStatus::kOptimal) break;  // keep the unrefined (optimal) solution
    if (backend_ == nullptr) warm_[level].head(mi) = qp_[level].ineqStatus();
    x_.noalias() += Z_ * z_;
  }
  // Z_k = Z_{k−1} · null(A_k Z_{k−1}): lower levels keep A_k x exactly.
  Ztmp_.noalias() = Z_ * Q_.rightCols(r - rank);
  Z_ = Ztmp_;
  info.solved = true;
  return true;
}

QpStatus WholeBodyController::runQp(int level, bool warm) {
  const int r = static_cast<int>(H_.rows());
  z_.resize(r);
  if (backend_ != nullptr) return backend_->solve(level, H_, g_, CZ_, lo_, hi_, z_);
  const int mi = static_cast<int>(CZ_.rows());
  const QpStatus s = warm ? qp_[level].solve(H_, g_, Aeq_empty_, beq_empty_, CZ_, lo_, hi_, warm_[level].head(mi))
                          : qp_[level].solve(H_, g_, Aeq_empty_, beq_empty_, CZ_, lo_, hi_);
  if (s == QpStatus::kOptimal) z_ = qp_[level].x();
  return s;
}

void WholeBodyController::computeResiduals(WbcOutput& out) {
  WbcVector e;
  e.noalias() = prob_.A1 * x_;
  e -= prob_.b1;
  info_[0].residual = e.size() > 0 ? e.cwiseAbs().maxCoeff() : 0.0;
  e.noalias() = prob_.C1 * x_;
  const double viol = std::max((prob_.l1 - e).maxCoeff(), (e - prob_.u1).maxCoeff());
  info_[0].violation = std::max(0.0, viol);
  e.noalias() = prob_.A2 * x_;
  e -= prob_.b2;
  info_[1].residual = (e.array() * prob_.w2.array().sqrt()).matrix().norm();
  e.noalias() = prob_.A3 * x_;
  e -= prob_.b3;
  info_[2].residual = (e.array() * prob_.w3.array().sqrt()).matrix().norm();
  out.levels = info_;
}

WbcStatus WholeBodyController::solve(const WbcInput& in, WbcOutput& out) noexcept {
  if (!in.q.allFinite() || !in.v.allFinite()) {
    out = WbcOutput();
    out.status = WbcStatus::kInvalidInput;
    return out.status;
  }
  computeAllTerms(model_, data_, in.q, in.v);
  return solve(data_, in, out);
}

WbcStatus WholeBodyController::solve(const RobotData& d, const WbcInput& in, WbcOutput& out) noexcept {
  for (auto& info : info_) info = WbcLevelInfo();
  out.tau.setZero();
  out.vdot.setZero();
  for (auto& f : out.f_W) f.setZero();
  out.levels = info_;

  // Input validation (the 400 Hz path reports, never throws).
  bool valid = in.q.allFinite() && in.v.allFinite() && in.p_WB_des.allFinite() && in.v_WB_des.allFinite() &&
               in.a_WB_des.allFinite() && in.q_WB_des.coeffs().allFinite() && in.w_WB_des_W.allFinite() &&
               in.dw_WB_des_W.allFinite() && finite3(in.p_WF_des) && finite3(in.v_WF_des) &&
               finite3(in.a_WF_des) && finite(d.M) && finite(d.h);
  const double qn = in.q_WB_des.norm();
  valid = valid && qn > 0.5 && qn < 2.0;
  for (std::size_t i = 0; i < kNumLegs && valid; ++i) {
    if (!in.stance[i]) continue;
    const double nn = in.n_W[i].norm();
    valid = in.n_W[i].allFinite() && nn >= 0.5 && nn <= 2.0;
    if (valid) n_W_[i] = in.n_W[i] / nn;
  }
  if (!valid) {
    out.status = WbcStatus::kInvalidInput;
    for (auto& w : warm_valid_) w = false;
    return out.status;
  }
  if (in.stance != last_stance_) {
    for (auto& w : warm_valid_) w = false;
    last_stance_ = in.stance;
  }

  assemble(d, in);

  WbcStatus status = WbcStatus::kOk;
  if (!solveLevel1()) {
    status = WbcStatus::kLevel1Infeasible;
  } else if (params_.num_levels >= 2) {
    if (!solveLowerLevel(1, prob_.A2, prob_.b2, prob_.w2)) {
      status = WbcStatus::kLevel2Failed;
    } else if (params_.num_levels >= 3) {
      if (!solveLowerLevel(2, prob_.A3, prob_.b3, prob_.w3)) status = WbcStatus::kLevel3Failed;
    }
  }
  out.status = status;
  if (status == WbcStatus::kLevel1Infeasible) {
    out.levels = info_;
    out.levels[0].residual = 0.0;
    return status;
  }

  computeResiduals(out);
  const int n = prob_.n;
  out.vdot = x_.head<18>();
  // τ = M_j v̇ + h_j − J_c,jᵀ f: the torque rows of C₁ plus h_j.
  out.tau.noalias() = prob_.C1.topRows(12) * x_.head(n);
  out.tau += d.h.tail<12>();
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    if (stance_index_[i] >= 0) out.f_W[i] = x_.segment<3>(18 + 3 * stance_index_[i]);
  }
  return status;
}

}  // namespace perceptive
