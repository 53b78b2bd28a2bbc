#include "perceptive/foothold/foothold_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>

#include "perceptive/common/errors.hpp"
#include "perceptive/foothold/default_foot_vector.hpp"
#include "perceptive/model/leg_kinematics.hpp"

namespace perceptive {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check(bool ok, const char* key, const char* expected, double got) {
  if (ok) return;
  std::ostringstream os;
  os << "FootholdOptimizerParams: key '" << key << "': expected " << expected << ", got " << got;
  throw ConfigError(os.str());
}

bool nonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

/// Lattice key of a cell: ties between equal costs go to the smaller (gx, gy).
struct CellKey {
  int gx = std::numeric_limits<int>::max();
  int gy = std::numeric_limits<int>::max();
  bool operator<(const CellKey& o) const { return gx < o.gx || (gx == o.gx && gy < o.gy); }
};

/// The best cell so far and the strict order "better than the best" on (cost, key).
struct Best {
  double cost = kInf;
  CellKey key;
  bool beatenBy(double c, const CellKey& k) const { return c < cost || (c == cost && k < key); }
};

/// Highest finite value of `layer` over the cells the segment a–b crosses; -inf if none is finite.
/// With unknown_value finite, unknown cells count as that value (the score of eq. (6)).
double maxOnLine(const GridMap& map, const float* layer, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 double unknown_value) {
  double m = -kInf;
  map.forEachOnLine(a, b, [&](const GridIndex& i) {
    const float v = layer[map.storageIndex(i)];
    const double x = std::isfinite(v) ? static_cast<double>(v) : unknown_value;
    if (x > m) m = x;
  });
  return m;
}

}  // namespace

/// Per-leg constants of one search (eqs. (3), (4), (12)).
struct FootholdOptimizer::LegSetup {
  Eigen::Vector3d A, B;           // eq. (2) targets p̃_lo + d, p̃_td + d
  Eigen::Vector3d thigh_lo, thigh_td;  // eq. (9) p̃_lo, p̃_td
  Eigen::Vector3d p_nom;          // eq. (12)
  std::array<Eigen::Vector3d, kNumLegs - 1> others;  // p̂_j, j ≠ i
  bool push_over = false;         // eq. (6) active
  int elevation = -1, score = -1;
};

FootholdOptimizerParams makeFootholdOptimizerParams(const FootholdConfig& foothold, const TorsoConfig& torso) {
  FootholdOptimizerParams p;
  p.foothold = foothold;
  p.l_nom_m = torso.l_nom_m;
  p.kappa = torso.kappa;
  p.kappa_downhill = torso.kappa_downhill;
  p.k_v_s = torso.k_v;
  return p;
}

