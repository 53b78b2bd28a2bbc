#pragma once
/// \file
/// Hierarchical whole-body controller (paper Sec. II, "hierarchical whole-body controller (WBC) [8]", which
/// "takes into account the plane normals to ensure the contact forces remain within the local friction
/// cones"). Strict-priority hierarchical QP (HO-QP) after Bellicoso et al., IROS 2017 (the paper's [8]),
/// solved with the dense Goldfarb–Idnani solver of qp_solver.hpp.
///
/// ## Decision variables
///   x = [v̇ (18); f_1 … f_nc (3 each, world frame, stance legs in leg order LF, RF, LH, RH)],
///   n = 18 + 3 nc ≤ 30.  v̇ uses the layout of v (robot_model.hpp): base linear acceleration in world,
///   base angular acceleration in the base frame, 12 joint accelerations. Joint torques follow from the
///   joint rows of the equations of motion,  τ = M_j v̇ + h_j − J_c,jᵀ f   (M_j, h_j: rows 6..17).
///
/// ## Priorities (highest first)
///  1. hard: floating-base equations of motion (rows 0..5 of M v̇ + h = Sᵀτ + J_cᵀ f),
///     stance feet do not accelerate (J_i v̇ + J̇_i v = 0, translational rows), joint torque limits
///     |τ_j| ≤ τ_max,j, friction pyramids on the terrain normal of each stance foot and
///     f_min ≤ f·n ≤ f_max.
///  2. torso linear acceleration (base origin, world axes), torso angular acceleration (base axes) and
///     swing-foot accelerations (world axes), each a PD-stabilised reference:
///       p̈_WB  = a_des + Kp (p_des − p_WB) + Kd (v_des − v_WB)
///       ω̇_B   = R_WBᵀ α_des + Kp ⊙ log(R_WBᵀ R_des) + Kd (R_WBᵀ ω_des − ω_B)
///       a_WF   = a_des + Kp (p_des − p_WF) + Kd (v_des − v_WF)   with a_WF = J_i v̇ + J̇_i v,
///     weighted by WbcTaskGains::weight (least squares within the level).
///  3. contact-force regularisation  w_f ‖f‖².
///
/// ## HO-QP (why the priorities are strict)
/// Level 1: x̂ = A₁⁺ b₁ (minimum-norm solution of the level-1 equalities; if A₁ is rank deficient and
/// inconsistent, e.g. a stance leg at its singularity, x̂ solves the pivot rows and the level-1 residual
/// reports the rest) and Z₁ = orthonormal basis of null(A₁), both from one column-pivoted Householder QR
/// of A₁ᵀ; then z₁ = argmin ½‖z‖² subject to
/// l₁ ≤ C₁ (x̂ + Z₁ z) ≤ u₁, i.e. x₁* is the minimum-norm point satisfying all hard constraints.
/// Level k = 2, 3: x = x*_{k−1} + Z_{k−1} z,
///     z* = argmin ½‖W_k^{1/2} (A_k x − b_k)‖² + ½ zᵀ E_k z   s.t.  l₁ ≤ C₁ x ≤ u₁   (E_k below),
/// then x_k* = x*_{k−1} + Z_{k−1} z*, Z_k = Z_{k−1} · null(A_k Z_{k−1}) (QR of (A_k Z_{k−1})ᵀ). Every lower
/// level therefore moves only along directions that leave all higher-level equality rows unchanged (their
/// residuals are kept exactly, not traded off against a weight), and it retains the level-1 inequalities
/// with their optimal slacks — which are zero, because level 1 is the only level with inequalities and
/// they are hard (an infeasible level 1 is reported, not relaxed). Levels 2 and 3 have no inequalities
/// of their own, so they need no slack variables.
/// The Tikhonov term ½ zᵀ E z, E = ε_k (N_k N_kᵀ + 10⁻³ I), ε_k = WbcParams::tikhonov_relative ·
/// max_i (H_k)_ii, N_k = null(A_k Z_{k−1}), keeps the reduced Hessian positive definite where A_k Z_{k−1}
/// is rank deficient: it pulls the directions level k cannot see toward x*_{k−1} (the next level decides
/// them), and the 10⁻³ ε_k floor on all directions guards against near-singular pivots. It changes level
/// k's own optimum by O(10⁻³ ε_k) (O(ε_k) where inequalities couple the directions) and cannot change any
/// higher level's residual (tested: < 1e-9). WbcParams::refinement_steps proximal re-solves about the new
/// x (same H, warm-started on the active set just found) then remove that bias and the rounding error the
/// ε-conditioned H leaves relative to |z*| (x*_{k−1} may be far from level k's optimum).
///
/// ## Friction pyramid (inscribed in the Coulomb cone)
/// For a stance foot with unit terrain normal n (world): t₁ = normalise(e_x − (e_x·n) n) (e_y instead of
/// e_x if n is within 30° of ±e_x, i.e. ‖e_x − (e_x·n) n‖ < 1/2), t₂ = n × t₁, and
///     |f·t₁| ≤ μ' f·n,  |f·t₂| ≤ μ' f·n,  f_min ≤ f·n ≤ f_max,   μ' = μ/√2,
/// so every force of the pyramid lies inside the cone ‖f_t‖ ≤ μ f·n (the pyramid is inscribed).
///
/// ## Real time
/// All buffers are fixed-capacity Eigen matrices inside the object and the three QpSolver instances are
/// sized for the worst case at construction: solve() never allocates and never throws.
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "perceptive/common/legs.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/control/controller_interface.hpp"
#include "perceptive/control/qp_solver.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive {

inline constexpr int kWbcMaxVars = 18 + 3 * static_cast<int>(kNumLegs);            ///< 30
inline constexpr int kWbcMaxLevel1Eq = 6 + 3 * static_cast<int>(kNumLegs);         ///< 18
inline constexpr int kWbcMaxLevel1Ineq = static_cast<int>(kNumJoints) + 5 * static_cast<int>(kNumLegs);  ///< 32
inline constexpr int kWbcNumLevels = 3;
/// Row/column capacity of the WBC's matrices (largest of the sizes above).
inline constexpr int kWbcCap = 32;

/// Fixed-capacity (≤ 32 × 32) matrix and vector: dynamic size, inline storage, never heap-allocated.
using WbcMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kWbcCap, kWbcCap>;
using WbcVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kWbcCap, 1>;
using WbcIntVector = Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kWbcCap, 1>;

/// Parameters of the whole-body controller (immutable after construction).
struct WbcParams {
  WbcTaskGains torso_position;     ///< level 2: base-origin position PD (world axes) and row weight
  WbcTaskGains torso_orientation;  ///< level 2: base orientation PD (base axes) and row weight
  WbcTaskGains swing_foot;         ///< level 2: swing-foot position PD (world axes) and row weight
  double force_regularization_weight = 1e-4;  ///< level 3 weight w_f [-], > 0
  double friction_coefficient = 0.6;          ///< Coulomb μ [-], > 0; the pyramid uses μ/√2
  double min_normal_force_N = 5.0;            ///< f_min [N], >= 0
  double max_normal_force_N = 1000.0;         ///< f_max [N], > f_min (may be +inf)
  JointVector torque_limit_Nm = JointVector::Constant(80.0);  ///< τ_max per joint [N·m], each > 0
  /// ε_k / max_i (H_k)_ii of the Tikhonov term of levels 2 and 3 [-], in (0, 1e-4].
  double tikhonov_relative = 1e-9;
  /// Relative pivot threshold of the rank-revealing QRs that give the null-space bases [-], in (0, 1e-3].
  double rank_tolerance = 1e-10;
  /// Number of levels solved (1..3); the others are skipped and x stays at the last solved level's
  /// optimum. 3 in operation; smaller values exist to compare priorities.
  int num_levels = 3;
  /// Iterative-refinement solves per lower level (0..3): each re-solves for the correction about the
  /// current x with the same H, warm-started on the active set found (typically 0 active-set changes).
  int refinement_steps = 1;
  /// Warm-start each level's QP from its previous active set when the stance set did not change.
  bool warm_start = true;
  QpSettings qp;  ///< settings of the three QP solvers
};

/// WbcParams from the controller and robot configuration: task gains and weights, μ, f_min and the
/// force-regularisation weight from `controller`; τ_max = robot.torque_limit_Nm for every joint.
WbcParams makeWbcParams(const ControllerConfig& controller, const RobotConfig& robot);

