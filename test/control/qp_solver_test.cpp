// Tests of the Goldfarb-Idnani QP solver against Ipopt (interior point, an independent method) and
// against problems whose optimum is known by construction, plus KKT checks on every solution.
#include "perceptive/control/qp_solver.hpp"

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "ipopt_qp_reference.hpp"

namespace perceptive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::IpoptReference;
using test::IpoptResult;
using test::Qp;

IpoptReference& ipopt() {
  static IpoptReference ref;
  return ref;
}

// ---------------------------------------------------------------------------------------------------
// Problem generators.

/// Random symmetric PD matrix with eigenvalues log-uniform in [1, cond], random eigenvectors.
Eigen::MatrixXd randomPd(int n, double cond, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < G.size(); ++i) G.data()[i] = N(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda[i] = std::pow(cond, n == 1 ? 0.0 : double(i) / (n - 1));
  std::shuffle(lambda.data(), lambda.data() + n, rng);
  Eigen::MatrixXd H = Q * lambda.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

Eigen::MatrixXd randomMatrix(int r, int c, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = N(rng);
  return M;
}

/// Feasible by construction: x0 satisfies all constraints; a strong linear cost pushes the optimum onto
/// many bounds. Row types: two-sided, lower only, upper only, and l == u (equality as a bound pair).
Qp randomFeasibleQp(int n, int meq, int min, double cond, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Qp qp;
  qp.H = randomPd(n, cond, rng);
  const Eigen::VectorXd x0 = randomMatrix(n, 1, rng);
  qp.A = randomMatrix(meq, n, rng);
  qp.b = qp.A * x0;
  qp.C = randomMatrix(min, n, rng);
  const Eigen::VectorXd c0 = qp.C * x0;
  qp.l.resize(min);
  qp.u.resize(min);
  int pinned = 0;  // rows with l == u; kept few so that Ipopt keeps enough degrees of freedom
  for (int i = 0; i < min; ++i) {
    double type = U(rng);
    if (type >= 0.97 && 2 * (meq + pinned + 1) > n) type = 0.0;
    const double lo = c0[i] - 0.05 - U(rng), hi = c0[i] + 0.05 + U(rng);
    if (type < 0.55) {
      qp.l[i] = lo, qp.u[i] = hi;
    } else if (type < 0.75) {
      qp.l[i] = lo, qp.u[i] = kInf;
    } else if (type < 0.97) {
      qp.l[i] = -kInf, qp.u[i] = hi;
    } else {
      qp.l[i] = qp.u[i] = c0[i];
      ++pinned;
    }
  }
  qp.g = randomMatrix(n, 1, rng) * (1.0 + 10.0 * U(rng)) * std::sqrt(cond);
  return qp;
}

/// Known optimum x_star: rows in `active` are tight at x_star (lower or upper at random) with multiplier
/// magnitudes from `mult` (0 gives a weakly active, degenerate bound); g is set from the KKT conditions.
struct KnownQp {
  Qp qp;
  Eigen::VectorXd x_star;
};

KnownQp knownOptimumQp(int n, int meq, const Eigen::MatrixXd& C, const std::vector<int>& active_rows,
                       const std::vector<double>& mult, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  KnownQp k;
  Qp& qp = k.qp;
  qp.H = randomPd(n, 100.0, rng);
  k.x_star = randomMatrix(n, 1, rng);
  qp.A = randomMatrix(meq, n, rng);
  qp.b = qp.A * k.x_star;
  qp.C = C;
  const int min = static_cast<int>(C.rows());
  const Eigen::VectorXd c0 = C * k.x_star;
  qp.l = c0.array() - 0.5 - Eigen::ArrayXd::Constant(min, 1.0);
  qp.u = c0.array() + 0.5 + Eigen::ArrayXd::Constant(min, 1.0);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(min);
  for (std::size_t a = 0; a < active_rows.size(); ++a) {
    const int i = active_rows[a];
    if (U(rng) < 0.5) {
      qp.l[i] = c0[i];
      z[i] = -mult[a];
    } else {
      qp.u[i] = c0[i];
      z[i] = mult[a];
    }
  }
  const Eigen::VectorXd y = randomMatrix(meq, 1, rng);
  qp.g = -(qp.H * k.x_star + qp.A.transpose() * y + qp.C.transpose() * z);
  return k;
}

// ---------------------------------------------------------------------------------------------------
// Independent KKT check of a solution (stationarity, primal feasibility, complementarity, dual sign).
void expectKkt(const Qp& qp, const QpSolver& s, double tol) {
  const Eigen::VectorXd x = s.x(), y = s.yEq(), z = s.zIneq();
  const Eigen::VectorXi st = s.ineqStatus();
  const Eigen::VectorXd hx = qp.H * x;
  const Eigen::VectorXd aty = qp.A.transpose() * y, ctz = qp.C.transpose() * z;
  const double stat_scale = std::max({1.0, qp.g.lpNorm<Eigen::Infinity>(), hx.lpNorm<Eigen::Infinity>(),
                                      aty.size() ? aty.lpNorm<Eigen::Infinity>() : 0.0,
                                      ctz.size() ? ctz.lpNorm<Eigen::Infinity>() : 0.0});
  EXPECT_LE((hx + qp.g + aty + ctz).lpNorm<Eigen::Infinity>(), tol * stat_scale) << "stationarity";
  const double xs = std::max(1.0, x.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < qp.meq(); ++i) {
    EXPECT_NEAR(qp.A.row(i).dot(x), qp.b[i], tol * xs * std::max(1.0, qp.A.row(i).norm())) << "eq " << i;
  }
  for (int i = 0; i < qp.min(); ++i) {
    const double cx = qp.C.row(i).dot(x);
    const double ti = tol * xs * std::max(1.0, qp.C.row(i).norm());
    EXPECT_GE(cx, qp.l[i] - ti) << "lower " << i;
    EXPECT_LE(cx, qp.u[i] + ti) << "upper " << i;
    const double zs = std::max(1.0, z.lpNorm<Eigen::Infinity>());
    if (st[i] == 1) {
      EXPECT_NEAR(cx, qp.u[i], ti) << "active upper " << i;
      EXPECT_GE(z[i], -tol * zs) << "dual sign upper " << i;
    } else if (st[i] == -1) {
      EXPECT_NEAR(cx, qp.l[i], ti) << "active lower " << i;
      EXPECT_LE(z[i], tol * zs) << "dual sign lower " << i;
    } else {
      EXPECT_EQ(z[i], 0.0) << "inactive row has a multiplier " << i;
    }
    // Complementarity in product form, against the bound the multiplier's sign selects.
    if (z[i] > 0.0) {
      EXPECT_LE(z[i] * std::abs(cx - qp.u[i]), tol * zs * xs * std::max(1.0, qp.C.row(i).norm()));
    }
    if (z[i] < 0.0) {
      EXPECT_LE(-z[i] * std::abs(cx - qp.l[i]), tol * zs * xs * std::max(1.0, qp.C.row(i).norm()));
    }
  }
  // Relative to the size of the two terms: f itself may be the small difference of large ones.
  const double f = 0.5 * x.dot(hx) + qp.g.dot(x);
  EXPECT_NEAR(s.objective(), f, 1e-10 * std::max({1.0, std::abs(x.dot(hx)), std::abs(qp.g.dot(x))}));
}

QpStatus solve(QpSolver& s, const Qp& qp) { return s.solve(qp.H, qp.g, qp.A, qp.b, qp.C, qp.l, qp.u); }
QpStatus solveWarm(QpSolver& s, const Qp& qp, const Eigen::VectorXi& warm) {
  return s.solve(qp.H, qp.g, qp.A, qp.b, qp.C, qp.l, qp.u, warm);
}

// ---------------------------------------------------------------------------------------------------

TEST(QpSolver, AgreesWithIpoptOnRandomFeasibleProblems) {
  std::mt19937 rng(20200401);
  std::uniform_int_distribution<int> pick_n(2, 30);
  const double conds[] = {1.0, 1e2, 1e4, 1e6};
  QpSolver solver(30, 18, 40);
  int solved = 0, total_active = 0, max_active = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    int n, meq, min;
    if (trial % 4 == 0) {
      n = 30, meq = 18, min = 40;  // WBC size
    } else {
      n = pick_n(rng);
      meq = std::uniform_int_distribution<int>(0, std::min(18, n - 1))(rng);
      min = std::uniform_int_distribution<int>(0, 40)(rng);
    }
    const double cond = conds[trial % 4 == 0 ? (trial / 4) % 4 : trial % 4];
    const Qp qp = randomFeasibleQp(n, meq, min, cond, rng);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " n=" << n << " meq=" << meq << " min=" << min
                                      << " cond=" << cond);
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
    expectKkt(qp, solver, 1e-8);
    const IpoptResult ref = ipopt().solve(qp);
    ASSERT_TRUE(ref.ok) << "Ipopt status " << ref.status;
    const double xs = std::max(1.0, ref.x.lpNorm<Eigen::Infinity>());
    EXPECT_LE((solver.x() - ref.x).lpNorm<Eigen::Infinity>(), 1e-6 * xs);
    EXPECT_NEAR(solver.objective(), ref.objective, 1e-8 * std::max(1.0, std::abs(ref.objective)));
    total_active += solver.numActiveIneq();
    max_active = std::max(max_active, solver.numActiveIneq());
    ++solved;
  }
  EXPECT_EQ(solved, 1000);
  // The generator is meant to exercise the active set: on average several bounds are active.
  EXPECT_GT(total_active, 3 * solved);
  RecordProperty("mean_active", std::to_string(double(total_active) / solved));
  RecordProperty("max_active", std::to_string(max_active));
}