FootholdOptimizer::FootholdOptimizer(const FootholdOptimizerParams& params, double map_resolution_m)
    : params_(params), resolution_(map_resolution_m) {
  const FootholdConfig& f = params_.foothold;
  check(positive(map_resolution_m), "map_resolution_m", "a finite number > 0 [m]", map_resolution_m);
  check(positive(f.search_radius_m), "search_radius_m", "a finite number > 0 [m]", f.search_radius_m);
  check(positive(f.max_step_height_m), "max_step_height_m", "a finite number > 0 [m]", f.max_step_height_m);
  check(nonNegative(f.min_foot_distance_m), "min_foot_distance_m", "a finite number >= 0 [m]", f.min_foot_distance_m);
  check(f.dlc_vertical_scale >= 0.0 && f.dlc_vertical_scale <= 1.0, "dlc_vertical_scale", "a number in [0, 1]",
        f.dlc_vertical_scale);
  const FootholdWeights& w = f.weights;
  check(nonNegative(w.default_leg_configuration), "weights.default_leg_configuration", "a finite number >= 0",
        w.default_leg_configuration);
  check(nonNegative(w.foothold_score), "weights.foothold_score", "a finite number >= 0", w.foothold_score);
  check(nonNegative(w.push_over), "weights.push_over", "a finite number >= 0", w.push_over);
  check(nonNegative(w.support_area), "weights.support_area", "a finite number >= 0", w.support_area);
  check(nonNegative(w.previous_foothold), "weights.previous_foothold", "a finite number >= 0", w.previous_foothold);
  check(nonNegative(w.leg_over_extension), "weights.leg_over_extension", "a finite number >= 0", w.leg_over_extension);
  check(positive(params_.l_nom_m), "l_nom_m", "a finite number > 0 [m]", params_.l_nom_m);
  check(params_.kappa >= 0.0 && params_.kappa <= 1.0, "kappa", "a number in [0, 1]", params_.kappa);
  check(params_.kappa_downhill >= 0.0 && params_.kappa_downhill <= 1.0, "kappa_downhill", "a number in [0, 1]",
        params_.kappa_downhill);
  check(nonNegative(params_.k_v_s), "k_v_s", "a finite number >= 0 [s]", params_.k_v_s);
  check(nonNegative(f.constraints.pit_radius_m), "constraints.pit_radius_m", "a finite number >= 0 [m]",
        f.constraints.pit_radius_m);
  check(nonNegative(f.constraints.pit_depth_m), "constraints.pit_depth_m", "a finite number >= 0 [m]",
        f.constraints.pit_depth_m);
  check(nonNegative(f.constraints.drop_radius_m), "constraints.drop_radius_m", "a finite number >= 0 [m]",
        f.constraints.drop_radius_m);
  check(nonNegative(f.constraints.drop_depth_m), "constraints.drop_depth_m", "a finite number >= 0 [m]",
        f.constraints.drop_depth_m);
  check(nonNegative(f.constraints.late_swing_window_s), "constraints.late_swing_window_s", "a finite number >= 0 [s]",
        f.constraints.late_swing_window_s);
  check(nonNegative(f.constraints.late_swing_max_height_change_m), "constraints.late_swing_max_height_change_m",
        "a finite number >= 0 [m]", f.constraints.late_swing_max_height_change_m);
  if (f.constraints.reachability || f.constraints.shank_clearance) {
    for (const LegGeometry& g : params_.legs) {
      check(g.p_HFE_KFE.norm() > 0.0 && g.p_KFE_FOOT.norm() > 0.0, "legs",
            "the leg geometry (RobotModel::legGeometry) with an optional constraint on; thigh length", g.p_HFE_KFE.norm());
    }
  }

  // Offsets of every cell whose centre can lie within the radius of a nominal anywhere in its own cell,
  // sorted by the lower bound of their horizontal distance from the nominal.
  const int n = static_cast<int>(std::ceil(f.search_radius_m / resolution_)) + 1;
  for (int dy = -n; dy <= n; ++dy) {
    for (int dx = -n; dx <= n; ++dx) {
      const double ex = std::max(0.0, std::abs(dx) - 0.5), ey = std::max(0.0, std::abs(dy) - 0.5);
      const double lb = resolution_ * std::sqrt(ex * ex + ey * ey);
      if (lb <= f.search_radius_m) offsets_.push_back(Offset{dx, dy, lb});
    }
  }
  std::stable_sort(offsets_.begin(), offsets_.end(),
                   [](const Offset& a, const Offset& b) { return a.rho_lb < b.rho_lb; });
}

bool FootholdOptimizer::setup(const FootholdQuery& q, const GridMap& map, std::size_t i, LegSetup& s,
                              FootholdLegResult& out) const noexcept {
  const FootholdLegQuery& lq = q.legs[i];
  out = FootholdLegResult{};
  if (!lq.search) {
    out.status = FootholdStatus::kNotRequested;
    return false;
  }
  out.status = FootholdStatus::kFailed;
  const bool finite = lq.p_thigh_liftoff.allFinite() && lq.p_thigh_touchdown.allFinite() &&
                      lq.v_thigh_measured.allFinite() && lq.v_thigh_desired.allFinite() &&
                      lq.p_stance.allFinite() && (!lq.has_previous || lq.p_previous.allFinite()) &&
                      q.n_plane.allFinite() && q.heading.allFinite() && q.p_feet_measured[0].allFinite() &&
                      q.p_feet_measured[1].allFinite() && q.p_feet_measured[2].allFinite() &&
                      q.p_feet_measured[3].allFinite();
  if (!finite) return false;
  // Eq. (4): horizontal thigh velocity error fed back into both predictions; eq. (3); eq. (12).
  Eigen::Vector3d e = lq.v_thigh_measured - lq.v_thigh_desired;
  e.z() = 0.0;
  s.thigh_lo = lq.p_thigh_liftoff + params_.k_v_s * e;
  s.thigh_td = lq.p_thigh_touchdown + params_.k_v_s * e;
  const double kappa = kappaForHeading(params_.kappa, params_.kappa_downhill, q.n_plane, q.heading);
  const Eigen::Vector3d d = defaultFootVector(params_.l_nom_m, kappa, q.n_plane);
  s.A = s.thigh_lo + d;
  s.B = s.thigh_td + d;
  s.p_nom = 0.5 * (s.thigh_lo + s.thigh_td) + d;
  out.p_nom = s.p_nom;
  std::size_t k = 0;
  for (std::size_t j = 0; j < kNumLegs; ++j) {
    if (j != i) s.others[k++] = q.p_feet_measured[j];
  }
  s.push_over = lq.swinging && lq.has_previous;
  s.elevation = map.layerIndex("elevation");
  s.score = map.layerIndex("score");
  if (std::abs(map.resolution() - resolution_) > 1e-9 * resolution_) return false;  // kFailed
  GridIndex c;
  out.status = FootholdStatus::kNoTerrain;
  out.p = s.p_nom;
  if (s.elevation < 0 || s.score < 0 || !map.index(s.p_nom.head<2>(), c)) return false;
  const float h_nom = map.at(s.elevation, c);
  if (std::isfinite(h_nom)) {
    out.p_nom.z() = h_nom;
    out.p.z() = h_nom;
  }
  return true;
}

