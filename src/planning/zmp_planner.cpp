#include "perceptive/planning/zmp_planner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "perceptive/common/errors.hpp"

namespace perceptive {
namespace {

constexpr int kCoeffs = 6;         // quintic
constexpr int kVarsPerPhase = 12;  // 6 coefficients x 2 axes
// Hessian nonzeros per phase: the lower triangle of the 12 x 12 block in the terrain mode (the
// bilinear rows couple x and y); in the flat mode only the two 6 x 6 per-axis triangles.
constexpr int kHessPerPhaseCoupled = kVarsPerPhase * (kVarsPerPhase + 1) / 2;
constexpr int kHessPerPhaseFlat = 2 * kCoeffs * (kCoeffs + 1) / 2;
constexpr double kInf = 2e19;      // beyond Ipopt's nlp_{lower,upper}_bound_inf (1e19)

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// tau^j and its first two derivatives.
struct Basis {
  Vec6 d0, d1, d2;
};

Basis basisAt(double tau) {
  Basis b;
  std::array<double, kCoeffs> pw{};
  pw[0] = 1.0;
  for (int j = 1; j < kCoeffs; ++j) pw[j] = pw[j - 1] * tau;
  for (int j = 0; j < kCoeffs; ++j) {
    b.d0(j) = pw[j];
    b.d1(j) = j >= 1 ? j * pw[j - 1] : 0.0;
    b.d2(j) = j >= 2 ? j * (j - 1) * pw[j - 2] : 0.0;
  }
  return b;
}

const Vec6& derivative(const Basis& b, int d) { return d == 0 ? b.d0 : (d == 1 ? b.d1 : b.d2); }

// int_0^T (p'')^2 dtau = c^T Q c for one axis (closed form).
Mat6 accelerationGram(double T) {
  Mat6 Q = Mat6::Zero();
  for (int i = 2; i < kCoeffs; ++i) {
    for (int j = 2; j < kCoeffs; ++j) {
      const int e = i + j - 3;
      Q(i, j) = static_cast<double>(i * (i - 1) * j * (j - 1)) * std::pow(T, e) / e;
    }
  }
  return Q;
}

// Quintic on [0, T] with the given end states (quintic Hermite interpolation).
Vec6 hermiteQuintic(double T, double p0, double v0, double a0, double p1, double v1, double a1) {
  Vec6 c;
  c << p0, v0, 0.5 * a0, 0.0, 0.0, 0.0;
  const double T2 = T * T, T3 = T2 * T;
  Eigen::Matrix3d A;
  A << T3, T3 * T, T3 * T2, 3 * T2, 4 * T3, 5 * T3 * T, 6 * T, 12 * T2, 20 * T3;
  const Eigen::Vector3d r(p1 - p0 - v0 * T - 0.5 * a0 * T2, v1 - v0 - a0 * T, a1 - a0);
  c.tail<3>() = A.partialPivLu().solve(r);
  return c;
}

bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

enum class RowType : std::uint8_t { kInitial, kContinuity, kZmp, kLoad };

// Identifies a constraint row across solves, to carry its multiplier over in a warm start.
struct RowKey {
  RowType type = RowType::kInitial;
  std::uint8_t sub = 0;                         // axis/derivative for equalities
  double t_abs = 0.0;                           // absolute time of the row
  Eigen::Vector2d n = Eigen::Vector2d::Zero();  // ZMP rows: normal, offset and bounds
  double c = 0.0, lo = 0.0, hi = 0.0;
};

// One ZMP constraint row of a phase, imposed at every sample of the phase.
//  flat mode:    lo <= n . p_zmp <= hi                       (c unused)
//  terrain mode: lo <= (P D - N Q - c D) / g <= hi, with (lo, hi) = (-inf, 0) or (0, inf)
struct ZmpRow {
  Eigen::Vector2d n = Eigen::Vector2d::Zero();
  double c = 0.0, lo = -kInf, hi = kInf;
};
constexpr std::size_t kMaxZmpRows = 8;

// The NLP in Ipopt's TNLP form. Sized once (capacity for ZmpPlannerParams::max_phases phases); each
// solve fills it through setup().
class ZmpNlp : public Ipopt::TNLP {
 public:
  ZmpNlp(const ZmpPlannerParams& params, std::atomic<bool>& stop) : params_(params), stop_(stop) {
    const std::size_t P = params.max_phases, N = params.samples_per_phase;
    const std::size_t max_rows = 6 + 6 * (P - 1) + P * N * (kMaxZmpRows + 1);
    T_.reserve(P);
    N_.reserve(P);
    regions_.reserve(P);
    zmp_rows_.reserve(P);
    H6_.reserve(P);
    lin_.reserve(P);
    keys_.reserve(max_rows);
    x0_.reserve(P * kVarsPerPhase);
    lambda0_.reserve(max_rows);
    x_.reserve(P * kVarsPerPhase);
    lambda_.reserve(max_rows);
  }