TEST(QpSolver, MultipliersAgreeWithIpoptOnWbcSize) {
  std::mt19937 rng(7);
  QpSolver solver(30, 18, 40);
  for (int trial = 0; trial < 50; ++trial) {
    const Qp qp = randomFeasibleQp(30, 18, 40, 1e2, rng);
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
    const IpoptResult ref = ipopt().solve(qp);
    ASSERT_TRUE(ref.ok);
    const double ys = std::max(1.0, ref.y.lpNorm<Eigen::Infinity>());
    const double zs = std::max(1.0, ref.z.lpNorm<Eigen::Infinity>());
    EXPECT_LE((solver.yEq() - ref.y).lpNorm<Eigen::Infinity>(), 1e-6 * ys) << trial;
    EXPECT_LE((solver.zIneq() - ref.z).lpNorm<Eigen::Infinity>(), 1e-6 * zs) << trial;
  }
}

TEST(QpSolver, UnconstrainedAndEqualityOnlyMatchClosedForm) {
  std::mt19937 rng(3);
  QpSolver solver(12, 5, 3);
  const Eigen::MatrixXd H = randomPd(12, 1e3, rng);
  const Eigen::VectorXd g = randomMatrix(12, 1, rng);
  const Eigen::MatrixXd none(0, 12);
  const Eigen::VectorXd empty(0);
  ASSERT_EQ(solver.solve(H, g, none, empty, none, empty, empty), QpStatus::kOptimal);
  const Eigen::VectorXd x_unc = -H.ldlt().solve(g);
  EXPECT_LE((solver.x() - x_unc).lpNorm<Eigen::Infinity>(), 1e-12 * x_unc.lpNorm<Eigen::Infinity>() * 1e3);
  EXPECT_EQ(solver.iterations(), 0);

  // Equality-constrained: solve the KKT system [H A^T; A 0] directly.
  const Eigen::MatrixXd A = randomMatrix(5, 12, rng);
  const Eigen::VectorXd b = randomMatrix(5, 1, rng);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(17, 17);
  K.topLeftCorner(12, 12) = H;
  K.topRightCorner(12, 5) = A.transpose();
  K.bottomLeftCorner(5, 12) = A;
  Eigen::VectorXd rhs(17);
  rhs << -g, b;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  ASSERT_EQ(solver.solve(H, g, A, b, none, empty, empty), QpStatus::kOptimal);
  EXPECT_LE((solver.x() - sol.head(12)).lpNorm<Eigen::Infinity>(), 1e-9 * sol.lpNorm<Eigen::Infinity>());
  EXPECT_LE((solver.yEq() - sol.tail(5)).lpNorm<Eigen::Infinity>(), 1e-9 * sol.lpNorm<Eigen::Infinity>());
}