void FootholdOptimizer::searchLeg(const FootholdQuery& q, const GridMap& map, std::size_t i, bool prune,
                                  FootholdLegResult& out) const noexcept {
  LegSetup s;
  if (!setup(q, map, i, s, out)) return;
  const FootholdLegQuery& lq = q.legs[i];
  const FootholdConfig& f = params_.foothold;
  const FootholdWeights& w = f.weights;
  const float* elev = map.data(s.elevation);
  const float* score = map.data(s.score);
  const double r2 = f.search_radius_m * f.search_radius_m;
  const double dmin = f.min_foot_distance_m;
  const double hmax = f.max_step_height_m;
  const Eigen::Vector2d stance_xy = lq.p_stance.head<2>();
  const Eigen::Vector2d prev_xy = lq.p_previous.head<2>();
  const Eigen::Vector2d nom_xy = s.p_nom.head<2>();

  Best best;
  FootholdCost best_cost;
  Eigen::Vector3d best_p = Eigen::Vector3d::Zero();

  // One definition per objective and constraint, used by both modes: the same expressions in the same
  // order give bit-identical terms and totals.
  const double gz = f.dlc_vertical_scale;
  const auto defaultLegConfiguration = [&](const Eigen::Vector3d& p) {  // eq. (2), vertical part scaled
    const Eigen::Vector3d a = s.A - p, b = s.B - p;
    return w.default_leg_configuration * (Eigen::Vector3d(a.x(), a.y(), gz * a.z()).norm() +
                                          Eigen::Vector3d(b.x(), b.y(), gz * b.z()).norm());
  };
  const auto previousFoothold = [&](const Eigen::Vector3d& p) {  // eq. (8)
    return lq.has_previous ? w.previous_foothold * (lq.p_previous - p).norm() : 0.0;
  };
  const auto legOverExtension = [&](const Eigen::Vector3d& p) {  // eq. (9)
    return w.leg_over_extension * ((s.thigh_lo - p).norm() + (s.thigh_td - p).norm());
  };
  const auto pushOver = [&](const Eigen::Vector2d& xy) {  // eq. (6)
    return s.push_over ? w.push_over * maxOnLine(map, score, prev_xy, xy, 1.0) : 0.0;
  };
  const auto stepHeightHolds = [&](const Eigen::Vector2d& xy, const Eigen::Vector3d& p) {  // eq. (10)
    const double h_obs =
        std::max(maxOnLine(map, elev, xy, stance_xy, -kInf), std::max(p.z(), lq.p_stance.z()));
    return h_obs - p.z() < hmax && h_obs - lq.p_stance.z() < hmax;
  };
  const auto take = [&](double total, const CellKey& key, const FootholdCost& c, const Eigen::Vector3d& p) {
    best.cost = total;
    best.key = key;
    best_cost = c;
    best_p = p;
  };

  // Evaluates one cell and updates the best.
  const auto evaluate = [&](const GridIndex& idx) {
    const int si = map.storageIndex(idx);
    const float hf = elev[si];
    if (!std::isfinite(hf)) return;
    const Eigen::Vector2d xy = map.position(idx);
    const Eigen::Vector3d p(xy.x(), xy.y(), static_cast<double>(hf));
    ++out.cells_visited;
    const CellKey key{map.cornerCellX() + idx.ix, map.cornerCellY() + idx.iy};
    const float sf = score[si];
    const double s_cell = std::isfinite(sf) ? static_cast<double>(sf) : 1.0;
    FootholdCost c;

    if (!prune) {
      // Reference, in the paper's order: constraints (eq. (10), eq. (11)), then every objective.
      bool feasible = stepHeightHolds(xy, p);
      double dist_sum = 0.0;
      for (const Eigen::Vector3d& o : s.others) {
        const double dj = (o - p).norm();
        feasible = feasible && dj > dmin;  // eq. (11)
        dist_sum += dj;
      }
      c.default_leg_configuration = defaultLegConfiguration(p);
      c.foothold_score = w.foothold_score * s_cell;  // eq. (5)
      c.previous_foothold = previousFoothold(p);
      c.leg_over_extension = legOverExtension(p);
      c.support_area = w.support_area / dist_sum;  // eq. (7)
      c.push_over = pushOver(xy);
      feasible = feasible && optionalConstraintsHold(lq, map, elev, i, p);
      if (!feasible) {
        ++out.cells_infeasible;
        return;
      }
      const double total = c.default_leg_configuration + c.foothold_score + c.previous_foothold +
                           c.leg_over_extension + c.support_area + c.push_over;
      if (best.beatenBy(total, key)) take(total, key, c, p);
      return;
    }

    // Pruned: cheapest first, abandon as soon as the partial sum cannot beat the best.
    double dist_sum = 0.0;
    for (const Eigen::Vector3d& o : s.others) {
      const double dj = (o - p).norm();
      if (!(dj > dmin)) {  // eq. (11)
        ++out.cells_infeasible;
        return;
      }
      dist_sum += dj;
    }
    c.default_leg_configuration = defaultLegConfiguration(p);
    double partial = c.default_leg_configuration;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    c.foothold_score = w.foothold_score * s_cell;
    partial += c.foothold_score;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    c.previous_foothold = previousFoothold(p);
    partial += c.previous_foothold;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    c.leg_over_extension = legOverExtension(p);
    partial += c.leg_over_extension;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    c.support_area = w.support_area / dist_sum;
    partial += c.support_area;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    if (!stepHeightHolds(xy, p)) {
      ++out.cells_infeasible;
      return;
    }
    c.push_over = pushOver(xy);
    partial += c.push_over;
    if (!best.beatenBy(partial, key)) return void(++out.cells_pruned);
    if (!optionalConstraintsHold(lq, map, elev, i, p)) {
      ++out.cells_infeasible;
      return;
    }
    take(partial, key, c, p);
  };

  if (prune) {
    GridIndex c0;
    map.index(nom_xy, c0);  // on the map: checked in setup()
    const double w2 = 2.0 * w.default_leg_configuration;
    for (const Offset& o : offsets_) {
      // Ring bound: every remaining cell costs at least 2 w_dlc rho_lb (eq. (2), triangle inequality).
      if (w2 * o.rho_lb > best.cost * (1.0 + 1e-9) + 1e-12) break;
      const GridIndex idx{c0.ix + o.dx, c0.iy + o.dy};
      if (!map.contains(idx)) continue;
      if ((map.position(idx) - nom_xy).squaredNorm() > r2) continue;  // S_i: centre in the closed disc
      evaluate(idx);
    }
  } else {
    map.forEachInCircle(nom_xy, f.search_radius_m, evaluate);
  }
  if (!std::isfinite(best.cost)) {
    if (out.cells_visited > 0 && lateSwingCommitted(lq) && lq.p_previous.allFinite()) {
      // Committed to its tread and nothing feasible around: the swing keeps its foothold.
      out.status = FootholdStatus::kOk;
      out.p = lq.p_previous;
      out.kept_previous = true;
      return;
    }
    // No known cell in S_i: no terrain there; known cells but all infeasible: no feasible cell. Either
    // way out.p is the nominal.
    out.status = out.cells_visited == 0 ? FootholdStatus::kNoTerrain : FootholdStatus::kNoFeasibleCell;
    return;
  }
  out.status = FootholdStatus::kOk;
  out.p = best_p;
  out.cost = best_cost;
}