  // Builds the problem for `request` (validated by the caller); regions precomputed by the caller.
  void setup(const ZmpPlanRequest& request, const std::vector<SupportRegion>& regions) {
    req_ = &request;
    P_ = request.phases.size();
    T_.clear();
    N_.clear();
    regions_.assign(regions.begin(), regions.end());
    zmp_rows_.clear();
    for (const SupportRegion& reg : regions_) {
      ZmpRows rows;
      for (std::size_t i = 0; i < reg.num_rows; ++i) {
        const bool has_lo = std::isfinite(reg.lo[i]);
        if (!params_.terrain_following) {
          // A two-sided row is one Ipopt constraint with both bounds (one slack, not two).
          rows.row[rows.count++] = {reg.n[i], 0.0, has_lo ? reg.lo[i] : -kInf, reg.b[i]};
        } else {
          // (P D - N Q - c D) / g changes with c, so each side is its own row.
          rows.row[rows.count++] = {reg.n[i], reg.b[i], -kInf, 0.0};
          if (has_lo) rows.row[rows.count++] = {reg.n[i], reg.lo[i], 0.0, kInf};
        }
      }
      zmp_rows_.push_back(rows);
    }
    H6_.clear();
    lin_.clear();
    keys_.clear();
    constant_ = 0.0;
    double t0 = request.t_start_s;
    for (std::size_t k = 0; k < P_; ++k) {
      const double T = request.phases[k].duration_s;
      T_.push_back(T);
      // Samples at (about) sample_spacing_s, between 3 and samples_per_phase, both ends included.
      const double wanted = std::ceil(T / params_.sample_spacing_s - 1e-9) + 1.0;
      const std::size_t N = std::min(params_.samples_per_phase,
                                     static_cast<std::size_t>(std::max(3.0, std::min(wanted, 1e3))));
      N_.push_back(std::max<std::size_t>(N, 2));
      // Objective blocks: acceleration Gram matrix + trapezoidal path-regulariser samples.
      Mat6 H = 2.0 * params_.w_acc * accelerationGram(T);
      Vec12 lin = Vec12::Zero();
      const std::size_t Nk = N_.back();
      const double dt = T / static_cast<double>(Nk - 1);
      for (std::size_t s = 0; s < Nk; ++s) {
        const double tau = dt * static_cast<double>(s);
        const double w = params_.w_path * dt * ((s == 0 || s + 1 == Nk) ? 0.5 : 1.0);
        const Vec6 phi = basisAt(tau).d0;
        const Eigen::Vector2d ref = ZmpPlanner::referencePosition(request, t0 + tau);
        H += 2.0 * w * phi * phi.transpose();
        lin.head<6>() -= 2.0 * w * ref.x() * phi;
        lin.tail<6>() -= 2.0 * w * ref.y() * phi;
        constant_ += w * ref.squaredNorm();
      }
      H6_.push_back(H);
      lin_.push_back(lin);
      t0 += T;
    }
    // Row keys, in the row order used everywhere below.
    for (std::uint8_t r = 0; r < 6; ++r) keys_.push_back({RowType::kInitial, r, request.t_start_s});
    double tj = request.t_start_s;
    for (std::size_t k = 0; k + 1 < P_; ++k) {
      tj += T_[k];
      for (std::uint8_t r = 0; r < 6; ++r) keys_.push_back({RowType::kContinuity, r, tj});
    }
    t0 = request.t_start_s;
    for (std::size_t k = 0; k < P_; ++k) {
      const ZmpRows& rows = zmp_rows_[k];
      const std::size_t N = N_[k];
      const double dt = T_[k] / static_cast<double>(N - 1);
      for (std::size_t s = firstSample(k); rows.count > 0 && s < N; ++s) {
        const double t = t0 + dt * static_cast<double>(s);
        const double relax = boundaryRelax(k, s, N);
        for (std::size_t i = 0; i < rows.count; ++i) {
          const ZmpRow& z = rows.row[i];
          // Polygon rows: flat mode n . p_zmp <= hi, terrain mode offset c (see boundaryRelax).
          if (params_.terrain_following) {
            keys_.push_back({RowType::kZmp, static_cast<std::uint8_t>(i), t, z.n, z.c + relax, z.lo, z.hi});
          } else {
            keys_.push_back({RowType::kZmp, static_cast<std::uint8_t>(i), t, z.n, z.c, z.lo, z.hi + relax});
          }
        }
        if (params_.terrain_following) keys_.push_back({RowType::kLoad, 0, t});
      }
      t0 += T_[k];
    }
    m_ = keys_.size();
    n_ = P_ * kVarsPerPhase;
  }

