// Tests of the ZMP COM planner (src/planning/zmp_planner.cpp).
#include "perceptive/planning/zmp_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>

#include <Eigen/Dense>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "zmp_scenarios.hpp"

namespace perceptive {
namespace {

using test::makeStanding;
using test::makeTrot;
using test::TrotScenario;

// Signed distance of p to the outside of the convex polygon (CCW vertices); <= 0 inside.
double polygonExcess(const std::vector<Eigen::Vector2d>& ccw, const Eigen::Vector2d& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ccw.size(); ++i) {
    const Eigen::Vector2d e = ccw[(i + 1) % ccw.size()] - ccw[i];
    const Eigen::Vector2d n_out = Eigen::Vector2d(e.y(), -e.x()).normalized();
    worst = std::max(worst, n_out.dot(p - ccw[i]));
  }
  return worst;
}

// Worst violation of the support regions by the ZMP on a dense grid, computed independently of the
// planner: segments by distance to the foot-to-foot line and the position along it, 4-leg polygons
// from the known CCW foot order LF, LH, RH, RF.
struct DenseCheck {
  double max_band_distance = 0.0;      // 2-leg phases: |distance to the diagonal line| [m]
  double max_cap_excess = -1.0;        // 2-leg phases: how far beyond the feet (<= 0 inside) [m]
  double max_polygon_excess = -1.0;    // 4-leg phases: signed distance outside the hull [m]
};

// ZMP on the flat ground for a COM sample (eq. of the point-mass model of [8]).
Eigen::Vector2d flatZmp(const ComSample& s, double h, double g) {
  return s.p_W.head<2>() - h / (s.a_W.z() + g) * s.a_W.head<2>();
}

DenseCheck checkDense(const ComPlan& plan, const ZmpPlanRequest& r, int points_per_phase) {
  DenseCheck out;
  for (std::size_t k = 0; k < plan.numPhases(); ++k) {
    const SupportPhase& ph = r.phases[k];
    std::vector<Eigen::Vector2d> stance;
    for (std::size_t leg : {0, 2, 3, 1}) {  // LF, LH, RH, RF: counter-clockwise
      if (ph.in_contact[leg]) stance.push_back(ph.p_W_foot[leg].head<2>());
    }
    for (int i = 0; i <= points_per_phase; ++i) {
      const double t = plan.phaseStart(k) + plan.phaseDuration(k) * i / points_per_phase;
      // Evaluate inside phase k also at its end point (left limit).
      const double tq = std::min(t, plan.phaseStart(k) + plan.phaseDuration(k) * (1.0 - 1e-12));
      const Eigen::Vector2d z = flatZmp(plan.evaluate(i == points_per_phase ? tq : t),
                                        r.com_height_m, r.gravity_mps2);
      if (stance.size() == 2) {
        const Eigen::Vector2d a = stance[0], b = stance[1];
        const double L = (b - a).norm();
        const Eigen::Vector2d u = (b - a) / L;
        const double along = u.dot(z - a);
        const double across = std::abs(u.x() * (z - a).y() - u.y() * (z - a).x());
        out.max_band_distance = std::max(out.max_band_distance, across);
        out.max_cap_excess = std::max(out.max_cap_excess, std::max(-along, along - L));
      } else if (stance.size() >= 3) {
        out.max_polygon_excess = std::max(out.max_polygon_excess, polygonExcess(stance, z));
      }
    }
  }
  return out;
}

// Left and right limits of p, v, a at every junction, and the initial state.
double maxJunctionJump(const ComPlan& plan) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < plan.numPhases(); ++k) {
    const double T = plan.phaseDuration(k);
    const ComPlan::Coefficients& cl = plan.coefficients(k);
    const ComPlan::Coefficients& cr = plan.coefficients(k + 1);
    for (int a = 0; a < 2; ++a) {
      double p = 0, v = 0, acc = 0;
      for (int j = 0; j < 6; ++j) {
        p += cl(j, a) * std::pow(T, j);
        if (j >= 1) v += j * cl(j, a) * std::pow(T, j - 1);
        if (j >= 2) acc += j * (j - 1) * cl(j, a) * std::pow(T, j - 2);
      }
      worst = std::max({worst, std::abs(p - cr(0, a)), std::abs(v - cr(1, a)),
                        std::abs(acc - 2.0 * cr(2, a))});
    }
  }
  return worst;
}

// The tests check plans, not solve time: the controller's CPU budget (max_cpu_time_s, 1 s by default)
// would stop accurate solves under the sanitizers on a loaded 2-core machine (kTimeLimit). The budget
// itself is tested in SolverLimitsMapToTheirStatus; bench_planner measures the time.
ZmpPlannerParams testParams() {
  ZmpPlannerParams p;
  p.max_cpu_time_s = 600.0;
  return p;
}

ZmpPlannerParams coldParams() {
  ZmpPlannerParams p = testParams();
  p.warm_start = false;
  return p;
}

// Standing on four feet with zero command at rest: the optimum is the COM staying put (cost 0).
TEST(ZmpPlanner, StandingWithZeroCommandStaysPut) {
  ZmpPlanner planner(testParams());
  const Eigen::Vector2d c(0.3, -0.2);
  ZmpPlanRequest r = makeStanding(c, 3, 0.4);
  ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
  const ComPlan& plan = planner.plan();
  ASSERT_EQ(plan.numPhases(), 3u);
  for (std::size_t k = 0; k < plan.numPhases(); ++k) {
    EXPECT_NEAR(plan.coefficients(k)(0, 0), c.x(), 1e-9);
    EXPECT_NEAR(plan.coefficients(k)(0, 1), c.y(), 1e-9);
    EXPECT_LT(plan.coefficients(k).bottomRows<5>().cwiseAbs().maxCoeff(), 1e-8);
  }
  for (int i = 0; i <= 100; ++i) {
    const ComSample s = plan.evaluate(1.2 * i / 100.0);
    EXPECT_LT((s.p_W.head<2>() - c).norm(), 1e-9);
    EXPECT_LT(s.a_W.norm(), 1e-8);
    EXPECT_NEAR(s.p_W.z(), 0.5, 1e-12);
  }
  EXPECT_NEAR(planner.info().objective, 0.0, 1e-12);
}