bool FootholdOptimizer::lateSwingCommitted(const FootholdLegQuery& lq) const noexcept {
  return lq.swinging && lq.has_previous && lq.t_touchdown_s < params_.foothold.constraints.late_swing_window_s;
}

bool FootholdOptimizer::optionalConstraintsHold(const FootholdLegQuery& lq, const GridMap& map, const float* elev,
                                                std::size_t i, const Eigen::Vector3d& p) const noexcept {
  const FootholdOptionalConstraints& k = params_.foothold.constraints;
  // A known cell whose centre lies within `radius` of p and whose height satisfies `beyond`.
  const auto knownCellNear = [&](double radius, auto&& beyond) {
    bool found = false;
    map.forEachInCircle(p.head<2>(), radius, [&](const GridIndex& idx) {
      const float h = elev[map.storageIndex(idx)];
      found = found || (std::isfinite(h) && beyond(static_cast<double>(h)));
    });
    return found;
  };
  // The late-swing height commitment: close to touch-down, no other tread than the one swung to now.
  if (lateSwingCommitted(lq) && std::abs(p.z() - lq.p_previous.z()) > k.late_swing_max_height_change_m) {
    return false;
  }
  const double top = p.z() + k.pit_depth_m, bottom = p.z() - k.drop_depth_m;
  // The pit check: no known cell near p higher than p + pit_depth_m.
  if (k.pit_radius_m > 0.0 && knownCellNear(k.pit_radius_m, [top](double h) { return h > top; })) return false;
  // The drop check: no known cell near p lower than p - drop_depth_m.
  if (k.drop_radius_m > 0.0 && knownCellNear(k.drop_radius_m, [bottom](double h) { return h < bottom; })) {
    return false;
  }
  if (!k.reachability && !k.shank_clearance) return true;
  const LegGeometry& g = params_.legs[i];
  const Eigen::Vector3d p_foot = p + params_.foot_point_height_m * Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d& R = lq.R_base_touchdown;
  const LegIkResult ik = solveLegIk(g, R.transpose() * (p_foot - lq.p_base_touchdown), lq.q_leg);
  if (k.reachability && ik.status != LegIkStatus::kOk) return false;
  if (!k.shank_clearance) return true;
  if (!legClearsMap(map, elev, g, ik, lq.p_base_touchdown, R)) return false;
  if (!k.check_liftoff) return true;
  Eigen::Vector3d travel = lq.p_thigh_liftoff - lq.p_thigh_touchdown;
  if (!k.liftoff_base_rises) travel.z() = std::fmin(travel.z(), 0.0);  // a climb of the plane is not the hip's
  const Eigen::Vector3d p_base_liftoff = lq.p_base_touchdown + travel;
  return legClearsMap(map, elev, g, solveLegIk(g, R.transpose() * (p_foot - p_base_liftoff), ik.q), p_base_liftoff, R);
}

