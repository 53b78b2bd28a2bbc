// Tests of the batch foothold search (src/foothold/foothold_optimizer.cpp, paper Sec. IV): the pruned
// search equals the brute-force transcription of eqs. (2)-(11) on random maps and states (rough, steps,
// stairs, NaN holes, two resolutions); behaviour on flat ground, at a step edge, above h_max, next to another
// foot, with push-over during swing; fallbacks; the provider seam; no allocation per call.
#include "perceptive/foothold/foothold_optimizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/analytic_terrain.hpp"
#include "perceptive/map/terrain_layers.hpp"
#include "perceptive/model/leg_kinematics.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

FootholdOptimizerParams defaultParams() {
  FootholdOptimizerParams p;  // the defaults are those of config/foothold.yaml and controller.yaml's torso
  p.foothold.search_radius_m = 0.35;
  p.foothold.max_step_height_m = 0.25;
  p.foothold.min_foot_distance_m = 0.10;
  p.l_nom_m = 0.52;
  p.kappa = 0.5;
  p.k_v_s = 0.1;
  return p;
}

GridMap makeMap(double res, const Vector2d& center = Vector2d::Zero()) {
  return GridMap(1.6, 1.6, res, {"elevation", "score"}, center);
}

/// Fills elevation from a height function and the score with a simple edge measure (normalised height
/// difference to the 4-neighbours), so that the score is non-trivial without OpenCV.
template <typename H>
void fill(GridMap& m, H&& h) {
  const int e = m.layerIndex("elevation");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = static_cast<float>(h(m.position({ix, iy})));
  }
  const int s = m.layerIndex("score");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      const float c = m.at(e, {ix, iy});
      float d = 0.0f;
      const GridIndex nb[4] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const GridIndex& n : nb) {
        if (m.contains(n) && std::isfinite(m.at(e, n))) d = std::max(d, std::abs(m.at(e, n) - c));
      }
      m.at(s, {ix, iy}) = std::isfinite(c) ? std::min(1.0f, d / 0.05f) : NAN;
    }
  }
}

/// A query of a trotting robot at the map centre: legs at (±0.35, ±0.2), thigh height 0.55 above `ground`.
FootholdQuery standingQuery(double ground = 0.0, double vx = 0.0) {
  FootholdQuery q;
  const double sx[4] = {0.35, 0.35, -0.35, -0.35}, sy[4] = {0.2, -0.2, 0.2, -0.2};
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    FootholdLegQuery& l = q.legs[i];
    l.search = true;
    l.swinging = false;
    const Vector3d thigh(sx[i], sy[i], ground + 0.55);
    l.p_thigh_touchdown = thigh + Vector3d(vx * 0.2, 0, 0);
    l.p_thigh_liftoff = thigh + Vector3d(vx * 0.6, 0, 0);
    l.v_thigh_measured = Vector3d(vx, 0, 0);
    l.v_thigh_desired = Vector3d(vx, 0, 0);
    l.p_stance = Vector3d(sx[i], sy[i], ground);
    q.p_feet_measured[i] = l.p_stance;
  }
  return q;
}

void expectSameResult(const FootholdLegResult& a, const FootholdLegResult& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  // Bit-identical: the same cell, the same sums.
  EXPECT_EQ(a.p.x(), b.p.x()) << what;
  EXPECT_EQ(a.p.y(), b.p.y()) << what;
  EXPECT_EQ(a.p.z(), b.p.z()) << what;
  EXPECT_EQ(a.cost.total(), b.cost.total()) << what;
  EXPECT_EQ(a.cost.default_leg_configuration, b.cost.default_leg_configuration) << what;
  EXPECT_EQ(a.cost.push_over, b.cost.push_over) << what;
}

// ≥ 10 000 random cases (maps and states) per resolution mix: the pruned search returns exactly the
// brute-force optimum.
TEST(FootholdOptimizer, PrunedSearchEqualsBruteForceOnRandomMapsAndStates) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const FootholdOptimizerParams params = defaultParams();
  const FootholdOptimizer opt035(params, 0.035);
  const FootholdOptimizer opt02(params, 0.02);
  GridMap m035 = makeMap(0.035), m02 = makeMap(0.02);
  long visited_pruned = 0, visited_brute = 0, cases = 0, ok = 0, infeasible = 0, off = 0;
  for (int trial = 0; trial < 2800; ++trial) {
    const bool fine = trial % 13 == 0;
    GridMap& m = fine ? m02 : m035;
    const FootholdOptimizer& opt = fine ? opt02 : opt035;
    // Terrain family.
    const int family = trial % 4;
    const double a = 0.02 + 0.2 * u(rng), phase = u(rng) * 6.3, tread = 0.2 + 0.15 * u(rng);
    const double rise = 0.05 + 0.2 * u(rng), edge_x = -0.3 + 0.6 * u(rng);
    std::mt19937 cell_rng(static_cast<unsigned>(trial));
    std::uniform_real_distribution<double> cu(0.0, 1.0);
    const double hole_p = trial % 3 == 0 ? 0.15 : 0.0;
    fill(m, [&](const Vector2d& p) {
      if (cu(cell_rng) < hole_p) return static_cast<double>(NAN);
      switch (family) {
        case 0: return a * std::sin(7.0 * p.x() + phase) * std::cos(5.0 * p.y()) + 0.03 * cu(cell_rng);  // rough
        case 1: return p.x() > edge_x ? rise : 0.0;                                                     // step
        case 2: return rise * std::floor((p.x() - edge_x) / tread);                                     // stairs
        default: return 0.01 * cu(cell_rng);                                                             // flat-ish
      }
    });
    // State.
    FootholdQuery q = standingQuery(0.0, 0.6 * u(rng) - 0.1);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      FootholdLegQuery& l = q.legs[i];
      const Vector3d jitter(0.15 * (u(rng) - 0.5), 0.15 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5));
      l.p_thigh_liftoff += jitter;
      l.p_thigh_touchdown += jitter;
      l.v_thigh_measured += Vector3d(0.4 * (u(rng) - 0.5), 0.4 * (u(rng) - 0.5), 0.0);
      l.swinging = u(rng) < 0.5;
      l.has_previous = u(rng) < 0.7;
      l.p_previous = Vector3d(l.p_stance.x() + 0.3 * (u(rng) - 0.3), l.p_stance.y() + 0.2 * (u(rng) - 0.5), 0.0);
      l.p_stance.z() = 0.2 * u(rng);
      q.p_feet_measured[i] += Vector3d(0.1 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5), 0.0);
      l.search = u(rng) < 0.95;
    }
    if (trial % 50 == 7) q.legs[0].p_thigh_liftoff.x() += 2.0;  // nominal off the map
    q.n_plane = Vector3d(0.2 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5), 1.0).normalized();
    FootholdSearchResult pruned, brute;
    opt.search(q, m, pruned);
    opt.bruteForce(q, m, brute);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      expectSameResult(pruned.legs[i], brute.legs[i], "trial " + std::to_string(trial) + " leg " + std::to_string(i));
      if (!q.legs[i].search) continue;
      ++cases;
      ok += pruned.legs[i].status == FootholdStatus::kOk;
      infeasible += pruned.legs[i].status == FootholdStatus::kNoFeasibleCell;
      off += pruned.legs[i].status == FootholdStatus::kNoTerrain;
      visited_pruned += pruned.legs[i].cells_visited;
      visited_brute += brute.legs[i].cells_visited;
    }
    if (HasFatalFailure()) return;
  }
  EXPECT_GE(cases, 10000);
  EXPECT_GT(ok, 9000);
  EXPECT_GT(off, 40);  // the off-map cases occurred
  // The ring bound skips most cells (measured ~0.2 of them visited).
  EXPECT_LT(static_cast<double>(visited_pruned), 0.5 * static_cast<double>(visited_brute));
  RecordProperty("visited_ratio", std::to_string(static_cast<double>(visited_pruned) / visited_brute));
  RecordProperty("no_feasible_cases", std::to_string(infeasible));
}

