# Periodic gaits (loaded by perceptive::loadGaits into perceptive::GaitPattern). Phase runs over [0, 1)
# once per cycle; a leg lifts off at liftoff_phase and swings for swing_fraction * cycle_s seconds.
# swing_fraction 0 means the leg never swings. Legs: LF, RF, LH, RH. Each top-level key is a gait name.

# All four feet down.
stand:
  cycle_s: 1.0
  legs:
    LF: {liftoff_phase: 0.0, swing_fraction: 0.0}
    RF: {liftoff_phase: 0.0, swing_fraction: 0.0}
    LH: {liftoff_phase: 0.0, swing_fraction: 0.0}
    RH: {liftoff_phase: 0.0, swing_fraction: 0.0}

# Statically stable crawl, one leg at a time in the order LH, LF, RH, RF (three feet always down).
static_walk:
  cycle_s: 2.0
  legs:
    LH: {liftoff_phase: 0.0,  swing_fraction: 0.25}
    LF: {liftoff_phase: 0.25, swing_fraction: 0.25}
    RH: {liftoff_phase: 0.5,  swing_fraction: 0.25}
    RF: {liftoff_phase: 0.75, swing_fraction: 0.25}

# The paper's gait: diagonal pairs LF+RH and RF+LH half a cycle apart, short four-foot phases between.
trot:
  cycle_s: 0.8
  legs:
    LF: {liftoff_phase: 0.0, swing_fraction: 0.45}
    RF: {liftoff_phase: 0.5, swing_fraction: 0.45}
    LH: {liftoff_phase: 0.5, swing_fraction: 0.45}
    RH: {liftoff_phase: 0.0, swing_fraction: 0.45}

# Lateral pairs LF+LH and RF+RH half a cycle apart.
pace:
  cycle_s: 0.6
  legs:
    LF: {liftoff_phase: 0.0, swing_fraction: 0.45}
    RF: {liftoff_phase: 0.5, swing_fraction: 0.45}
    LH: {liftoff_phase: 0.0, swing_fraction: 0.45}
    RH: {liftoff_phase: 0.5, swing_fraction: 0.45}
