// Dual active-set QP solver of Goldfarb and Idnani [GI], Math. Programming 27 (1983) 1-33.
//
// Notation follows [GI] §3-4. Every constraint is stored as a half-space n^T x >= b (equalities as
// n^T x = b). Constraint ids: equality row i -> i; lower bound of inequality row i -> m_eq + 2 i
// (n = C_i, b = l_i); upper bound -> m_eq + 2 i + 1 (n = -C_i, b = -u_i).
//
// With H = L L^T and the active normals N (n x q), the solver keeps J = L^-T Q and the upper
// triangular R with J^T N = [R; 0] ([GI] eq. (3.4)); J_1 / J_2 are the first q / last n-q columns of J.
// For a constraint p with d = J^T n_p ([GI] eq. (4.1)):
//   primal step direction z = J_2 d_2,  dual step direction r = R^-1 d_1  ([GI] eqs. (4.6), (4.7)),
//   full step t2 = -s_p / (z^T n_p) with s_p = n_p^T x - b_p, z^T n_p = ||d_2||^2,
//   partial step t1 = min over active bounds with r_j > 0 of u_j / r_j  ([GI] step 2(b)).
// Adding a constraint zeroes d_2 below its first entry with one Householder reflection applied to J_2
// (equivalent to the Givens sequence of [GI] §4 and cheaper); dropping one restores R to triangular form
// with Givens rotations applied to the rows of R and the columns of J ([GI] §4, "deleting a constraint").
#include "perceptive/control/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace perceptive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkSettings(const QpSettings& s) {
  if (s.max_iterations < 0 || !(s.feasibility_tol > 0.0) || !(s.dependence_tol > 0.0) || !(s.pd_tol > 0.0)) {
    throw std::invalid_argument(
        "QpSettings: expected max_iterations >= 0 and positive tolerances, got max_iterations=" +
        std::to_string(s.max_iterations) + ", feasibility_tol=" + std::to_string(s.feasibility_tol) +
        ", dependence_tol=" + std::to_string(s.dependence_tol) + ", pd_tol=" + std::to_string(s.pd_tol));
  }
}

}  // namespace

const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration limit";
    case QpStatus::kNotPositiveDefinite: return "not positive definite";
    case QpStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

QpSolver::QpSolver(int max_vars, int max_eq, int max_ineq, const QpSettings& settings)
    : settings_(settings), max_n_(max_vars), max_eq_(max_eq), max_in_(max_ineq) {
  if (max_vars < 1 || max_eq < 0 || max_ineq < 0) {
    throw std::invalid_argument("QpSolver: expected max_vars >= 1, max_eq >= 0, max_ineq >= 0, got " +
                                std::to_string(max_vars) + ", " + std::to_string(max_eq) + ", " +
                                std::to_string(max_ineq));
  }
  checkSettings(settings);
  L_.setZero(max_n_, max_n_);
  J_.setZero(max_n_, max_n_);
  R_.setZero(max_n_, max_n_);
  W_.setZero(max_n_, max_n_);
  Hr_.setZero(max_n_, max_n_);
  perm_.setZero(max_n_);
  for (Eigen::VectorXd* v : {&d_, &z_, &r_, &np_, &hv_, &hw_, &w_, &y_, &x_, &u_, &x_out_}) {
    v->setZero(max_n_);
  }
  active_.setZero(max_n_);
  dependent_eq_.setZero(std::max(max_eq_, 1));
  Cx_.setZero(max_in_);
  c_norm_.setZero(max_in_);
  c_inv_norm_.setZero(max_in_);
  a_norm_.setZero(max_eq_);
  y_eq_.setZero(max_eq_);
  z_in_.setZero(max_in_);
  ineq_status_.setZero(max_in_);
}

void QpSolver::setSettings(const QpSettings& settings) {
  checkSettings(settings);
  settings_ = settings;
}

QpStatus QpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                         const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                         const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u) {
  return solveImpl(H, g, A_eq, b_eq, C, l, u, nullptr);
}