TEST(FootholdOptimizer, FlatGroundOptimumIsTheNominalCellWhenStandingAndOnTheEq2ValleyWhenWalking) {
  const FootholdOptimizer opt(defaultParams(), 0.035);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  opt.search(standingQuery(), m, r);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    ASSERT_EQ(r.legs[i].status, FootholdStatus::kOk);
    EXPECT_LE((r.legs[i].p - r.legs[i].p_nom).head<2>().cwiseAbs().maxCoeff(), 0.035) << i;
    EXPECT_EQ(r.legs[i].p.z(), 0.0);
  }
  // Walking: eq. (2) is constant along the segment between its two targets (an ellipse of zero
  // eccentricity's degenerate case), so the optimum may slide along it, within half its length.
  const double vx = 0.3;
  opt.search(standingQuery(0.0, vx), m, r);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    ASSERT_EQ(r.legs[i].status, FootholdStatus::kOk);
    const Vector3d d = r.legs[i].p - r.legs[i].p_nom;
    EXPECT_LE(std::abs(d.x()), 0.5 * vx * 0.4 + 0.035) << i;
    EXPECT_LE(std::abs(d.y()), 0.035) << i;
  }
}

TEST(FootholdOptimizer, TheNominalTakesKappaDownhillWhereThePlaneFallsAlongTheHeading) {
  FootholdOptimizerParams p = defaultParams();
  p.kappa = 0.3;
  p.kappa_downhill = 0.8;
  const FootholdOptimizer opt(p, 0.035);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  const double th = 0.5;
  FootholdQuery q = standingQuery();
  q.n_plane = Vector3d(std::sin(th), 0.0, std::cos(th));  // falls along +x
  FootholdSearchResult down, up;
  opt.search(q, m, down);
  q.heading = -Vector3d::UnitX();  // the same plane, walked the other way: uphill
  opt.search(q, m, up);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    ASSERT_EQ(down.legs[i].status, FootholdStatus::kOk) << i;
    ASSERT_EQ(up.legs[i].status, FootholdStatus::kOk) << i;
    // eq. (3): x = −l_nom (1 − κ) sin θ, κ = 0.8 downhill and 0.3 uphill.
    EXPECT_NEAR(down.legs[i].p_nom.x() - up.legs[i].p_nom.x(), 0.52 * (0.7 - 0.2) * std::sin(th), 1e-12) << i;
  }
  p.kappa_downhill = -0.1;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
}

/// The search without and with one more constraint (`enable` turns it on), and the brute force with it.
struct SearchWithAndWithout {
  FootholdSearchResult plain, checked, brute;
};
template <typename Enable>
SearchWithAndWithout searchWithAndWithout(FootholdOptimizerParams p, const FootholdQuery& q, const GridMap& m,
                                          Enable&& enable) {
  SearchWithAndWithout r;
  FootholdOptimizer(p, 0.035).search(q, m, r.plain);
  enable(p.foothold.constraints);
  const FootholdOptimizer opt(p, 0.035);
  opt.search(q, m, r.checked);
  opt.bruteForce(q, m, r.brute);
  return r;
}

TEST(FootholdOptimizer, PitCheckKeepsTheFootOutOfATrenchBetweenBeams) {
  // A 0.12 m wide, 0.1 m deep trench across the front legs' nominal footholds (x = 0.35), as between
  // the beams of the stair gap. Eq. (2) without its vertical part (the shipped dlc_vertical_scale 0) and
  // this test's edge score (zero on the trench floor away from its walls) make the trench floor the
  // optimum; the pit check rejects it: its walls are within 0.07 m and 0.1 m higher.
  FootholdOptimizerParams p = defaultParams();
  p.foothold.dlc_vertical_scale = 0.0;
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d& xy) { return std::abs(xy.x() - 0.35) < 0.06 ? 0.0 : 0.1; });
  const FootholdQuery q = standingQuery(0.1);
  const auto [plain, checked, brute] = searchWithAndWithout(p, q, m, [](FootholdOptionalConstraints& c) {
    c.pit_radius_m = 0.07;
    c.pit_depth_m = 0.03;
  });
  for (std::size_t i : {0u, 1u}) {
    ASSERT_EQ(plain.legs[i].status, FootholdStatus::kOk) << i;
    EXPECT_EQ(plain.legs[i].p.z(), 0.0) << i;  // in the trench
    ASSERT_EQ(checked.legs[i].status, FootholdStatus::kOk) << i;
    EXPECT_FLOAT_EQ(checked.legs[i].p.z(), 0.1f) << i;  // on a beam top beside it
    EXPECT_GT(std::abs(checked.legs[i].p.x() - 0.35), 0.06) << i;
    EXPECT_GT(checked.legs[i].cells_infeasible, 0u) << i;
    expectSameResult(checked.legs[i], brute.legs[i], "pit, leg " + std::to_string(i));
  }
  // The hind legs stand on flat ground away from it: the check changes nothing there.
  for (std::size_t i : {2u, 3u}) EXPECT_EQ(checked.legs[i].p, plain.legs[i].p) << i;
  p.foothold.constraints.pit_radius_m = -0.01;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
}