TEST(QpSolver, KnownOptimumWithStronglyAndWeaklyActiveBounds) {
  std::mt19937 rng(13);
  QpSolver solver(30, 18, 40);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 30, meq = 10;
    const Eigen::MatrixXd C = randomMatrix(40, n, rng);
    std::vector<int> active;
    std::vector<double> mult;
    for (int i = 0; i < 40 && static_cast<int>(active.size()) < n - meq; ++i) {
      if ((i + trial) % 3 == 0) {
        active.push_back(i);
        mult.push_back(i % 5 == 0 ? 0.0 : 0.1 + 0.3 * (i % 7));  // every 5th weakly active
      }
    }
    const KnownQp k = knownOptimumQp(n, meq, C, active, mult, rng);
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    ASSERT_EQ(solve(solver, k.qp), QpStatus::kOptimal);
    EXPECT_LE((solver.x() - k.x_star).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, k.x_star.lpNorm<Eigen::Infinity>()));
    expectKkt(k.qp, solver, 1e-8);
  }
}

TEST(QpSolver, DegenerateDuplicatedRowsAndManyActiveBounds) {
  std::mt19937 rng(11);
  QpSolver solver(30, 18, 60);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 12, meq = 3;
    // 10 base rows, their duplicates scaled by 2, and 10 combinations of them: 30 rows, of which 20 to 30
    // are tight at x*, far more than the n - meq = 9 that can be linearly independent.
    const Eigen::MatrixXd base = randomMatrix(10, n, rng);
    Eigen::MatrixXd C(30, n);
    C.topRows(10) = base;
    C.middleRows(10, 10) = 2.0 * base;
    C.bottomRows(10) = randomMatrix(10, 10, rng) * base;
    Qp qp;
    qp.H = randomPd(n, 100.0, rng);
    const Eigen::VectorXd x_star = randomMatrix(n, 1, rng);
    qp.A = randomMatrix(meq, n, rng);
    qp.b = qp.A * x_star;
    qp.C = C;
    const Eigen::VectorXd c0 = C * x_star;
    qp.l = c0.array() - 1.0;
    qp.u = c0.array() + 1.0;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(30);
    for (int i = 0; i < 30; ++i) {
      const bool tight = i < 20 || (i % 2 == trial % 2);
      if (!tight) continue;
      // Lower bound tight on base rows and their duplicates; combination rows alternate sides.
      const bool lower = i < 20 || i % 4 == 0;
      if (lower) {
        qp.l[i] = c0[i];
      } else {
        qp.u[i] = c0[i];
      }
      // Only base rows carry a multiplier (every third base row is weakly active with z = 0); x* is
      // still the unique optimum and any split of multipliers over duplicates is valid.
      if (i < 10 && i % 3 != 0) z[i] = -(0.5 + i);
    }
    const Eigen::VectorXd y = randomMatrix(meq, 1, rng);
    qp.g = -(qp.H * x_star + qp.A.transpose() * y + C.transpose() * z);
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
    EXPECT_LE((solver.x() - x_star).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, x_star.lpNorm<Eigen::Infinity>()));
    expectKkt(qp, solver, 1e-8);
    // At most n - meq linearly independent bounds fit in the working set.
    EXPECT_LE(solver.numActiveIneq(), n - meq);
    const IpoptResult ref = ipopt().solve(qp);
    ASSERT_TRUE(ref.ok);
    EXPECT_LE((solver.x() - ref.x).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, ref.x.lpNorm<Eigen::Infinity>()));
  }
}