// Independent solution: with the inequalities inactive the problem is an equality-constrained QP.
// The test assembles it from the problem statement in its own way (Gauss-Legendre quadrature for
// int |p''|^2, RK4 integration of the twist for p_ref) and solves its KKT system with Eigen.
TEST(ZmpPlanner, MatchesKktSolutionOfEqualityConstrainedQp) {
  ZmpPlannerParams params = coldParams();
  params.samples_per_phase = 6;
  // Solve to high accuracy: this test checks the formulation, not the default stopping tolerance.
  params.tolerance = 1e-10;
  params.constraint_tolerance = 1e-10;
  ZmpPlanner planner(params);
  ZmpPlanRequest r = makeStanding(Eigen::Vector2d(0.1, -0.05), 2, 0.3);
  r.t_start_s = 2.0;
  r.v_W_com_xy = Eigen::Vector2d(0.02, 0.01);
  r.a_W_com_xy = Eigen::Vector2d(0.05, -0.03);
  r.v_C_des_xy = Eigen::Vector2d(0.05, 0.02);
  r.wz_des = 0.3;
  r.yaw_WC = 0.4;
  ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);

  const int P = 2, N = static_cast<int>(params.samples_per_phase), n = 12 * P;
  // Gauss-Legendre, 4 points on [-1, 1]: exact for the degree-6 integrand.
  const std::array<double, 4> gx = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                    0.8611363115940526};
  const std::array<double, 4> gw = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                    0.3478548451374538};
  auto basis = [](double tau, int d) {
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (int j = d; j < 6; ++j) {
      double f = 1.0;
      for (int m = 0; m < d; ++m) f *= (j - m);
      b(j) = f * std::pow(tau, j - d);
    }
    return b;
  };
  // p_ref by RK4 on (yaw, x, y).
  auto reference = [&](double dt) {
    Eigen::Vector3d y(r.yaw_WC, r.p_W_com_xy.x(), r.p_W_com_xy.y());
    auto f = [&](const Eigen::Vector3d& s) {
      const double c = std::cos(s(0)), sn = std::sin(s(0));
      return Eigen::Vector3d(r.wz_des, c * r.v_C_des_xy.x() - sn * r.v_C_des_xy.y(),
                             sn * r.v_C_des_xy.x() + c * r.v_C_des_xy.y());
    };
    const int steps = 2000;
    const double hstep = dt / steps;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector3d k1 = f(y), k2 = f(y + 0.5 * hstep * k1), k3 = f(y + 0.5 * hstep * k2),
                            k4 = f(y + hstep * k3);
      y += hstep / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return Eigen::Vector2d(y(1), y(2));
  };
  // Cost x^T M x + 2 q^T x.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  double t_phase = 0.0;
  for (int k = 0; k < P; ++k) {
    const double T = r.phases[k].duration_s;
    for (int a = 0; a < 2; ++a) {
      const int o = 12 * k + 6 * a;
      for (int g = 0; g < 4; ++g) {
        const Eigen::Matrix<double, 6, 1> b2 = basis(0.5 * T * (gx[g] + 1.0), 2);
        M.block<6, 6>(o, o) += params.w_acc * 0.5 * T * gw[g] * b2 * b2.transpose();
      }
      for (int s = 0; s < N; ++s) {
        const double tau = T * s / (N - 1);
        const double w = params.w_path * T / (N - 1) * ((s == 0 || s == N - 1) ? 0.5 : 1.0);
        const Eigen::Matrix<double, 6, 1> b0 = basis(tau, 0);
        const double ref = reference(t_phase + tau)(a);
        M.block<6, 6>(o, o) += w * b0 * b0.transpose();
        q.segment<6>(o) -= w * ref * b0;
      }
    }
    t_phase += T;
  }
  // Equalities: initial state, continuity at the junction.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, n);
  Eigen::VectorXd bvec = Eigen::VectorXd::Zero(12);
  for (int a = 0; a < 2; ++a) {
    const std::array<double, 3> init = {r.p_W_com_xy(a), r.v_W_com_xy(a), r.a_W_com_xy(a)};
    for (int d = 0; d < 3; ++d) {
      A.block<1, 6>(3 * a + d, 6 * a) = basis(0.0, d).transpose();
      bvec(3 * a + d) = init[d];
      A.block<1, 6>(6 + 3 * a + d, 6 * a) = basis(r.phases[0].duration_s, d).transpose();
      A.block<1, 6>(6 + 3 * a + d, 12 + 6 * a) = -basis(0.0, d).transpose();
    }
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 12, n + 12);
  K.topLeftCorner(n, n) = 2.0 * M;
  K.topRightCorner(n, 12) = A.transpose();
  K.bottomLeftCorner(12, n) = A;
  Eigen::VectorXd rhs(n + 12);
  rhs << -2.0 * q, bvec;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  ASSERT_LT((K * sol - rhs).norm(), 1e-9 * rhs.norm());

  double worst = 0.0;
  for (int k = 0; k < P; ++k) {
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < 6; ++j) {
        const double expected = sol(12 * k + 6 * a + j);
        const double got = planner.plan().coefficients(k)(j, a);
        worst = std::max(worst, std::abs(got - expected) / std::max(1.0, std::abs(expected)));
      }
    }
  }
  std::printf("largest coefficient difference to the KKT solution: %.3g\n", worst);
  EXPECT_LT(worst, 1e-8);
  // The comparison is valid only if the ZMP constraints are inactive: well inside the polygon.
  const DenseCheck d = checkDense(planner.plan(), r, 200);
  EXPECT_LT(d.max_polygon_excess, -params.margin_m - 0.1);
}