  // Starting point: given primal x0 (size n) and, if warm, multipliers (size m).
  std::vector<double>& startX() { return x0_; }
  std::vector<double>& startLambda() { return lambda0_; }
  const std::vector<RowKey>& keys() const { return keys_; }
  const std::vector<double>& solutionX() const { return x_; }
  const std::vector<double>& solutionLambda() const { return lambda_; }
  double solutionObjective() const { return objective_; }
  std::size_t numVariables() const { return n_; }
  std::size_t numConstraints() const { return m_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(n_);
    m = static_cast<Ipopt::Index>(m_);
    std::size_t nnz = 6 * kCoeffs + (P_ - 1) * 6 * 2 * kCoeffs;
    nnz += (m_ - 6 - 6 * (P_ - 1)) * kVarsPerPhase;
    nnz_jac_g = static_cast<Ipopt::Index>(nnz);
    nnz_h_lag = static_cast<Ipopt::Index>(
        P_ * (params_.terrain_following ? kHessPerPhaseCoupled : kHessPerPhaseFlat));
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = -kInf;
      x_u[i] = kInf;
    }
    const ZmpPlanRequest& r = *req_;
    const std::array<double, 6> init = {r.p_W_com_xy.x(), r.v_W_com_xy.x(), r.a_W_com_xy.x(),
                                        r.p_W_com_xy.y(), r.v_W_com_xy.y(), r.a_W_com_xy.y()};
    for (Ipopt::Index i = 0; i < m; ++i) {
      const RowKey& key = keys_[static_cast<std::size_t>(i)];
      switch (key.type) {
        case RowType::kInitial:
          g_l[i] = g_u[i] = init[key.sub];
          break;
        case RowType::kContinuity:
          g_l[i] = g_u[i] = 0.0;
          break;
        case RowType::kZmp:
          g_l[i] = key.lo;
          g_u[i] = key.hi;
          break;
        case RowType::kLoad:
          g_l[i] = params_.min_load_ratio;
          g_u[i] = kInf;
          break;
      }
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) std::copy(x0_.begin(), x0_.begin() + n, x);
    if (init_z) {
      std::fill(z_L, z_L + n, 0.0);
      std::fill(z_U, z_U + n, 0.0);
    }
    if (init_lambda) {
      if (lambda0_.size() != static_cast<std::size_t>(m)) return false;
      std::copy(lambda0_.begin(), lambda0_.end(), lambda);
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    double f = constant_;
    for (std::size_t k = 0; k < P_; ++k) {
      const Eigen::Map<const Vec12> c(x + k * kVarsPerPhase);
      for (int a = 0; a < 2; ++a) {
        const auto ca = c.segment<6>(6 * a);
        f += 0.5 * ca.dot(H6_[k] * ca);
      }
      f += lin_[k].dot(c);
    }
    obj_value = f;
    return true;
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    for (std::size_t k = 0; k < P_; ++k) {
      const Eigen::Map<const Vec12> c(x + k * kVarsPerPhase);
      Eigen::Map<Vec12> gk(grad_f + k * kVarsPerPhase);
      gk.head<6>() = H6_[k] * c.head<6>();
      gk.tail<6>() = H6_[k] * c.tail<6>();
      gk += lin_[k];
    }
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    rows(x, g, nullptr, nullptr, nullptr);
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      rows(nullptr, nullptr, iRow, jCol, nullptr);
    } else {
      rows(x, nullptr, nullptr, nullptr, values);
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      Ipopt::Index e = 0;
      for (std::size_t k = 0; k < P_; ++k) {
        const auto base = static_cast<Ipopt::Index>(k * kVarsPerPhase);
        for (Ipopt::Index r = 0; r < kVarsPerPhase; ++r) {
          for (Ipopt::Index c = hessFirstColumn(r); c <= r; ++c, ++e) {
            iRow[e] = base + r;
            jCol[e] = base + c;
          }
        }
      }
      return true;
    }
    // Per phase, the lower triangle of obj_factor * H_obj + sum_rows lambda_r * H_r.
    std::size_t row = 6 + 6 * (P_ - 1);
    Ipopt::Index e = 0;
    for (std::size_t k = 0; k < P_; ++k) {
      Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();
      H.topLeftCorner<6, 6>() = obj_factor * H6_[k];
      H.bottomRightCorner<6, 6>() = obj_factor * H6_[k];
      const ZmpRows& rows = zmp_rows_[k];
      const std::size_t N = N_[k];
      const double dt = T_[k] / static_cast<double>(N - 1);
      for (std::size_t s = firstSample(k); rows.count > 0 && s < N; ++s) {
        const Basis b = basisAt(dt * static_cast<double>(s));
        for (std::size_t i = 0; i < rows.count; ++i, ++row) {
          if (!params_.terrain_following) continue;
          const TerrainRow t = terrainRow(k, rows.row[i].n, b);
          const double l = lambda[row] / req_->gravity_mps2;
          H += l * (t.p * t.d.transpose() + t.d * t.p.transpose() - t.nn * t.q.transpose() -
                    t.q * t.nn.transpose());
        }
        if (params_.terrain_following) ++row;  // load row: linear
      }
      for (int r = 0; r < kVarsPerPhase; ++r) {
        for (int c = hessFirstColumn(r); c <= r; ++c) values[e++] = H(r, c);
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    lambda_.assign(lambda, lambda + m);
    objective_ = obj_value;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !stop_.load(std::memory_order_relaxed);
  }

 private:
  // The current state (phase 0, tau = 0) fixes the ZMP there: no row for it (validate() checks it).
  static std::size_t firstSample(std::size_t k) { return k == 0 ? 1 : 0; }

  // At the instant a two-foot segment phase meets a polygon phase (a foot touches down onto, or lifts
  // off from, a trot diagonal), the ZMP is one point that must lie in both regions. When the segment is
  // an edge of the polygon (two feet of a three-foot triangle: eq. (14) delayed one leg of a trot pair,
  // Fig. 4), the polygon shrunk by the margin misses the segment's band and no plan would exist. At that
  // sample the polygon's rows hold without the margin: band ∩ unshrunk hull, the inner half of the band.
  // Returns how far the rows of phase k at sample s (of N) are relaxed [m].
  double boundaryRelax(std::size_t k, std::size_t s, std::size_t N) const {
    if (regions_[k].kind != SupportRegion::Kind::kPolygon) return 0.0;
    const bool after_segment = s == 0 && k > 0 && regions_[k - 1].kind == SupportRegion::Kind::kSegment;
    const bool before_segment = s + 1 == N && k + 1 < P_ && regions_[k + 1].kind == SupportRegion::Kind::kSegment;
    return after_segment || before_segment ? params_.margin_m : 0.0;
  }

  // First column of the lower-triangle row r (local to a phase) in the Hessian structure.
  int hessFirstColumn(int r) const { return params_.terrain_following || r < kCoeffs ? 0 : kCoeffs; }

  // Vectors (over the 12 coefficients of a phase, x block then y block) of the terrain-mode row
  // (P D - N Q - b D) / g: P = p.c, Q = q.c, D = g + d.c, N = n0 + nn.c.
  struct TerrainRow {
    Vec12 p, q, d, nn;
    double n0;
  };
  TerrainRow terrainRow(std::size_t k, const Eigen::Vector2d& n, const Basis& b) const {
    const SupportRegion& reg = regions_[k];
    const ZmpPlanRequest& r = *req_;
    const double da = r.terrain_a - reg.plane_a, db = r.terrain_b - reg.plane_b;
    TerrainRow t;
    t.p << n.x() * b.d0, n.y() * b.d0;
    t.q << n.x() * b.d2, n.y() * b.d2;
    t.d << da * b.d2, db * b.d2;
    t.nn << da * b.d0, db * b.d0;
    t.n0 = r.terrain_c - reg.plane_c + r.com_height_m;
    return t;
  }

  // One pass over all rows: values (g), structure (iRow/jCol) or Jacobian values (jac); the others
  // are null. The order of rows and nonzeros is the same in every mode.
  void rows(const double* x, double* g, Ipopt::Index* iRow, Ipopt::Index* jCol, double* jac) const {
    std::size_t row = 0, e = 0;
    auto put = [&](std::size_t col, double value) {
      if (iRow != nullptr) {
        iRow[e] = static_cast<Ipopt::Index>(row);
        jCol[e] = static_cast<Ipopt::Index>(col);
      }
      if (jac != nullptr) jac[e] = value;
      ++e;
    };
    auto dotBlock = [&](std::size_t col0, const Vec6& w) {
      return x != nullptr ? Eigen::Map<const Vec6>(x + col0).dot(w) : 0.0;
    };
    const Basis b0 = basisAt(0.0);
    // Initial state: phase 0, axis a, derivative d.
    for (int a = 0; a < 2; ++a) {
      for (int d = 0; d < 3; ++d, ++row) {
        const Vec6& w = derivative(b0, d);
        if (g != nullptr) g[row] = dotBlock(6 * a, w);
        for (int j = 0; j < kCoeffs; ++j) put(6 * a + j, w(j));
      }
    }
    // Continuity between phase k (at T_k) and k + 1 (at 0).
    for (std::size_t k = 0; k + 1 < P_; ++k) {
      const Basis bT = basisAt(T_[k]);
      for (int a = 0; a < 2; ++a) {
        for (int d = 0; d < 3; ++d, ++row) {
          const std::size_t c0 = k * kVarsPerPhase + 6 * a, c1 = c0 + kVarsPerPhase;
          const Vec6& wT = derivative(bT, d);
          const Vec6& w0 = derivative(b0, d);
          if (g != nullptr) g[row] = dotBlock(c0, wT) - dotBlock(c1, w0);
          for (int j = 0; j < kCoeffs; ++j) put(c0 + j, wT(j));
          for (int j = 0; j < kCoeffs; ++j) put(c1 + j, -w0(j));
        }
      }
    }
    // ZMP (and, in terrain mode, load) rows at the samples of each phase.
    const double h_over_g = req_->com_height_m / req_->gravity_mps2;
    const double inv_g = 1.0 / req_->gravity_mps2;
    for (std::size_t k = 0; k < P_; ++k) {
      const SupportRegion& reg = regions_[k];
      const ZmpRows& rows = zmp_rows_[k];
      const std::size_t N = N_[k];
      const double dt = T_[k] / static_cast<double>(N - 1);
      const std::size_t col = k * kVarsPerPhase;
      Vec12 c = Vec12::Zero();
      if (x != nullptr) c = Eigen::Map<const Vec12>(x + col);
      for (std::size_t s = firstSample(k); rows.count > 0 && s < N; ++s) {
        const Basis b = basisAt(dt * static_cast<double>(s));
        for (std::size_t i = 0; i < rows.count; ++i, ++row) {
          const ZmpRow& z = rows.row[i];
          Vec12 grad;
          if (!params_.terrain_following) {
            // Flat ZMP, p_zmp = p - h/g p'' (point-mass model of [8]): linear row lo <= n . p_zmp <= hi.
            const Vec6 w = b.d0 - h_over_g * b.d2;
            grad << z.n.x() * w, z.n.y() * w;
            if (g != nullptr) g[row] = grad.dot(c);
          } else {
            // Inclined support plane: (P D - N Q - c D) / g against 0 (see the header).
            const TerrainRow t = terrainRow(k, z.n, b);
            const double P = t.p.dot(c), Q = t.q.dot(c);
            const double D = req_->gravity_mps2 + t.d.dot(c), Nn = t.n0 + t.nn.dot(c);
            const double bi = z.c + boundaryRelax(k, s, N);
            if (g != nullptr) g[row] = (P * D - Nn * Q - bi * D) * inv_g;
            grad = (t.p * D + t.d * P - t.nn * Q - t.q * Nn - bi * t.d) * inv_g;
          }
          for (int j = 0; j < kVarsPerPhase; ++j) put(col + j, grad(j));
        }
        if (params_.terrain_following) {
          // Load row D / g >= min_load_ratio (the feet can only push).
          const double da = req_->terrain_a - reg.plane_a, db = req_->terrain_b - reg.plane_b;
          Vec12 grad;
          grad << da * inv_g * b.d2, db * inv_g * b.d2;
          if (g != nullptr) g[row] = 1.0 + grad.dot(c);
          for (int j = 0; j < kVarsPerPhase; ++j) put(col + j, grad(j));
          ++row;
        }
      }
    }
  }

  const ZmpPlannerParams& params_;
  std::atomic<bool>& stop_;
  const ZmpPlanRequest* req_ = nullptr;
  std::size_t P_ = 0, n_ = 0, m_ = 0;
  std::vector<double> T_;
  std::vector<std::size_t> N_;  // samples per phase
  std::vector<SupportRegion> regions_;
  struct ZmpRows {
    std::array<ZmpRow, kMaxZmpRows> row{};
    std::size_t count = 0;
  };
  std::vector<ZmpRows> zmp_rows_;
  std::vector<Mat6, Eigen::aligned_allocator<Mat6>> H6_;
  std::vector<Vec12, Eigen::aligned_allocator<Vec12>> lin_;
  double constant_ = 0.0;
  std::vector<RowKey> keys_;
  std::vector<double> x0_, lambda0_, x_, lambda_;
  double objective_ = 0.0;
};

ZmpPlanStatus mapStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return ZmpPlanStatus::kSolved;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      return ZmpPlanStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return ZmpPlanStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop:
      return ZmpPlanStatus::kTimeLimit;
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Number_Detected:
      return ZmpPlanStatus::kInvalidInput;
    default:
      return ZmpPlanStatus::kSolverError;
  }
}

void require(bool ok, const char* name, const char* expected, double found) {
  if (!ok) {
    std::ostringstream os;
    os << "ZmpPlannerParams." << name << ": expected " << expected << ", got " << found;
    throw ConfigError(os.str());
  }
}

}  // namespace