bool FootholdOptimizer::legClearsMap(const GridMap& map, const float* elev, const LegGeometry& g,
                                     const LegIkResult& ik, const Eigen::Vector3d& p_B,
                                     const Eigen::Matrix3d& R) const noexcept {
  const FootholdOptionalConstraints& k = params_.foothold.constraints;
  // Knee (KFE) of the IK solution and the shank's orientation, base frame: frames are parallel to the base
  // at q = 0, HAA about x, HFE and KFE about y (model/leg_geometry.hpp).
  const Eigen::Matrix3d R_hip = Eigen::AngleAxisd(ik.q.x(), Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d knee_B =
      g.p_B_HAA + R_hip * (g.p_HAA_HFE + Eigen::AngleAxisd(ik.q.y(), Eigen::Vector3d::UnitY()) * g.p_HFE_KFE);
  const Eigen::Matrix3d R_WS = R * R_hip * Eigen::AngleAxisd(ik.q.y() + ik.q.z(), Eigen::Vector3d::UnitY());
  const Eigen::Vector3d knee = p_B + R * knee_B;
  const Eigen::Vector3d foot = p_B + R * ik.p_B_foot_reached;
  // The map is above the point q by more than `clearance`: the cell under q, and with `side` > 0 also the
  // cells `side` away along ±x and ±y (a sphere of radius `side` centred at q has its equator there).
  auto hits = [&](const Eigen::Vector3d& q, double clearance, double side) {
    auto above = [&](double x, double y, double z) {
      GridIndex c;
      if (!map.index(Eigen::Vector2d(x, y), c)) return false;
      const float h = elev[map.storageIndex(c)];
      return std::isfinite(h) && static_cast<double>(h) > z;
    };
    if (above(q.x(), q.y(), q.z() - clearance)) return true;
    if (!(side > 0.0)) return false;
    const double z = q.z() - k.collision_margin_m;
    return above(q.x() + side, q.y(), z) || above(q.x() - side, q.y(), z) || above(q.x(), q.y() + side, z) ||
           above(q.x(), q.y() - side, z);
  };
  const double step = 0.5 * map.resolution();
  if (g.num_shank_capsules == 0) {  // the KFE–foot segment
    const Eigen::Vector3d d = knee - foot;
    const double length = d.norm();
    if (!(length > 0.0)) return true;
    const Eigen::Vector3d u = d / length;
    for (double t = k.shank_skip_m; t <= length; t += step) {
      if (hits(foot + t * u, k.shank_clearance_m, 0.0)) return false;
    }
    return true;
  }
  // The URDF's collision capsules; points within shank_skip_m of the foot are not checked.
  for (std::size_t c = 0; c < g.num_shank_capsules; ++c) {
    const ShankCapsule& cap = g.shank_capsules[c];
    const Eigen::Vector3d a = knee + R_WS * cap.a, b = knee + R_WS * cap.b;
    const double length = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int s = 0; s <= n; ++s) {
      const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(s) / n);
      if ((q - foot).norm() < k.shank_skip_m) continue;
      if (hits(q, cap.radius + k.collision_margin_m, cap.radius)) return false;
    }
  }
  return true;
}