QpStatus QpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                         const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                         const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                         const Eigen::Ref<const Eigen::VectorXi>& warm_status) {
  if (warm_status.size() != C.rows()) {
    n_ = m_eq_ = m_in_ = q_ = q_eq_ = 0;
    iterations_ = 0;
    return status_ = QpStatus::kInvalidInput;
  }
  for (Eigen::Index i = 0; i < warm_status.size(); ++i) {
    if (warm_status[i] < -1 || warm_status[i] > 1) {
      n_ = m_eq_ = m_in_ = q_ = q_eq_ = 0;
      iterations_ = 0;
      return status_ = QpStatus::kInvalidInput;
    }
  }
  return solveImpl(H, g, A_eq, b_eq, C, l, u, warm_status.data());
}

// H = L L^T (right-looking, column oriented), then J = L^-T ([GI] step 0). Raw column loops: for the
// sizes of a WBC (n ~ 30) the per-call overhead of Eigen's dynamic segments dominated this function.
bool QpSolver::factorHessian(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  const int n = n_;
  const Eigen::Index ldl = L_.outerStride();
  double* L = L_.data();
  double max_diag = 0.0;
  for (int j = 0; j < n; ++j) {
    max_diag = std::max(max_diag, H(j, j));
    const double* hj = H.col(j).data();
    double* lj = L + j * ldl;
    for (int i = j; i < n; ++i) lj[i] = hj[i];
  }
  if (!(max_diag > 0.0)) return false;
  const double pivot_min = settings_.pd_tol * max_diag;
  for (int j = 0; j < n; ++j) {
    double* lj = L + j * ldl;
    if (!(lj[j] > pivot_min)) return false;
    const double ljj = std::sqrt(lj[j]);
    lj[j] = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < n; ++i) lj[i] *= inv;
    for (int k = j + 1; k < n; ++k) {
      double* lk = L + k * ldl;
      const double f = lj[k];
      for (int i = k; i < n; ++i) lk[i] -= f * lj[i];
    }
  }
  return true;
}

void QpSolver::formJ() {
  const int n = n_;
  const Eigen::Index ldl = L_.outerStride();
  const double* L = L_.data();
  // X = L^-1 column by column (forward substitution in axpy form), stored in J, then J = X^T.
  const Eigen::Index ldj = J_.outerStride();
  double* J = J_.data();
  for (int j = 0; j < n; ++j) {
    double* xj = J + j * ldj;
    for (int i = 0; i < n; ++i) xj[i] = 0.0;
    xj[j] = 1.0;
    for (int i = j; i < n; ++i) {
      const double* li = L + i * ldl;
      const double xi = xj[i] / li[i];
      xj[i] = xi;
      for (int k = i + 1; k < n; ++k) xj[k] -= xi * li[k];
    }
  }
  J_.topLeftCorner(n, n).transposeInPlace();
}

namespace {
// True if every entry is finite: x * 0 is 0 for finite x and NaN for +-inf and NaN, and a sum with a
// NaN term is NaN. Eigen's packet reduction vectorises this; a scalar compare-and-branch loop, or
// Eigen's allFinite(), was a visible share of a warm-started solve.
bool allFiniteCols(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  double acc = 0.0;
  for (Eigen::Index j = 0; j < M.cols(); ++j) acc += (M.col(j) * 0.0).sum();
  return acc == 0.0;
}

// Dot product of two contiguous arrays (Eigen's vectorised reduction).
inline double dot(const double* a, const double* b, int len) {
  if (len <= 0) return 0.0;
  return Eigen::Map<const Eigen::VectorXd>(a, len).dot(Eigen::Map<const Eigen::VectorXd>(b, len));
}
}  // namespace

void QpSolver::loadNormal(const Eigen::Ref<const Eigen::MatrixXd>& A_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                          int id) {
  if (id < m_eq_) {
    np_.head(n_) = A_eq.row(id).transpose();
  } else {
    const int row = (id - m_eq_) / 2;
    if ((id - m_eq_) % 2 == 0) {
      np_.head(n_) = C.row(row).transpose();
    } else {
      np_.head(n_) = -C.row(row).transpose();
    }
  }
}

