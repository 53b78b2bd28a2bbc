# Campaign file of apps/run_experiments (issue #14; layout: apps/run_experiments/campaign.hpp).
# A tiny campaign for CI and smoke runs: four short lockstep trials (2 cells x 2), seconds on two cores.
# The blind trot on flat ground without the camera (4 s: the goal 0.7 m ahead comes within the 0.3 m goal
# radius after about 3.2 s), and the perceptive trot towards the step down with a 212x120 camera (fast
# enough under ASan), which does not reach the step in 3 s. RunExperimentsIntegrationTest runs it as two
# GNU parallel shards and merges them.
#   run_experiments config/experiments/ci.yaml --out /tmp/ci
campaign: ci
spread: {x_m: 0.0, y_m: 0.1, yaw_deg: 5.0}
seed_base: 1
trial_timeout_s: 600
tables:
  - name: ci
    title: "CI smoke campaign"
    note: "Short trials (3–4 s simulated): they check the machinery, not the controller."
cells:
  - {name: flat_blind, table: ci, row: flat, column: blind, scenario: flat, controller: blind, velocity: 0.3,
     duration_s: 4.0, trials: 2, args: "--goal 0.7,0 --sim-arg --camera --sim-arg off"}
  - {name: step_down, table: ci, row: step down, column: perceptive, scenario: step_down, velocity: 0.3,
     duration_s: 3.0, trials: 2,
     args: "--sim-arg --camera-width --sim-arg 212 --sim-arg --camera-height --sim-arg 120"}