TEST(ZmpPlanner, TrotZmpInsideSupportOnDenseGrid) {
  for (double four_leg_s : {0.0, 0.1}) {
    ZmpPlannerParams params = testParams();
    ZmpPlanner planner(params);
    TrotScenario s;
    s.cycles = 2;
    s.two_leg_s = four_leg_s > 0.0 ? 0.3 : 0.4;
    s.four_leg_s = four_leg_s;
    const ZmpPlanRequest r = makeTrot(s);
    ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved) << "four_leg_s " << four_leg_s;
    // 1000 points per phase (samples: 10 per phase). Between samples the ZMP may bulge out by a
    // fraction of a millimetre; the margin (2 cm) and band (2 cm) absorb it.
    const DenseCheck d = checkDense(planner.plan(), r, 1000);
    SCOPED_TRACE(four_leg_s);
    EXPECT_LE(d.max_band_distance, params.line_tolerance_m + 0.5e-3);
    EXPECT_GE(d.max_band_distance, params.line_tolerance_m - 1e-3);  // the band is used, not trivial
    EXPECT_LE(d.max_cap_excess, -params.margin_m + 0.5e-3);
    if (four_leg_s > 0.0) {
      EXPECT_LE(d.max_polygon_excess, -params.margin_m + 0.5e-3);
    }
    std::printf("four_leg_s %.2f: iterations %d, band %.5f m, cap %.5f m, polygon %.5f m\n",
                four_leg_s, planner.info().iterations, d.max_band_distance, d.max_cap_excess,
                d.max_polygon_excess);
  }
}

// A sweep over speeds and gait timings (two cycles each): every plan solves and keeps its ZMP in
// Eq. (14) delays one leg of a trot pair (Fig. 4), so the contact schedule has short three-foot phases
// next to the two-foot diagonals: LH touches down 7 ms before RF, and later LF lifts off 7 ms before RH.
// Each triangle has the diagonal as an edge; the triangle shrunk by the margin misses the diagonal's band
// (config: band 1 cm, margin 2 cm), and the ZMP is continuous, so at the instant the two meet only the
// band ∩ the unshrunk triangle can hold. Such requests were infeasible on blocks; this one must solve, with
// the ZMP in the band, inside the unshrunk triangles and inside the margin of the four-foot polygons on a
// dense grid (with the relaxation switched off it is reported kInfeasible).
TEST(ZmpPlanner, ShortThreeFootPhasesBesideTrotDiagonalsAreFeasible) {
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.36;
  s.four_leg_s = 0.04;
  const ZmpPlanRequest trot = makeTrot(s);
  ASSERT_EQ(trot.phases.size(), 7u);  // A, 4, B, 4, A, 4, B
  ZmpPlanRequest r = trot;
  r.phases.clear();
  const double d = 0.007;
  // A (LF+RH), then LH lands early: [LF, LH, RH] for 7 ms, then all four.
  SupportPhase a = trot.phases[0];
  a.duration_s -= d;
  SupportPhase touch = trot.phases[1];
  touch.duration_s = d;
  touch.in_contact = {true, false, true, true};
  // The four-foot phase, then LF lifts off early: [RF, LH, RH] for 7 ms, then B (RF+LH).
  SupportPhase four = trot.phases[1];
  four.duration_s -= d;
  SupportPhase lift = trot.phases[1];
  lift.duration_s = d;
  lift.in_contact = {false, true, true, true};
  r.phases = {a, touch, four, lift, trot.phases[2], trot.phases[3], trot.phases[4]};
  ZmpPlannerParams params = testParams();
  params.line_tolerance_m = 0.01;  // config/controller.yaml: a band narrower than the margin (0.02)
  ZmpPlanner planner(params);
  ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
  const DenseCheck dense = checkDense(planner.plan(), r, 1000);
  EXPECT_LE(dense.max_band_distance, params.line_tolerance_m + 0.5e-3);
  EXPECT_LE(dense.max_cap_excess, -params.margin_m + 0.5e-3);
  // Polygons (the triangles included): inside the feet's hull; the triangles meet the band at their
  // shared edge, so inside the hull but not necessarily inside the margin.
  EXPECT_LE(dense.max_polygon_excess, 0.5e-3);
  // The same trot without the delays still keeps every polygon inside the margin.
  ASSERT_EQ(planner.solve(trot), ZmpPlanStatus::kSolved);
  EXPECT_LE(checkDense(planner.plan(), trot, 1000).max_polygon_excess, -params.margin_m + 0.5e-3);
  std::printf("three-foot transitions: iterations %d, band %.5f m, polygon %.5f m\n", planner.info().iterations,
              dense.max_band_distance, dense.max_polygon_excess);
}

