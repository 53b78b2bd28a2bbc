#pragma once
/// \file
/// ZMP-based COM motion planner (the paper's torso optimizer, Sec. II, after Bellicoso et al. [8],
/// [13]), solved with Ipopt.
///
/// Decision variables: per support phase k and axis (x, y) a quintic p(tau) = sum_j c_j tau^j,
/// tau in [0, T_k] (12 coefficients per phase). Problem:
///   min  sum_k w_acc * int_0^{T_k} |p''|^2 dtau  +  w_path * sum_samples dt_s |p(t_s) - p_ref(t_s)|^2
///   s.t. p, p', p'' at t_start equal the current state                     (6 equalities)
///        p, p', p'' continuous at each phase junction                       (6 per junction)
///        ZMP inside the phase's support region at N_k samples of phase k   (lo <= n . p_zmp <= b)
///        (except at the current instant, which the state fixes: there the ZMP must lie within
///        the region grown by margin_m, checked before solving)
/// p_ref is the path regulariser of [13]: the desired twist (v_C_des, wz_des) integrated from the
/// current COM position and yaw. The flat-ground ZMP of the point-mass model is
///   p_zmp = p_xy - h / g * p''_xy                     (z'' = 0, constant height h)
/// so the default problem is a convex QP.
///
/// Terrain option (beyond the paper, its stated limitation in Sec. VII; off by default): the COM
/// height follows the terrain plane, z = a x + b y + c + h, and the ZMP is taken on each phase's
/// inclined support plane z = a_s x + b_s y + c_s (SupportRegion::plane_*). The ZMP is where the line
/// of the gravito-inertial force f = p'' + g e_z through the COM meets that plane:
///   p_zmp = p - (N / D) f,  N = z - a_s x - b_s y - c_s,  D = z'' + g - a_s x'' - b_s y''
/// and the constraint n . p_zmp <= b is imposed as (P D - N Q - b D) / g <= 0 with P = n . p_xy and
/// Q = n . p''_xy, together with D / g >= min_load_ratio (the feet push, D > 0). This is bilinear in
/// the coefficients (nonlinear). If the feet lie on the terrain plane itself, N = h and D = g and it
/// reduces exactly to the flat criterion; a = b = 0 with feet at height c is the flat case.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive/planning/com_plan.hpp"
#include "perceptive/planning/support_region.hpp"

namespace perceptive {

/// Immutable parameters of the planner. Validated by the ZmpPlanner constructor.
struct ZmpPlannerParams {
  std::size_t max_phases = 16;         ///< capacity: most phases per request, 1..ComPlan::kMaxPhases
  /// ZMP/regulariser samples per phase, both ends included: ceil(T / sample_spacing_s) + 1, at
  /// least 3 and at most samples_per_phase (>= 2), so short 4-leg phases get fewer rows.
  std::size_t samples_per_phase = 10;
  double sample_spacing_s = 0.035;     ///< target time between samples [s], > 0
  double margin_m = 0.02;              ///< polygon shrink and segment end-cap margin [m], >= 0
  double line_tolerance_m = 0.02;      ///< half-width of the band about a 2-foot segment [m], > 0
  double w_acc = 1.0;                  ///< weight of int |p''|^2 [1/(m^2 s^-3)], >= 0
  double w_path = 400.0;               ///< weight of int |p - p_ref|^2 [1/(m^2 s)], > 0
  bool terrain_following = false;      ///< COM height follows terrain plane, ZMP on inclined plane
  double min_load_ratio = 0.2;         ///< terrain mode: D / g >= this at every sample, in (0, 1]
  int max_iterations = 100;            ///< Ipopt max_iter, >= 1
  /// Ipopt max_cpu_time [s]: a backstop only. Ipopt 3.11 has no wall-time limit, and its CPU time
  /// is that of the whole process (getrusage), so the 400 Hz loop's own CPU time counts too; enforce
  /// the real deadline from the app's clock with ZmpPlanner::requestStop().
  double max_cpu_time_s = 1.0;
  double tolerance = 1e-6;             ///< Ipopt tol, > 0
  double constraint_tolerance = 1e-6;  ///< Ipopt constr_viol_tol [m], > 0
  bool warm_start = true;              ///< warm start from the previous accepted solution
  double warm_mu_init = 1e-6;          ///< Ipopt mu_init for warm starts, > 0
  /// Extra Ipopt options in Ipopt's options-file syntax ("name value" per line), applied once at
  /// construction after the settings above (e.g. "derivative_test second-order" for debugging).
  /// Options set per solve (warm_start_init_point, mu_init, warm_start_*_push) cannot be overridden.
  std::string ipopt_options;
};

/// Input of one solve: the upcoming support phases and the current COM state.
struct ZmpPlanRequest {
  /// Creates an empty request whose phase list can hold max_phases phases without allocating.
  explicit ZmpPlanRequest(std::size_t max_phases = ComPlan::kMaxPhases) { phases.reserve(max_phases); }

