// Benchmarks of the batch foothold search (issue #12; paper Sec. IV-F: 1.8 ms mean for four feet on an
// i7-7600U, about twice that at worst; the control period is 2.5 ms).
//   BM_FootholdSearch/<scene>/<resolution mm>/<mode>: one FootholdOptimizer call for four legs, all
//     swinging with a previous optimum (every term active, eq. (6) included), robot trotting at 0.3 m/s at
//     the map centre. scene 0 flat, 1 stairs (0.17 m rise, 0.29 m tread), 2 rough (random bumps ±5 cm);
//     mode 0 pruned (search()), 1 brute force (bruteForce()). The score layer is TerrainLayers' eq. (5).
//     The configuration is config/foothold.yaml without the leg-model constraints (shank clearance and
//     the late-swing commitment off; the pit and drop checks as shipped): the search of the paper's terms.
//   BM_FootholdSearchRandomStates/<scene>/<resolution mm>: the pruned search over 256 random states (thigh
//     predictions ±10 cm, velocity errors, previous optima, swinging or not), each call timed; counters
//     p50_us, p99_us, max_us: median, 99th percentile and worst single call (the paper's "about twice the
//     mean" worst case); on a loaded machine the max measures preemption, the p99 the search. ik 0: as
//     BM_FootholdSearch; ik 1: config/foothold.yaml as shipped, the shank clearance at touch-down and
//     lift-off (ANYmal C's URDF collision capsules, analytic leg IK per candidate) included.
// After the runs a table prints the speed-up (brute / pruned) per scene and resolution from this run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "perceptive/config/foothold_config.hpp"
#include "perceptive/foothold/foothold_optimizer.hpp"
#include "perceptive/map/terrain_layers.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;
using Eigen::Vector2d;
using Eigen::Vector3d;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;
const char* kScenes[] = {"flat", "stairs", "rough"};

double sceneHeight(int scene, const Vector2d& p, std::mt19937& rng) {
  switch (scene) {
    case 0: return 0.0;
    case 1: return p.x() < 0.3 ? 0.0 : 0.17 * (1.0 + std::floor((p.x() - 0.3) / 0.29));
    default: {
      std::uniform_real_distribution<double> u(-0.01, 0.01);
      return 0.04 * std::sin(9.0 * p.x()) * std::cos(7.0 * p.y()) + u(rng);
    }
  }
}

struct Setup {
  GridMap map;
  FootholdOptimizer optimizer;
  FootholdQuery query;
  Setup(int scene, double res, const FootholdConfig& fc)
      : map(1.6, 1.6, res, {"elevation"}, Vector2d::Zero()), optimizer(params(fc), res) {
    std::mt19937 rng(5);
    const int e = map.layerIndex("elevation");
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        map.at(e, {ix, iy}) = static_cast<float>(sceneHeight(scene, map.position({ix, iy}), rng));
      }
    }
    TerrainLayers layers(map, fc);
    layers.compute(map);
    const double sx[4] = {0.35, 0.35, -0.35, -0.35}, sy[4] = {0.2, -0.2, 0.2, -0.2};
    const double vx = 0.3;
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      FootholdLegQuery& l = query.legs[i];
      const Vector2d xy(sx[i], sy[i]);
      const double ground = map.height(xy);
      const Vector3d thigh(sx[i], sy[i], ground + 0.55);
      l.search = true;
      l.swinging = true;
      l.p_thigh_touchdown = thigh + Vector3d(vx * 0.2, 0, 0);
      l.p_thigh_liftoff = thigh + Vector3d(vx * 0.6, 0, 0);
      l.v_thigh_measured = Vector3d(vx + 0.05, 0.02, 0);
      l.v_thigh_desired = Vector3d(vx, 0, 0);
      l.p_stance = Vector3d(sx[i] - 0.1, sy[i], map.height(Vector2d(sx[i] - 0.1, sy[i])));
      l.has_previous = true;
      l.p_previous = Vector3d(sx[i] + 0.12, sy[i] + 0.02, ground);
      l.t_touchdown_s = 0.2;
      // For the optional constraints of the shipped config (shank clearance at touch-down and lift-off):
      // the base at touch-down above the map centre, the legs in ANYmal C's trotting posture.
      l.p_base_touchdown = Vector3d(vx * 0.2, 0.0, map.height(Vector2d::Zero()) + 0.55);
      l.q_leg = i < 2 ? Vector3d(0.0, 0.6, -0.9) : Vector3d(0.0, -0.6, 0.9);
      query.p_feet_measured[i] = l.p_stance;
    }
  }
  static FootholdOptimizerParams params(const FootholdConfig& fc) {
    static const RobotModel model = RobotModel::fromUrdfFile(kRoot + "/models/anymal_c/anymal_c.urdf");
    FootholdOptimizerParams p;
    p.foothold = fc;
    for (std::size_t i = 0; i < kNumLegs; ++i) p.legs[i] = model.legGeometry(static_cast<Leg>(i));
    return p;
  }
};