// the support regions on the dense grid.
TEST(ZmpPlanner, TrotSweepKeepsTheZmpInside) {
  ZmpPlannerParams params = testParams();
  ZmpPlanner planner(params);
  int cases = 0;
  for (double speed : {0.0, 0.15, 0.3, 0.5}) {
    for (double four_leg_s : {0.0, 0.06, 0.12}) {
      for (double two_leg_s : {0.25, 0.35}) {
        TrotScenario s;
        s.speed_mps = speed;
        s.two_leg_s = two_leg_s;
        s.four_leg_s = four_leg_s;
        s.cycles = 2;
        const ZmpPlanRequest r = makeTrot(s);
        const ZmpPlanStatus st = planner.solve(r);
        SCOPED_TRACE(testing::Message() << "speed " << speed << " two_leg " << two_leg_s
                                        << " four_leg " << four_leg_s);
        ASSERT_EQ(st, ZmpPlanStatus::kSolved) << toString(st);
        const DenseCheck d = checkDense(planner.plan(), r, 500);
        EXPECT_LE(d.max_band_distance, params.line_tolerance_m + 0.5e-3);
        EXPECT_LE(d.max_cap_excess, -params.margin_m + 0.5e-3);
        EXPECT_LE(d.max_polygon_excess, four_leg_s > 0.0 ? -params.margin_m + 0.5e-3 : -1.0);
        EXPECT_LT(maxJunctionJump(planner.plan()), 1e-8);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 24);
}

TEST(ZmpPlanner, SplinesAreC2AndStartAtTheCurrentState) {
  ZmpPlanner planner(testParams());
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  ZmpPlanRequest r = makeTrot(s);
  r.t_start_s = 10.0;
  ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
  const ComPlan& plan = planner.plan();
  EXPECT_EQ(plan.numPhases(), 7u);
  EXPECT_LT(maxJunctionJump(plan), 1e-8);
  const ComSample s0 = plan.evaluate(10.0);
  EXPECT_LT((s0.p_W.head<2>() - r.p_W_com_xy).norm(), 1e-9);
  EXPECT_LT((s0.v_W.head<2>() - r.v_W_com_xy).norm(), 1e-9);
  EXPECT_LT((s0.a_W.head<2>() - r.a_W_com_xy).norm(), 1e-9);
  // Sampled across each junction (evaluate() switches phase there) the state is continuous.
  for (std::size_t k = 1; k < plan.numPhases(); ++k) {
    const double t = plan.phaseStart(k);
    const ComSample l = plan.evaluate(t - 1e-9), rr = plan.evaluate(t + 1e-9);
    EXPECT_LT((l.p_W - rr.p_W).norm(), 1e-8);
    EXPECT_LT((l.v_W - rr.v_W).norm(), 1e-7);
    EXPECT_LT((l.a_W - rr.a_W).norm(), 1e-5);
  }
}

TEST(ZmpPlanner, MeanVelocityTracksTheCommand) {
  struct Case {
    double four_leg_s;
    double yaw;
  };
  for (const Case& c : {Case{0.0, 0.0}, Case{0.1, 0.0}, Case{0.0, 0.7}}) {
    ZmpPlanner planner(testParams());
    TrotScenario s;
    s.cycles = 2;
    s.two_leg_s = c.four_leg_s > 0.0 ? 0.3 : 0.4;
    s.four_leg_s = c.four_leg_s;
    ZmpPlanRequest r = makeTrot(s);
    // Rotate the whole scenario by the heading: feet, state and (through yaw_WC) the command.
    const Eigen::Rotation2Dd R(c.yaw);
    for (SupportPhase& ph : r.phases) {
      for (Eigen::Vector3d& f : ph.p_W_foot) f.head<2>() = R * f.head<2>().eval();
    }
    r.p_W_com_xy = R * r.p_W_com_xy;
    r.v_W_com_xy = R * r.v_W_com_xy;
    r.yaw_WC = c.yaw;
    ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
    const ComPlan& plan = planner.plan();
    const Eigen::Vector2d v_mean =
        (plan.evaluate(plan.endTime()).p_W - plan.evaluate(plan.startTime()).p_W).head<2>() /
        (plan.endTime() - plan.startTime());
    const Eigen::Vector2d v_cmd = R * r.v_C_des_xy;
    std::printf("four_leg %.1f yaw %.1f: mean velocity (%.5f, %.5f), command (%.5f, %.5f)\n",
                c.four_leg_s, c.yaw, v_mean.x(), v_mean.y(), v_cmd.x(), v_cmd.y());
    // Within 1 % of the 0.3 m/s command.
    EXPECT_LT((v_mean - v_cmd).norm(), 0.003);
  }
}

TEST(ZmpPlanner, FollowsADesiredYawRate) {
  ZmpPlanner planner(testParams());
  ZmpPlanRequest r = makeStanding(Eigen::Vector2d::Zero(), 2, 0.4);
  // Feet far apart so the ZMP never binds: the plan then follows the curved regulariser closely.
  for (SupportPhase& ph : r.phases) {
    for (Eigen::Vector3d& f : ph.p_W_foot) f.head<2>() *= 4.0;
  }
  r.v_C_des_xy = Eigen::Vector2d(0.2, 0.0);
  r.v_W_com_xy = Eigen::Vector2d(0.2, 0.0);
  r.wz_des = 1.0;
  ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
  // p_ref closed form for a circle of radius v / wz: (R sin(wz t), R (1 - cos(wz t))).
  const double rad = 0.2;
  for (int i = 0; i <= 80; ++i) {
    const double t = 0.01 * i;
    const Eigen::Vector2d ref(rad * std::sin(t), rad * (1.0 - std::cos(t)));
    EXPECT_LT((ZmpPlanner::referencePosition(r, t) - ref).norm(), 1e-12);
    // The plan trades acceleration against the regulariser: it stays within 2 mm of the circle
    // except near the free end of the horizon (no terminal cost), where it cuts the curve (< 1 cm).
    const double dev = (planner.plan().evaluate(t).p_W.head<2>() - ref).norm();
    EXPECT_LT(dev, t <= 0.6 ? 2e-3 : 1e-2) << "t = " << t;
  }
  // The velocity turns with the commanded yaw rate: heading of the COM velocity at mid-horizon.
  const Eigen::Vector2d v = planner.plan().evaluate(0.4).v_W.head<2>();
  EXPECT_NEAR(std::atan2(v.y(), v.x()), 0.4, 0.02);
}

// Footholds far from the current COM with a tiny horizon: the initial ZMP cannot be supported.
TEST(ZmpPlanner, InfeasibleRequestKeepsThePreviousPlan) {
  ZmpPlanner planner(testParams());
  ComPlanExchange exchange;
  TrotScenario s;
  const ZmpPlanRequest good = makeTrot(s);
  ASSERT_EQ(planner.solveAndPublish(good, exchange), ZmpPlanStatus::kSolved);
  const ComPlan before = planner.plan();
  const ComPlan* served = exchange.latest();
  ASSERT_NE(served, nullptr);
  ASSERT_EQ(served->sequence, before.sequence);

  ZmpPlanRequest far = makeStanding(Eigen::Vector2d(2.0, 0.0), 1, 0.05);
  far.p_W_com_xy = Eigen::Vector2d::Zero();
  EXPECT_EQ(planner.solveAndPublish(far, exchange), ZmpPlanStatus::kInfeasible);
  EXPECT_EQ(planner.info().status, ZmpPlanStatus::kInfeasible);

  // Disjoint consecutive regions (the ZMP is continuous): infeasible as well.
  ZmpPlanRequest jump = makeStanding(Eigen::Vector2d::Zero(), 2, 0.3);
  for (Eigen::Vector3d& f : jump.phases[1].p_W_foot) f.x() += 3.0;
  EXPECT_EQ(planner.solveAndPublish(jump, exchange), ZmpPlanStatus::kInfeasible);

  EXPECT_EQ(planner.plan().sequence, before.sequence);
  served = exchange.latest();
  ASSERT_NE(served, nullptr);
  EXPECT_EQ(served->sequence, before.sequence);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.8 * i / 20.0;
    EXPECT_EQ(served->evaluate(t).p_W, before.evaluate(t).p_W);
  }
}

TEST(ZmpPlanner, InvalidInputsAreRejected) {
  ZmpPlanner planner(testParams());
  const ZmpPlanRequest good = makeTrot(TrotScenario{});
  ASSERT_EQ(planner.solve(good), ZmpPlanStatus::kSolved);
  const std::uint64_t seq = planner.plan().sequence;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ZmpPlanRequest> bad(8, good);
  bad[0].p_W_com_xy.x() = nan;
  bad[1].v_C_des_xy.y() = std::numeric_limits<double>::infinity();
  bad[2].phases[0].p_W_foot[0].z() = nan;  // LF is in stance in the first phase
  bad[3].phases.clear();
  bad[4].phases[1].duration_s = -0.1;
  bad[5].com_height_m = 0.0;
  bad[6].phases[0].p_W_foot[3] = bad[6].phases[0].p_W_foot[0];  // coincident diagonal feet
  while (bad[7].phases.size() <= ZmpPlannerParams{}.max_phases) bad[7].phases.push_back(good.phases[0]);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(planner.solve(bad[i]), ZmpPlanStatus::kInvalidInput) << "case " << i;
    EXPECT_EQ(planner.info().ipopt_status, 0) << "Ipopt must not run, case " << i;
  }
  EXPECT_EQ(planner.plan().sequence, seq);
  // A NaN in a swinging leg's (unused) foot is fine.
  ZmpPlanRequest swing_nan = good;
  swing_nan.phases[0].p_W_foot[1].x() = nan;  // RF swings in the first phase
  EXPECT_EQ(planner.solve(swing_nan), ZmpPlanStatus::kSolved);
}