const char* toString(ZmpPlanStatus status) noexcept {
  switch (status) {
    case ZmpPlanStatus::kSolved: return "solved";
    case ZmpPlanStatus::kInfeasible: return "infeasible";
    case ZmpPlanStatus::kIterationLimit: return "iteration limit";
    case ZmpPlanStatus::kTimeLimit: return "time limit";
    case ZmpPlanStatus::kInvalidInput: return "invalid input";
    case ZmpPlanStatus::kSolverError: return "solver error";
  }
  return "unknown";
}

struct ZmpPlanner::Impl {
  explicit Impl(const ZmpPlannerParams& p) : params(p) {}
  ZmpPlannerParams params;
  std::atomic<bool> stop{false};
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<ZmpNlp> nlp;
  std::vector<SupportRegion> regions;
  ComPlan plan;
  ZmpSolveInfo info;
  std::uint64_t accepted = 0;
  // Warm start: the last accepted solution (its plan is `plan`), its row keys and multipliers.
  bool have_warm = false;
  std::vector<RowKey> warm_keys;
  std::vector<double> warm_lambda;

  ZmpPlanStatus validate(const ZmpPlanRequest& r);
  void initialGuess(const ZmpPlanRequest& r);
  bool warmMultipliers();
};

ZmpPlanStatus ZmpPlanner::Impl::validate(const ZmpPlanRequest& r) {
  const std::size_t P = r.phases.size();
  if (P == 0 || P > params.max_phases) return ZmpPlanStatus::kInvalidInput;
  if (!std::isfinite(r.t_start_s) || !finite2(r.p_W_com_xy) || !finite2(r.v_W_com_xy) ||
      !finite2(r.a_W_com_xy) || !finite2(r.v_C_des_xy) || !std::isfinite(r.wz_des) ||
      !std::isfinite(r.yaw_WC) || !std::isfinite(r.terrain_a) || !std::isfinite(r.terrain_b) ||
      !std::isfinite(r.terrain_c)) {
    return ZmpPlanStatus::kInvalidInput;
  }
  if (!(r.com_height_m > 0.0 && std::isfinite(r.com_height_m)) ||
      !(r.gravity_mps2 > 0.0 && std::isfinite(r.gravity_mps2))) {
    return ZmpPlanStatus::kInvalidInput;
  }
  regions.clear();
  for (const SupportPhase& ph : r.phases) {
    if (!(ph.duration_s >= 1e-3 && std::isfinite(ph.duration_s))) return ZmpPlanStatus::kInvalidInput;
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      if (ph.in_contact[i] && !ph.p_W_foot[i].allFinite()) return ZmpPlanStatus::kInvalidInput;
    }
    SupportRegion reg;
    if (!computeSupportRegion(ph, params.margin_m, params.line_tolerance_m, r.terrain_a, r.terrain_b,
                              reg)) {
      return ZmpPlanStatus::kInvalidInput;
    }
    regions.push_back(reg);
  }
  // The ZMP at tau = 0 is fixed by the current state, so it gets no constraint row. It must lie in
  // the first support region grown by the margin (for a polygon: the hull of the feet itself),
  // otherwise no plan exists and kInfeasible is reported without running Ipopt. The margin is
  // the slack for a state taken from the previous plan between its samples.
  const SupportRegion& reg = regions.front();
  const double g = r.gravity_mps2, h = r.com_height_m;
  const double tol = 10.0 * params.constraint_tolerance + params.margin_m;
  const Eigen::Vector2d& p = r.p_W_com_xy;
  const Eigen::Vector2d& a = r.a_W_com_xy;
  if (!params.terrain_following) {
    const Eigen::Vector2d zmp = p - h / g * a;
    for (std::size_t i = 0; i < reg.num_rows; ++i) {
      const double v = reg.n[i].dot(zmp);
      if (v > reg.b[i] + tol || v < reg.lo[i] - tol) return ZmpPlanStatus::kInfeasible;
    }
  } else if (reg.num_rows > 0) {
    const double da = r.terrain_a - reg.plane_a, db = r.terrain_b - reg.plane_b;
    const double D = g + da * a.x() + db * a.y();
    const double N = da * p.x() + db * p.y() + r.terrain_c - reg.plane_c + h;
    if (D / g < params.min_load_ratio - tol) return ZmpPlanStatus::kInfeasible;
    for (std::size_t i = 0; i < reg.num_rows; ++i) {
      const double P = reg.n[i].dot(p), Q = reg.n[i].dot(a);
      if ((P * D - N * Q - reg.b[i] * D) / g > tol) return ZmpPlanStatus::kInfeasible;
      if (std::isfinite(reg.lo[i]) && (P * D - N * Q - reg.lo[i] * D) / g < -tol) {
        return ZmpPlanStatus::kInfeasible;
      }
    }
  }
  return ZmpPlanStatus::kSolved;
}