TEST(FootholdOptimizer, DropCheckKeepsTheFootOffACellStraddlingABeamsEdge) {
  // 0.12 m beams 0.15 m high with 0.12 m trenches (the stair gap); a cell takes the highest point in its
  // square, as the mapping does, so the cell straddling a beam's edge reads as beam top. The score is
  // one value everywhere (eq. (5) cannot tell the cells of a 0.12 m beam apart: each is near an edge). The
  // front legs' nominal lies 2 cm behind a beam's rear edge; the pit check keeps them out of the trench,
  // so the optimum is the straddling cell, half over the trench; the drop check moves it onto the beam.
  FootholdOptimizerParams p = defaultParams();
  GridMap m = makeMap(0.035);
  const FootholdQuery q = standingQuery(0.15);
  FootholdSearchResult first;
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdOptimizer(p, 0.035).search(q, m, first);
  const double x0 = first.legs[0].p_nom.x() + 0.02;  // a beam's rear edge
  const auto beam = [x0](double x) { return std::fmod(x - x0 + 2.4, 0.24) < 0.12; };
  fill(m, [&](const Vector2d& xy) {  // the highest point of the cell's square
    const double r = 0.0175;
    return beam(xy.x() - r) || beam(xy.x()) || beam(xy.x() + r - 1e-9) ? 0.15 : 0.0;
  });
  m.fill(m.layerIndex("score"), 0.4f);
  const auto halfOverTheTrench = [&](const Vector3d& f) {  // the foot's cell square reaches past the edge
    return f.z() > 0.1 && (!beam(f.x() - 0.0175) || !beam(f.x() + 0.0175 - 1e-9));
  };
  p.foothold.constraints.pit_radius_m = 0.04;
  const auto [plain, checked, brute] = searchWithAndWithout(p, q, m, [](FootholdOptionalConstraints& c) {
    c.drop_radius_m = 0.04;
    c.drop_depth_m = 0.03;
  });
  for (std::size_t i : {0u, 1u}) {
    ASSERT_EQ(plain.legs[i].status, FootholdStatus::kOk) << i;
    EXPECT_TRUE(halfOverTheTrench(plain.legs[i].p)) << i << ": " << plain.legs[i].p.transpose();
    ASSERT_EQ(checked.legs[i].status, FootholdStatus::kOk) << i;
    EXPECT_FLOAT_EQ(checked.legs[i].p.z(), 0.15f) << i;
    EXPECT_FALSE(halfOverTheTrench(checked.legs[i].p)) << i << ": " << checked.legs[i].p.transpose();
    EXPECT_GT(checked.legs[i].cells_infeasible, plain.legs[i].cells_infeasible) << i;
  }
  for (std::size_t i = 0; i < kNumLegs; ++i) expectSameResult(checked.legs[i], brute.legs[i], "drop, leg " + std::to_string(i));
  p.foothold.constraints.drop_depth_m = -0.01;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
}

TEST(FootholdOptimizer, StepEdgeUnderTheNominalMovesTheFootOntoFlatGround) {
  // The nominal of LF lies on the edge of a 0.17 m step; the score layer comes from TerrainLayers (eq. (5)).
  MappingConfig mc;
  mc.grid.length_x_m = 1.6;
  mc.grid.length_y_m = 1.6;
  mc.grid.resolution_m = 0.035;
  GridMap m(mc.grid, {"elevation"}, Vector2d::Zero());
  const FootholdOptimizerParams params = defaultParams();
  const FootholdScoreConfig& sc = params.foothold.score;
  TerrainLayers layers(m, params.foothold);
  const FootholdOptimizer opt(params, 0.035);
  FootholdQuery q = standingQuery();
  FootholdSearchResult r;
  opt.search(q, m, r);  // no score layer values yet: the map is unknown
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kNoTerrain);
  const double edge_x = r.legs[0].p_nom.x();  // from the first call's nominal
  const int e = m.layerIndex("elevation");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(e, {ix, iy}) = m.position({ix, iy}).x() > edge_x ? 0.17f : 0.0f;
  }
  layers.compute(m);
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  const int s = m.layerIndex("score");
  GridIndex c;
  ASSERT_TRUE(m.index(r.legs[0].p.head<2>(), c));
  EXPECT_LT(m.at(s, c), 0.01f);  // a flat cell
  EXPECT_GT(std::abs(r.legs[0].p.x() - edge_x), sc.window_radius_m);  // at least one score window away
  // On one side: its height is one of the two levels exactly.
  EXPECT_TRUE(r.legs[0].p.z() == 0.0 || std::abs(r.legs[0].p.z() - 0.17) < 1e-6);
  RecordProperty("moved_off_edge_m", std::to_string(std::abs(r.legs[0].p.x() - edge_x)));
}

TEST(FootholdOptimizer, AStepHigherThanHmaxIsNeverChosen) {
  const FootholdOptimizer opt(defaultParams(), 0.035);
  GridMap m = makeMap(0.035);
  // The front legs' nominals (x = 0.45) on a 0.3 m platform (> h_max = 0.25) starting at x = 0.38; their
  // stance feet (x = 0.35) on the ground.
  FootholdQuery q = standingQuery();
  for (std::size_t i = 0; i < 2; ++i) {
    q.legs[i].p_thigh_liftoff.x() += 0.1;
    q.legs[i].p_thigh_touchdown.x() += 0.1;
  }
  fill(m, [](const Vector2d& p) { return p.x() > 0.38 ? 0.3 : 0.0; });
  FootholdSearchResult r;
  opt.search(q, m, r);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(r.legs[i].status, FootholdStatus::kOk);
    EXPECT_EQ(r.legs[i].p.z(), 0.0) << i;
    EXPECT_LE(r.legs[i].p.x(), 0.38) << i;
    EXPECT_NEAR(r.legs[i].p_nom.z(), 0.3, 1e-6) << i;
  }
  // Eq. (10) is what rejects the platform: with h_max above its height no cell is infeasible.
  EXPECT_GT(r.legs[0].cells_infeasible, 0u);
  FootholdOptimizerParams tall = defaultParams();
  tall.foothold.max_step_height_m = 0.35;
  FootholdOptimizer(tall, 0.035).search(q, m, r);
  EXPECT_EQ(r.legs[0].cells_infeasible, 0u);
}