TEST(ZmpPlanner, SolverLimitsMapToTheirStatus) {
  const ZmpPlanRequest r = makeTrot(TrotScenario{});
  {
    ZmpPlannerParams p = testParams();
    p.max_iterations = 1;
    ZmpPlanner planner(p);
    EXPECT_EQ(planner.solve(r), ZmpPlanStatus::kIterationLimit);
    EXPECT_TRUE(planner.plan().empty());
  }
  {
    ZmpPlanner planner(testParams());
    planner.requestStop();  // e.g. the caller's wall-clock deadline passed
    EXPECT_EQ(planner.solve(r), ZmpPlanStatus::kTimeLimit);
    EXPECT_TRUE(planner.plan().empty());
    EXPECT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);  // the stop applied to one solve only
    planner.requestStop();  // a deadline that fired just after that solve had ended ...
    planner.clearStopRequest();  // ... is withdrawn by the caller: the next solve runs to the end
    EXPECT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
  }
}

TEST(ZmpPlanner, RejectsBadParameters) {
  ZmpPlannerParams p;
  p.samples_per_phase = 1;
  EXPECT_THROW(ZmpPlanner{p}, ConfigError);
  p = ZmpPlannerParams{};
  p.max_phases = 17;
  EXPECT_THROW(ZmpPlanner{p}, ConfigError);
  p = ZmpPlannerParams{};
  p.line_tolerance_m = 0.0;
  try {
    ZmpPlanner planner(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("line_tolerance_m"), std::string::npos) << e.what();
  }
}

