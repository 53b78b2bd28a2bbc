// QP solver of the whole-body controller on a WBC-sized instance (30 variables, 18 equalities,
// 40 two-sided inequalities), cold and warm-started, with Ipopt on the same instances as the baseline.
//
//   bench_control --benchmark_filter=BM_Wbc --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// A ring of `period` instances (the benchmark argument) is generated once: each is the base instance moved
// along a smooth periodic path (H, g, A, b, C, l, u all change), so consecutive instances differ as
// consecutive control ticks do and the ring wraps around without a jump. The path amplitude is fixed, so a
// shorter period means larger changes per tick: with period 64 (0.16 s at 400 Hz) the active set changes
// on about a quarter of the ticks, with period 256 on fewer (counter set_changes). The warm benchmark
// warm-starts every tick from the previous tick's active set; the cold one solves the same ticks from
// scratch; Ipopt solves them too.
#include "perceptive/control/qp_solver.hpp"

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using perceptive::QpSolver;
using perceptive::QpStatus;

constexpr int kN = 30, kMeq = 18, kMin = 40;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Qp {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, l, u;
};

Eigen::MatrixXd gaussian(int r, int c, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = N(rng);
  return M;
}

// Base instance: H with condition number 1e3, bounds around a feasible x0 and a linear cost that
// pushes the optimum onto 10-12 of the inequality bounds (the most 30 - 18 equalities leave room for).
struct WbcInstances {
  std::vector<Qp> ticks;
  explicit WbcInstances(int period) {
    std::mt19937 rng(400);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    Qp base;
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(kN, kN, rng)).householderQ();
    Eigen::VectorXd ev(kN);
    for (int i = 0; i < kN; ++i) ev[i] = std::pow(1e3, double(i) / (kN - 1));
    base.H = Q * ev.asDiagonal() * Q.transpose();
    const Eigen::VectorXd x0 = gaussian(kN, 1, rng);
    base.A = gaussian(kMeq, kN, rng);
    base.b = base.A * x0;
    base.C = gaussian(kMin, kN, rng);
    const Eigen::VectorXd c0 = base.C * x0;
    base.l = c0.array() - 0.1 - 0.3 * Eigen::ArrayXd::Random(kMin).abs();
    base.u = c0.array() + 0.1 + 0.3 * Eigen::ArrayXd::Random(kMin).abs();
    for (int i = 0; i < kMin; i += 5) base.u[i] = kInf;  // some one-sided rows
    base.g = 30.0 * gaussian(kN, 1, rng);
    const Eigen::MatrixXd dH = 0.02 * Q * Eigen::VectorXd::Random(kN).cwiseAbs().asDiagonal() * Q.transpose();
    const Eigen::VectorXd dg = 0.3 * gaussian(kN, 1, rng), dx = 0.002 * gaussian(kN, 1, rng);
    const Eigen::MatrixXd dA = 1e-3 * gaussian(kMeq, kN, rng), dC = 1e-3 * gaussian(kMin, kN, rng);
    for (int k = 0; k < period; ++k) {
      const double s = std::sin(2.0 * M_PI * k / period), c = std::cos(2.0 * M_PI * k / period);
      Qp t = base;
      t.H += (1.0 + s) * dH;
      t.g += s * dg;
      t.A += c * dA;
      t.b = t.A * (x0 + s * dx);
      t.C += s * dC;
      const Eigen::VectorXd shift = (t.C - base.C) * x0;
      t.l += shift;
      t.u += shift;
      ticks.push_back(t);
    }
  }
};

const WbcInstances& instances(int period) {
  static const WbcInstances fast(64), slow(256);
  return period == 64 ? fast : slow;
}

QpStatus solveTick(QpSolver& s, const Qp& p) { return s.solve(p.H, p.g, p.A, p.b, p.C, p.l, p.u); }