// Primal start: the previous plan re-fitted on the new phases (quintic Hermite through its states
// at the new junctions), or, cold, the current state extrapolated with constant acceleration.
void ZmpPlanner::Impl::initialGuess(const ZmpPlanRequest& r) {
  std::vector<double>& x = nlp->startX();
  x.assign(r.phases.size() * kVarsPerPhase, 0.0);
  double t = r.t_start_s;
  ComSample s0;
  s0.p_W.head<2>() = r.p_W_com_xy;
  s0.v_W.head<2>() = r.v_W_com_xy;
  s0.a_W.head<2>() = r.a_W_com_xy;
  for (std::size_t k = 0; k < r.phases.size(); ++k) {
    const double T = r.phases[k].duration_s;
    ComSample s1;
    if (have_warm) {
      s1 = plan.evaluate(t + T);
    } else {
      s1.a_W = s0.a_W;
      s1.v_W = s0.v_W + s0.a_W * T;
      s1.p_W = s0.p_W + s0.v_W * T + 0.5 * s0.a_W * T * T;
    }
    for (int a = 0; a < 2; ++a) {
      const Vec6 c = hermiteQuintic(T, s0.p_W(a), s0.v_W(a), s0.a_W(a), s1.p_W(a), s1.v_W(a),
                                    s1.a_W(a));
      std::copy(c.data(), c.data() + kCoeffs, x.begin() + static_cast<std::ptrdiff_t>(k * 12 + 6 * a));
    }
    s0 = s1;
    t += T;
  }
}