/// config/foothold.yaml; without the leg-model constraints unless `ik`.
FootholdConfig benchConfig(bool ik) {
  FootholdConfig fc = loadFootholdConfig(kRoot + "/config/foothold.yaml");
  if (!ik) {
    fc.constraints.reachability = false;
    fc.constraints.shank_clearance = false;
    fc.constraints.check_liftoff = false;
    fc.constraints.late_swing_window_s = 0.0;
  }
  return fc;
}

void BM_FootholdSearch(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const double res = 1e-3 * static_cast<double>(state.range(1));
  const bool brute = state.range(2) != 0;
  const FootholdConfig fc = benchConfig(false);
  Setup s(scene, res, fc);
  FootholdSearchResult r;
  for (auto _ : state) {
    if (brute) {
      s.optimizer.bruteForce(s.query, s.map, r);
    } else {
      s.optimizer.search(s.query, s.map, r);
    }
    benchmark::DoNotOptimize(r);
  }
  double visited = 0.0, pruned = 0.0;
  int ok = 0;
  for (const FootholdLegResult& l : r.legs) {
    visited += l.cells_visited;
    pruned += l.cells_pruned;
    ok += l.status == FootholdStatus::kOk;
  }
  state.counters["cells_visited"] = visited;
  state.counters["cells_pruned"] = pruned;
  state.counters["legs_ok"] = ok;
  state.SetLabel(std::string(kScenes[scene]) + (brute ? " brute" : " pruned"));
}

void BM_FootholdSearchRandomStates(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const double res = 1e-3 * static_cast<double>(state.range(1));
  const FootholdConfig fc = benchConfig(state.range(2) != 0);
  Setup s(scene, res, fc);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<FootholdQuery> queries(256, s.query);
  for (FootholdQuery& q : queries) {
    for (FootholdLegQuery& l : q.legs) {
      const Vector3d jitter(0.1 * u(rng), 0.1 * u(rng), 0.0);
      l.p_thigh_liftoff += jitter;
      l.p_thigh_touchdown += jitter;
      l.v_thigh_measured += Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.0);
      l.swinging = u(rng) > 0.0;
      l.p_previous += Vector3d(0.1 * u(rng), 0.05 * u(rng), 0.0);
    }
  }
  std::vector<double> us;
  us.reserve(1 << 20);
  FootholdSearchResult r;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    s.optimizer.search(queries[k++ % queries.size()], s.map, r);
    benchmark::DoNotOptimize(r);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    if (us.size() < us.capacity()) us.push_back(1e6 * dt);
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us.empty() ? 0.0 : us[us.size() / 2];
  state.counters["p99_us"] = us.empty() ? 0.0 : us[us.size() * 99 / 100];
  state.counters["max_us"] = us.empty() ? 0.0 : us.back();
  state.SetLabel(std::string(kScenes[scene]) + " pruned, 256 random states" +
                 (state.range(2) != 0 ? ", shipped (shank clearance)" : ""));
}

BENCHMARK(BM_FootholdSearchRandomStates)
    ->ArgNames({"scene", "res_mm", "ik"})
    ->ArgsProduct({{0, 1, 2}, {35, 10}, {0, 1}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_FootholdSearch)
    ->ArgNames({"scene", "res_mm", "brute"})
    ->ArgsProduct({{0, 1, 2}, {35, 10}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// Console output plus, at the end, the brute / pruned ratio per scene and resolution of this run (median
/// of the repetitions when --benchmark_repetitions is given, else the single run).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "median") continue;
      if (!aggregate && saw_aggregates_) continue;
      if (aggregate) saw_aggregates_ = true;
      times_[r.run_name.str()] = r.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nspeed-up brute / pruned (real time, this run):\n");
    for (int scene = 0; scene < 3; ++scene) {
      for (int res : {35, 10}) {
        const std::string base = "BM_FootholdSearch/scene:" + std::to_string(scene) + "/res_mm:" + std::to_string(res);
        const auto p = times_.find(base + "/brute:0"), b = times_.find(base + "/brute:1");
        if (p == times_.end() || b == times_.end()) continue;
        std::printf("  %-6s %2d mm: pruned %9.2f us, brute %9.2f us, x%.1f\n", kScenes[scene], res, p->second,
                    b->second, b->second / p->second);
      }
    }
  }

 private:
  std::map<std::string, double> times_;
  bool saw_aggregates_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
