# Simulation scenarios (loaded by perceptive::loadScenarios). SI units unless the key names one.
# A scene is either {mjcf: <file relative to the repository root>} or {generator: flat | slope | blocks | stairs |
# beams | parkour | random_stairs | random_steps | random_blocks | random_gaps, <parameters>}
# (include/perceptive/config/scenario_config.hpp documents each generator's keys). start: base position [m] and yaw [rad]; goal: base (x, y) [m]; command: twist in the
# control frame, vx, vy [m/s], wz [rad/s]. The standing base height is 0.54 m (config/robot.yaml), so the
# robot starts 2 cm above its stance. Each top-level key is a scenario name.

flat:
  scene: {generator: flat}
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 5.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 25.0

# A gentle 10 deg ramp up (rises 0.26 m over 1.5 m), a 1 m plateau, and the same ramp down.
slope:
  scene:
    generator: slope
    angle_deg: 10.0
    start_x_m: 1.0
    ramp_length_m: 1.5
    plateau_length_m: 1.0
    width_m: 3.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 6.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 30.0

# Small random blocks, 1 to 5 cm high, 0.2 m square, in x 1..4 m, y -1..1 m.
blocks:
  scene:
    generator: blocks
    seed: 42
    count: 40
    min_height_m: 0.01
    max_height_m: 0.05
    size_m: 0.2
    x_min_m: 1.0
    x_max_m: 4.0
    y_min_m: -1.0
    y_max_m: 1.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 5.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 25.0

# One 0.17 m step up (the paper's step height, Sec. VI) 1 m ahead, then a 2 m top floor.
step_up:
  scene:
    generator: stairs
    rise_m: 0.17
    steps: 1
    direction: up
    start_x_m: 1.0
    bottom_length_m: 0.0
    top_length_m: 2.0
    width_m: 3.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 2.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 20.0

# A staircase up: 4 risers of 0.17 m with 0.29 m treads (a common building stair) from x = 1 m, then a
# 1.5 m top floor 0.68 m high (x 1.87..3.37 m).
staircase:
  scene:
    generator: stairs
    rise_m: 0.17
    tread_m: 0.29
    steps: 4
    direction: up
    start_x_m: 1.0
    bottom_length_m: 0.0
    top_length_m: 1.5
    width_m: 3.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 2.6, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 30.0

# ---- Issue #13: the paper's scenes (Sec. VI). A `_down` trial starts on the top: z = top height + 0.56 m.

# Stair gap (Sec. VI-B, Fig. 5): 5 beams 0.12 m deep, each shifted 0.24 m along x and 0.05 m higher than the
# one before (tops 0.05 .. 0.25 m), solid down to the ground, 0.12 m gaps between them; the last beam is
# widened to a 2 m platform. Up: beams at x 1.00, 1.24, 1.48, 1.72, platform x 1.96..3.96 (0.25 m high).
stair_gap_up:
  scene:
    generator: beams
    count: 5
    depth_m: 0.12
    pitch_m: 0.24
    first_height_m: 0.05
    rise_m: 0.05
    platform_length_m: 2.0
    direction: up
    start_x_m: 1.0
    width_m: 3.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 3.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 30.0

