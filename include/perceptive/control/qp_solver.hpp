#pragma once
/// \file
/// Dense strictly convex QP solver for the 400 Hz whole-body controller: the dual active-set method of
/// Goldfarb and Idnani, "A numerically stable dual method for solving strictly convex quadratic
/// programs", Math. Programming 27 (1983) 1-33 (referred to as [GI] below).
///
/// Problem (n variables, m_eq equality rows, m_in two-sided inequality rows):
///
///     minimise    1/2 x^T H x + g^T x
///     subject to  A_eq x  = b_eq                (m_eq rows)
///                 l <= C x <= u                  (m_in rows; l_i = -inf or u_i = +inf for one-sided rows)
///
/// H must be symmetric positive definite; only its lower triangle is used. A positive semi-definite
/// Hessian must be regularised by the caller (e.g. H + 1e-8 I); a non-PD H is detected in the Cholesky
/// factorisation and reported as QpStatus::kNotPositiveDefinite.
///
/// Multiplier convention (the same as OSQP's): at the solution
///
///     H x + g + A_eq^T y_eq + C^T z_in = 0,
///
/// y_eq is free, z_in,i >= 0 only if the upper bound of row i is active (C_i x = u_i), z_in,i <= 0 only if
/// the lower bound is active (C_i x = l_i), and z_in,i = 0 for an inactive row.
///
/// All storage is allocated in the constructor for the maximum sizes; solve() accepts any actual size up
/// to those maxima, never allocates and never throws.
#include <Eigen/Core>

namespace perceptive {

/// Outcome of QpSolver::solve().
enum class QpStatus {
  kOptimal,              ///< KKT conditions hold to the tolerances of QpSettings.
  kInfeasible,           ///< The constraints admit no point (inconsistent equalities, empty inequality set, l > u).
  kIterationLimit,       ///< QpSettings::max_iterations active-set changes were made without reaching the optimum.
  kNotPositiveDefinite,  ///< The Cholesky factorisation of H found a pivot <= pd_tol * max_i H_ii.
  kInvalidInput,         ///< Sizes exceed the maxima or disagree, the used data hold NaN/Inf (bounds may be +-inf;
                         ///< a row of A_eq or C whose squared norm overflows counts as Inf), bad warm start.
};

/// Short name of a status ("optimal", "infeasible", ...), for logs written by the caller.
const char* toString(QpStatus status);

/// Tolerances and limits. All tolerances are relative to the scale of the quantity they test (documented
/// per member), so that scaling the problem does not change the active set that is found.
struct QpSettings {
  /// Cap on the number of active-set changes (one constraint added or dropped = one iteration) after
  /// the initial working set (equalities and warm-start rows) is formed.
  int max_iterations = 1000;
  /// A half-space n^T x >= b counts as violated when n^T x - b < -feasibility_tol * max(1, |b|, ||n||_2 ||x||_inf);
  /// the same relative tolerance checks dependent equality rows for consistency, and a warm-start bound
  /// counts as dual infeasible when its multiplier is < -feasibility_tol * max(1, max_j |u_j|).
  double feasibility_tol = 1e-10;
  /// A constraint normal n is linearly dependent on the active normals when, in the Cholesky-factored
  /// space, the part of J^T n orthogonal to the active set satisfies ||(J^T n)_2|| <= dependence_tol * ||J^T n||
  /// (warm-start shortcut: an LU pivot <= dependence_tol * ||n||). Dual step components r_j <=
  /// dependence_tol * max(1, ||r||_inf) are treated as zero in the partial-step ratio test.
  double dependence_tol = 1e-10;
  /// H is not positive definite when a Cholesky pivot is <= pd_tol * max_i H_ii.
  double pd_tol = 1e-14;
};

/// Workspace and result of the dual active-set QP solver (see the file comment for the problem).
///
/// Typical use in a control loop:
///
///     QpSolver qp(30, 18, 40);                            // once, allocates
///     QpStatus s = qp.solve(H, g, A, b, C, l, u);          // first tick: cold start
///     s = qp.solve(H, g, A, b, C, l, u, qp.ineqStatus());  // next ticks: warm start from the last active set
class QpSolver {
 public:
  /// Allocates all storage for problems of up to max_vars variables, max_eq equality rows and max_ineq
  /// inequality rows. Throws std::invalid_argument if max_vars < 1, max_eq < 0 or max_ineq < 0, or if
  /// settings hold a negative iteration cap or a non-positive tolerance.
  QpSolver(int max_vars, int max_eq, int max_ineq, const QpSettings& settings = QpSettings());