TEST(QpSolver, ExactlyDuplicatedRowsAtAVertex) {
  // min 1/2 |x - (2,2)|^2 s.t. x1 <= 1 (three copies), x2 <= 1 (two copies), x1 + x2 <= 2 (tight too).
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g(2);
  g << -2.0, -2.0;
  Eigen::MatrixXd C(6, 2);
  C << 1, 0, 1, 0, 1, 0, 0, 1, 0, 1, 1, 1;
  Eigen::VectorXd l = Eigen::VectorXd::Constant(6, -kInf);
  Eigen::VectorXd u(6);
  u << 1, 1, 1, 1, 1, 2;
  QpSolver solver(2, 0, 6);
  const Eigen::MatrixXd none(0, 2);
  const Eigen::VectorXd empty(0);
  ASSERT_EQ(solver.solve(H, g, none, empty, C, l, u), QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()[0], 1.0, 1e-14);
  EXPECT_NEAR(solver.x()[1], 1.0, 1e-14);
  EXPECT_NEAR(solver.objective(), -3.0, 1e-14);
  // Scaled by the row norm, x1 + x2 <= 2 is the most violated bound at the unconstrained optimum (2, 2),
  // and adding it alone reaches (1, 1): the five other tight rows stay out of the working set.
  EXPECT_EQ(solver.numActiveIneq(), 1);
  EXPECT_EQ(solver.ineqStatus()[5], 1);
  // Multipliers are not unique here, but C^T z must equal -(H x + g) = (1, 1) with z >= 0.
  const Eigen::Vector2d ctz = C.transpose() * solver.zIneq();
  EXPECT_NEAR(ctz[0], 1.0, 1e-14);
  EXPECT_NEAR(ctz[1], 1.0, 1e-14);
  EXPECT_GE(solver.zIneq().minCoeff(), 0.0);
}

