// Benchmarks of the ZMP COM planner: cold and warm solves for the default horizon, one trot cycle of
// 0.8 s (diagonal-support phases of 0.3 s with 4-leg phases of 0.1 s between, and a pure trot of two
// 0.4 s diagonal phases), 10 samples per phase. Target: warm re-plan <= 10 ms median (>= 50 Hz).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "perceptive/planning/zmp_planner.hpp"

namespace {

using perceptive::ComPlan;
using perceptive::ComSample;
using perceptive::SupportPhase;
using perceptive::ZmpPlanner;
using perceptive::ZmpPlannerParams;
using perceptive::ZmpPlanRequest;
using perceptive::ZmpPlanStatus;

// One trot cycle at 0.3 m/s, feet at the nominal stance (+-0.36, +-0.22) m under the hips at the
// middle of each diagonal phase; current COM on the first diagonal, moving at the command.
ZmpPlanRequest trotCycle(double two_leg_s, double four_leg_s, double t0) {
  const double v = 0.3, lx = 0.36, ly = 0.22, step = two_leg_s + four_leg_s;
  ZmpPlanRequest r;
  std::array<Eigen::Vector3d, 4> feet{};
  auto place = [&](std::size_t leg, double t_mid) {
    const double sx = leg < 2 ? 1.0 : -1.0, sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;
    feet[leg] = Eigen::Vector3d(v * (t0 + t_mid) + sx * lx, sy * ly, 0.0);
  };
  for (int i = 0; i < 2; ++i) {
    const bool a = i == 0;
    const std::array<std::size_t, 2> legs = a ? std::array<std::size_t, 2>{0, 3}
                                              : std::array<std::size_t, 2>{1, 2};
    for (std::size_t leg : legs) place(leg, i * step + 0.5 * two_leg_s);
    SupportPhase two;
    two.duration_s = two_leg_s;
    for (std::size_t leg : legs) two.in_contact[leg] = true;
    two.p_W_foot = feet;
    r.phases.push_back(two);
    if (four_leg_s > 0.0) {
      const std::array<std::size_t, 2> next = a ? std::array<std::size_t, 2>{1, 2}
                                                : std::array<std::size_t, 2>{0, 3};
      for (std::size_t leg : next) place(leg, (i + 1) * step + 0.5 * two_leg_s);
      SupportPhase four;
      four.duration_s = four_leg_s;
      four.in_contact = {true, true, true, true};
      four.p_W_foot = feet;
      r.phases.push_back(four);
    }
  }
  const Eigen::Vector2d fa = r.phases[0].p_W_foot[0].head<2>(), fb = r.phases[0].p_W_foot[3].head<2>();
  const Eigen::Vector2d u = (fb - fa).normalized();
  const Eigen::Vector2d c0(v * t0, 0.0);
  r.t_start_s = t0;
  r.p_W_com_xy = fa + u * u.dot(c0 - fa);
  r.v_W_com_xy = Eigen::Vector2d(v, 0.0);
  r.v_C_des_xy = Eigen::Vector2d(v, 0.0);
  return r;
}

// The request 10 ms later (a 100 Hz re-plan): state taken from the plan, phases advanced and the
// horizon kept one cycle long by extending the last phase.
ZmpPlanRequest advanced(const ZmpPlanRequest& r, const ComPlan& plan, double dt) {
  ZmpPlanRequest next = r;
  next.t_start_s += dt;
  const ComSample s = plan.evaluate(next.t_start_s);
  next.p_W_com_xy = s.p_W.head<2>();
  next.v_W_com_xy = s.v_W.head<2>();
  next.a_W_com_xy = s.a_W.head<2>();
  next.phases.front().duration_s -= dt;
  next.phases.back().duration_s += dt;
  return next;
}

void solveCold(benchmark::State& state, double two_leg_s, double four_leg_s, bool terrain) {
  ZmpPlannerParams p;
  p.warm_start = false;
  p.terrain_following = terrain;
  ZmpPlanner planner(p);
  const ZmpPlanRequest r = trotCycle(two_leg_s, four_leg_s, 0.0);
  int iterations = 0;
  for (auto _ : state) {
    if (planner.solve(r) != ZmpPlanStatus::kSolved) state.SkipWithError("solve failed");
    iterations = planner.info().iterations;
  }
  state.counters["ipopt_iter"] = iterations;
  state.counters["vars"] = static_cast<double>(planner.info().num_variables);
  state.counters["rows"] = static_cast<double>(planner.info().num_constraints);
}

// Each iteration re-plans 10 ms after the previous accepted plan, warm started from it (shifted).
void solveWarm(benchmark::State& state, double two_leg_s, double four_leg_s, bool terrain) {
  ZmpPlannerParams p;
  p.terrain_following = terrain;
  ZmpPlanner planner(p);
  const ZmpPlanRequest r0 = trotCycle(two_leg_s, four_leg_s, 0.0);
  if (planner.solve(r0) != ZmpPlanStatus::kSolved) state.SkipWithError("first solve failed");
  ZmpPlanRequest r = r0;
  double iterations = 0.0;
  long n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (r.phases.front().duration_s < 0.03) {  // restart the cycle (untimed) before a phase vanishes
      r = r0;
      planner.resetWarmStart();
      if (planner.solve(r) != ZmpPlanStatus::kSolved) state.SkipWithError("restart failed");
    }
    r = advanced(r, planner.plan(), 0.01);
    state.ResumeTiming();
    if (planner.solve(r) != ZmpPlanStatus::kSolved) state.SkipWithError("solve failed");
    iterations += planner.info().iterations;
    ++n;
  }
  state.counters["ipopt_iter"] = n > 0 ? iterations / n : 0.0;
}

void BM_ZmpPlanCold(benchmark::State& s) { solveCold(s, 0.3, 0.1, false); }
void BM_ZmpPlanWarm(benchmark::State& s) { solveWarm(s, 0.3, 0.1, false); }
void BM_ZmpPlanColdPureTrot(benchmark::State& s) { solveCold(s, 0.4, 0.0, false); }
void BM_ZmpPlanWarmPureTrot(benchmark::State& s) { solveWarm(s, 0.4, 0.0, false); }
void BM_ZmpPlanColdTerrain(benchmark::State& s) { solveCold(s, 0.3, 0.1, true); }
void BM_ZmpPlanWarmTerrain(benchmark::State& s) { solveWarm(s, 0.3, 0.1, true); }

// Sampling the plan in the 400 Hz loop.
void BM_ZmpPlanEvaluate(benchmark::State& state) {
  ZmpPlanner planner(ZmpPlannerParams{});
  planner.solve(trotCycle(0.3, 0.1, 0.0));
  const ComPlan plan = planner.plan();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.evaluate(t));
    t = t > 0.8 ? 0.0 : t + 0.0025;
  }
}

BENCHMARK(BM_ZmpPlanCold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanWarm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanColdPureTrot)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanWarmPureTrot)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanColdTerrain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanWarmTerrain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZmpPlanEvaluate);

}  // namespace

BENCHMARK_MAIN();