  /// Solves the QP from a cold start (the working set starts with the equality rows only).
  /// \param H     (n x n) symmetric positive definite Hessian; only the lower triangle is used.
  /// \param g     (n) linear cost.
  /// \param A_eq  (m_eq x n) equality rows; linearly dependent rows are skipped if consistent.
  /// \param b_eq  (m_eq) equality right-hand side.
  /// \param C     (m_in x n) inequality rows.
  /// \param l     (m_in) lower bounds, -inf allowed.
  /// \param u     (m_in) upper bounds, +inf allowed; l_i > u_i gives kInfeasible.
  /// Preconditions: n <= max_vars, m_eq <= max_eq, m_in <= max_ineq (else kInvalidInput).
  /// Never throws, never allocates. The results below refer to the last call.
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_eq, const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                 const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                 const Eigen::Ref<const Eigen::VectorXd>& u);

  /// Solves the QP warm-started from a guess of the active inequality bounds.
  /// \param warm_status (m_in) per inequality row: -1 lower bound guessed active, +1 upper bound guessed
  ///        active, 0 inactive; typically ineqStatus() of the previous tick. Any other value gives
  ///        kInvalidInput; a guess on an infinite bound is ignored.
  /// First, the equality-constrained QP on the guessed working set (all equality rows plus the guessed
  /// bounds) is solved directly by the null-space method (LU with partial pivoting of the working-set
  /// normals, reduced Hessian Z^T H Z); if that point satisfies every bound and every guessed bound has a
  /// multiplier >= 0, it is the optimum and is returned after 0 iterations (the common case in a control
  /// loop, and the cheap one: no [GI] factorisation is built). Otherwise the [GI] path runs: the guessed
  /// bounds are added to the working set after the equalities (skipping linearly dependent ones), the
  /// solution on that working set is computed, guessed bounds with a negative multiplier are dropped one
  /// at a time (most negative first; each drop counts as an iteration) until the pair is dual feasible,
  /// and the ordinary dual iterations continue from there ([GI] only needs a dual-feasible starting pair).
  QpStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A_eq, const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                 const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                 const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXi>& warm_status);

  /// Status of the last solve.
  QpStatus status() const { return status_; }
  /// (n) primal solution of the last solve. For kIterationLimit the last (dual-feasible, primal
  /// infeasible) iterate; for the other non-optimal statuses unspecified.
  Eigen::Ref<const Eigen::VectorXd> x() const { return x_out_.head(n_); }
  /// Objective 1/2 x^T H x + g^T x at x().
  double objective() const { return objective_; }
  /// (m_eq) equality multipliers (sign convention in the file comment); 0 for skipped dependent rows.
  Eigen::Ref<const Eigen::VectorXd> yEq() const { return y_eq_.head(m_eq_); }
  /// (m_in) inequality multipliers: >= 0 on an active upper bound, <= 0 on an active lower bound, else 0.
  Eigen::Ref<const Eigen::VectorXd> zIneq() const { return z_in_.head(m_in_); }
  /// (m_in) active set: -1 lower bound active, +1 upper bound active, 0 inactive. Pass it to the warm
  /// solve of the next tick.
  Eigen::Ref<const Eigen::VectorXi> ineqStatus() const { return ineq_status_.head(m_in_); }
  /// Number of active inequality bounds at the end of the last solve.
  int numActiveIneq() const { return q_ - q_eq_; }
  /// Number of equality rows skipped as linearly dependent (and consistent) in the last solve.
  int numDependentEq() const { return num_dependent_eq_; }
  /// Active-set changes made by the last solve (see QpSettings::max_iterations).
  int iterations() const { return iterations_; }

  const QpSettings& settings() const { return settings_; }
  /// Replaces the settings (not real-time safe only in the sense that it may throw std::invalid_argument
  /// on invalid values, as the constructor does).
  void setSettings(const QpSettings& settings);

  int maxVars() const { return max_n_; }
  int maxEq() const { return max_eq_; }
  int maxIneq() const { return max_in_; }

 private:
  QpStatus solveImpl(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& A_eq, const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                     const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                     const Eigen::Ref<const Eigen::VectorXd>& u, const int* warm_status);
  bool factorHessian(const Eigen::Ref<const Eigen::MatrixXd>& H);
  void formJ();
  int mostViolated(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& l,
                   const Eigen::Ref<const Eigen::VectorXd>& u);
  bool warmShortcut(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& A_eq,
                    const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                    const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const int* warm_status);
  void loadNormal(const Eigen::Ref<const Eigen::MatrixXd>& A_eq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                  int id);
  void computeStep(bool with_directions);
  bool isDependent() const;
  void addToWorkingSet(int id, bool z_current);
  void dropFromWorkingSet(int k);
  void solveOnWorkingSet(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::VectorXd>& b_eq,
                         const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u);
  double rhs(int id, const Eigen::Ref<const Eigen::VectorXd>& b_eq, const Eigen::Ref<const Eigen::VectorXd>& l,
             const Eigen::Ref<const Eigen::VectorXd>& u) const;
  void finish(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g);

  QpSettings settings_;
  int max_n_, max_eq_, max_in_;
  int n_ = 0, m_eq_ = 0, m_in_ = 0;

  // Factorisation [GI §3]: H = L L^T, J = L^-T Q, and J^T N = [R; 0] for the active normals N (n x q).
  Eigen::MatrixXd L_;  // (max_n x max_n) Cholesky factor, lower
  Eigen::MatrixXd J_;  // (max_n x max_n)
  Eigen::MatrixXd R_;  // (max_n x max_n) upper triangular, q x q block used
  Eigen::VectorXd d_;   // (max_n) J^T n_p for the constraint being added
  Eigen::VectorXd z_;   // (max_n) primal step direction J_2 d_2
  Eigen::VectorXd r_;   // (max_n) dual step direction R^-1 d_1
  Eigen::VectorXd np_;  // (max_n) normal n_p of the constraint being added
  Eigen::VectorXd hv_, hw_;  // (max_n) Householder vector and J_2 v
  Eigen::VectorXd w_, y_;    // (max_n) J^T g and J^T x on the working set
  Eigen::VectorXd x_;  // (max_n) current iterate
  Eigen::VectorXd u_;  // (max_n) multipliers of the working set, [GI] sign (H x + g = N u, u >= 0 on bounds)
  Eigen::VectorXi active_;  // (max_n) constraint ids of the working set, equalities first
  // Warm-start shortcut (null-space method on the guessed working set).
  Eigen::MatrixXd W_;       // (max_n x max_n) Y = L^T Z
  Eigen::MatrixXd Hr_;      // (max_n x max_n) reduced Hessian Z^T H Z and its Cholesky factor
  Eigen::VectorXi perm_;    // (max_n) row permutation of the LU of the working-set normals
  int q_ = 0;     // size of the working set
  int q_eq_ = 0;  // equalities in the working set (they occupy positions 0..q_eq_-1)
  Eigen::VectorXi dependent_eq_;  // (max_eq) ids of skipped equality rows
  int num_dependent_eq_ = 0;

  Eigen::VectorXd Cx_;      // (max_in) C x
  Eigen::VectorXd c_norm_;  // (max_in) ||C_i||_2
  Eigen::VectorXd c_inv_norm_;  // (max_in) 1 / ||C_i||_2 (guarded against 0)
  Eigen::VectorXd a_norm_;  // (max_eq) ||A_eq,i||_2

  // Results.
  QpStatus status_ = QpStatus::kInvalidInput;
  Eigen::VectorXd x_out_, y_eq_, z_in_;
  Eigen::VectorXi ineq_status_;
  double objective_ = 0.0;
  int iterations_ = 0;
};

}  // namespace perceptive