  /// Contiguous phases starting at t_start_s, 1..max_phases of them, each lasting >= 1 ms.
  std::vector<SupportPhase> phases;
  double t_start_s = 0.0;            ///< absolute time of the current state [s]
  Eigen::Vector2d p_W_com_xy = Eigen::Vector2d::Zero();  ///< current COM position [m]
  Eigen::Vector2d v_W_com_xy = Eigen::Vector2d::Zero();  ///< current COM velocity [m/s]
  Eigen::Vector2d a_W_com_xy = Eigen::Vector2d::Zero();  ///< current COM acceleration [m/s^2]
  Eigen::Vector2d v_C_des_xy = Eigen::Vector2d::Zero();  ///< desired (vx, vy) in control frame [m/s]
  double wz_des = 0.0;            ///< desired yaw rate [rad/s]
  double yaw_WC = 0.0;            ///< current heading of the control frame [rad]
  double com_height_m = 0.5;      ///< COM height h above the (terrain) plane [m], > 0
  double gravity_mps2 = 9.81;     ///< gravity g [m/s^2], > 0
  /// Terrain plane z = a x + b y + c. Flat mode: only c is used (COM z = c + h, constant).
  double terrain_a = 0.0, terrain_b = 0.0, terrain_c = 0.0;
};

/// Outcome of a solve.
enum class ZmpPlanStatus {
  kSolved,          ///< optimal (or Ipopt's acceptable level); the plan was accepted
  kInfeasible,      ///< no plan satisfies the constraints: the current state's ZMP lies outside the
                    ///< first support region grown by margin_m (checked before Ipopt runs), or
                    ///< Ipopt found the problem locally infeasible (Infeasible_Problem_Detected,
                    ///< Restoration_Failed)
  kIterationLimit,  ///< max_iterations reached
  kTimeLimit,       ///< max_cpu_time_s reached or requestStop() was called
  kInvalidInput,    ///< request malformed: NaN/inf, no or too many phases, bad duration/height/g
  kSolverError,     ///< any other Ipopt failure (numerical trouble, internal error)
};

/// Human-readable name of a status ("solved", "infeasible", ...).
const char* toString(ZmpPlanStatus status) noexcept;

/// Statistics of the last solve.
struct ZmpSolveInfo {
  ZmpPlanStatus status = ZmpPlanStatus::kInvalidInput;
  int ipopt_status = 0;        ///< raw Ipopt ApplicationReturnStatus (0 if Ipopt did not run)
  int iterations = 0;          ///< Ipopt iterations
  double objective = 0.0;      ///< cost at the solution (including the regulariser's constant)
  bool warm_started = false;   ///< the solve started from the previous solution
  std::size_t num_variables = 0, num_constraints = 0;
};

/// ZMP COM planner. Owns one Ipopt application, created once and reused for every solve.
/// Not thread-safe: one thread calls solve(); requestStop() may be called from any thread.
/// The library starts no thread: the controller app runs solve() in its own thread and publishes
/// accepted plans to a ComPlanExchange, from which the 400 Hz loop samples without waiting.
class ZmpPlanner {
 public:
  /// \throws ConfigError if a parameter is out of range (message names the parameter, the expected
  ///         range and the value found) or Ipopt rejects `ipopt_options` / cannot be initialised.
  explicit ZmpPlanner(const ZmpPlannerParams& params);
  ~ZmpPlanner();
  ZmpPlanner(const ZmpPlanner&) = delete;
  ZmpPlanner& operator=(const ZmpPlanner&) = delete;

  /// Plans the COM over request.phases. Blocking (a few ms, see bench/planning_zmp_bench.cpp); run
  /// it beside the control loop. On kSolved the new plan replaces plan(); on any other status plan()
  /// keeps the previous accepted plan and the warm start is kept as well. Never throws.
  /// Warm start (params.warm_start): the primal start is the previous plan re-fitted on the new
  /// phases (quintic Hermite through its states at the new phase ends: the shift in time), the
  /// multipliers are those of the previous rows with the same constraint at the same absolute time
  /// (others 0), with Ipopt's warm_start_init_point and mu_init = warm_mu_init.
  /// Allocates inside Ipopt: not for the real-time thread.
  ZmpPlanStatus solve(const ZmpPlanRequest& request) noexcept;

  /// solve(), then publish the plan to `exchange` if and only if the status is kSolved.
  ZmpPlanStatus solveAndPublish(const ZmpPlanRequest& request, ComPlanExchange& exchange) noexcept;

  /// Asks the running solve (or, if none runs, the next one) to stop at its next iteration with
  /// kTimeLimit. Thread-safe; lets the caller enforce a wall-clock deadline.
  void requestStop() noexcept;
  /// Withdraws a pending stop request (one that arrived after the solve it was meant for had ended, so
  /// that it does not cut the next solve short). Thread-safe.
  void clearStopRequest() noexcept;

  /// Drops the warm start; the next solve starts cold.
  void resetWarmStart() noexcept;

  /// The last accepted plan (empty before the first successful solve).
  const ComPlan& plan() const noexcept;
  /// Statistics of the last solve.
  const ZmpSolveInfo& info() const noexcept;
  const ZmpPlannerParams& params() const noexcept;

  /// The path regulariser of [13]: COM xy at time t_s [s] when moving from request.p_W_com_xy at
  /// request.t_start_s with the desired twist (velocity rotating with the yaw rate). Dimension 2.
  static Eigen::Vector2d referencePosition(const ZmpPlanRequest& request, double t_s) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace perceptive