TEST(FootholdOptimizer, MinimumDistanceToTheOtherFeetIsRespected) {
  const FootholdOptimizerParams params = defaultParams();
  const FootholdOptimizer opt(params, 0.035);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdQuery q = standingQuery();
  FootholdSearchResult r;
  opt.search(q, m, r);
  const Vector3d nominal_choice = r.legs[0].p;
  q.p_feet_measured[1] = nominal_choice + Vector3d(0.0, -0.02, 0.0);  // RF's foot next to LF's optimum
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_GT((r.legs[0].p - q.p_feet_measured[1]).norm(), params.foothold.min_foot_distance_m);
  EXPECT_LT((r.legs[0].p - q.p_feet_measured[1]).norm(), params.foothold.min_foot_distance_m + 0.06);
  EXPECT_GT(r.legs[0].cells_infeasible, 0u);
}

TEST(FootholdOptimizer, PushOverKeepsASwingingFootFromJumpingAcrossAnEdge) {
  // The line below scores 1 (at least the edge of a max_step_height_m step); with a push-over weight of 2
  // crossing it costs more than staying 2 cells behind the nominal (the default 1.1 weighs a real edge,
  // whose score is below 1, and does not outweigh those 2 cells here).
  FootholdOptimizerParams params = defaultParams();
  params.foothold.weights.push_over = 2.0;
  const FootholdOptimizer opt(params, 0.035);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdQuery q = standingQuery();
  FootholdSearchResult r;
  opt.search(q, m, r);
  const Vector3d nom = r.legs[0].p_nom;
  // A one-cell line of score 1 just behind the nominal (an edge), the previous optimum behind it.
  const int s = m.layerIndex("score");
  GridIndex cn;
  ASSERT_TRUE(m.index(nom.head<2>(), cn));
  for (int iy = 0; iy < m.sizeY(); ++iy) m.at(s, {cn.ix - 1, iy}) = 1.0f;
  const double x_edge = m.position({cn.ix - 1, 0}).x();
  q.legs[0].has_previous = true;
  q.legs[0].p_previous = Vector3d(x_edge - 0.07, nom.y(), 0.0);
  q.legs[0].swinging = false;  // grounded: eq. (6) is 0, the optimum follows the nominal across the edge
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_GT(r.legs[0].p.x(), x_edge);
  EXPECT_EQ(r.legs[0].cost.push_over, 0.0);
  q.legs[0].swinging = true;  // swinging: crossing the edge costs w_push · 1; it stays behind the edge
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_LT(r.legs[0].p.x(), x_edge);
  EXPECT_EQ(r.legs[0].cost.push_over, 0.0);  // its line from the previous optimum stays on score 0
}

TEST(FootholdOptimizer, FallbacksNominalOffTheMapNoFeasibleCellAndNotRequested) {
  FootholdOptimizerParams params = defaultParams();
  const FootholdOptimizer opt(params, 0.035);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdQuery q = standingQuery();
  q.legs[0].p_thigh_liftoff.x() += 3.0;
  q.legs[0].p_thigh_touchdown.x() += 3.0;
  q.legs[3].search = false;
  FootholdSearchResult r;
  opt.search(q, m, r);
  EXPECT_EQ(r.legs[0].status, FootholdStatus::kNoTerrain);
  EXPECT_LT((r.legs[0].p - r.legs[0].p_nom).norm(), 1e-15);  // the nominal is the result
  EXPECT_GT(r.legs[0].p.x(), 1.0);
  EXPECT_EQ(r.legs[1].status, FootholdStatus::kOk);
  EXPECT_EQ(r.legs[3].status, FootholdStatus::kNotRequested);
  // Every cell within d_min of another foot: no feasible cell.
  params.foothold.min_foot_distance_m = 5.0;
  const FootholdOptimizer strict(params, 0.035);
  strict.search(standingQuery(), m, r);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    EXPECT_EQ(r.legs[i].status, FootholdStatus::kNoFeasibleCell);
    EXPECT_LT((r.legs[i].p - r.legs[i].p_nom).norm(), 1e-15);
  }
  // A map of another resolution or without a score layer.
  GridMap coarse = makeMap(0.05);
  fill(coarse, [](const Vector2d&) { return 0.0; });
  opt.search(standingQuery(), coarse, r);
  EXPECT_EQ(r.legs[0].status, FootholdStatus::kFailed);
  GridMap no_score(1.6, 1.6, 0.035, {"elevation"});
  opt.search(standingQuery(), no_score, r);
  EXPECT_EQ(r.legs[0].status, FootholdStatus::kNoTerrain);
  // Non-finite input.
  q = standingQuery();
  q.legs[2].v_thigh_measured.x() = NAN;
  opt.search(q, m, r);
  EXPECT_EQ(r.legs[2].status, FootholdStatus::kFailed);
}

TEST(FootholdStatus, NamesForReports) {
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kOk), "ok");
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kNotRequested), "not_requested");
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kNoTerrain), "no_terrain");
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kNoFeasibleCell), "no_feasible_cell");
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kFailed), "failed");
  EXPECT_STREQ(footholdStatusName(static_cast<FootholdStatus>(kNumFootholdStatus)), "unknown");
}

TEST(FootholdOptimizer, InvalidParametersThrow) {
  FootholdOptimizerParams p = defaultParams();
  p.foothold.weights.support_area = -1.0;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
  p = defaultParams();
  p.kappa = 1.5;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
  p = defaultParams();
  p.foothold.constraints.late_swing_window_s = -0.1;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
  EXPECT_THROW(FootholdOptimizer(defaultParams(), 0.0), ConfigError);
}