TEST(QpSolver, RankDeficientEqualities) {
  std::mt19937 rng(5);
  const int n = 10;
  QpSolver solver(n, 8, 6);
  const Eigen::MatrixXd H = randomPd(n, 1e2, rng);
  const Eigen::VectorXd g = randomMatrix(n, 1, rng);
  const Eigen::MatrixXd A0 = randomMatrix(4, n, rng);
  const Eigen::VectorXd x0 = randomMatrix(n, 1, rng);
  const Eigen::VectorXd b0 = A0 * x0;
  // Rows 4..6 are combinations of rows 0..3 (one an exact duplicate), consistent right-hand sides.
  Eigen::MatrixXd A(7, n);
  A.topRows(4) = A0;
  A.row(4) = A0.row(0) + 2.0 * A0.row(1);
  A.row(5) = A0.row(2);
  A.row(6) = -0.5 * A0.row(3) + 3.0 * A0.row(0) - A0.row(2);
  Eigen::VectorXd b(7);
  b.head(4) = b0;
  b[4] = b0[0] + 2.0 * b0[1];
  b[5] = b0[2];
  b[6] = -0.5 * b0[3] + 3.0 * b0[0] - b0[2];
  const Eigen::MatrixXd C = randomMatrix(6, n, rng);
  const Eigen::VectorXd cx0 = C * x0;
  const Eigen::VectorXd l = cx0.array() - 0.2, u = cx0.array() + 0.2;

  // Reference: the same problem without the dependent rows.
  ASSERT_EQ(solver.solve(H, g, A0, b0, C, l, u), QpStatus::kOptimal);
  const Eigen::VectorXd x_ref = solver.x();
  const double f_ref = solver.objective();
  Qp reduced{H, A0, C, g, b0, l, u};
  const IpoptResult ref = ipopt().solve(reduced);
  ASSERT_TRUE(ref.ok);
  EXPECT_LE((x_ref - ref.x).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, ref.x.lpNorm<Eigen::Infinity>()));

  ASSERT_EQ(solver.solve(H, g, A, b, C, l, u), QpStatus::kOptimal);
  EXPECT_EQ(solver.numDependentEq(), 3);
  EXPECT_LE((solver.x() - x_ref).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, x_ref.lpNorm<Eigen::Infinity>()));
  EXPECT_NEAR(solver.objective(), f_ref, 1e-10 * std::max(1.0, std::abs(f_ref)));
  EXPECT_EQ(solver.yEq()[4], 0.0);
  EXPECT_EQ(solver.yEq()[5], 0.0);
  EXPECT_EQ(solver.yEq()[6], 0.0);
  expectKkt(Qp{H, A, C, g, b, l, u}, solver, 1e-8);

  // Inconsistent: perturb the right-hand side of a dependent row.
  Eigen::VectorXd b_bad = b;
  b_bad[6] += 1e-3;
  EXPECT_EQ(solver.solve(H, g, A, b_bad, C, l, u), QpStatus::kInfeasible);
  b_bad = b;
  b_bad[5] -= 1.0;  // duplicate row with a different value
  EXPECT_EQ(solver.solve(H, g, A, b_bad, C, l, u), QpStatus::kInfeasible);

  // More equalities than variables, all consistent: the unique point A x = b.
  const Eigen::MatrixXd Af = randomMatrix(n, n, rng);
  Eigen::MatrixXd Aover(n + 2, n);
  Aover.topRows(n) = Af;
  Aover.row(n) = Af.row(1) - Af.row(7);
  Aover.row(n + 1) = 4.0 * Af.row(3);
  QpSolver big(n, n + 2, 0);
  const Eigen::VectorXd bover = Aover * x0;
  const Eigen::MatrixXd none(0, n);
  const Eigen::VectorXd empty(0);
  ASSERT_EQ(big.solve(H, g, Aover, bover, none, empty, empty), QpStatus::kOptimal);
  EXPECT_EQ(big.numDependentEq(), 2);
  EXPECT_LE((big.x() - x0).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, x0.lpNorm<Eigen::Infinity>()) * 100);
}