double QpSolver::rhs(int id, const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::VectorXd>& l,
                     const Eigen::Ref<const Eigen::VectorXd>& u) const {
  if (id < m_eq_) return b_eq[id];
  const int row = (id - m_eq_) / 2;
  return (id - m_eq_) % 2 == 0 ? l[row] : -u[row];
}

// d = J^T n_p; with directions also r = R^-1 d_1 and z = J_2 d_2 ([GI] step 2(a)).
void QpSolver::computeStep(bool with_directions) {
  const int n = n_, q = q_;
  d_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * np_.head(n);
  if (!with_directions) return;
  // R r = d_1 by column-oriented back substitution (axpy form; Eigen's panel solver is slow at q ~ 30).
  r_.head(q) = d_.head(q);
  const Eigen::Index ldr = R_.outerStride();
  const double* R = R_.data();
  double* r = r_.data();
  for (int j = q - 1; j >= 0; --j) {
    const double* rj = R + j * ldr;
    const double t = r[j] / rj[j];
    r[j] = t;
    for (int i = 0; i < j; ++i) r[i] -= t * rj[i];
  }
  if (q < n) {
    z_.head(n).noalias() = J_.block(0, q, n, n - q) * d_.segment(q, n - q);
  } else {
    z_.head(n).setZero();
  }
}

bool QpSolver::isDependent() const {
  const int n = n_, q = q_;
  if (q >= n) return true;
  const double d2 = d_.segment(q, n - q).norm();
  return !(d2 > settings_.dependence_tol * d_.head(n).norm());
}

// Appends constraint id (whose d_ = J^T n is current) to the working set. If z_current, z_ = J_2 d_2
// is current too and J_2 v = z - alpha J e_q saves a matrix-vector product.
void QpSolver::addToWorkingSet(int id, bool z_current) {
  const int n = n_, q = q_, m = n - q;
  double alpha = d_[q];
  if (m > 1) {
    const double sigma = d_.segment(q, m).norm();
    alpha = d_[q] >= 0.0 ? -sigma : sigma;
    hv_.head(m) = d_.segment(q, m);
    hv_[0] -= alpha;
    const double vtv = hv_.head(m).squaredNorm();
    if (vtv > 0.0) {
      // J_2 <- J_2 (I - beta v v^T) maps J_2^T n to alpha e_1.
      if (z_current) {
        hw_.head(n) = z_.head(n) - alpha * J_.col(q).head(n);
      } else {
        hw_.head(n).noalias() = J_.block(0, q, n, m) * hv_.head(m);
      }
      hw_.head(n) *= 2.0 / vtv;
      J_.block(0, q, n, m).noalias() -= hw_.head(n) * hv_.head(m).transpose();
    }
  }
  R_.col(q).head(q) = d_.head(q);
  R_(q, q) = alpha;
  active_[q] = id;
  ++q_;
  if (id >= m_eq_) {
    ineq_status_[(id - m_eq_) / 2] = (id - m_eq_) % 2 == 0 ? -1 : 1;
  }
}

// Removes the constraint at working-set position k (an inequality, k >= q_eq_).
void QpSolver::dropFromWorkingSet(int k) {
  const int n = n_;
  const int id = active_[k];
  ineq_status_[(id - m_eq_) / 2] = 0;
  for (int c = k; c < q_ - 1; ++c) {
    R_.col(c).head(c + 2) = R_.col(c + 1).head(c + 2);
    active_[c] = active_[c + 1];
    u_[c] = u_[c + 1];
  }
  --q_;
  // R is now upper Hessenberg in columns k..q-1: rotate rows (j, j+1) to zero R(j+1, j).
  for (int j = k; j < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    const double rho = std::hypot(a, b);
    if (rho == 0.0) continue;
    const double c = a / rho, s = b / rho;
    R_(j, j) = rho;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      const double rj = R_(j, col), rj1 = R_(j + 1, col);
      R_(j, col) = c * rj + s * rj1;
      R_(j + 1, col) = -s * rj + c * rj1;
    }
    double* Jj = J_.col(j).data();
    double* Jj1 = J_.col(j + 1).data();
    for (int i = 0; i < n; ++i) {
      const double a_i = Jj[i], b_i = Jj1[i];
      Jj[i] = c * a_i + s * b_i;
      Jj1[i] = -s * a_i + c * b_i;
    }
  }
}

