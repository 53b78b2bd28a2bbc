// Full hierarchical whole-body controller (3-level HO-QP: level-1 QR + QP, level-2 and level-3 QPs with one
// refinement solve each) on ANYmal C, 4 and 2 stance legs, warm-started (consecutive ticks of a control
// loop) and cold. The QP solver alone is benchmarked in control_qp_bench.cpp (BM_WbcQpSolver*).
//
//   bench_control_wbc --benchmark_filter=BM_Wbc --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// A ring of kTicks inputs is generated once: the standing (or trotting) state moved along a smooth
// periodic path (base pose, joint angles, velocities, references), so consecutive ticks differ as they do
// at 400 Hz and the ring wraps without a jump. RobotData is computed once per tick outside the timed
// region for the *Solve benchmarks (the caller computes it once per tick and shares it); the
// *WithDynamics variant times computeAllTerms + solve.
//
// Recorded 2026-12-12 (Release, 2-core shared machine under load average ~8 from parallel builds, so wall
// time ≈ 3× CPU time), medians of 10 repetitions, wall / CPU:
//   BM_WbcHoQp4Stance              112 µs / 36.8 µs     BM_WbcHoQp4StanceCold   100 µs / 39.2 µs
//   BM_WbcHoQp2Stance               52 µs / 26.5 µs     BM_WbcHoQp2StanceCold    57 µs / 26.0 µs
//   BM_WbcHoQp4StanceWithDynamics  104 µs / 41.6 µs
// Target (issue): full HO-QP ≤ 150 µs median — met. For comparison, the issue quotes legged_control's
// reported 0.33–0.53 ms average for its WBC.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/wbc.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using perceptive::RobotData;
using perceptive::WbcInput;
using perceptive::WbcOutput;
using perceptive::WbcParams;
using perceptive::WbcStatus;
using perceptive::WholeBodyController;

constexpr int kTicks = 64;
const std::string kRoot = PERCEPTIVE_SOURCE_DIR;

struct Setup {
  perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRoot + "/config/robot.yaml");
  perceptive::ControllerConfig controller = perceptive::loadControllerConfig(kRoot + "/config/controller.yaml");
  perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(kRoot + "/" + robot.urdf, [this] {
    perceptive::RobotModelOptions o;
    o.armature = perceptive::JointArmature::fromPerType(robot.armature_kgm2);
    return o;
  }());
  std::vector<WbcInput> ticks4, ticks2;
  std::vector<RobotData> data4, data2;

  Setup() {
    for (int k = 0; k < kTicks; ++k) {
      const double s = std::sin(2.0 * M_PI * k / kTicks), c = std::cos(2.0 * M_PI * k / kTicks);
      for (int stance = 0; stance < 2; ++stance) {
        WbcInput in;
        const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.02 * s, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(0.01 * c, Eigen::Vector3d::UnitX()));
        in.q.head<3>() = Eigen::Vector3d(0.01 * s, 0.005 * c, robot.nominal_base_height_m + 0.01 * s);
        in.q.segment<4>(3) << q_WB.w(), q_WB.x(), q_WB.y(), q_WB.z();
        in.q.tail<12>() = robot.q_j_stand.array() + 0.02 * s;
        in.v.setZero();
        in.v.head<3>() = Eigen::Vector3d(0.05 * c, -0.02 * s, 0.03 * c);
        in.v.tail<12>().setConstant(0.1 * c);
        in.stance.fill(true);
        if (stance == 1) in.stance = {true, false, false, true};
        for (auto& n : in.n_W) n = Eigen::Vector3d(0.05 * s, 0.0, 1.0).normalized();
        RobotData d(model);
        perceptive::computeAllTerms(model, d, in.q, in.v);
        in.p_WB_des = Eigen::Vector3d(0.0, 0.0, robot.nominal_base_height_m);
        in.v_WB_des = Eigen::Vector3d(0.1, 0.0, 0.0);
        for (std::size_t i = 0; i < perceptive::kNumLegs; ++i) {
          in.p_WF_des[i] = d.p_WF[i] + Eigen::Vector3d(0.02, 0.0, 0.05 + 0.02 * s);
          in.v_WF_des[i] = Eigen::Vector3d(0.3, 0.0, 0.2 * c);
          in.a_WF_des[i] = Eigen::Vector3d(0.0, 0.0, -2.0 * s);
        }
        (stance == 0 ? ticks4 : ticks2).push_back(in);
        (stance == 0 ? data4 : data2).push_back(d);
      }
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void runSolve(benchmark::State& state, bool two_stance, bool warm, bool with_dynamics) {
  const Setup& s = setup();
  WbcParams p = perceptive::makeWbcParams(s.controller, s.robot);
  p.warm_start = warm;
  WholeBodyController wbc(s.model, p);
  const std::vector<WbcInput>& ticks = two_stance ? s.ticks2 : s.ticks4;
  const std::vector<RobotData>& data = two_stance ? s.data2 : s.data4;
  WbcOutput out;
  for (int k = 0; k < kTicks; ++k) wbc.solve(data[k], ticks[k], out);  // warm-up round
  int k = 0;
  long failures = 0;
  double iterations = 0.0;
  for (auto _ : state) {
    const WbcStatus st = with_dynamics ? wbc.solve(ticks[k], out) : wbc.solve(data[k], ticks[k], out);
    benchmark::DoNotOptimize(out.tau.data());
    failures += st != WbcStatus::kOk;
    iterations += out.levels[0].iterations + out.levels[1].iterations + out.levels[2].iterations;
    k = (k + 1) % kTicks;
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["qp_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}

void BM_WbcHoQp4Stance(benchmark::State& state) { runSolve(state, false, true, false); }
BENCHMARK(BM_WbcHoQp4Stance)->Unit(benchmark::kMicrosecond);
void BM_WbcHoQp4StanceCold(benchmark::State& state) { runSolve(state, false, false, false); }
BENCHMARK(BM_WbcHoQp4StanceCold)->Unit(benchmark::kMicrosecond);
void BM_WbcHoQp2Stance(benchmark::State& state) { runSolve(state, true, true, false); }
BENCHMARK(BM_WbcHoQp2Stance)->Unit(benchmark::kMicrosecond);
void BM_WbcHoQp2StanceCold(benchmark::State& state) { runSolve(state, true, false, false); }
BENCHMARK(BM_WbcHoQp2StanceCold)->Unit(benchmark::kMicrosecond);
void BM_WbcHoQp4StanceWithDynamics(benchmark::State& state) { runSolve(state, false, true, true); }
BENCHMARK(BM_WbcHoQp4StanceWithDynamics)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