TEST(FootholdSearchProvider, ConvertsFootPointsAndRejectsOtherTerrains) {
  const double foot = 0.0075;
  FootholdSearchProvider provider(defaultParams(), 0.035, foot);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d& p) { return 0.1 + 0.0 * p.x(); });
  const FootholdQuery lq = standingQuery(0.1);
  FootholdBatchQuery q;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    q.requested[i] = true;
    q.nominal[i].p_W_thigh_liftoff_predicted = lq.legs[i].p_thigh_liftoff;
    q.nominal[i].p_W_thigh_touchdown_predicted = lq.legs[i].p_thigh_touchdown;
    q.p_W_stance[i] = lq.legs[i].p_stance + Vector3d(0, 0, foot);
    q.p_W_foot_measured[i] = q.p_W_stance[i];
  }
  q.terrain = &m;
  FootholdBatchResult res;
  provider.selectFootholds(q, res);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    ASSERT_EQ(res.status[i], FootholdStatus::kOk);
    EXPECT_NEAR(res.p_W[i].z(), 0.1 + foot, 1e-6);  // a foot point above the cell's height
    EXPECT_EQ(provider.lastResult().legs[i].p.head<2>(), res.p_W[i].head<2>());
    EXPECT_FALSE(res.kept_previous[i]);  // a free search (FootholdOptimizerConstraints.LateSwing...: kept)
  }
  const FlatTerrain flat(0.0);
  q.terrain = &flat;
  res.kept_previous.fill(true);
  provider.selectFootholds(q, res);
  EXPECT_EQ(res.status[0], FootholdStatus::kNoTerrain);
  for (std::size_t i = 0; i < kNumLegs; ++i) EXPECT_FALSE(res.kept_previous[i]);
  q.terrain = nullptr;
  provider.selectFootholds(q, res);
  EXPECT_EQ(res.status[0], FootholdStatus::kNoTerrain);
}