// Multipliers of the previous solution carried over to the rows of the new problem that impose the
// same constraint at (nearly) the same absolute time; the others start at zero.
bool ZmpPlanner::Impl::warmMultipliers() {
  const std::vector<RowKey>& keys = nlp->keys();
  std::vector<double>& lambda = nlp->startLambda();
  lambda.assign(keys.size(), 0.0);
  if (!have_warm) return false;
  // The same constraint (type, axis/derivative or half-plane) at the nearest absolute time within
  // about half a sample spacing: sample times of the shrinking first phase move between re-plans.
  const double t_match = 0.6 * params.sample_spacing_s;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const RowKey& k = keys[i];
    double best = t_match;
    for (std::size_t j = 0; j < warm_keys.size(); ++j) {
      const RowKey& o = warm_keys[j];
      const double dt = std::abs(o.t_abs - k.t_abs);
      if (o.type != k.type || o.sub != k.sub || dt > best) continue;
      if (k.type == RowType::kZmp &&
          (o.n.dot(k.n) < 1.0 - 1e-9 || std::abs(o.c - k.c) > 1e-6 || std::abs(o.lo - k.lo) > 1e-6 ||
           std::abs(o.hi - k.hi) > 1e-6)) {
        continue;
      }
      lambda[i] = warm_lambda[j];
      best = dt;
    }
  }
  return true;
}

