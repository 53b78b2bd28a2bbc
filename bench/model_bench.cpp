// RobotModel benchmarks on the project's ANYmal C URDF (models/anymal_c/anymal_c.urdf).
//   BM_RobotModel_FkFootJacobians  forwardKinematics(q) + computeFootJacobians (4 × 6×18)
//   BM_RobotModel_Crba             crba (18×18 mass matrix, includes its own kinematics)
//   BM_RobotModel_Rnea             nonLinearEffects h(q, v) (includes its own kinematics)
//   BM_RobotModel_All              computeAllTerms: FK with velocities, foot Jacobians and J̇·v, M, COM and its
//                                  Jacobian, h, centroidal momentum, sharing the kinematics
//   BM_RobotModel_AllSeparate      the four calls FK + foot Jacobians, crba, nonLinearEffects one after another
// Pinocchio 4.1 on the same model, this machine (from the task brief): FK + 4 foot Jacobians 0.90 µs,
// CRBA 0.82 µs, RNEA 1.63 µs, all together 3.80 µs.
// Inputs cycle through 64 random (q, v) so that nothing is constant-folded or branch-predicted away.
#include <array>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;

constexpr std::size_t kInputs = 64;

// Loaded once (first use) and shared by all benchmarks.
struct Setup {
  RobotModel model;
  std::array<Vector19d, kInputs> q{};
  std::array<Vector18d, kInputs> v{};
  Setup() : model(load()) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < kInputs; ++i) {
      for (int k = 0; k < 3; ++k) q[i][k] = u(rng);
      q[i].segment<4>(3) = Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized();
      for (int k = 7; k < 19; ++k) q[i][k] = 3.0 * u(rng);
      for (int k = 0; k < 18; ++k) v[i][k] = 2.0 * u(rng);
    }
  }
  static RobotModel load() {
    RobotModelOptions opt;
    opt.armature = 0.01;
    return RobotModel::fromUrdfFile(std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/anymal_c.urdf", opt);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_RobotModel_FkFootJacobians(benchmark::State& state) {
  const Setup& s = setup();
  RobotData data(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(s.model, data, s.q[i]);
    computeFootJacobians(s.model, data);
    benchmark::DoNotOptimize(data.J_WF[3](0, 17));
    benchmark::ClobberMemory();
    i = (i + 1) % kInputs;
  }
}

void BM_RobotModel_Crba(benchmark::State& state) {
  const Setup& s = setup();
  RobotData data(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    crba(s.model, data, s.q[i]);
    benchmark::DoNotOptimize(data.M(17, 17));
    benchmark::ClobberMemory();
    i = (i + 1) % kInputs;
  }
}

void BM_RobotModel_Rnea(benchmark::State& state) {
  const Setup& s = setup();
  RobotData data(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    nonLinearEffects(s.model, data, s.q[i], s.v[i]);
    benchmark::DoNotOptimize(data.h[17]);
    benchmark::ClobberMemory();
    i = (i + 1) % kInputs;
  }
}

void BM_RobotModel_All(benchmark::State& state) {
  const Setup& s = setup();
  RobotData data(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    computeAllTerms(s.model, data, s.q[i], s.v[i]);
    benchmark::DoNotOptimize(data.M(17, 17));
    benchmark::DoNotOptimize(data.h[17]);
    benchmark::ClobberMemory();
    i = (i + 1) % kInputs;
  }
}

void BM_RobotModel_AllSeparate(benchmark::State& state) {
  const Setup& s = setup();
  RobotData data(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(s.model, data, s.q[i]);
    computeFootJacobians(s.model, data);
    crba(s.model, data, s.q[i]);
    nonLinearEffects(s.model, data, s.q[i], s.v[i]);
    benchmark::DoNotOptimize(data.M(17, 17));
    benchmark::DoNotOptimize(data.h[17]);
    benchmark::ClobberMemory();
    i = (i + 1) % kInputs;
  }
}

BENCHMARK(BM_RobotModel_FkFootJacobians);
BENCHMARK(BM_RobotModel_Crba);
BENCHMARK(BM_RobotModel_Rnea);
BENCHMARK(BM_RobotModel_All);
BENCHMARK(BM_RobotModel_AllSeparate);

}  // namespace

BENCHMARK_MAIN();
