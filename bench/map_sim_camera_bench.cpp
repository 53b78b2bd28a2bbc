// Benchmarks of one elevation-map update with a cloud from the simulated camera (issue #11): the robot
// stands in its keyframe pose at the origin of the scenario `staircase` (4 × 0.17 m risers, 0.29 m
// treads, from x = 1 m) and sim_anymal's DepthCamera (424 × 240, D435-like noise and dropout, seed 1)
// captures one frame; the map (config/mapping.yaml, 1.6 m × 1.6 m) is centred 1 m ahead of the base
// (apps/map_render/sim_mapping.hpp). Paper (Sec. VI-A): 28.9 ms end to end per 61 624-point cloud on its
// GPU pipeline, 8.4 ms inside the GPU; target here <= 4 ms median on one core at 0.035 m, 61 624 points.
//   BM_ElevationMapUpdateSimCamera/<points>/<resolution mm>: ElevationMapping::update (point rejection
//     incl. feet, per-cell scan fusion, drift compensation, visibility cleanup, Kalman fusion) followed by
//     TerrainLayers::compute (in-painting, normals, slope, foothold score eq. (5)): one cloud to a map the
//     foothold search can use. points = 0: the camera's own count (every kept pixel); 61624: the paper's
//     count, every (n / 61624)-th point of the frame (maptool::subsamplePoints).
//   BM_ElevationMapUpdateSimCameraMapOnly/…: the update alone (…NoUpperBound: with the free-space bound of
//     unknown cells off); BM_ElevationMapUpdateSimCameraLayersOnly/
//     <resolution mm>: TerrainLayers::compute alone on the resulting map (the split of the first).
// Each iteration integrates the same cloud 1/6 s after the previous one (a standing robot's steady state:
// the map is already known where the cloud falls).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "sim_mapping.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::maptool;

const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

// The staircase scene and one camera frame of it, built once.
struct CameraFrame {
  sim::SimScene scene;
  sim::MjDataPtr d;
  std::unique_ptr<sim::DepthCamera> camera;
  sim::DepthFrame frame;
  std::array<Eigen::Vector3d, 4> feet_W;
  SimMappingOptions options;

  CameraFrame() : scene(loadScenarioScene(kRoot, "staircase")), d(mj_makeData(scene.model.get())) {
    sim::StartPose start;
    const int key = mj_name2id(scene.model.get(), mjOBJ_KEY, "standing");
    start.p_WB = Eigen::Vector3d(0.0, 0.0, scene.model->key_qpos[key * scene.model->nq + 2]);
    sim::setStartPose(*scene.model, scene.index, start, *d);
    options = loadSimMappingOptions(kRoot);
    camera = std::make_unique<sim::DepthCamera>(*scene.model, scene.index, options.camera);
    camera->capture(*d, frame);
    for (int leg = 0; leg < 4; ++leg) {
      const double* g = d->geom_xpos + 3 * scene.index.foot_geom[static_cast<std::size_t>(leg)];
      feet_W[static_cast<std::size_t>(leg)] = Eigen::Vector3d(g[0], g[1], g[2]);
    }
  }
};

const CameraFrame& cameraFrame() {
  static const CameraFrame f;
  return f;
}

// The cloud of the benchmark: all points (points = 0) or `points` of them.
struct Cloud {
  std::vector<float> xyz;
  PointCloudInput in;
};

Cloud cloud(std::int64_t points) {
  const CameraFrame& f = cameraFrame();
  Cloud c;
  c.xyz = subsamplePoints(f.frame, points > 0 ? static_cast<std::size_t>(points) : f.frame.points.size());
  c.in = cloudOf(f.frame, 0.0, f.feet_W.data(), f.feet_W.size());
  c.in.points_S = c.xyz.data();
  c.in.num_points = c.xyz.size() / 3;
  return c;
}

MappingConfig mappingConfig(std::int64_t resolution_mm) {
  MappingConfig m = cameraFrame().options.mapping;
  m.grid.resolution_m = 1e-3 * static_cast<double>(resolution_mm);
  return m;
}

const Eigen::Vector2d kCentre(1.0, 0.0);  // 1 m ahead of the base at the origin

void counters(benchmark::State& state, const Cloud& c, const GridMap& map) {
  state.counters["points"] = static_cast<double>(c.in.num_points);
  state.counters["camera_points"] = static_cast<double>(cameraFrame().frame.points.size());
  state.counters["cells"] = map.sizeX() * map.sizeY();
}

void BM_ElevationMapUpdateSimCamera(benchmark::State& state) {
  Cloud c = cloud(state.range(0));
  ElevationMapping m(mappingConfig(state.range(1)), kCentre);
  TerrainLayers layers(m.map(), cameraFrame().options.foothold);
  double t = 0.0;
  for (auto _ : state) {
    c.in.t_s = (t += 1.0 / 6.0);
    benchmark::DoNotOptimize(m.update(c.in));
    layers.compute(m.map());
  }
  counters(state, c, m.map());
}

void BM_ElevationMapUpdateSimCameraMapOnly(benchmark::State& state) {
  Cloud c = cloud(state.range(0));
  ElevationMapping m(mappingConfig(state.range(1)), kCentre);
  double t = 0.0;
  for (auto _ : state) {
    c.in.t_s = (t += 1.0 / 6.0);
    benchmark::DoNotOptimize(m.update(c.in));
  }
  counters(state, c, m.map());
}

// The same as …MapOnly with the free-space upper bound of unknown cells off (its cost).
void BM_ElevationMapUpdateSimCameraMapOnlyNoUpperBound(benchmark::State& state) {
  Cloud c = cloud(state.range(0));
  MappingConfig mc = mappingConfig(state.range(1));
  mc.visibility_cleanup.upper_bound = false;
  ElevationMapping m(mc, kCentre);
  double t = 0.0;
  for (auto _ : state) {
    c.in.t_s = (t += 1.0 / 6.0);
    benchmark::DoNotOptimize(m.update(c.in));
  }
  counters(state, c, m.map());
}

void BM_ElevationMapUpdateSimCameraLayersOnly(benchmark::State& state) {
  Cloud c = cloud(61624);
  ElevationMapping m(mappingConfig(state.range(0)), kCentre);
  m.update(c.in);
  TerrainLayers layers(m.map(), cameraFrame().options.foothold);
  for (auto _ : state) layers.compute(m.map());
  counters(state, c, m.map());
}

#define SIM_CAMERA_ARGS ->Args({61624, 35})->Args({0, 35})->Args({61624, 10})->Args({0, 10})
BENCHMARK(BM_ElevationMapUpdateSimCamera) SIM_CAMERA_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElevationMapUpdateSimCameraMapOnly) SIM_CAMERA_ARGS->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElevationMapUpdateSimCameraMapOnlyNoUpperBound)->Args({61624, 35})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ElevationMapUpdateSimCameraLayersOnly)->Arg(35)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
