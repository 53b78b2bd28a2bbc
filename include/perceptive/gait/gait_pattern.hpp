#pragma once
/// \file
/// Periodic gait description perceptive::GaitPattern, loaded from config/gaits.yaml and consumed by the
/// contact schedule (paper Sec. V-A).
///
/// The struct itself is plain data defined in config/gait_config.hpp (the config stage, beneath gait,
/// fills it and may not include gait); this header keeps `#include "perceptive/gait/gait_pattern.hpp"`
/// working for the gait stage and its users. Its validation, validateGaitPattern(), is declared with the
/// contact schedule (gait/contact_schedule.hpp).
#include "perceptive/config/gait_config.hpp"