// The request a control loop would send `dt` after `r`: state from the plan, phases advanced.
ZmpPlanRequest advance(const ZmpPlanRequest& r, const ComPlan& plan, double dt) {
  ZmpPlanRequest next = r;
  next.t_start_s = r.t_start_s + dt;
  const ComSample s = plan.evaluate(next.t_start_s);
  next.p_W_com_xy = s.p_W.head<2>();
  next.v_W_com_xy = s.v_W.head<2>();
  next.a_W_com_xy = s.a_W.head<2>();
  double left = dt;
  while (left > 0.0 && !next.phases.empty()) {
    if (next.phases.front().duration_s > left + 1e-9) {
      next.phases.front().duration_s -= left;
      left = 0.0;
    } else {
      left -= next.phases.front().duration_s;
      next.phases.erase(next.phases.begin());
    }
  }
  return next;
}

TEST(ZmpPlanner, WarmStartGivesTheColdSolution) {
  TrotScenario s;
  s.cycles = 3;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  const ZmpPlanRequest r0 = makeTrot(s);
  ZmpPlanner warm(testParams());
  ZmpPlanner cold(coldParams());
  ASSERT_EQ(warm.solve(r0), ZmpPlanStatus::kSolved);
  EXPECT_FALSE(warm.info().warm_started);
  int warm_total = 0, cold_total = 0;
  ZmpPlanRequest r = r0;
  for (int i = 1; i <= 5; ++i) {
    r = advance(r, warm.plan(), 0.02);
    ASSERT_EQ(warm.solve(r), ZmpPlanStatus::kSolved) << i;
    EXPECT_TRUE(warm.info().warm_started);
    ASSERT_EQ(cold.solve(r), ZmpPlanStatus::kSolved) << i;
    EXPECT_FALSE(cold.info().warm_started);
    std::printf("re-plan %d: warm %d iterations, cold %d\n", i, warm.info().iterations,
                cold.info().iterations);
    warm_total += warm.info().iterations;
    cold_total += cold.info().iterations;
    double worst = 0.0;
    for (int k = 0; k <= 200; ++k) {
      const double t = r.t_start_s + (warm.plan().endTime() - r.t_start_s) * k / 200.0;
      worst = std::max(worst, (warm.plan().evaluate(t).p_W - cold.plan().evaluate(t).p_W).norm());
    }
    // Both stop at Ipopt's default tol (1e-6), so they agree to that order (10 um).
    EXPECT_LT(worst, 1e-5);
  }
  // Iteration counts are deterministic: the shifted warm start must at least halve them.
  EXPECT_LT(2 * warm_total, cold_total);
}

// Receding horizon as the controller runs it: every 10 ms a new request starts from the last plan's
// state (which lies between that plan's samples) with the finished phases dropped. Every re-plan
// must solve, through phase switches, over one full gait cycle.
TEST(ZmpPlanner, RecedingHorizonReplansEvery10msStaySolved) {
  for (double four_leg_s : {0.0, 0.1}) {
    SCOPED_TRACE(four_leg_s);
    TrotScenario s;
    s.cycles = 3;
    s.two_leg_s = four_leg_s > 0.0 ? 0.3 : 0.4;
    s.four_leg_s = four_leg_s;
    ZmpPlanner planner(testParams());
    ZmpPlanRequest r = makeTrot(s);
    ASSERT_EQ(planner.solve(r), ZmpPlanStatus::kSolved);
    int solved = 1;
    for (int i = 1; i <= 80; ++i) {
      r = advance(r, planner.plan(), 0.01);
      const ZmpPlanStatus st = planner.solve(r);
      ASSERT_EQ(st, ZmpPlanStatus::kSolved) << "re-plan " << i << ": " << toString(st);
      ++solved;
      EXPECT_LT(maxJunctionJump(planner.plan()), 1e-8);
    }
    EXPECT_EQ(solved, 81);
  }
}

TEST(ZmpPlanner, TerrainModeReducesToFlatForLevelGround) {
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  s.ground_z_m = 0.12;
  const ZmpPlanRequest r = makeTrot(s);
  // Both solved to high accuracy: the test compares formulations, not stopping tolerances (the
  // terrain mode splits each two-sided segment row into two rows, so Ipopt's iterates differ).
  ZmpPlannerParams pf = testParams();
  pf.tolerance = 1e-10;
  pf.constraint_tolerance = 1e-10;
  ZmpPlannerParams pt = pf;
  pt.terrain_following = true;
  ZmpPlanner flat(pf), terrain(pt);
  ASSERT_EQ(flat.solve(r), ZmpPlanStatus::kSolved);
  ASSERT_EQ(terrain.solve(r), ZmpPlanStatus::kSolved);
  // Compared as trajectories: high-order coefficients amplify the solvers' 1e-8 bound relaxation.
  double dp = 0.0, da = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = flat.plan().endTime() * i / 1000.0;
    const ComSample a = flat.plan().evaluate(t), b = terrain.plan().evaluate(t);
    dp = std::max(dp, (a.p_W - b.p_W).norm());
    da = std::max(da, (a.a_W - b.a_W).norm());
  }
  std::printf("flat vs terrain mode on level ground: |dp| %.3g m, |da| %.3g m/s^2\n", dp, da);
  EXPECT_LT(dp, 1e-8);
  EXPECT_LT(da, 1e-6);
  EXPECT_NEAR(terrain.plan().evaluate(0.5).p_W.z(), 0.12 + 0.5, 1e-12);
  EXPECT_NEAR(flat.plan().evaluate(0.5).p_W.z(), 0.12 + 0.5, 1e-12);
}