void FootholdOptimizer::search(const FootholdQuery& query, const GridMap& map,
                               FootholdSearchResult& result) const noexcept {
  for (std::size_t i = 0; i < kNumLegs; ++i) searchLeg(query, map, i, true, result.legs[i]);
}

void FootholdOptimizer::bruteForce(const FootholdQuery& query, const GridMap& map,
                                   FootholdSearchResult& result) const noexcept {
  for (std::size_t i = 0; i < kNumLegs; ++i) searchLeg(query, map, i, false, result.legs[i]);
}

FootholdSearchProvider::FootholdSearchProvider(const FootholdOptimizerParams& params, double map_resolution_m,
                                               double foot_point_height_m)
    : optimizer_(
          [&] {
            FootholdOptimizerParams p = params;
            p.foot_point_height_m = foot_point_height_m;
            return p;
          }(),
          map_resolution_m),
      foot_point_height_m_(foot_point_height_m) {}

void FootholdSearchProvider::selectFootholds(const FootholdBatchQuery& query,
                                             FootholdBatchResult& result) noexcept {
  const auto* map = dynamic_cast<const GridMap*>(query.terrain);
  if (map == nullptr) {
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      result.status[i] = query.requested[i] ? FootholdStatus::kNoTerrain : FootholdStatus::kNotRequested;
      result.kept_previous[i] = false;
      last_.legs[i] = FootholdLegResult{};
      last_.legs[i].status = result.status[i];
    }
    return;
  }
  const Eigen::Vector3d up = foot_point_height_m_ * Eigen::Vector3d::UnitZ();
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    FootholdLegQuery& l = q_.legs[i];
    const NominalFoothold& n = query.nominal[i];
    l.search = query.requested[i];
    l.swinging = query.swinging[i];
    l.p_thigh_liftoff = n.p_W_thigh_liftoff_predicted;
    l.p_thigh_touchdown = n.p_W_thigh_touchdown_predicted;
    l.v_thigh_measured = n.v_W_thigh_measured;
    l.v_thigh_desired = n.v_W_thigh_desired;
    l.p_stance = query.p_W_stance[i] - up;
    l.p_previous = query.p_W_previous[i] - up;
    l.has_previous = query.has_previous[i];
    l.t_touchdown_s = query.t_touchdown_s[i];
    l.p_base_touchdown = query.p_W_base_touchdown[i];
    l.R_base_touchdown = query.R_W_base_touchdown[i];
    l.q_leg = query.q_leg[i];
    q_.p_feet_measured[i] = query.p_W_foot_measured[i] - up;
  }
  q_.n_plane = query.n_plane_W;
  q_.heading = query.heading_W;
  optimizer_.search(q_, *map, last_);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    result.status[i] = last_.legs[i].status;
    result.kept_previous[i] = last_.legs[i].kept_previous;
    if (result.status[i] == FootholdStatus::kOk) result.p_W[i] = last_.legs[i].p + up;
  }
}

}  // namespace perceptive