void BM_WbcQpSolverCold(benchmark::State& state) {
  const auto& ticks = instances(static_cast<int>(state.range(0))).ticks;
  const int num_ticks = static_cast<int>(ticks.size());
  QpSolver solver(kN, kMeq, kMin);
  int k = 0;
  long iters = 0, active = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    const QpStatus st = solveTick(solver, ticks[k]);
    benchmark::DoNotOptimize(solver.x().data());
    failures += st != QpStatus::kOptimal;
    iters += solver.iterations();
    active += solver.numActiveIneq();
    ++solves;
    k = (k + 1) % num_ticks;
  }
  state.counters["iterations"] = double(iters) / solves;
  state.counters["active"] = double(active) / solves;
  state.counters["failures"] = double(failures);
}
BENCHMARK(BM_WbcQpSolverCold)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_WbcQpSolverWarm(benchmark::State& state) {
  const auto& ticks = instances(static_cast<int>(state.range(0))).ticks;
  const int num_ticks = static_cast<int>(ticks.size());
  QpSolver solver(kN, kMeq, kMin);
  solveTick(solver, ticks[num_ticks - 1]);
  Eigen::VectorXi prev = solver.ineqStatus();
  int k = 0;
  long iters = 0, active = 0, solves = 0, failures = 0, changes = 0;
  for (auto _ : state) {
    const Qp& p = ticks[k];
    const QpStatus st = solver.solve(p.H, p.g, p.A, p.b, p.C, p.l, p.u, prev);
    changes += prev != solver.ineqStatus();
    prev = solver.ineqStatus();  // same size every tick: no allocation
    benchmark::DoNotOptimize(solver.x().data());
    failures += st != QpStatus::kOptimal;
    iters += solver.iterations();
    active += solver.numActiveIneq();
    ++solves;
    k = (k + 1) % num_ticks;
  }
  state.counters["iterations"] = double(iters) / solves;
  state.counters["active"] = double(active) / solves;
  state.counters["failures"] = double(failures);
  state.counters["set_changes"] = double(changes) / solves;
}
BENCHMARK(BM_WbcQpSolverWarm)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

// Ipopt reference on the same ticks (dense Jacobian/Hessian, options as in the unit test).
class IpoptQp : public Ipopt::TNLP {
 public:
  explicit IpoptQp(const Qp* qp) : qp_(qp) {}
  void set(const Qp* qp) { qp_ = qp; }
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = kN;
    m = kMeq + kMin;
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (int i = 0; i < n; ++i) x_l[i] = -2e19, x_u[i] = 2e19;
    for (int i = 0; i < kMeq; ++i) g_l[i] = g_u[i] = qp_->b[i];
    for (int i = 0; i < kMin; ++i) {
      g_l[kMeq + i] = std::isinf(qp_->l[i]) ? -2e19 : qp_->l[i];
      g_u[kMeq + i] = std::isinf(qp_->u[i]) ? 2e19 : qp_->u[i];
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    f = 0.5 * xv.dot(qp_->H * xv) + qp_->g.dot(xv);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = qp_->H * xv + qp_->g;
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* gv) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> out(gv, m);
    out.head(kMeq) = qp_->A * xv;
    out.tail(kMin) = qp_->C * xv;
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* values) override {
    for (int i = 0, k = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          row[k] = i, col[k] = j;
        } else {
          values[k] = i < kMeq ? qp_->A(i, j) : qp_->C(i - kMeq, j);
        }
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col,
              Ipopt::Number* values) override {
    for (int i = 0, k = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          row[k] = i, col[k] = j;
        } else {
          values[k] = obj_factor * qp_->H(i, j);
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  Eigen::VectorXd x_;

 private:
  const Qp* qp_;
};

void BM_WbcQpIpoptReference(benchmark::State& state) {
  const auto& ticks = instances(static_cast<int>(state.range(0))).ticks;
  const int num_ticks = static_cast<int>(ticks.size());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    state.SkipWithError("Ipopt failed to initialise");
    return;
  }
  Ipopt::SmartPtr<IpoptQp> nlp = new IpoptQp(&ticks[0]);
  // Agreement with our solver on the ticks used, so the ratio compares equal answers.
  QpSolver solver(kN, kMeq, kMin);
  double max_dx = 0.0;
  long failures = 0;
  int k = 0;
  for (auto _ : state) {
    nlp->set(&ticks[k]);
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    state.PauseTiming();
    failures += st != Ipopt::Solve_Succeeded && st != Ipopt::Solved_To_Acceptable_Level;
    solveTick(solver, ticks[k]);
    max_dx = std::max(max_dx, (solver.x() - nlp->x_).lpNorm<Eigen::Infinity>());
    state.ResumeTiming();
    k = (k + 1) % num_ticks;
  }
  state.counters["max_dx_vs_ours"] = max_dx;
  state.counters["failures"] = double(failures);
}
BENCHMARK(BM_WbcQpIpoptReference)->Arg(64)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
