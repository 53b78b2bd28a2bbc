# Campaign file of apps/run_experiments (issue #14; layout: apps/run_experiments/campaign.hpp).
# The random scene families of issue #13 (config/scenarios.yaml: terrain, start and goal drawn from the
# seed), 20 seeds each (seeds 1..20), the perceptive trot at the families' command (0.3 m/s). The paper has
# no figure for them. Start offsets as in paper.yaml.
#   run_experiments config/experiments/random.yaml --out /tmp/random      (80 trials)
campaign: random
spread: {x_m: 0.0, y_m: 0.15, yaw_deg: 10.0}
seed_base: 1
trial_timeout_s: 3600
tables:
  - name: random
    title: "Random scene families (issue #13)"
    note: "Terrain, start and goal drawn from the trial's seed (1..20)."
cells:
  - {name: random_stairs, table: random, row: random_stairs, column: perceptive, scenario: random_stairs, trials: 20}
  - {name: random_blocks, table: random, row: random_blocks, column: perceptive, scenario: random_blocks, trials: 20}
  - {name: random_steps, table: random, row: random_steps, column: perceptive, scenario: random_steps, trials: 20}
  - {name: random_gaps, table: random, row: random_gaps, column: perceptive, scenario: random_gaps, trials: 20}