// Minimiser of the objective on the working set as equalities, and its multipliers:
// with y = J^T x (so that x^T H x = y^T y) and w = J^T g, y_1 = R^-T b_A, y_2 = -w_2, x = J y and
// R u = y_1 + w_1 (from J^T (H x + g) = J^T N u = [R u; 0]).
void QpSolver::solveOnWorkingSet(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                                 const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u) {
  const int n = n_, q = q_;
  w_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * g;
  for (int j = 0; j < q; ++j) y_[j] = rhs(active_[j], b_eq, l, u);
  R_.topLeftCorner(q, q).transpose().triangularView<Eigen::Lower>().solveInPlace(y_.head(q));
  y_.segment(q, n - q) = -w_.segment(q, n - q);
  x_.head(n).noalias() = J_.topLeftCorner(n, n) * y_.head(n);
  u_.head(q) = y_.head(q) + w_.head(q);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(u_.head(q));
}

void QpSolver::finish(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g) {
  const int n = n_;
  x_out_.head(n) = x_.head(n);
  // 1/2 x^T H x from the lower triangle only.
  double xhx = 0.0;
  for (int j = 0; j < n; ++j) {
    xhx += H(j, j) * x_[j] * x_[j];
    if (j + 1 < n) xhx += 2.0 * x_[j] * H.col(j).segment(j + 1, n - j - 1).dot(x_.segment(j + 1, n - j - 1));
  }
  objective_ = 0.5 * xhx + g.dot(x_.head(n));
  y_eq_.head(m_eq_).setZero();
  z_in_.head(m_in_).setZero();
  // [GI] sign H x + g = N u  ->  H x + g + A_eq^T y + C^T z = 0.
  for (int j = 0; j < q_; ++j) {
    const int id = active_[j];
    if (id < m_eq_) {
      y_eq_[id] = -u_[j];
    } else {
      const int row = (id - m_eq_) / 2;
      z_in_[row] = (id - m_eq_) % 2 == 0 ? -u_[j] : u_[j];
    }
  }
}

// [GI] step 1: the most violated bound not in the working set, violation scaled by the row norm; -1 if
// none is violated beyond the tolerance of QpSettings::feasibility_tol.
int QpSolver::mostViolated(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                           const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (m_in_ > 0) Cx_.head(m_in_).noalias() = C * x_.head(n_);
  const double x_inf = x_.head(n_).lpNorm<Eigen::Infinity>();
  int p = -1;
  double best = 0.0;
  for (int i = 0; i < m_in_; ++i) {
    if (ineq_status_[i] != 0) continue;
    const double scale = c_norm_[i] * x_inf;
    const double inv_norm = c_inv_norm_[i];
    if (l[i] != -kInf) {
      const double viol = l[i] - Cx_[i];
      if (viol > settings_.feasibility_tol * std::max({1.0, std::abs(l[i]), scale}) && viol * inv_norm > best) {
        best = viol * inv_norm;
        p = m_eq_ + 2 * i;
      }
    }
    if (u[i] != kInf) {
      const double viol = Cx_[i] - u[i];
      if (viol > settings_.feasibility_tol * std::max({1.0, std::abs(u[i]), scale}) && viol * inv_norm > best) {
        best = viol * inv_norm;
        p = m_eq_ + 2 * i + 1;
      }
    }
  }
  return p;
}

