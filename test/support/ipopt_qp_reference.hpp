#pragma once
/// \file
/// Ipopt as the independent reference QP solver of the tests (QP solver, WBC levels): the dense QP
///   min ½ xᵀHx + gᵀx  s.t.  A x = b,  l <= C x <= u
/// through Ipopt's C++ TNLP interface with dense Jacobian and Hessian, banner off, tol 1e-12 and the bounds
/// unrelaxed. Needs the test's IPOPT flag (perceptive_dep::ipopt: include dir and -DHAVE_CSTDDEF).
#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace perceptive::test {

/// A QP instance: min 1/2 x^T H x + g^T x  s.t.  A x = b,  l <= C x <= u.
struct Qp {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, l, u;
  int n() const { return static_cast<int>(H.rows()); }
  int meq() const { return static_cast<int>(A.rows()); }
  int min() const { return static_cast<int>(C.rows()); }
};

// ---------------------------------------------------------------------------------------------------
// Reference: Ipopt through its C++ TNLP interface (dense Jacobian and Hessian).
class IpoptQp : public Ipopt::TNLP {
 public:
  explicit IpoptQp(const Qp& qp) : qp_(qp) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = qp_.n();
    m = qp_.meq() + qp_.min();
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (int i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    for (int i = 0; i < qp_.meq(); ++i) g_l[i] = g_u[i] = qp_.b[i];
    for (int i = 0; i < qp_.min(); ++i) {
      g_l[qp_.meq() + i] = std::isinf(qp_.l[i]) ? -2e19 : qp_.l[i];
      g_u[qp_.meq() + i] = std::isinf(qp_.u[i]) ? 2e19 : qp_.u[i];
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    std::fill(x, x + n, 0.0);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    f = 0.5 * xv.dot(qp_.H * xv) + qp_.g.dot(xv);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = qp_.H * xv + qp_.g;
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* gv) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> out(gv, m);
    out.head(qp_.meq()) = qp_.A * xv;
    out.tail(qp_.min()) = qp_.C * xv;
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* values) override {
    int k = 0;
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          row[k] = i;
          col[k] = j;
        } else {
          values[k] = i < qp_.meq() ? qp_.A(i, j) : qp_.C(i - qp_.meq(), j);
        }
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col,
              Ipopt::Number* values) override {
    int k = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          row[k] = i;
          col[k] = j;
        } else {
          values[k] = obj_factor * qp_.H(i, j);
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj;
  }
  const Qp& qp_;
  Eigen::VectorXd x_, lambda_;  // Ipopt's lambda: grad f + J^T lambda = 0, our sign convention
  double objective_ = 0.0;
};

struct IpoptResult {
  bool ok = false;
  int status = 0;
  Eigen::VectorXd x, y, z;
  double objective = 0.0;
};

class IpoptReference {
 public:
  IpoptReference() : app_(IpoptApplicationFactory()) {
    app_->Options()->SetStringValue("sb", "yes");
    app_->Options()->SetIntegerValue("print_level", 0);
    app_->Options()->SetNumericValue("tol", 1e-12);
    app_->Options()->SetStringValue("mu_strategy", "adaptive");
    app_->Options()->SetStringValue("hessian_constant", "yes");
    app_->Options()->SetStringValue("jac_c_constant", "yes");
    app_->Options()->SetStringValue("jac_d_constant", "yes");
    // Ipopt relaxes every bound by 1e-8 relative by default, which moves its optimum (and lowers its
    // objective) by more than the agreement asked for here; compare against the unrelaxed problem.
    app_->Options()->SetNumericValue("bound_relax_factor", 0.0);
    if (app_->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialise");
  }
  IpoptResult solve(const Qp& qp) {
    Ipopt::SmartPtr<IpoptQp> nlp = new IpoptQp(qp);
    const Ipopt::ApplicationReturnStatus st = app_->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    IpoptResult r;
    r.status = st;
    // At tol = 1e-12 Ipopt sometimes stops with "search direction becomes too small" on the badly
    // conditioned instances: it has reached its precision limit; the agreement checks still apply.
    r.ok = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level ||
           st == Ipopt::Search_Direction_Becomes_Too_Small;
    if (nlp->x_.size() != qp.n() || nlp->lambda_.size() != qp.meq() + qp.min()) {
      r.ok = false;  // Ipopt stopped before finalize_solution
      return r;
    }
    r.x = nlp->x_;
    r.y = nlp->lambda_.head(qp.meq());
    r.z = nlp->lambda_.tail(qp.min());
    r.objective = nlp->objective_;
    return r;
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
};

}  // namespace perceptive::test
