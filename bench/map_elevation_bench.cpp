// Benchmarks of the elevation mapping (issue #11; paper: 28.9 ms end to end per 61 624-point cloud on
// its GPU pipeline, 8.4 ms inside the GPU; target here <= 4 ms median on one core at 0.035 m).
//   BM_ElevationMapUpdate/<points>/<resolution mm>: ElevationMapping::update (rejection, scan fusion,
//     drift compensation, visibility cleanup, Kalman fusion) with one cloud of a staircase;
//   BM_ElevationMapTerrainLayers/<resolution mm>: TerrainLayers::compute (in-painting, normals, slope,
//     foothold score eq. (5)) on the resulting map;
//   BM_ElevationMapPipeline/<points>/<resolution mm>: both, i.e. one cloud to a map the search can use.
// The cloud is synthetic: points on a staircase (0.17 m risers, 0.29 m treads, starting 0.4 m ahead)
// inside the footprint of a camera 0.6 m high pitched 30° down, with the configured height noise — the
// same per-point work as the simulated camera's cloud (a cloud from sim_anymal's camera replaces it
// once the mapper app records one).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "perceptive/config/foothold_config.hpp"
#include "perceptive/map/elevation_mapping.hpp"
#include "perceptive/map/terrain_layers.hpp"

namespace {

using namespace perceptive;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

double stairs(double x) { return x < 0.4 ? 0.0 : 0.17 * (1.0 + std::floor((x - 0.4) / 0.29)); }

struct Scene {
  PointCloudInput in;
  std::vector<float> points;
};

Scene staircaseCloud(const ElevationMapping& m, int n) {
  Scene s;
  s.in.p_WS = Eigen::Vector3d(0.3, 0.0, 0.6);
  // S: z forward-down (optical axis), pitched 30° below the horizon, x to the right.
  const Eigen::Matrix3d R_WS = (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-M_PI / 2 - M_PI / 6, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  s.in.q_WS = Eigen::Quaterniond(R_WS);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(0.45, 1.9), uy(-0.6, 0.6);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix3d R_SW = R_WS.transpose();
  while (static_cast<int>(s.points.size()) < 3 * n) {
    const double x = ux(rng), y = uy(rng) * (x / 1.9);
    Eigen::Vector3d p(x, y, stairs(x));
    const Eigen::Vector3d p_S0 = R_SW * (p - s.in.p_WS);
    p.z() += m.pointSigma(p_S0.z()) * g(rng);
    const Eigen::Vector3d p_S = R_SW * (p - s.in.p_WS);
    s.points.insert(s.points.end(), {static_cast<float>(p_S.x()), static_cast<float>(p_S.y()), static_cast<float>(p_S.z())});
  }
  s.in.points_S = s.points.data();
  s.in.num_points = static_cast<std::size_t>(n);
  return s;
}

MappingConfig config(double resolution_m) {
  MappingConfig c = loadMappingConfig(kRoot + "/config/mapping.yaml");
  c.grid.resolution_m = resolution_m;
  return c;
}

void BM_ElevationMapUpdate(benchmark::State& state) {
  ElevationMapping m(config(1e-3 * static_cast<double>(state.range(1))), Eigen::Vector2d(0.8, 0.0));
  Scene s = staircaseCloud(m, static_cast<int>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    s.in.t_s = (t += 1.0 / 6.0);
    benchmark::DoNotOptimize(m.update(s.in));
  }
  state.counters["points"] = static_cast<double>(s.in.num_points);
  state.counters["cells"] = m.map().sizeX() * m.map().sizeY();
}
BENCHMARK(BM_ElevationMapUpdate)->Args({61624, 35})->Args({86072, 35})->Args({61624, 10})->Unit(benchmark::kMillisecond);

void BM_ElevationMapTerrainLayers(benchmark::State& state) {
  ElevationMapping m(config(1e-3 * static_cast<double>(state.range(0))), Eigen::Vector2d(0.8, 0.0));
  Scene s = staircaseCloud(m, 61624);
  m.update(s.in);
  NormalsConfig normals;  // second argument: the slope-limited normals (shipped, 1) or plain Sobel (0)
  normals.slope_limited = state.range(1) != 0;
  TerrainLayers layers(m.map(), loadFootholdConfig(kRoot + "/config/foothold.yaml"), EdgeSharpeningConfig{},
                       normals);
  for (auto _ : state) layers.compute(m.map());
}
BENCHMARK(BM_ElevationMapTerrainLayers)
    ->Args({35, 1})
    ->Args({35, 0})
    ->Args({10, 1})
    ->Args({10, 0})
    ->Unit(benchmark::kMillisecond);

void BM_ElevationMapPipeline(benchmark::State& state) {
  ElevationMapping m(config(1e-3 * static_cast<double>(state.range(1))), Eigen::Vector2d(0.8, 0.0));
  Scene s = staircaseCloud(m, static_cast<int>(state.range(0)));
  TerrainLayers layers(m.map(), loadFootholdConfig(kRoot + "/config/foothold.yaml"));
  double t = 0.0;
  for (auto _ : state) {
    s.in.t_s = (t += 1.0 / 6.0);
    m.update(s.in);
    layers.compute(m.map());
  }
}
BENCHMARK(BM_ElevationMapPipeline)->Args({61624, 35})->Args({61624, 10})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