// Feet on an inclined plane that the COM follows: the ZMP on that plane is exactly the flat one
// (N = h, D = g), so both modes give the same xy; z follows the plane.
TEST(ZmpPlanner, TerrainModeOnAnInclineKeepsTheFlatXyAndLiftsZ) {
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  ZmpPlanRequest r = makeTrot(s);
  r.terrain_a = 0.25;
  r.terrain_b = -0.1;
  r.terrain_c = 0.05;
  for (SupportPhase& ph : r.phases) {
    for (Eigen::Vector3d& f : ph.p_W_foot) f.z() = r.terrain_a * f.x() + r.terrain_b * f.y() + r.terrain_c;
  }
  ZmpPlannerParams pf = testParams();
  pf.tolerance = 1e-10;
  pf.constraint_tolerance = 1e-10;
  ZmpPlannerParams pt = pf;
  pt.terrain_following = true;
  ZmpPlanner flat(pf), terrain(pt);
  ASSERT_EQ(flat.solve(r), ZmpPlanStatus::kSolved);
  ASSERT_EQ(terrain.solve(r), ZmpPlanStatus::kSolved);
  for (int i = 0; i <= 100; ++i) {
    const double t = terrain.plan().endTime() * i / 100.0;
    const ComSample a = terrain.plan().evaluate(t), b = flat.plan().evaluate(t);
    EXPECT_LT((a.p_W.head<2>() - b.p_W.head<2>()).norm(), 1e-6);
    EXPECT_NEAR(a.p_W.z(), r.terrain_a * a.p_W.x() + r.terrain_b * a.p_W.y() + r.terrain_c + 0.5, 1e-12);
    EXPECT_NEAR(a.v_W.z(), r.terrain_a * a.v_W.x() + r.terrain_b * a.v_W.y(), 1e-12);
  }
}

// Stairs-like footholds on a steeper, lower flight (z = 0.45 x - 0.1, front feet 3 cm up, hind feet
// 3 cm down) than the plane the COM follows (z = 0.3 x): the support planes differ from the COM plane
// and the criterion is nonlinear. The ZMP, computed
// here independently as the intersection of the gravito-inertial force line through the COM with
// each phase's support plane (least squares by QR for 4 feet; for 2 feet the plane through the
// diagonal, level across it like the terrain), must lie inside the support regions on a dense grid.
TEST(ZmpPlanner, TerrainModeKeepsTheInclinedZmpInsideOnStairs) {
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  ZmpPlanRequest r = makeTrot(s);
  r.terrain_a = 0.3;
  r.terrain_b = 0.0;
  r.terrain_c = 0.0;
  for (SupportPhase& ph : r.phases) {
    for (std::size_t leg = 0; leg < 4; ++leg) {
      Eigen::Vector3d& f = ph.p_W_foot[leg];
      f.z() = 0.45 * f.x() - 0.1 + (leg < 2 ? 0.03 : -0.03);
    }
  }
  ZmpPlannerParams pt = testParams();
  pt.terrain_following = true;
  ZmpPlanner terrain(pt);
  ASSERT_EQ(terrain.solve(r), ZmpPlanStatus::kSolved) << toString(terrain.info().status);
  const ComPlan& plan = terrain.plan();
  double band = 0.0, cap = -1.0, poly = -1.0, max_shift = 0.0;
  for (std::size_t k = 0; k < plan.numPhases(); ++k) {
    const SupportPhase& ph = r.phases[k];
    std::vector<Eigen::Vector3d> st;
    for (std::size_t leg : {0, 2, 3, 1}) {
      if (ph.in_contact[leg]) st.push_back(ph.p_W_foot[leg]);
    }
    Eigen::Vector3d n_plane;  // support plane: n . (x - x0) = 0
    Eigen::Vector3d x0 = st[0];
    if (st.size() == 2) {
      const Eigen::Vector3d u = (st[1] - st[0]).normalized();
      const Eigen::Vector3d nt(-r.terrain_a, -r.terrain_b, 1.0);
      n_plane = nt - nt.dot(u) * u;
    } else {
      Eigen::MatrixXd A(st.size(), 3);
      Eigen::VectorXd z(st.size());
      for (std::size_t i = 0; i < st.size(); ++i) {
        A.row(i) << st[i].x(), st[i].y(), 1.0;
        z(i) = st[i].z();
      }
      const Eigen::Vector3d abc = A.householderQr().solve(z);
      n_plane = Eigen::Vector3d(-abc(0), -abc(1), 1.0);
      x0 = Eigen::Vector3d(0.0, 0.0, abc(2));
    }
    std::vector<Eigen::Vector2d> st2;
    for (const Eigen::Vector3d& f : st) st2.push_back(f.head<2>());
    for (int i = 0; i <= 1000; ++i) {
      const double t = plan.phaseStart(k) + plan.phaseDuration(k) * std::min(i / 1000.0, 1.0 - 1e-12);
      const ComSample c = plan.evaluate(t);
      const Eigen::Vector3d f = c.a_W + Eigen::Vector3d(0.0, 0.0, r.gravity_mps2);
      const double lambda = n_plane.dot(c.p_W - x0) / n_plane.dot(f);
      const Eigen::Vector3d zmp = c.p_W - lambda * f;
      ASSERT_NEAR(n_plane.dot(zmp - x0), 0.0, 1e-12);
      max_shift = std::max(max_shift, (zmp.head<2>() - flatZmp(c, r.com_height_m, r.gravity_mps2)).norm());
      const Eigen::Vector2d p = zmp.head<2>();
      if (st2.size() == 2) {
        const double L = (st2[1] - st2[0]).norm();
        const Eigen::Vector2d u = (st2[1] - st2[0]) / L;
        const double along = u.dot(p - st2[0]);
        band = std::max(band, std::abs(u.x() * (p - st2[0]).y() - u.y() * (p - st2[0]).x()));
        cap = std::max(cap, std::max(-along, along - L));
      } else {
        poly = std::max(poly, polygonExcess(st2, p));
      }
    }
  }
  std::printf("stairs: band %.5f cap %.5f polygon %.5f, max |zmp_inclined - zmp_flat| %.5f m, "
              "iterations %d\n", band, cap, poly, max_shift, terrain.info().iterations);
  EXPECT_LE(band, pt.line_tolerance_m + 0.5e-3);
  EXPECT_LE(cap, -pt.margin_m + 0.5e-3);
  EXPECT_LE(poly, -pt.margin_m + 0.5e-3);
  EXPECT_GT(max_shift, 1e-3);  // the inclined criterion really differs from the flat one here
}