ZmpPlanner::ZmpPlanner(const ZmpPlannerParams& p) : impl_(std::make_unique<Impl>(p)) {
  require(p.max_phases >= 1 && p.max_phases <= ComPlan::kMaxPhases, "max_phases",
          "an integer in [1, ComPlan::kMaxPhases = 16]", static_cast<double>(p.max_phases));
  require(p.samples_per_phase >= 2 && p.samples_per_phase <= 100, "samples_per_phase",
          "an integer in [2, 100]", static_cast<double>(p.samples_per_phase));
  require(p.sample_spacing_s > 0.0 && std::isfinite(p.sample_spacing_s), "sample_spacing_s",
          "a finite value > 0", p.sample_spacing_s);
  require(p.margin_m >= 0.0 && std::isfinite(p.margin_m), "margin_m", "a finite value >= 0",
          p.margin_m);
  require(p.line_tolerance_m > 0.0 && std::isfinite(p.line_tolerance_m), "line_tolerance_m",
          "a finite value > 0", p.line_tolerance_m);
  require(p.w_acc >= 0.0 && std::isfinite(p.w_acc), "w_acc", "a finite value >= 0", p.w_acc);
  require(p.w_path > 0.0 && std::isfinite(p.w_path), "w_path", "a finite value > 0", p.w_path);
  require(p.min_load_ratio > 0.0 && p.min_load_ratio <= 1.0, "min_load_ratio", "a value in (0, 1]",
          p.min_load_ratio);
  require(p.max_iterations >= 1, "max_iterations", "an integer >= 1", p.max_iterations);
  require(p.max_cpu_time_s > 0.0, "max_cpu_time_s", "a value > 0", p.max_cpu_time_s);
  require(p.tolerance > 0.0, "tolerance", "a value > 0", p.tolerance);
  require(p.constraint_tolerance > 0.0, "constraint_tolerance", "a value > 0",
          p.constraint_tolerance);
  require(p.warm_mu_init > 0.0, "warm_mu_init", "a value > 0", p.warm_mu_init);

  Impl& m = *impl_;
  m.nlp = new ZmpNlp(m.params, m.stop);
  m.regions.reserve(p.max_phases);
  m.app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> o = m.app->Options();
  o->SetStringValue("sb", "yes");
  o->SetIntegerValue("print_level", 0);
  o->SetIntegerValue("max_iter", p.max_iterations);
  o->SetNumericValue("max_cpu_time", p.max_cpu_time_s);
  o->SetNumericValue("tol", p.tolerance);
  o->SetNumericValue("constr_viol_tol", p.constraint_tolerance);
  const char* linear = p.terrain_following ? "no" : "yes";
  o->SetStringValue("hessian_constant", linear);
  o->SetStringValue("jac_c_constant", "yes");  // equalities are linear in both modes
  o->SetStringValue("jac_d_constant", linear);
  // Approximate minimum degree ordering: the KKT systems are tiny, so MUMPS' cheapest analysis is
  // the fastest (measured ~20 % faster re-plans than the automatic choice).
  o->SetIntegerValue("mumps_pivot_order", 0);
  // Initialise from the given option text, never from a file: Initialize() would read ./ipopt.opt.
  std::istringstream extra(p.ipopt_options);
  if (m.app->Initialize(extra) != Ipopt::Solve_Succeeded) {
    throw ConfigError("ZmpPlannerParams.ipopt_options: expected valid Ipopt options (\"name value\" "
                      "per line), Ipopt rejected: '" + p.ipopt_options + "'");
  }
}