TEST(QpSolver, InfeasibleInequalitiesAreReported) {
  const int n = 3;
  QpSolver solver(n, 1, 4);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd none(0, n);
  const Eigen::VectorXd empty(0);
  // x1 + x2 >= 3, x1 <= 1, x2 <= 1.
  Eigen::MatrixXd C(3, n);
  C << 1, 1, 0, 1, 0, 0, 0, 1, 0;
  Eigen::VectorXd l(3), u(3);
  l << 3, -kInf, -kInf;
  u << kInf, 1, 1;
  EXPECT_EQ(solver.solve(H, g, none, empty, C, l, u), QpStatus::kInfeasible);
  // Feasible again with x1 + x2 >= 2: optimum (1, 1, 0) exactly on all three bounds.
  l[0] = 2.0;
  ASSERT_EQ(solver.solve(H, g, none, empty, C, l, u), QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()[0], 1.0, 1e-14);
  EXPECT_NEAR(solver.x()[1], 1.0, 1e-14);
  // Equality against a bound: x3 = 2, x3 <= 1.
  Eigen::MatrixXd A(1, n);
  A << 0, 0, 1;
  Eigen::VectorXd b(1);
  b << 2.0;
  Eigen::MatrixXd C2(1, n);
  C2 << 0, 0, 1;
  Eigen::VectorXd l2(1), u2(1);
  l2 << -kInf;
  u2 << 1.0;
  EXPECT_EQ(solver.solve(H, g, A, b, C2, l2, u2), QpStatus::kInfeasible);
  // Crossed bounds and a zero row with a positive lower bound.
  l2 << 1.5;
  EXPECT_EQ(solver.solve(H, g, none, empty, C2, l2, u2), QpStatus::kInfeasible);
  Eigen::MatrixXd C0 = Eigen::MatrixXd::Zero(1, n);
  l2 << 1e-3;
  u2 << kInf;
  EXPECT_EQ(solver.solve(H, g, none, empty, C0, l2, u2), QpStatus::kInfeasible);
  // Random infeasible WBC-size problems: two rows with a gap (c x >= 1 and c' x <= -1 with c' = c).
  std::mt19937 rng(99);
  QpSolver wbc(30, 18, 40);
  for (int trial = 0; trial < 20; ++trial) {
    Qp qp = randomFeasibleQp(30, 18, 40, 1e2, rng);
    qp.C.row(39) = qp.C.row(7) * (1.0 + trial);
    qp.l[7] = 1.0, qp.u[7] = kInf;
    qp.l[39] = -kInf, qp.u[39] = -(1.0 + trial);
    EXPECT_EQ(solve(wbc, qp), QpStatus::kInfeasible) << trial;
  }
}

TEST(QpSolver, IterationCapIsReported) {
  std::mt19937 rng(17);
  QpSolver solver(30, 18, 40);
  const Qp qp = randomFeasibleQp(30, 18, 40, 1e2, rng);
  ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
  const int needed = solver.iterations();
  ASSERT_GE(needed, 4);
  QpSettings tiny;
  tiny.max_iterations = 2;
  solver.setSettings(tiny);
  EXPECT_EQ(solve(solver, qp), QpStatus::kIterationLimit);
  EXPECT_EQ(solver.iterations(), 2);
  tiny.max_iterations = needed;
  solver.setSettings(tiny);
  EXPECT_EQ(solve(solver, qp), QpStatus::kOptimal);
  EXPECT_EQ(solver.iterations(), needed);
  tiny.max_iterations = -1;
  EXPECT_THROW(solver.setSettings(tiny), std::invalid_argument);
}

TEST(QpSolver, NonPositiveDefiniteAndInvalidInputs) {
  std::mt19937 rng(23);
  const int n = 6;
  QpSolver solver(n, 2, 3);
  Eigen::MatrixXd H = randomPd(n, 10.0, rng);
  const Eigen::VectorXd g = randomMatrix(n, 1, rng);
  const Eigen::MatrixXd none(0, n);
  const Eigen::VectorXd empty(0);
  // Indefinite: one negative eigenvalue.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  Eigen::VectorXd ev = es.eigenvalues();
  ev[2] = -0.5;
  const Eigen::MatrixXd Hind = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  EXPECT_EQ(solver.solve(Hind, g, none, empty, none, empty, empty), QpStatus::kNotPositiveDefinite);
  // Positive semi-definite (rank n - 1): caller must regularise.
  ev[2] = 0.0;
  const Eigen::MatrixXd Hpsd = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  EXPECT_EQ(solver.solve(Hpsd, g, none, empty, none, empty, empty), QpStatus::kNotPositiveDefinite);
  EXPECT_EQ(solver.solve(Hpsd + 1e-6 * Eigen::MatrixXd::Identity(n, n), g, none, empty, none, empty, empty),
            QpStatus::kOptimal);
  EXPECT_EQ(solver.solve(-Eigen::MatrixXd::Identity(n, n), g, none, empty, none, empty, empty),
            QpStatus::kNotPositiveDefinite);
  // Sizes beyond the maxima or inconsistent.
  const Eigen::MatrixXd H7 = Eigen::MatrixXd::Identity(7, 7);
  EXPECT_EQ(solver.solve(H7, Eigen::VectorXd::Zero(7), Eigen::MatrixXd(0, 7), empty, Eigen::MatrixXd(0, 7), empty,
                         empty),
            QpStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(H, Eigen::VectorXd::Zero(5), none, empty, none, empty, empty), QpStatus::kInvalidInput);
  const Eigen::MatrixXd C = randomMatrix(4, n, rng);
  const Eigen::VectorXd l4 = Eigen::VectorXd::Constant(4, -1.0), u4 = Eigen::VectorXd::Constant(4, 1.0);
  EXPECT_EQ(solver.solve(H, g, none, empty, C, l4, u4), QpStatus::kInvalidInput);  // 4 > max_ineq = 3
  // NaN in the data.
  Eigen::VectorXd gnan = g;
  gnan[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(H, gnan, none, empty, none, empty, empty), QpStatus::kInvalidInput);
  Eigen::MatrixXd Hnan = H;
  Hnan(4, 1) = std::numeric_limits<double>::infinity();  // lower triangle
  EXPECT_EQ(solver.solve(Hnan, g, none, empty, none, empty, empty), QpStatus::kInvalidInput);
  Eigen::MatrixXd Cnan = C.topRows(3);
  Cnan(2, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(H, g, none, empty, Cnan, l4.head(3), u4.head(3)), QpStatus::kInvalidInput);
  Eigen::MatrixXd Anan = randomMatrix(2, n, rng);
  Anan(1, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.solve(H, g, Anan, Eigen::VectorXd::Zero(2), none, empty, empty), QpStatus::kInvalidInput);
  Eigen::VectorXd lnan = l4.head(3);
  lnan[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(H, g, none, empty, C.topRows(3), lnan, u4.head(3)), QpStatus::kInvalidInput);
  // Bad warm start vector.
  const Eigen::MatrixXd C3 = C.topRows(3);
  const Eigen::VectorXd l3 = l4.head(3), u3 = u4.head(3);
  Eigen::VectorXi warm(3);
  warm << 0, 2, 0;
  EXPECT_EQ(solver.solve(H, g, none, empty, C3, l3, u3, warm), QpStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(H, g, none, empty, C3, l3, u3, Eigen::VectorXi::Zero(2)), QpStatus::kInvalidInput);
  EXPECT_THROW(QpSolver(0, 1, 1), std::invalid_argument);
  EXPECT_STREQ(toString(QpStatus::kIterationLimit), "iteration limit");
}