# The mirror image: platform x 0..2 (0.25 m high), then beams 0.20, 0.15, 0.10, 0.05 m at x 2.12, 2.36,
# 2.60, 2.84 (0.12 m deep), then the ground; the robot starts on the platform.
stair_gap_down:
  scene: {generator: beams, count: 5, depth_m: 0.12, pitch_m: 0.24, first_height_m: 0.05, rise_m: 0.05,
          platform_length_m: 2.0, direction: down, start_x_m: 0.0, width_m: 3.0}
  start: {x: 1.0, y: 0.0, z: 0.81, yaw: 0.0}
  goal: {x: 4.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 30.0

# Stairways of Sec. VI-D: 12 steps of 0.29 m tread, 0.10 m (moderate) or 0.17 m (steep) rise. Up: risers at
# x = 1.0 + 0.29 k (k = 0..11, the last at 4.19 m), top floor x 4.19..6.19 (1.20 / 2.04 m high).
stairs_moderate_up:
  scene: {generator: stairs, rise_m: 0.10, tread_m: 0.29, steps: 12, direction: up, start_x_m: 1.0,
          bottom_length_m: 0.0, top_length_m: 2.0, width_m: 3.0}
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 5.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0

# Down: top floor x 0..2 (1.20 / 2.04 m high), risers at x = 2.0 + 0.29 k (the last at 5.19 m), the ground
# after.
stairs_moderate_down:
  scene: {generator: stairs, rise_m: 0.10, tread_m: 0.29, steps: 12, direction: down, start_x_m: 0.0,
          bottom_length_m: 0.0, top_length_m: 2.0, width_m: 3.0}
  start: {x: 1.0, y: 0.0, z: 1.76, yaw: 0.0}
  goal: {x: 6.2, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0

stairs_steep_up:
  scene: {generator: stairs, rise_m: 0.17, tread_m: 0.29, steps: 12, direction: up, start_x_m: 1.0,
          bottom_length_m: 0.0, top_length_m: 2.0, width_m: 3.0}
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 5.0, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0

stairs_steep_down:
  scene: {generator: stairs, rise_m: 0.17, tread_m: 0.29, steps: 12, direction: down, start_x_m: 0.0,
          bottom_length_m: 0.0, top_length_m: 2.0, width_m: 3.0}
  start: {x: 1.0, y: 0.0, z: 2.60, yaw: 0.0}
  goal: {x: 6.2, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0

# One 0.17 m step down: top floor x 0..2, the riser at x = 2 m, the ground after; the robot starts on top.
step_down:
  scene: {generator: stairs, steps: 1, rise_m: 0.17, direction: down, start_x_m: 0.0, bottom_length_m: 0.0,
          top_length_m: 2.0, width_m: 3.0}
  start: {x: 1.0, y: 0.0, z: 0.73, yaw: 0.0}
  goal: {x: 3.2, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 20.0

# Parkour (Sec. VI-C, Fig. 7): 3 x 5 loose bricks (0.22 x 0.11 x 0.065 m, 2 kg, friction 0.7; free bodies
# that move when stepped on) lying on the ground in x 1.0..2.05 on a 0.35 m grid; the 0.22 m platform
# (33 % of the leg length) x 2.8..4.0; a ramp from its top edge down to the ground at x 5.2 (10.4 deg).
parkour:
  scene:
    generator: parkour
    seed: 7
    bricks_x_m: 1.0
    brick_rows: 3
    brick_columns: 5
    brick_pitch_m: 0.35
    brick_jitter_m: 0.03
    brick_max_yaw_deg: 20.0
    brick_size_m: [0.22, 0.11, 0.065]
    brick_mass_kg: 2.0
    brick_friction: 0.7
    platform_x_m: 2.8
    platform_length_m: 1.2
    platform_height_m: 0.22
    slope_length_m: 1.2
    width_m: 3.0
  start: {x: 0.0, y: 0.0, z: 0.56, yaw: 0.0}
  goal: {x: 5.9, y: 0.0}
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 40.0

# ---- Issue #13: randomised families. `run_trial --scenario NAME --seed N` draws a new terrain per seed
# (std::mt19937_64 seeded with N; the same N always gives the same terrain on every machine; see
# drawScenario in scenario_config.hpp). Ranges are [lo, hi]. No start/goal keys: the robot starts
# approach_m before the obstacle's first edge (on the top floor for a flight down, on the entry platform
# for gaps), start_clearance_m (default 0.56) above the surface, and the goal is goal_past_m after its
# last edge, on flat ground.

# One flight: 4..12 steps, rise 0.08..0.18 m, tread 0.25..0.35 m, up or down (1/2 each); 2 m top floor.
random_stairs:
  scene:
    generator: random_stairs
    rise_m: [0.08, 0.18]
    tread_m: [0.25, 0.35]
    steps: [4, 12]
    direction: either
    floor_length_m: 2.0
    start_x_m: 1.0
    approach_m: 1.0
    goal_past_m: 0.8
    width_m: 3.0
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0

# One step up or down of 0.05..0.22 m.
random_steps:
  scene:
    generator: random_steps
    height_m: [0.05, 0.22]
    direction: either
    floor_length_m: 2.0
    start_x_m: 1.0
    approach_m: 1.0
    goal_past_m: 0.8
    width_m: 3.0
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 25.0

# A field 3 m long (x 1..4) and 2 m wide of 0.5 m cells, each with one block 0.3..0.5 m square-ish (x and y
# drawn apart), 0.02..0.12 m high, anywhere inside its cell: 6 x 4 = 24 blocks the robot must cross.
random_blocks:
  scene:
    generator: random_blocks
    size_m: [0.3, 0.5]
    height_m: [0.02, 0.12]
    cell_m: 0.5
    field_length_m: 3.0
    start_x_m: 1.0
    approach_m: 1.0
    goal_past_m: 1.0
    width_m: 2.0
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 35.0

# Entry platform x -1..1 of height H in 0.10..0.20 m, 4..8 beams 0.2..0.4 m deep (tops H +- 0.03 m) with
# gaps of 0.05..0.15 m down to the ground, then an exit platform 2 m long at H. With probability 1/2 each
# beam is a row of stepping stones 0.3..0.5 m wide (y) with 0.05..0.15 m gaps between them.
random_gaps:
  scene:
    generator: random_gaps
    gap_m: [0.05, 0.15]
    depth_m: [0.2, 0.4]
    height_m: [0.10, 0.20]
    height_jitter_m: 0.03
    count: [4, 8]
    stones_probability: 0.5
    stone_width_m: [0.3, 0.5]
    platform_length_m: 2.0
    start_x_m: -1.0
    approach_m: 1.0
    goal_past_m: 1.0
    width_m: 3.0
  command: {vx: 0.3, vy: 0.0, wz: 0.0}
  duration_s: 45.0