TEST(FootholdOptimizer, SearchAndProviderDoNotAllocate) {
  const FootholdOptimizer opt(defaultParams(), 0.035);
  FootholdSearchProvider provider(defaultParams(), 0.035, 0.0075);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d& p) { return 0.05 * std::sin(8.0 * p.x()); });
  FootholdQuery q = standingQuery(0.0, 0.3);
  for (auto& l : q.legs) {
    l.swinging = true;
    l.has_previous = true;
    l.p_previous = l.p_stance + Vector3d(0.1, 0, 0);
  }
  FootholdBatchQuery bq;
  bq.requested.fill(true);
  bq.terrain = &m;
  FootholdSearchResult r;
  FootholdBatchResult br;
  test::AllocationCounter counter;
  for (int k = 0; k < 50; ++k) {
    opt.search(q, m, r);
    opt.bruteForce(q, m, r);
    provider.selectFootholds(bq, br);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace perceptive

// ---------------------------------------------------------------------------------------------------
// Optional constraints (reachability, shank clearance) with the ANYmal C legs.

namespace perceptive {
namespace {

const RobotModel& anymal() {
  static const RobotModel m = RobotModel::fromUrdfFile(std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/anymal_c.urdf");
  return m;
}

FootholdOptimizerParams constrainedParams(bool reach, bool shank) {
  FootholdOptimizerParams p = defaultParams();
  for (std::size_t i = 0; i < kNumLegs; ++i) p.legs[i] = anymal().legGeometry(static_cast<Leg>(i));
  p.foothold.constraints.reachability = reach;
  p.foothold.constraints.shank_clearance = shank;
  return p;
}

/// The standing robot: base `base_height` above flat ground at the origin, thighs at the HFE joints.
FootholdQuery robotQuery(double base_height, double vx = 0.0) {
  FootholdQuery q;
  const Vector3d base(0.0, 0.0, base_height);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const LegGeometry& g = anymal().legGeometry(static_cast<Leg>(i));
    const bool front = i < 2;
    FootholdLegQuery& l = q.legs[i];
    l.search = true;
    const Vector3d thigh = base + g.p_B_HAA + g.p_HAA_HFE;
    l.p_thigh_touchdown = thigh + Vector3d(vx * 0.2, 0, 0);
    l.p_thigh_liftoff = thigh + Vector3d(vx * 0.6, 0, 0);
    l.v_thigh_measured = l.v_thigh_desired = Vector3d(vx, 0, 0);
    l.p_stance = Vector3d(thigh.x(), thigh.y(), 0.0);
    l.p_base_touchdown = base + Vector3d(vx * 0.2, 0, 0);
    l.q_leg = front ? Vector3d(0.0, 0.6, -0.9) : Vector3d(0.0, -0.6, 0.9);
    q.p_feet_measured[i] = l.p_stance;
  }
  return q;
}

TEST(FootholdOptimizerConstraints, ConstrainedPrunedSearchEqualsBruteForce) {
  // Also with the lift-off pose checked, the pit and drop checks, the late-swing height commitment and a
  // scaled eq. (2) (the second optimizer, every other pair of trials).
  FootholdOptimizerParams p2 = constrainedParams(true, true);
  p2.foothold.constraints.check_liftoff = true;
  p2.foothold.dlc_vertical_scale = 0.3;
  p2.foothold.constraints.pit_radius_m = 0.07;
  p2.foothold.constraints.drop_radius_m = 0.04;
  p2.foothold.constraints.late_swing_window_s = 0.15;
  p2.foothold.constraints.late_swing_max_height_change_m = 0.03;
  const FootholdOptimizer opt1(constrainedParams(true, true), 0.035), opt2(p2, 0.035);
  GridMap m = makeMap(0.035);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0, infeasible_cells = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double a = 0.02 + 0.12 * u(rng), x0 = 0.2 + 0.3 * u(rng);
    fill(m, [&](const Vector2d& p) { return trial % 2 ? (std::abs(p.x()) > x0 ? a : 0.0) : a * std::sin(9 * p.x() + p.y()); });
    FootholdQuery q = robotQuery(0.45 + 0.2 * u(rng), 0.5 * u(rng));
    for (auto& l : q.legs) {
      l.swinging = u(rng) < 0.5;
      l.has_previous = u(rng) < 0.5;
      l.p_previous = l.p_stance + Vector3d(0.2 * u(rng), 0.0, 0.0);
      l.t_touchdown_s = 0.3 * u(rng);
    }
    FootholdSearchResult pruned, brute;
    const FootholdOptimizer& opt = (trial / 2) % 2 ? opt2 : opt1;
    opt.search(q, m, pruned);
    opt.bruteForce(q, m, brute);
    for (std::size_t i = 0; i < kNumLegs; ++i) {
      expectSameResult(pruned.legs[i], brute.legs[i], "trial " + std::to_string(trial) + " leg " + std::to_string(i));
      ++cases;
      infeasible_cells += static_cast<int>(brute.legs[i].cells_infeasible);
    }
    if (HasFatalFailure()) return;
  }
  EXPECT_EQ(cases, 480);  // 120 trials: the capsule checks cost ~20 ms per trial in Release, ~1 s under ASan
  EXPECT_GT(infeasible_cells, 1000);  // the constraints did reject cells
  std::printf("%d leg queries, %d cells rejected by the optional constraints\n", cases, infeasible_cells);
}

TEST(FootholdOptimizerConstraints, ReachabilityRejectsCellsTheLegCannotReach) {
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  // Base 0.75 m above the ground: the stretched leg (HFE to foot 0.64 m) cannot reach it anywhere.
  const FootholdQuery high = robotQuery(0.75);
  FootholdOptimizer(constrainedParams(false, false), 0.035).search(high, m, r);
  EXPECT_EQ(r.legs[0].status, FootholdStatus::kOk);
  FootholdOptimizer(constrainedParams(true, false), 0.035).search(high, m, r);
  for (std::size_t i = 0; i < kNumLegs; ++i) EXPECT_EQ(r.legs[i].status, FootholdStatus::kNoFeasibleCell) << i;
  // Walking fast from a nearly stretched stance: the chosen cells are reachable (IK kOk).
  const FootholdOptimizer reach(constrainedParams(true, false), 0.035);
  const FootholdQuery q = robotQuery(0.6, 0.6);
  reach.search(q, m, r);
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    ASSERT_EQ(r.legs[i].status, FootholdStatus::kOk) << i;
    const LegGeometry& g = anymal().legGeometry(static_cast<Leg>(i));
    const Vector3d p_B = r.legs[i].p + Vector3d(0, 0, 0.0075) - q.legs[i].p_base_touchdown;
    EXPECT_EQ(solveLegIk(g, p_B, q.legs[i].q_leg).status, LegIkStatus::kOk) << i;
  }
}

TEST(FootholdOptimizerConstraints, ShankClearanceKeepsAFrontFootAwayFromTheBlockBehindIt) {
  GridMap m = makeMap(0.035);
  const FootholdQuery q = robotQuery(0.52);
  FootholdSearchResult r;
  FootholdOptimizer(constrainedParams(false, false), 0.035).search(q, m, r);  // unknown map: nominal only
  const double x_nom = r.legs[0].p_nom.x();
  // A 0.3 m wall (above h_max: no foothold on it) ending 2 cm behind LF's nominal; the score layer is zero
  // everywhere (no edge term), so only the clearance can move the foot. LF's shank rises backward from the
  // foot toward the knee, over the wall.
  const double face = x_nom - 0.02;
  const int e = m.layerIndex("elevation"), s = m.layerIndex("score");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      const Vector2d p = m.position({ix, iy});
      m.at(e, {ix, iy}) = p.x() < face && p.x() > face - 0.2 && p.y() > 0.0 ? 0.3f : 0.0f;
      m.at(s, {ix, iy}) = 0.0f;
    }
  }
  FootholdOptimizer(constrainedParams(false, false), 0.035).search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  const double free_x = r.legs[0].p.x();
  FootholdOptimizer(constrainedParams(false, true), 0.035).search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_LT(free_x - face, 0.04);            // unconstrained: right in front of the face
  EXPECT_GT(r.legs[0].p.x(), free_x);        // constrained: moved forward, away from the block
  EXPECT_GT(r.legs[0].cells_infeasible, 0u);
  EXPECT_EQ(r.legs[0].p.z(), 0.0);
  RecordProperty("clearance_moved_m", std::to_string(r.legs[0].p.x() - free_x));
}

}  // namespace
}  // namespace perceptive

