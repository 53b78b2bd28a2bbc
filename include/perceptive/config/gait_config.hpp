#pragma once
/// \file
/// Loader of the periodic gaits in config/gaits.yaml into perceptive::GaitPattern (gait/gait_pattern.hpp).
#include <string>
#include <vector>

#include "perceptive/gait/gait_pattern.hpp"

namespace perceptive {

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