ZmpPlanner::~ZmpPlanner() = default;

ZmpPlanStatus ZmpPlanner::solve(const ZmpPlanRequest& request) noexcept {
  Impl& m = *impl_;
  m.info = ZmpSolveInfo{};
  try {
    const ZmpPlanStatus valid = m.validate(request);
    if (valid != ZmpPlanStatus::kSolved) {
      m.info.status = valid;
      return valid;
    }
    m.nlp->setup(request, m.regions);
    m.initialGuess(request);
    const bool warm = m.params.warm_start && m.warmMultipliers();
    Ipopt::SmartPtr<Ipopt::OptionsList> o = m.app->Options();
    o->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
    if (warm) {
      o->SetNumericValue("mu_init", m.params.warm_mu_init);
      o->SetNumericValue("warm_start_bound_push", 1e-9);
      o->SetNumericValue("warm_start_mult_bound_push", 1e-9);
      o->SetNumericValue("warm_start_slack_bound_push", 1e-9);
    } else {
      o->SetNumericValue("mu_init", 0.1);  // Ipopt's default
    }
    const Ipopt::ApplicationReturnStatus raw =
        m.app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(m.nlp)));
    m.stop.store(false, std::memory_order_relaxed);
    m.info.ipopt_status = static_cast<int>(raw);
    m.info.status = mapStatus(raw);
    m.info.warm_started = warm;
    m.info.num_variables = m.nlp->numVariables();
    m.info.num_constraints = m.nlp->numConstraints();
    if (Ipopt::IsValid(m.app->Statistics())) {
      m.info.iterations = m.app->Statistics()->IterationCount();
    }
    if (m.info.status != ZmpPlanStatus::kSolved) return m.info.status;

    // Accept: the plan, and the solution as the next warm start.
    const std::vector<double>& x = m.nlp->solutionX();
    m.info.objective = m.nlp->solutionObjective();
    const ComHeightModel height =
        m.params.terrain_following
            ? ComHeightModel{request.terrain_a, request.terrain_b, request.terrain_c,
                             request.com_height_m}
            : ComHeightModel{0.0, 0.0, request.terrain_c, request.com_height_m};
    m.plan.reset(request.t_start_s, height);
    for (std::size_t k = 0; k < request.phases.size(); ++k) {
      ComPlan::Coefficients c;
      for (int a = 0; a < 2; ++a) {
        for (int j = 0; j < kCoeffs; ++j) c(j, a) = x[k * kVarsPerPhase + 6 * a + j];
      }
      m.plan.appendPhase(request.phases[k].duration_s, c);
    }
    m.plan.sequence = ++m.accepted;
    m.warm_keys.assign(m.nlp->keys().begin(), m.nlp->keys().end());
    m.warm_lambda.assign(m.nlp->solutionLambda().begin(), m.nlp->solutionLambda().end());
    m.have_warm = true;
    return ZmpPlanStatus::kSolved;
  } catch (...) {
    // Ipopt or std::bad_alloc: report, keep the previous plan.
    m.stop.store(false, std::memory_order_relaxed);
    m.info.status = ZmpPlanStatus::kSolverError;
    return m.info.status;
  }
}

ZmpPlanStatus ZmpPlanner::solveAndPublish(const ZmpPlanRequest& request,
                                          ComPlanExchange& exchange) noexcept {
  const ZmpPlanStatus status = solve(request);
  if (status == ZmpPlanStatus::kSolved) exchange.publish(impl_->plan);
  return status;
}

void ZmpPlanner::requestStop() noexcept { impl_->stop.store(true, std::memory_order_relaxed); }

void ZmpPlanner::clearStopRequest() noexcept { impl_->stop.store(false, std::memory_order_relaxed); }

void ZmpPlanner::resetWarmStart() noexcept { impl_->have_warm = false; }

const ComPlan& ZmpPlanner::plan() const noexcept { return impl_->plan; }
const ZmpSolveInfo& ZmpPlanner::info() const noexcept { return impl_->info; }
const ZmpPlannerParams& ZmpPlanner::params() const noexcept { return impl_->params; }

Eigen::Vector2d ZmpPlanner::referencePosition(const ZmpPlanRequest& r, double t_s) noexcept {
  // p_ref(t) = p0 + int_0^dt R(yaw + wz s) v_C ds; closed form with sinc for small wz dt.
  const double dt = t_s - r.t_start_s;
  const double half = 0.5 * r.wz_des * dt;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double yaw_mid = r.yaw_WC + half;
  const double S = dt * sinc * std::cos(yaw_mid), C = dt * sinc * std::sin(yaw_mid);
  const Eigen::Vector2d& v = r.v_C_des_xy;
  return r.p_W_com_xy + Eigen::Vector2d(v.x() * S - v.y() * C, v.x() * C + v.y() * S);
}

}  // namespace perceptive