// Warm-start shortcut: solve the equality-constrained QP on the guessed working set W (all equality rows
// and the guessed bounds) directly, by the null-space method with variable reduction, and accept it if it
// is optimal (every bound satisfied, every multiplier of a bound >= 0); then no J = L^-T Q is needed.
//   P N = [L1; L2] U (LU with partial pivoting of the n x q normal matrix, in J_), so with P x = [x_B; x_N]
//   N^T x = b_W  <=>  x_B = L1^-T (U^-T b_W - L2^T x_N);  null-space basis Z = P^T [-L1^-T L2^T; I].
//   Reduced problem: (Z^T H Z) x_N = -Z^T (H x_0 + g), with Z^T H Z = Y^T Y, Y = L^T Z.
//   Multipliers from N u = H x + g: u = U^-1 L1^-1 (P (H x + g))_B.
// Returns false (and leaves the working set empty) when W is rank deficient or the solution is not optimal.
bool QpSolver::warmShortcut(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                            const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                            const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                            const int* warm_status) {
  const int n = n_;
  int q = 0;
  for (int i = 0; i < m_eq_; ++i) active_[q++] = i;
  for (int i = 0; i < m_in_; ++i) {
    if (warm_status[i] == 0) continue;
    const bool lower = warm_status[i] < 0;
    if ((lower && l[i] == -kInf) || (!lower && u[i] == kInf)) continue;
    if (q == n) return false;
    active_[q++] = m_eq_ + 2 * i + (lower ? 0 : 1);
  }
  if (q == 0) return false;
  const int k = n - q;
  const Eigen::Index ld = J_.outerStride();
  double* M = J_.data();
  for (int j = 0; j < q; ++j) {
    loadNormal(A_eq, C, active_[j]);
    J_.col(j).head(n) = np_.head(n);
    r_[j] = np_.head(n).norm();
    w_[j] = rhs(active_[j], b_eq, l, u);
  }
  for (int i = 0; i < n; ++i) perm_[i] = i;
  for (int c = 0; c < q; ++c) {
    double* col = M + c * ld;
    int piv = c;
    double best = std::abs(col[c]);
    for (int i = c + 1; i < n; ++i) {
      if (std::abs(col[i]) > best) best = std::abs(col[i]), piv = i;
    }
    if (!(best > settings_.dependence_tol * r_[c])) return false;
    if (piv != c) {
      for (int cc = 0; cc < q; ++cc) std::swap(M[cc * ld + c], M[cc * ld + piv]);
      std::swap(perm_[c], perm_[piv]);
    }
    const double inv = 1.0 / col[c];
    for (int i = c + 1; i < n; ++i) col[i] *= inv;
    for (int cc = c + 1; cc < q; ++cc) {
      double* o = M + cc * ld;
      const double f = o[c];
      for (int i = c + 1; i < n; ++i) o[i] -= f * col[i];
    }
  }
  // Particular solution in permuted coordinates: t = U^-T b_W, x_B = L1^-T t, x_N = 0.
  for (int j = 0; j < q; ++j) {
    const double* uj = M + j * ld;
    w_[j] = (w_[j] - dot(uj, w_.data(), j)) / uj[j];
  }
  for (int i = q - 1; i >= 0; --i) {
    const double* li = M + i * ld;
    w_[i] -= dot(li + i + 1, w_.data() + i + 1, q - i - 1);
  }
  x_.head(n).setZero();
  for (int i = 0; i < q; ++i) x_[perm_[i]] = w_[i];

  const Eigen::Index ldl = L_.outerStride();
  const double* L = L_.data();
  // grad = H x + g = L (L^T x) + g, into hw_ (y_ holds L^T x).
  auto gradient = [&]() {
    for (int i = 0; i < n; ++i) {
      const double* li = L + i * ldl;
      y_[i] = dot(li + i, x_.data() + i, n - i);
    }
    hw_.head(n) = g;
    for (int i = 0; i < n; ++i) {
      const double* li = L + i * ldl;
      const double yi = y_[i];
      for (int r = i; r < n; ++r) hw_[r] += li[r] * yi;
    }
  };
  gradient();
  if (k > 0) {
    // Null-space basis in original coordinates, Z (n x k) in R_: column c is P^T [-L1^-T l2_c; e_c].
    R_.topLeftCorner(n, k).setZero();
    for (int c = 0; c < k; ++c) {
      for (int j = 0; j < q; ++j) hv_[j] = M[j * ld + q + c];  // row q + c of L2
      for (int i = q - 1; i >= 0; --i) {
        const double* li = M + i * ld;
        hv_[i] -= dot(li + i + 1, hv_.data() + i + 1, q - i - 1);
      }
      for (int i = 0; i < q; ++i) R_(perm_[i], c) = -hv_[i];
      R_(perm_[q + c], c) = 1.0;
    }
    // Y = L^T Z (n x k) in W_, reduced Hessian Y^T Y (k x k) in Hr_, factored in place.
    for (int c = 0; c < k; ++c) {
      const double* zc = R_.col(c).data();
      for (int i = 0; i < n; ++i) {
        const double* li = L + i * ldl;
        W_(i, c) = dot(li + i, zc + i, n - i);
      }
    }
    for (int c = 0; c < k; ++c) {
      for (int r = c; r < k; ++r) Hr_(r, c) = W_.col(r).head(n).dot(W_.col(c).head(n));
      d_[c] = -R_.col(c).head(n).dot(hw_.head(n));
    }
    for (int j = 0; j < k; ++j) {
      double* hj = Hr_.col(j).data();
      if (!(hj[j] > 0.0)) return false;
      const double s = std::sqrt(hj[j]);
      hj[j] = s;
      for (int i = j + 1; i < k; ++i) hj[i] /= s;
      for (int c = j + 1; c < k; ++c) {
        double* hc = Hr_.col(c).data();
        for (int i = c; i < k; ++i) hc[i] -= hj[c] * hj[i];
      }
    }
    for (int j = 0; j < k; ++j) {  // forward, then backward substitution
      const double* hj = Hr_.col(j).data();
      d_[j] /= hj[j];
      for (int i = j + 1; i < k; ++i) d_[i] -= hj[i] * d_[j];
    }
    for (int j = k - 1; j >= 0; --j) {
      const double* hj = Hr_.col(j).data();
      double t = d_[j];
      for (int i = j + 1; i < k; ++i) t -= hj[i] * d_[i];
      d_[j] = t / hj[j];
    }
    x_.head(n).noalias() += R_.topLeftCorner(n, k) * d_.head(k);
    gradient();
  }
  // Multipliers: t = (P grad)_B, t <- L1^-1 t, u = U^-1 t.
  for (int j = 0; j < q; ++j) u_[j] = hw_[perm_[j]];
  for (int j = 0; j < q; ++j) {
    const double* lj = M + j * ld;
    for (int i = j + 1; i < q; ++i) u_[i] -= lj[i] * u_[j];
  }
  for (int j = q - 1; j >= 0; --j) {
    const double* uj = M + j * ld;
    u_[j] /= uj[j];
    for (int i = 0; i < j; ++i) u_[i] -= uj[i] * u_[j];
  }
  double u_max = 0.0;
  for (int j = m_eq_; j < q; ++j) u_max = std::max(u_max, std::abs(u_[j]));
  for (int j = m_eq_; j < q; ++j) {
    if (u_[j] < -settings_.feasibility_tol * std::max(1.0, u_max)) return false;
  }
  for (int j = m_eq_; j < q; ++j) {
    u_[j] = std::max(u_[j], 0.0);
    const int id = active_[j];
    ineq_status_[(id - m_eq_) / 2] = (id - m_eq_) % 2 == 0 ? -1 : 1;
  }
  if (mostViolated(C, l, u) >= 0) {
    ineq_status_.head(m_in_).setZero();
    return false;
  }
  q_ = q;
  q_eq_ = m_eq_;
  return true;
}