struct WarmStats {
  int ticks = 0, cold_iters = 0, warm_iters = 0, max_warm = 0, changes = 0, warm_at_most_2 = 0;
};

// A control loop: every tick H, g, A, b, C and the bounds move by a relative amount `scale`; the cold
// solver starts from scratch, the warm one from the previous tick's active set. Both must agree.
WarmStats runWarmLoop(double scale, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  QpSolver cold(30, 18, 40), warm(30, 18, 40);
  Qp qp = randomFeasibleQp(30, 18, 40, 1e2, rng);
  EXPECT_EQ(solve(warm, qp), QpStatus::kOptimal);
  WarmStats st;
  for (int tick = 0; tick < 200; ++tick) {
    qp.H += scale * randomPd(30, 10.0, rng);
    for (int i = 0; i < qp.g.size(); ++i) qp.g[i] += scale * N(rng) * (1.0 + std::abs(qp.g[i]));
    for (int i = 0; i < qp.A.size(); ++i) qp.A.data()[i] += 0.1 * scale * N(rng);
    for (int i = 0; i < qp.C.size(); ++i) qp.C.data()[i] += 0.1 * scale * N(rng);
    const Eigen::VectorXd x_prev = warm.x();
    qp.b = qp.A * x_prev;  // keep the equalities consistent with a nearby point
    for (int i = 0; i < qp.min(); ++i) {
      const double shift = 0.1 * scale * N(rng);
      if (std::isfinite(qp.l[i])) qp.l[i] += shift;
      if (std::isfinite(qp.u[i])) qp.u[i] += shift;
    }
    const Eigen::VectorXi prev = warm.ineqStatus();
    EXPECT_EQ(solve(cold, qp), QpStatus::kOptimal) << tick;
    EXPECT_EQ(solveWarm(warm, qp, prev), QpStatus::kOptimal) << tick;
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, cold.x().lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(warm.objective(), cold.objective(), 1e-10 * std::max(1.0, std::abs(cold.objective())));
    EXPECT_EQ(warm.ineqStatus(), cold.ineqStatus()) << tick;
    expectKkt(qp, warm, 1e-8);
    const int changed = static_cast<int>((warm.ineqStatus() - prev).cwiseAbs().cast<bool>().count());
    st.changes += changed > 0;
    st.warm_at_most_2 += warm.iterations() <= 2;
    st.cold_iters += cold.iterations();
    st.warm_iters += warm.iterations();
    st.max_warm = std::max(st.max_warm, warm.iterations());
    ++st.ticks;
  }
  return st;
}