namespace perceptive {
namespace {

/// Independent check of the shank collision model through the rigid-body model's forward kinematics: the
/// least clearance (beyond radius + margin) of leg i's shank capsules over map `m`, the base at p_B (no
/// rotation), the foot at terrain point p (IK as the optimizer solves it). Points within `skip` of the
/// foot are not counted. Negative: the shank would touch the mapped terrain.
double shankClearanceByFk(const GridMap& m, std::size_t i, const Vector3d& p, const Vector3d& p_B,
                          const Vector3d& q_guess, double margin, double skip) {
  const RobotModel& model = anymal();
  const Leg leg = static_cast<Leg>(i);
  const LegGeometry& g = model.legGeometry(leg);
  const Vector3d foot = p + Vector3d(0, 0, 0.0075);
  const LegIkResult ik = solveLegIk(g, foot - p_B, q_guess);
  Vector19d q = model.neutralConfiguration();
  q.head<3>() = p_B;
  q.segment<4>(3) << 1.0, 0.0, 0.0, 0.0;
  for (std::size_t k = 0; k < kJointsPerLeg; ++k) q(7 + jointIndex(leg, k)) = ik.q(static_cast<Eigen::Index>(k));
  RobotData d(model);
  forwardKinematics(model, d, q);
  const std::size_t shank = bodyIndex(leg, 2);
  const int e = m.layerIndex("elevation");
  auto heightAt = [&](double x, double y) {
    GridIndex c;
    if (!m.index(Vector2d(x, y), c)) return -1e9;
    const float h = m.at(e, c);
    return std::isfinite(h) ? static_cast<double>(h) : -1e9;
  };
  double worst = 1e9;
  for (std::size_t c = 0; c < g.num_shank_capsules; ++c) {
    const ShankCapsule& cap = g.shank_capsules[c];
    for (int s = 0; s <= 100; ++s) {
      const Vector3d pt = d.p_WL[shank] + d.R_WL[shank] * (cap.a + (cap.b - cap.a) * (s / 100.0));
      if ((pt - d.p_WF[i]).norm() < skip) continue;
      worst = std::min(worst, pt.z() - cap.radius - margin - heightAt(pt.x(), pt.y()));
      for (const Vector2d& o : {Vector2d(1, 0), Vector2d(-1, 0), Vector2d(0, 1), Vector2d(0, -1)}) {
        worst = std::min(worst, pt.z() - margin - heightAt(pt.x() + cap.radius * o.x(), pt.y() + cap.radius * o.y()));
      }
    }
  }
  return worst;
}

// LF walks toward a 0.2 m step whose face lies 0.1 m behind its nominal foothold (the nominal is on the
// top), with a long stance: the base moves 0.25 m between touch-down and lift-off. On the floor in front
// of the face, the shank's adapter (ahead of the KFE–foot line on ANYmal C) would lean over the edge by
// lift-off. The check is independent: the URDF capsules placed by the rigid-body model's forward
// kinematics. Only the collision capsules checked at the lift-off pose keep the foot off that floor.
TEST(FootholdOptimizerConstraints, LiftoffCheckWithTheShankCapsulesKeepsAFrontShankOffTheEdgeAhead) {
  FootholdQuery q = robotQuery(0.52, 0.3);
  for (auto& l : q.legs) {
    l.p_thigh_liftoff = l.p_thigh_touchdown + Vector3d(0.25, 0, 0);
    l.swinging = true;
  }
  const FootholdLegQuery& lf = q.legs[0];
  const Vector3d base_td = lf.p_base_touchdown;
  const Vector3d base_lo = base_td + (lf.p_thigh_liftoff - lf.p_thigh_touchdown);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  FootholdOptimizer(constrainedParams(false, false), 0.035).search(q, m, r);
  const double face = r.legs[0].p_nom.x() - 0.1;
  fill(m, [&](const Vector2d& p) { return p.x() > face ? 0.2 : 0.0; });
  struct Mode {
    const char* name;
    bool shank, liftoff, capsules;
  };
  const Mode modes[] = {{"unconstrained", false, false, true},
                        {"capsules at touch-down", true, false, true},
                        {"KFE-foot segment, both poses", true, true, false},
                        {"capsules, both poses", true, true, true}};
  double clearance_td[4], clearance_lo[4], x[4];
  for (int k = 0; k < 4; ++k) {
    FootholdOptimizerParams p = constrainedParams(false, modes[k].shank);
    p.foothold.constraints.check_liftoff = modes[k].liftoff;
    if (!modes[k].capsules) {
      for (LegGeometry& g : p.legs) g.num_shank_capsules = 0;
    }
    FootholdOptimizer(p, 0.035).search(q, m, r);
    ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk) << modes[k].name;
    const double margin = p.foothold.constraints.collision_margin_m, skip = p.foothold.constraints.shank_skip_m;
    x[k] = r.legs[0].p.x();
    clearance_td[k] = shankClearanceByFk(m, 0, r.legs[0].p, base_td, lf.q_leg, margin, skip);
    clearance_lo[k] = shankClearanceByFk(m, 0, r.legs[0].p, base_lo, lf.q_leg, margin, skip);
    std::printf("%-30s foothold x - face %+.3f m, z %.2f; shank clearance touch-down %+.3f, lift-off %+.3f m\n",
                modes[k].name, x[k] - face, r.legs[0].p.z(), clearance_td[k], clearance_lo[k]);
  }
  // Without the lift-off pose, or with the straight KFE-foot segment, the foot stays on the floor in
  // front of the face and the shank would cut into the edge by lift-off.
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(x[k], face) << modes[k].name;
    EXPECT_LT(clearance_lo[k], -0.05) << modes[k].name;
  }
  // The full check: a foothold whose shank clears the map at both poses (to the half-cell sampling).
  EXPECT_GT(clearance_td[3], -0.005);
  EXPECT_GT(clearance_lo[3], -0.005);
  EXPECT_GT(x[3], face);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.2f));
}

// dlc_vertical_scale (eq. (2)): with the paper's 3-D distance the predicted thighs (today's height) make
// the top of a 0.2 m step under the nominal cost as much as a foothold 0.2 m short of it, so the search
// stays on the floor; without the vertical part the foot goes onto the step. 1 is the default and gives
// the unscaled distance exactly.
// A hind leg (RH: its knee points forward on ANYmal C) in front of a platform while the front feet stand on
// it: the thigh prediction of Sec. IV-A follows the control plane, which climbs, so the predicted lift-off
// pose lies higher than the touch-down pose although the hind hip stays as low as long as its foot is on
// the floor (the parkour trial of #13: RH's knee flange on the platform's edge mid-stance). The check is
// independent: the URDF capsules by the rigid-body model's forward kinematics at the lift-off pose the
// body really takes, moved on horizontally at the touch-down height.
TEST(FootholdOptimizerConstraints, LiftoffCheckDoesNotTrustAClimbOfThePlaneForAHindKneeBeforeAPlatform) {
  const std::size_t rh = 3;
  const double kPlatformFaceAheadM = 0.06, kPlatformHeightM = 0.22;  // the face ahead of RH's nominal
  FootholdQuery q = robotQuery(0.52, 0.3);
  for (auto& l : q.legs) {
    l.p_thigh_liftoff = l.p_thigh_touchdown + Vector3d(0.15, 0, 0.05);  // the plane climbs 0.05 m
    l.swinging = true;
  }
  const FootholdLegQuery& leg = q.legs[rh];
  const Vector3d base_td = leg.p_base_touchdown;
  const Vector3d base_level = base_td + Vector3d(0.15, 0, 0.0);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  FootholdOptimizer(constrainedParams(false, false), 0.035).search(q, m, r);
  const double face = r.legs[rh].p_nom.x() + kPlatformFaceAheadM;
  fill(m, [&](const Vector2d& p) { return p.x() > face ? kPlatformHeightM : 0.0; });
  double clearance_level[2], x[2];
  for (int rises = 0; rises < 2; ++rises) {
    FootholdOptimizerParams p = constrainedParams(false, true);
    p.foothold.constraints.check_liftoff = true;
    p.foothold.constraints.liftoff_base_rises = rises == 1;
    FootholdOptimizer(p, 0.035).search(q, m, r);
    ASSERT_EQ(r.legs[rh].status, FootholdStatus::kOk);
    const double margin = p.foothold.constraints.collision_margin_m, skip = p.foothold.constraints.shank_skip_m;
    x[rises] = r.legs[rh].p.x();
    clearance_level[rises] = shankClearanceByFk(m, rh, r.legs[rh].p, base_level, leg.q_leg, margin, skip);
    std::printf("liftoff_base_rises %d: foothold x - face %+.3f m, z %.2f; knee clearance at touch-down %+.3f, "
                "at the level lift-off %+.3f m\n",
                rises, x[rises] - face, r.legs[rh].p.z(),
                shankClearanceByFk(m, rh, r.legs[rh].p, base_td, leg.q_leg, margin, skip), clearance_level[rises]);
  }
  // Trusting the climb: the foot stays on the floor before the face and the knee would cut into the edge.
  EXPECT_LT(x[1], face);
  EXPECT_LT(clearance_level[1], -0.01);
  // Keeping the touch-down height: a foothold whose shank clears the map at the level lift-off pose.
  EXPECT_GT(clearance_level[0], -0.005);
  EXPECT_NE(x[0], x[1]);
  EXPECT_GT(x[0], face);  // here: onto the platform
}