QpStatus QpSolver::solveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                             const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                             const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                             const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                             const Eigen::Ref<const Eigen::VectorXd>& u, const int* warm_status) {
  iterations_ = 0;
  q_ = q_eq_ = 0;
  num_dependent_eq_ = 0;
  objective_ = 0.0;
  const Eigen::Index n = H.rows(), m_eq = A_eq.rows(), m_in = C.rows();
  const bool sizes_ok = n >= 1 && n <= max_n_ && H.cols() == n && g.size() == n && m_eq <= max_eq_ &&
                        (A_eq.cols() == n || m_eq == 0) && b_eq.size() == m_eq && m_in <= max_in_ &&
                        (C.cols() == n || m_in == 0) && l.size() == m_in && u.size() == m_in;
  if (!sizes_ok) {
    n_ = m_eq_ = m_in_ = 0;
    return status_ = QpStatus::kInvalidInput;
  }
  n_ = static_cast<int>(n);
  m_eq_ = static_cast<int>(m_eq);
  m_in_ = static_cast<int>(m_in);
  ineq_status_.head(m_in_).setZero();
  y_eq_.head(m_eq_).setZero();
  z_in_.head(m_in_).setZero();
  x_out_.head(n_).setZero();

  // NaN/Inf checks ride on passes that are made anyway: the row norms of A_eq and C (a NaN/Inf entry
  // makes its row norm non-finite) and the Cholesky factorisation of H (a NaN/Inf entry of the lower
  // triangle makes it fail; only then is H scanned, to tell kInvalidInput from kNotPositiveDefinite).
  bool finite = allFiniteCols(g) && allFiniteCols(b_eq);
  for (int i = 0; i < m_in_ && finite; ++i) finite = !std::isnan(l[i]) && !std::isnan(u[i]);
  if (!finite) return status_ = QpStatus::kInvalidInput;

  for (int i = 0; i < m_in_; ++i) {
    if (l[i] > u[i] || l[i] == kInf || u[i] == -kInf) return status_ = QpStatus::kInfeasible;
  }
  // Row norms, accumulated column by column (the matrices are column major).
  c_norm_.head(m_in_).setZero();
  for (int j = 0; j < n_ && m_in_ > 0; ++j) c_norm_.head(m_in_) += C.col(j).cwiseAbs2();
  c_norm_.head(m_in_) = c_norm_.head(m_in_).cwiseSqrt();
  a_norm_.head(m_eq_).setZero();
  for (int j = 0; j < n_ && m_eq_ > 0; ++j) a_norm_.head(m_eq_) += A_eq.col(j).cwiseAbs2();
  a_norm_.head(m_eq_) = a_norm_.head(m_eq_).cwiseSqrt();
  if (!allFiniteCols(c_norm_.head(m_in_)) || !allFiniteCols(a_norm_.head(m_eq_))) {
    return status_ = QpStatus::kInvalidInput;
  }
  c_inv_norm_.head(m_in_) =
      c_norm_.head(m_in_).cwiseMax(std::numeric_limits<double>::min()).cwiseInverse();

  if (!factorHessian(H)) {
    bool h_finite = true;
    for (int j = 0; j < n_; ++j) h_finite = h_finite && allFiniteCols(H.col(j).segment(j, n_ - j));
    return status_ = h_finite ? QpStatus::kNotPositiveDefinite : QpStatus::kInvalidInput;
  }
  if (warm_status != nullptr && warmShortcut(g, A_eq, b_eq, C, l, u, warm_status)) {
    finish(H, g);
    return status_ = QpStatus::kOptimal;
  }
  formJ();

  // Initial working set: equalities (skipping linearly dependent rows), then the warm-start guess.
  for (int i = 0; i < m_eq_; ++i) {
    loadNormal(A_eq, C, i);
    computeStep(false);
    if (isDependent()) {
      dependent_eq_[num_dependent_eq_++] = i;
    } else {
      addToWorkingSet(i, false);
    }
  }
  q_eq_ = q_;
  if (warm_status != nullptr) {
    for (int i = 0; i < m_in_; ++i) {
      if (warm_status[i] == 0 || q_ == n_) continue;
      const bool lower = warm_status[i] < 0;
      if ((lower && l[i] == -kInf) || (!lower && u[i] == kInf)) continue;
      const int id = m_eq_ + 2 * i + (lower ? 0 : 1);
      loadNormal(A_eq, C, id);
      computeStep(false);
      if (!isDependent()) addToWorkingSet(id, false);
    }
  }
  solveOnWorkingSet(g, b_eq, l, u);
  const double x_inf = x_.head(n_).lpNorm<Eigen::Infinity>();

  // A skipped equality row is a combination of earlier rows, so its residual at any x satisfying those
  // rows is the same number: nonzero means the equalities are inconsistent.
  for (int k = 0; k < num_dependent_eq_; ++k) {
    const int i = dependent_eq_[k];
    const double res = A_eq.row(i).dot(x_.head(n_)) - b_eq[i];
    const double tol = settings_.feasibility_tol * std::max({1.0, std::abs(b_eq[i]), a_norm_[i] * x_inf});
    if (std::abs(res) > tol) return status_ = QpStatus::kInfeasible;
  }

  // Warm start: drop guessed bounds with a negative multiplier until the pair (x, A) is dual feasible.
  while (q_ > q_eq_) {
    int k_min = -1;
    double u_min = 0.0, u_max = 0.0;
    for (int j = q_eq_; j < q_; ++j) {
      u_max = std::max(u_max, std::abs(u_[j]));
      if (u_[j] < u_min) {
        u_min = u_[j];
        k_min = j;
      }
    }
    if (k_min < 0 || u_min >= -settings_.feasibility_tol * std::max(1.0, u_max)) break;
    if (iterations_ >= settings_.max_iterations) {
      finish(H, g);
      return status_ = QpStatus::kIterationLimit;
    }
    dropFromWorkingSet(k_min);
    ++iterations_;
    solveOnWorkingSet(g, b_eq, l, u);
  }
  for (int j = q_eq_; j < q_; ++j) u_[j] = std::max(u_[j], 0.0);

  // [GI] main loop.
  for (;;) {
    // Step 1: the most violated bound.
    const int p = mostViolated(C, l, u);
    if (p < 0) break;

    // Step 2: make p active, dropping blocking bounds on the way.
    double u_p = 0.0;
    loadNormal(A_eq, C, p);
    const double b_p = rhs(p, b_eq, l, u);
    for (;;) {
      if (iterations_ >= settings_.max_iterations) {
        finish(H, g);
        return status_ = QpStatus::kIterationLimit;
      }
      computeStep(true);
      const int q = q_;
      // Step 2(b): partial step length t1 (largest dual step keeping the bound multipliers >= 0).
      const double r_tol = settings_.dependence_tol * std::max(1.0, r_.head(q).lpNorm<Eigen::Infinity>());
      double t1 = kInf;
      int k_block = -1;
      for (int j = q_eq_; j < q; ++j) {
        if (r_[j] > r_tol) {
          const double ratio = u_[j] / r_[j];
          if (ratio < t1) {
            t1 = ratio;
            k_block = j;
          }
        }
      }
      ++iterations_;
      if (isDependent()) {
        // z = 0: n_p lies in the span of the active normals; no primal step is possible.
        if (k_block < 0) return status_ = QpStatus::kInfeasible;  // [GI] step 2(c)(i)
        u_.head(q) -= t1 * r_.head(q);                               // [GI] step 2(c)(ii): dual step only
        u_p += t1;
        dropFromWorkingSet(k_block);
        continue;
      }
      const double s_p = np_.head(n_).dot(x_.head(n_)) - b_p;
      const double t2 = std::max(0.0, -s_p / d_.segment(q, n_ - q).squaredNorm());
      const double t = std::min(t1, t2);
      x_.head(n_) += t * z_.head(n_);  // [GI] step 2(c)(iii)
      u_.head(q) -= t * r_.head(q);
      u_p += t;
      if (t2 <= t1) {  // full step: p becomes active
        addToWorkingSet(p, true);
        u_[q] = u_p;
        break;
      }
      dropFromWorkingSet(k_block);  // partial step: the blocking bound leaves
    }
  }
  finish(H, g);
  return status_ = QpStatus::kOptimal;
}

}  // namespace perceptive
