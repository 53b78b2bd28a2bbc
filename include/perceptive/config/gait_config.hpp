#pragma once
/// \file
/// Periodic gait description perceptive::GaitPattern (plain data) and its loader from config/gaits.yaml.
///
/// GaitPattern is defined here, in the config stage, because the loader fills it and config lies beneath
/// gait in the stage order (docs/architecture.md): config may not include gait. The gait stage consumes it
/// through gait/gait_pattern.hpp, which includes this header.
#include <array>
#include <string>
#include <vector>

#include "perceptive/common/legs.hpp"

namespace perceptive {

/// One periodic gait (immutable data), consumed by the contact schedule (paper Sec. V-A). Phase runs over
/// [0, 1) once per cycle; leg i lifts off at phase `liftoff_phase[i]` and swings for
/// `swing_fraction[i] * cycle_s` seconds, then stands until its next lift-off. A leg with
/// swing_fraction 0 never swings (standing).
struct GaitPattern {
  std::string name;                               ///< e.g. "trot"
  double cycle_s = 0.8;                           ///< stride period [s], > 0
  std::array<double, kNumLegs> liftoff_phase{};   ///< per leg (LF, RF, LH, RH), each in [0, 1)
  std::array<double, kNumLegs> swing_fraction{};  ///< per leg, each in [0, 1)
};

/// Loads a gait file of the layout
/// ```
/// trot:                 # gait name (unique: a repeated top-level key is an error)
///   cycle_s: 0.8
///   legs:
///     LF: {liftoff_phase: 0.0, swing_fraction: 0.45}
///     RF: {liftoff_phase: 0.5, swing_fraction: 0.45}
///     LH: {liftoff_phase: 0.5, swing_fraction: 0.45}
///     RH: {liftoff_phase: 0.0, swing_fraction: 0.45}
/// ```
/// Returns the gaits in file order (at least one). Each gait needs cycle_s > 0 [s] and all four legs,
/// keyed LF, RF, LH, RH, with liftoff_phase and swing_fraction each in [0, 1).
/// \throws ConfigError (see yaml_reader.hpp for the message format) if the file is missing or malformed,
///   a key is missing, of the wrong type, out of range or unknown; an unknown leg:
///   `<file>: key 'trot.legs.XX': unknown key (allowed: LF, RF, LH, RH)`; a repeated name:
///   `<file>: key 'trot': duplicate key (expected each key once per map)`; no gait at all:
///   `<file>: top level: expected at least one gait, got an empty map`.
std::vector<GaitPattern> loadGaits(const std::string& path);

}  // namespace perceptive