// The late-swing height commitment (constraints.late_swing_window_s): a swinging LF whose foothold lies on
// the floor 0.1 m before a 0.17 m step (a stair's riser) while the nominal has moved onto the step's top.
// Early in the swing the search retargets onto the top; within the window before touch-down it keeps the
// floor's height and moves the foot along it only. The score layer is zero (no edge term, no push-over), so
// the commitment alone keeps the foot down.
TEST(FootholdOptimizerConstraints, LateSwingCommitmentKeepsASwingOnItsTreadNearTouchDown) {
  FootholdQuery q = robotQuery(0.52, 0.3);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  FootholdOptimizer(defaultParams(), 0.035).search(q, m, r);
  const double face = r.legs[0].p_nom.x() - 0.1;
  const int e = m.layerIndex("elevation"), sc = m.layerIndex("score");
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      m.at(e, {ix, iy}) = m.position({ix, iy}).x() > face ? 0.17f : 0.0f;
      m.at(sc, {ix, iy}) = 0.0f;
    }
  }
  FootholdLegQuery& lf = q.legs[0];
  lf.swinging = true;
  lf.has_previous = true;
  lf.p_previous = Vector3d(face - 0.1, lf.p_stance.y(), 0.0);
  FootholdOptimizerParams p = defaultParams();
  p.foothold.dlc_vertical_scale = 0.0;  // as shipped: the predicted thighs keep today's height
  p.foothold.constraints.late_swing_window_s = 0.15;
  p.foothold.constraints.late_swing_max_height_change_m = 0.05;
  const FootholdOptimizer opt(p, 0.035);
  lf.t_touchdown_s = 0.3;  // early: outside the window
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.17f));
  EXPECT_GT(r.legs[0].p.x(), face);
  lf.t_touchdown_s = 0.1;  // late: within the window
  opt.search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_EQ(r.legs[0].p.z(), 0.0);
  EXPECT_LT(r.legs[0].p.x(), face);
  EXPECT_GT(r.legs[0].cells_infeasible, 0u);
  EXPECT_FALSE(r.legs[0].kept_previous);
  {  // no cell of its height left around the nominal (the search area all on the top): it keeps p*_prev
    FootholdQuery q2 = q;
    q2.legs[0].p_previous = Vector3d(face - 0.5, lf.p_stance.y(), 0.0);
    GridMap top = m;
    fill(top, [&](const Vector2d& xy) { return xy.x() > face - 0.45 ? 0.17 : 0.0; });
    opt.search(q2, top, r);
    ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
    EXPECT_TRUE(r.legs[0].kept_previous);
    EXPECT_EQ(r.legs[0].p, q2.legs[0].p_previous);
    FootholdSearchResult brute;
    opt.bruteForce(q2, top, brute);
    expectSameResult(r.legs[0], brute.legs[0], "kept previous");
  }
  lf.has_previous = false;  // nothing to commit to
  opt.search(q, m, r);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.17f));
  lf.has_previous = true;
  FootholdOptimizerParams off = p;  // the window 0: off
  off.foothold.constraints.late_swing_window_s = 0.0;
  FootholdOptimizer(off, 0.035).search(q, m, r);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.17f));
  lf.swinging = false;  // a grounded leg's next foothold: not committed
  opt.search(q, m, r);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.17f));
}

TEST(FootholdOptimizer, DlcVerticalScaleDecidesBetweenTheStepTopAndTheFloorBeforeIt) {
  FootholdQuery q = robotQuery(0.52, 0.3);
  GridMap m = makeMap(0.035);
  fill(m, [](const Vector2d&) { return 0.0; });
  FootholdSearchResult r;
  FootholdOptimizerParams p = defaultParams();
  FootholdOptimizer(p, 0.035).search(q, m, r);
  const double face = r.legs[0].p_nom.x() - 0.05;
  fill(m, [&](const Vector2d& pt) { return pt.x() > face ? 0.2 : 0.0; });
  FootholdOptimizer(p, 0.035).search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_EQ(r.legs[0].p.z(), 0.0);
  EXPECT_LT(r.legs[0].p.x(), face);
  const double dlc_3d = r.legs[0].cost.default_leg_configuration;
  p.foothold.dlc_vertical_scale = 0.0;
  FootholdOptimizer(p, 0.035).search(q, m, r);
  ASSERT_EQ(r.legs[0].status, FootholdStatus::kOk);
  EXPECT_EQ(r.legs[0].p.z(), static_cast<double>(0.2f));
  EXPECT_GT(r.legs[0].p.x(), face + 0.035);  // off the edge cell (its score is 1)
  EXPECT_LT(r.legs[0].cost.default_leg_configuration, dlc_3d);
  p.foothold.dlc_vertical_scale = 1.5;
  EXPECT_THROW(FootholdOptimizer(p, 0.035), ConfigError);
}

}  // namespace
}  // namespace perceptive