TEST(QpSolver, WarmStartGivesTheSameSolutionInFewerIterations) {
  // Small changes (1e-3): the active set stays, warm starts take 0 iterations.
  const WarmStats small = runWarmLoop(1e-3, 31);
  EXPECT_EQ(small.max_warm, 0);
  EXPECT_GT(small.cold_iters, 10 * small.ticks);
  // Larger changes (2e-2 per tick): the active set changes on about half of the ticks (90 of 200 with
  // this seed); 0-2 iterations on at least 80 % of all ticks (measured: 174 of 200, at most 6), and warm
  // stays far cheaper than cold (measured: 1.0 vs 28 iterations per tick).
  const WarmStats large = runWarmLoop(2e-2, 32);
  EXPECT_GT(large.changes, 20);
  EXPECT_GE(large.warm_at_most_2 * 5, large.ticks * 4);
  EXPECT_LT(large.warm_iters * 10, large.cold_iters);
  RecordProperty("cold_iterations_mean", std::to_string(double(small.cold_iters) / small.ticks));
  RecordProperty("large_warm_iterations_mean", std::to_string(double(large.warm_iters) / large.ticks));
  RecordProperty("large_cold_iterations_mean", std::to_string(double(large.cold_iters) / large.ticks));
  RecordProperty("large_active_set_changes", std::to_string(large.changes));
  RecordProperty("large_max_warm_iterations", std::to_string(large.max_warm));
  RecordProperty("large_ticks_with_at_most_2_warm_iterations", std::to_string(large.warm_at_most_2));
}

TEST(QpSolver, WarmStartFromAWrongGuessStillFindsTheOptimum) {
  std::mt19937 rng(37);
  std::uniform_int_distribution<int> side(-1, 1);
  QpSolver solver(30, 18, 40), ref(30, 18, 40);
  for (int trial = 0; trial < 100; ++trial) {
    const Qp qp = randomFeasibleQp(30, 18, 40, 1e3, rng);
    ASSERT_EQ(solve(ref, qp), QpStatus::kOptimal);
    Eigen::VectorXi guess(40);
    for (int i = 0; i < 40; ++i) guess[i] = side(rng);  // mostly wrong, including infinite sides
    ASSERT_EQ(solveWarm(solver, qp, guess), QpStatus::kOptimal) << trial;
    EXPECT_LE((solver.x() - ref.x()).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, ref.x().lpNorm<Eigen::Infinity>()));
    expectKkt(qp, solver, 1e-8);
  }
}

TEST(QpSolver, ScalingTheProblemKeepsTheActiveSet) {
  std::mt19937 rng(41);
  QpSolver solver(20, 6, 25);
  for (int trial = 0; trial < 20; ++trial) {
    const Qp qp = randomFeasibleQp(20, 6, 25, 1e2, rng);
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
    const Eigen::VectorXi st = solver.ineqStatus();
    const Eigen::VectorXd x = solver.x();
    // Objective scaled by 1e6, constraint rows by 1e-4 and 1e3, variables unchanged.
    Qp s = qp;
    s.H *= 1e6;
    s.g *= 1e6;
    s.A *= 1e-4;
    s.b *= 1e-4;
    s.C *= 1e3;
    s.l *= 1e3;
    s.u *= 1e3;
    ASSERT_EQ(solve(solver, s), QpStatus::kOptimal);
    EXPECT_EQ(solver.ineqStatus(), st);
    EXPECT_LE((solver.x() - x).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, x.lpNorm<Eigen::Infinity>()));
  }
}

TEST(QpSolver, SolveDoesNotAllocate) {
  std::mt19937 rng(43);
  QpSolver solver(30, 18, 40);
  const Qp qp = randomFeasibleQp(30, 18, 40, 1e2, rng);
  const Qp small = randomFeasibleQp(11, 4, 9, 1e2, rng);
  ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
  const Eigen::VectorXi prev = solver.ineqStatus();
  ASSERT_GT(solver.numActiveIneq(), 0);
  Eigen::VectorXi wrong_guess(40);
  for (int i = 0; i < 40; ++i) wrong_guess[i] = (i % 3) - 1;
  ASSERT_EQ(solveWarm(solver, qp, wrong_guess), QpStatus::kOptimal);  // warm-up of this path too
  {
    test::AllocationCounter counter;
    const QpStatus cold = solve(solver, qp);
    const QpStatus warm = solveWarm(solver, qp, prev);
    const QpStatus smaller = solve(solver, small);
    // A wrong guess: the shortcut fails and the [GI] warm path (adds, drops, iterations) runs.
    const QpStatus wrong = solveWarm(solver, qp, wrong_guess);
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_EQ(wrong, QpStatus::kOptimal);
    EXPECT_GT(solver.iterations(), 0);
    EXPECT_EQ(cold, QpStatus::kOptimal);
    EXPECT_EQ(warm, QpStatus::kOptimal);
    EXPECT_EQ(smaller, QpStatus::kOptimal);
  }
}

}  // namespace
}  // namespace perceptive
