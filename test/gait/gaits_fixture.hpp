#pragma once
// Gait patterns used by the gait tests, constructed directly (the YAML loader lives in config/).
#include "perceptive/gait/gait_pattern.hpp"

namespace perceptive::test {

inline GaitPattern makeGait(const char* name, double cycle_s, std::array<double, kNumLegs> liftoff,
                            std::array<double, kNumLegs> swing) {
  GaitPattern g;
  g.name = name;
  g.cycle_s = cycle_s;
  g.liftoff_phase = liftoff;
  g.swing_fraction = swing;
  return g;
}

// Order of the arrays: LF, RF, LH, RH.
inline GaitPattern standGait() { return makeGait("stand", 1.0, {0, 0, 0, 0}, {0, 0, 0, 0}); }
// Static walk LF -> RH -> RF -> LH, one leg at a time.
inline GaitPattern walkGait() {
  return makeGait("static_walk", 1.2, {0.0, 0.5, 0.75, 0.25}, {0.25, 0.25, 0.25, 0.25});
}
// Trot (the paper's gait): diagonal pairs LF+RH and RF+LH half a cycle apart.
inline GaitPattern trotGait() {
  return makeGait("trot", 0.8, {0.0, 0.5, 0.5, 0.0}, {0.5, 0.5, 0.5, 0.5});
}
// Pace: lateral pairs LF+LH and RF+RH half a cycle apart.
inline GaitPattern paceGait() {
  return makeGait("pace", 0.6, {0.0, 0.5, 0.0, 0.5}, {0.5, 0.5, 0.5, 0.5});
}

}  // namespace perceptive::test