// The exact Jacobian and Hessian (values and sparsity) against Ipopt's finite-difference derivative
// checker at the starting point, on the stairs-like request of the previous test, in the nonlinear
// terrain mode and in the flat mode. (A sign error planted in the terrain Hessian is flagged here.)
TEST(ZmpPlanner, DerivativesMatchFiniteDifferences) {
  TrotScenario s;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  ZmpPlanRequest r = makeTrot(s);
  r.terrain_a = 0.3;
  for (SupportPhase& ph : r.phases) {
    for (std::size_t leg = 0; leg < 4; ++leg) {
      Eigen::Vector3d& f = ph.p_W_foot[leg];
      f.z() = 0.45 * f.x() - 0.1 + (leg < 2 ? 0.03 : -0.03);
    }
  }
  r.a_W_com_xy = Eigen::Vector2d(0.2, -0.1);  // a generic point: nonzero second derivatives
  for (bool terrain : {true, false}) {
    SCOPED_TRACE(terrain ? "terrain mode" : "flat mode");
    const std::string log = std::string(PERCEPTIVE_BINARY_DIR) + "/zmp_derivative_check.txt";
    std::remove(log.c_str());
    ZmpPlannerParams p;
    p.terrain_following = terrain;
    p.max_iterations = 1;  // the check runs before the first iteration
    p.max_cpu_time_s = 600.0;  // the checker itself is slow (seconds under the sanitizers)
    p.ipopt_options = "derivative_test second-order\nderivative_test_tol 1e-5\n"
                      "derivative_test_perturbation 1e-6\nfile_print_level 5\noutput_file " +
                      log + "\n";
    {
      ZmpPlanner planner(p);
      EXPECT_EQ(planner.solve(r), ZmpPlanStatus::kIterationLimit);
    }
    std::ifstream in(log);
    ASSERT_TRUE(in.good()) << log;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("No errors detected by derivative checker"), std::string::npos) << text;
  }
}

TEST(ZmpPlanner, SamplingAndExchangeDoNotAllocate) {
  ZmpPlanner planner(testParams());
  ASSERT_EQ(planner.solve(makeTrot(TrotScenario{})), ZmpPlanStatus::kSolved);
  ComPlanExchange exchange;
  exchange.publish(planner.plan());
  const ComPlan* plan = exchange.latest();
  ASSERT_NE(plan, nullptr);
  double sum = plan->evaluate(0.1).p_W.sum();
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 400; ++i) {
      const ComPlan* p = exchange.latest();
      sum += p->evaluate(0.002 * i).a_W.sum();
      if (i % 100 == 0) exchange.publish(planner.plan());
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sum));
}

// The solver in its own thread beside a 400 Hz-style sampling loop that never waits for it.
TEST(ZmpPlanner, PlannerThreadPublishesWhileTheLoopSamples) {
  ZmpPlanner planner(testParams());
  ComPlanExchange exchange;
  TrotScenario s;
  s.cycles = 2;
  s.two_leg_s = 0.3;
  s.four_leg_s = 0.1;
  const ZmpPlanRequest r0 = makeTrot(s);
  constexpr int kSolves = 30;
  std::atomic<bool> done{false};
  std::atomic<int> solved{0}, rejected{0};
  std::thread producer([&] {
    ZmpPlanRequest r = r0;
    ComPlan last;
    for (int i = 0; i < kSolves; ++i) {
      ZmpPlanRequest q = r;
      if (i == kSolves / 2) q.a_W_com_xy.x() = std::numeric_limits<double>::quiet_NaN();
      const ZmpPlanStatus st = planner.solveAndPublish(q, exchange);
      if (st == ZmpPlanStatus::kSolved) {
        ++solved;
        last = planner.plan();
        r = advance(r, last, 0.01);
      } else {
        ++rejected;
        std::printf("solve %d: %s (Ipopt %d, %d iterations)\n", i, toString(st),
                    planner.info().ipopt_status, planner.info().iterations);
      }
    }
    done = true;
  });
  std::uint64_t last_seen = 0;
  long ticks = 0, ticks_with_plan = 0;
  bool ok = true;
  while (!done.load()) {
    const ComPlan* p = exchange.latest();
    ++ticks;
    if (p == nullptr) continue;
    ++ticks_with_plan;
    ok = ok && p->sequence >= last_seen;
    last_seen = p->sequence;
    const ComSample smp = p->evaluate(p->startTime() + 0.0025);
    ok = ok && smp.p_W.allFinite() && smp.v_W.allFinite();
  }
  producer.join();
  EXPECT_TRUE(ok);
  EXPECT_EQ(solved.load(), kSolves - 1);
  EXPECT_EQ(rejected.load(), 1);
  const ComPlan* p = exchange.latest();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->sequence, static_cast<std::uint64_t>(kSolves - 1));
  EXPECT_GT(ticks_with_plan, 0);
  std::printf("loop ticks while planning: %ld (%ld with a plan)\n", ticks, ticks_with_plan);
}

}  // namespace
}  // namespace perceptive
