#pragma once
/// \file
/// Periodic gait description (immutable data), loaded from config/gaits.yaml and consumed by the
/// contact schedule (paper Sec. V-A).
#include <array>
#include <string>

#include "perceptive/common/legs.hpp"

namespace perceptive {

/// One periodic gait. Phase runs over [0, 1) once per cycle; leg i lifts off at phase
/// `liftoff_phase[i]` and swings for `swing_fraction[i] * cycle_s` seconds, then stands until its
/// next lift-off. A leg with swing_fraction 0 never swings (standing).
struct GaitPattern {
  std::string name;                               ///< e.g. "trot"
  double cycle_s = 0.8;                           ///< stride period [s], > 0
  std::array<double, kNumLegs> liftoff_phase{};   ///< per leg (LF, RF, LH, RH), each in [0, 1)
  std::array<double, kNumLegs> swing_fraction{};  ///< per leg, each in [0, 1)
};

}  // namespace perceptive
