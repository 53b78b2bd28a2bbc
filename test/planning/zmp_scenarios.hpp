#pragma once
// Test scenarios for the ZMP planner: trot and standing requests with footholds placed like a
// Raibert-style contact schedule would (each stance foot under its hip at the middle of its stance).
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "perceptive/planning/zmp_planner.hpp"

namespace perceptive::test {

struct TrotScenario {
  double speed_mps = 0.3;      // commanded forward speed (control frame x)
  double two_leg_s = 0.4;      // duration of each diagonal-support phase
  double four_leg_s = 0.0;     // duration of the 4-leg phase between diagonals (0: pure trot)
  int cycles = 1;              // gait cycles in the horizon (2 diagonal phases each)
  double half_length_m = 0.36; // hip x offset of the nominal footholds from the COM
  double half_width_m = 0.22;  // hip y offset
  double com_height_m = 0.5;
  double ground_z_m = 0.0;
};

// Nominal foothold of `leg` for a COM at `c` (xy).
inline Eigen::Vector3d nominalFoot(const TrotScenario& s, std::size_t leg, const Eigen::Vector2d& c) {
  const double sx = (leg == 0 || leg == 1) ? 1.0 : -1.0;  // LF, RF front
  const double sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // LF, LH left
  return Eigen::Vector3d(c.x() + sx * s.half_length_m, c.y() + sy * s.half_width_m, s.ground_z_m);
}

// Phases A (LF+RH), [4-leg], B (RF+LH), [4-leg], ... starting at t = 0 with the COM reference moving
// along +x at speed_mps. The current COM lies on the first diagonal (its ZMP is supported), moving at
// the commanded speed with zero acceleration.
inline ZmpPlanRequest makeTrot(const TrotScenario& s) {
  ZmpPlanRequest r;
  const double step = s.two_leg_s + s.four_leg_s;
  std::array<Eigen::Vector3d, 4> feet{};
  std::array<bool, 4> placed{};
  double t = 0.0;
  for (int i = 0; i < 2 * s.cycles; ++i) {
    const bool pair_a = (i % 2) == 0;
    const std::array<std::size_t, 2> legs = pair_a ? std::array<std::size_t, 2>{0, 3}
                                                   : std::array<std::size_t, 2>{1, 2};
    const Eigen::Vector2d c_mid(s.speed_mps * (i * step + 0.5 * s.two_leg_s), 0.0);
    for (std::size_t leg : legs) {
      feet[leg] = nominalFoot(s, leg, c_mid);
      placed[leg] = true;
    }
    SupportPhase two;
    two.duration_s = s.two_leg_s;
    for (std::size_t leg : legs) two.in_contact[leg] = true;
    two.p_W_foot = feet;
    r.phases.push_back(two);
    t += s.two_leg_s;
    if (s.four_leg_s > 0.0 && i + 1 < 2 * s.cycles) {
      // The next pair touches down at its nominal foothold for the next diagonal phase.
      const std::array<std::size_t, 2> next = pair_a ? std::array<std::size_t, 2>{1, 2}
                                                     : std::array<std::size_t, 2>{0, 3};
      const Eigen::Vector2d c_next(s.speed_mps * ((i + 1) * step + 0.5 * s.two_leg_s), 0.0);
      for (std::size_t leg : next) feet[leg] = nominalFoot(s, leg, c_next);
      SupportPhase four;
      four.duration_s = s.four_leg_s;
      four.in_contact = {true, true, true, true};
      four.p_W_foot = feet;
      r.phases.push_back(four);
      t += s.four_leg_s;
    }
  }
  // Current COM: the point of the first diagonal nearest to the reference start (origin).
  const Eigen::Vector2d a = r.phases[0].p_W_foot[0].head<2>(), b = r.phases[0].p_W_foot[3].head<2>();
  const Eigen::Vector2d u = (b - a).normalized();
  r.p_W_com_xy = a + u * u.dot(-a);
  r.v_W_com_xy = Eigen::Vector2d(s.speed_mps, 0.0);
  r.a_W_com_xy.setZero();
  r.v_C_des_xy = Eigen::Vector2d(s.speed_mps, 0.0);
  r.com_height_m = s.com_height_m;
  r.terrain_c = s.ground_z_m;
  return r;
}

// Four feet at the nominal stance around `c`, for `phases` phases of `duration_s` each.
inline ZmpPlanRequest makeStanding(const Eigen::Vector2d& c, int phases, double duration_s) {
  ZmpPlanRequest r;
  TrotScenario s;
  SupportPhase ph;
  ph.duration_s = duration_s;
  ph.in_contact = {true, true, true, true};
  for (std::size_t leg = 0; leg < 4; ++leg) ph.p_W_foot[leg] = nominalFoot(s, leg, c);
  for (int k = 0; k < phases; ++k) r.phases.push_back(ph);
  r.p_W_com_xy = c;
  return r;
}

}  // namespace perceptive::test
