# Simulation scenarios (loaded by perceptive::loadScenarios). SI units unless the key names one.
# A scene is either {mjcf: <file relative to the repository root>} or {generator: flat | slope | blocks | stairs,
# <parameters>}. start: base position [m] and yaw [rad]; goal: base (x, y) [m]; command: twist in the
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