/// Four zero 3-vectors (Eigen does not zero-initialise std::array<Eigen::Vector3d, N>{}).
inline std::array<Eigen::Vector3d, kNumLegs> zeroLegVectors() {
  return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

/// References and state of one WBC tick. Frames: W world, B base, F foot.
struct WbcInput {
  Vector19d q = Vector19d::Zero();  ///< generalised coordinates (19), unit quaternion
  Vector18d v = Vector18d::Zero();  ///< generalised velocities (18)
  std::array<bool, kNumLegs> stance{};  ///< true: foot in contact (level-1 constraints), false: swing task
  /// Terrain normal at each stance foot, world, unit (normalised internally; norm must be in [0.5, 2]).
  /// World z until the map's normal layer is available.
  std::array<Eigen::Vector3d, kNumLegs> n_W{{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()}};
  Eigen::Vector3d p_WB_des = Eigen::Vector3d::Zero();  ///< desired base position, world [m]
  Eigen::Vector3d v_WB_des = Eigen::Vector3d::Zero();  ///< desired base velocity, world [m/s]
  Eigen::Vector3d a_WB_des = Eigen::Vector3d::Zero();  ///< desired base acceleration, world [m/s²]
  Eigen::Quaterniond q_WB_des = Eigen::Quaterniond::Identity();  ///< desired base orientation (unit)
  Eigen::Vector3d w_WB_des_W = Eigen::Vector3d::Zero();   ///< desired angular velocity, world [rad/s]
  Eigen::Vector3d dw_WB_des_W = Eigen::Vector3d::Zero();  ///< desired angular acceleration, world [rad/s²]
  std::array<Eigen::Vector3d, kNumLegs> p_WF_des = zeroLegVectors();  ///< desired swing-foot positions, world [m]
  std::array<Eigen::Vector3d, kNumLegs> v_WF_des = zeroLegVectors();  ///< desired swing-foot velocities, world [m/s]
  std::array<Eigen::Vector3d, kNumLegs> a_WF_des = zeroLegVectors();  ///< desired swing-foot accelerations [m/s²]
};

/// Outcome of WholeBodyController::solve().
enum class WbcStatus : std::uint8_t {
  kOk = 0,             ///< every requested level solved to optimality
  kLevel2Failed,       ///< level 2's QP failed: output is the level-1 solution (feasible, safe to apply)
  kLevel3Failed,       ///< level 3's QP failed: output is the level-2 solution
  kLevel1Infeasible,   ///< the hard constraints admit no solution (or the level-1 QP failed): no output
  kInvalidInput,       ///< non-finite input or a terrain normal of norm outside [0.5, 2]: no output
};

/// Short name of a status ("ok", "level2_failed", ...).
const char* toString(WbcStatus status);

/// Per-level diagnostics of one solve.
struct WbcLevelInfo {
  bool solved = false;            ///< the level's QP ran and returned kOptimal (false if skipped)
  QpStatus qp_status = QpStatus::kInvalidInput;  ///< status of the level's QP (if it ran)
  int iterations = 0;  ///< active-set changes of the level's QP solves (incl. refinement; 0 with a backend)
  int num_vars = 0;               ///< dimension of the level's reduced problem (dim of Z_{k−1})
  int num_rows = 0;               ///< equality-task rows of the level
  /// Level 1: ‖A₁x − b₁‖_∞ (EOM base rows [N, N·m], contact accelerations [m/s²]).
  /// Levels 2, 3: weighted residual ‖W_k^{1/2}(A_k x − b_k)‖₂ at the final x (also for skipped levels).
  double residual = 0.0;
  /// Level 1 only: max over the inequality rows of the bound violation at the final x (0 if feasible).
  double violation = 0.0;
};

/// Result of one solve. Forces of swing legs are zero.
struct WbcOutput {
  WbcStatus status = WbcStatus::kInvalidInput;
  JointVector tau = JointVector::Zero();      ///< joint torques (12) [N·m]
  Vector18d vdot = Vector18d::Zero();         ///< generalised accelerations (18)
  std::array<Eigen::Vector3d, kNumLegs> f_W = zeroLegVectors();  ///< contact forces on the feet, world [N]
  std::array<WbcLevelInfo, kWbcNumLevels> levels{};  ///< levels 1, 2, 3 at index 0, 1, 2
};

/// The assembled full-space problem of the last solve (for diagnosis and reference solvers). Sizes are
/// those of the last solve: n = 18 + 3 nc columns.
struct WbcProblem {
  int n = 0;                 ///< number of variables
  int num_stance = 0;        ///< nc
  WbcMatrix A1;  WbcVector b1;            ///< level-1 equalities (6 + 3 nc rows)
  WbcMatrix C1;  WbcVector l1, u1;        ///< level-1 inequalities (12 + 5 nc rows), l1 ≤ C1 x ≤ u1
  WbcMatrix A2;  WbcVector b2, w2;        ///< level-2 rows (6 + 3 (4 − nc)) and row weights
  WbcMatrix A3;  WbcVector b3, w3;        ///< level-3 rows (3 nc) and row weights
};

/// Alternative solver for the levels' reduced QPs, min ½ zᵀ H z + gᵀ z s.t. l ≤ C z ≤ u (no equalities:
/// they are eliminated by the null-space parameterisation). Lets a reference solver (e.g. Ipopt in the
/// tests) replace the built-in Goldfarb–Idnani solver level by level. Not needed in operation.
class WbcQpBackend {
 public:
  virtual ~WbcQpBackend() = default;
  /// level: 0, 1, 2 for levels 1, 2, 3. H (r × r) positive definite, g (r), C (m × r), l, u (m, ±inf
  /// allowed). Writes the minimiser into z (r) and returns kOptimal on success.
  virtual QpStatus solve(int level, const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& C,
                         const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> z) = 0;
};

/// Strict-priority whole-body controller (see the file comment). Not thread-safe; one instance per loop.
class WholeBodyController {
 public:
  /// Sizes all buffers and solvers for 4 stance feet. The model is referenced, not copied: it must
  /// outlive the controller. Build it with options.armature equal to RobotConfig::armature_kgm2 so that
  /// M matches the simulator.
  /// \throws ConfigError if a parameter is out of range (the message names the WbcParams member, the
  ///   expected range and the value found).
  WholeBodyController(const RobotModel& model, const WbcParams& params);

  /// Solves one tick using `data`, which the caller has filled with computeAllTerms(model, data, in.q,
  /// in.v) for this tick (the WBC reads M, h, p_WF, v_WF, J_WF, dJv_WF from it and computes nothing
  /// twice). Never throws, never allocates. On kLevel1Infeasible / kInvalidInput the output's tau, vdot
  /// and f_W are zero and the caller must fall back (e.g. to a damping or stand command).
  WbcStatus solve(const RobotData& data, const WbcInput& in, WbcOutput& out) noexcept;

  /// As above, but first runs computeAllTerms(model, internal data, in.q, in.v).
  WbcStatus solve(const WbcInput& in, WbcOutput& out) noexcept;

  /// Replaces the built-in QP solver of every level by `backend` (not owned; nullptr restores the built-in
  /// solver). solve() is then only as real-time safe as the backend.
  void setQpBackend(WbcQpBackend* backend) { backend_ = backend; }

  /// The full-space problem assembled by the last solve.
  const WbcProblem& problem() const { return prob_; }
  /// x* (n) of the last solve: [v̇; stacked stance forces].
  Eigen::Ref<const Eigen::VectorXd> solution() const { return x_.head(prob_.n); }
  /// Internal RobotData used by solve(in, out) (valid after that overload).
  const RobotData& data() const { return data_; }
  const WbcParams& params() const { return params_; }
  const RobotModel& model() const { return model_; }

  /// Friction-pyramid tangents (t₁, t₂) of a unit normal n, as used for the level-1 rows (file comment).
  static void pyramidTangents(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

 private:
  void assemble(const RobotData& data, const WbcInput& in);
  bool solveLevel1();
  bool solveLowerLevel(int level, const WbcMatrix& A, const WbcVector& b, const WbcVector& w);
  void computeResiduals(WbcOutput& out);
  /// Solves level `level`'s reduced QP (H_, g_, CZ_, lo_, hi_) into z_; warm from warm_[level] if `warm`.
  QpStatus runQp(int level, bool warm);

  const RobotModel& model_;
  WbcParams params_;
  RobotData data_;
  WbcProblem prob_;
  std::array<Eigen::Vector3d, kNumLegs> n_W_ = zeroLegVectors();  // normalised input normals
  std::array<int, kNumLegs> stance_index_{};     // position of each stance leg among the stance legs, or -1

  // HO-QP state.
  WbcVector x_;        // current x* (n)
  WbcMatrix Z_;        // null-space basis (n × r)
  WbcMatrix Q_;        // scratch: orthogonal factor of a QR
  WbcMatrix B_, Bt_;   // scratch: A_k Z and its transpose
  WbcMatrix CZ_;       // C1 Z
  WbcMatrix H_, Ztmp_;
  WbcVector g_, lo_, hi_, Cx_, r_, y_, z_;
  WbcQpBackend* backend_ = nullptr;
  WbcMatrix Aeq_empty_;
  WbcVector beq_empty_;
  Eigen::ColPivHouseholderQR<WbcMatrix> qr_;
  std::array<QpSolver, kWbcNumLevels> qp_;
  std::array<WbcIntVector, kWbcNumLevels> warm_{};
  std::array<bool, kWbcNumLevels> warm_valid_{};
  std::array<bool, kNumLegs> last_stance_{};
  std::array<WbcLevelInfo, kWbcNumLevels> info_{};
};

}  // namespace perceptive
