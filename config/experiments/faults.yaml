# Campaign file of apps/run_experiments (issue #15): injected faults on the steep stairs and the stair gap,
# the perceptive trot at 0.3 m/s with impedance on, each fault alone. Rows: the fault (simulator options,
# apps/sim_anymal: --drift-z, --cloud-drop, --map-latency, --depth-noise-scale, --push, --friction,
# --payload); columns: the scene. Same spread and seeds as config/experiments/paper.yaml, so the row "no
# fault" is that campaign's figure on these starts.
#   run_experiments config/experiments/faults.yaml --out /tmp/faults      (96 trials)
campaign: faults
spread: {x_m: 0.0, y_m: 0.15, yaw_deg: 10.0}
seed_base: 1
trial_timeout_s: 3600
tables:
  - name: faults
    title: "Injected faults (issue #15)"
    note: "Perceptive trot, 0.3 m/s, impedance on; each fault alone."
cells:
  - {name: none_stairs_steep_up, table: faults, row: "no fault", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6}
  - {name: none_stair_gap_up, table: faults, row: "no fault", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3}
  - {name: none_stair_gap_down, table: faults, row: "no fault", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3}
  - {name: drift_stairs_steep_up, table: faults, row: "odometry drift z 0.02 m/s", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --drift-z --sim-arg 0.02"}
  - {name: drift_stair_gap_up, table: faults, row: "odometry drift z 0.02 m/s", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --drift-z --sim-arg 0.02"}
  - {name: drift_stair_gap_down, table: faults, row: "odometry drift z 0.02 m/s", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --drift-z --sim-arg 0.02"}
  - {name: drop_stairs_steep_up, table: faults, row: "half the clouds dropped", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --cloud-drop --sim-arg 0.5"}
  - {name: drop_stair_gap_up, table: faults, row: "half the clouds dropped", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --cloud-drop --sim-arg 0.5"}
  - {name: drop_stair_gap_down, table: faults, row: "half the clouds dropped", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --cloud-drop --sim-arg 0.5"}
  - {name: late_stairs_steep_up, table: faults, row: "clouds late: map latency 0.15 s", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --map-latency --sim-arg 0.15"}
  - {name: late_stair_gap_up, table: faults, row: "clouds late: map latency 0.15 s", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --map-latency --sim-arg 0.15"}
  - {name: late_stair_gap_down, table: faults, row: "clouds late: map latency 0.15 s", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --map-latency --sim-arg 0.15"}
  - {name: noise_stairs_steep_up, table: faults, row: "depth noise x 3", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --depth-noise-scale --sim-arg 3"}
  - {name: noise_stair_gap_up, table: faults, row: "depth noise x 3", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --depth-noise-scale --sim-arg 3"}
  - {name: noise_stair_gap_down, table: faults, row: "depth noise x 3", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --depth-noise-scale --sim-arg 3"}
  - {name: push_stairs_steep_up, table: faults, row: "lateral pushes 80 N x 0.2 s at 4, 7, 10 s", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --push --sim-arg 4,0.2,0,80,0 --sim-arg --push --sim-arg 7,0.2,0,-80,0 --sim-arg --push --sim-arg 10,0.2,0,80,0"}
  - {name: push_stair_gap_up, table: faults, row: "lateral pushes 80 N x 0.2 s at 4, 7, 10 s", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --push --sim-arg 4,0.2,0,80,0 --sim-arg --push --sim-arg 7,0.2,0,-80,0 --sim-arg --push --sim-arg 10,0.2,0,80,0"}
  - {name: push_stair_gap_down, table: faults, row: "lateral pushes 80 N x 0.2 s at 4, 7, 10 s", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --push --sim-arg 4,0.2,0,80,0 --sim-arg --push --sim-arg 7,0.2,0,-80,0 --sim-arg --push --sim-arg 10,0.2,0,80,0"}
  - {name: mu04_stairs_steep_up, table: faults, row: "friction 0.4", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --friction --sim-arg 0.4"}
  - {name: mu04_stair_gap_up, table: faults, row: "friction 0.4", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --friction --sim-arg 0.4"}
  - {name: mu04_stair_gap_down, table: faults, row: "friction 0.4", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --friction --sim-arg 0.4"}
  - {name: payload_stairs_steep_up, table: faults, row: "10 kg payload at (0.15, 0.05, 0.10) m", column: "steep stairs up", scenario: stairs_steep_up, velocity: 0.3, trials: 6, args: "--sim-arg --payload --sim-arg 10,0.15,0.05,0.10"}
  - {name: payload_stair_gap_up, table: faults, row: "10 kg payload at (0.15, 0.05, 0.10) m", column: "stair gap up", scenario: stair_gap_up, velocity: 0.3, trials: 3, args: "--sim-arg --payload --sim-arg 10,0.15,0.05,0.10"}
  - {name: payload_stair_gap_down, table: faults, row: "10 kg payload at (0.15, 0.05, 0.10) m", column: "stair gap down", scenario: stair_gap_down, velocity: 0.3, trials: 3, args: "--sim-arg --payload --sim-arg 10,0.15,0.05,0.10"}
