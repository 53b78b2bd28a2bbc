# Campaign file of apps/run_experiments (issue #14; layout: apps/run_experiments/campaign.hpp).
# The paper's Sec. VI experiments (Jenelten et al., RA-L 2020, Table I): the stair gap up and down at 0.3
# and 0.5 m/s (3 trials each, 12 in all), the stairs up and down, moderate and steep, impedance on and off
# (18 trials each at 0.3 m/s, 144 in all), and the blind trot on the stair gap and the stairs (3 trials each).
# Each trial starts from an offset of the scenario's start (lateral y in [-0.15, 0.15] m, evenly spread, and
# heading in [-10, 10] deg, a golden-ratio sequence) with its own seed (camera noise): seed_base + trial.
#   run_experiments config/experiments/paper.yaml --out /tmp/paper      (174 trials)
campaign: paper
spread: {x_m: 0.0, y_m: 0.15, yaw_deg: 10.0}
seed_base: 1
trial_timeout_s: 3600
tables:
  - name: stair_gap
    title: "Stair gap (Sec. VI-A)"
    note: "The paper: 12/12 over the four perceptive cells; the blind trot always fails."
  - name: stairs
    title: "Stairs (Table I)"
    note: "The paper, 18 trials per cell at 0.3 m/s: moderate 18/18 in every case; steep up 10/18 with impedance, 3/18 without; steep down 14/18 with, 12/18 without; the blind trot fails."
cells:
  - {name: stair_gap_up_0.3, table: stair_gap, row: "ascending, 0.3 m/s", column: perceptive,
     scenario: stair_gap_up, velocity: 0.3, trials: 3, paper: {success: 3, trials: 3}}
  - {name: stair_gap_up_0.5, table: stair_gap, row: "ascending, 0.5 m/s", column: perceptive,
     scenario: stair_gap_up, velocity: 0.5, trials: 3, paper: {success: 3, trials: 3}}
  - {name: stair_gap_down_0.3, table: stair_gap, row: "descending, 0.3 m/s", column: perceptive,
     scenario: stair_gap_down, velocity: 0.3, trials: 3, paper: {success: 3, trials: 3}}
  - {name: stair_gap_down_0.5, table: stair_gap, row: "descending, 0.5 m/s", column: perceptive,
     scenario: stair_gap_down, velocity: 0.5, trials: 3, paper: {success: 3, trials: 3}}
  - {name: stairs_moderate_up_imp_on, table: stairs, row: "moderate up", column: "impedance on",
     scenario: stairs_moderate_up, impedance: on, velocity: 0.3, trials: 18, paper: {success: 18, trials: 18}}
  - {name: stairs_moderate_up_imp_off, table: stairs, row: "moderate up", column: "impedance off",
     scenario: stairs_moderate_up, impedance: off, velocity: 0.3, trials: 18, paper: {success: 18, trials: 18}}
  - {name: stairs_moderate_down_imp_on, table: stairs, row: "moderate down", column: "impedance on",
     scenario: stairs_moderate_down, impedance: on, velocity: 0.3, trials: 18, paper: {success: 18, trials: 18}}
  - {name: stairs_moderate_down_imp_off, table: stairs, row: "moderate down", column: "impedance off",
     scenario: stairs_moderate_down, impedance: off, velocity: 0.3, trials: 18, paper: {success: 18, trials: 18}}
  - {name: stairs_steep_up_imp_on, table: stairs, row: "steep up", column: "impedance on",
     scenario: stairs_steep_up, impedance: on, velocity: 0.3, trials: 18, paper: {success: 10, trials: 18}}
  - {name: stairs_steep_up_imp_off, table: stairs, row: "steep up", column: "impedance off",
     scenario: stairs_steep_up, impedance: off, velocity: 0.3, trials: 18, paper: {success: 3, trials: 18}}
  - {name: stairs_steep_down_imp_on, table: stairs, row: "steep down", column: "impedance on",
     scenario: stairs_steep_down, impedance: on, velocity: 0.3, trials: 18, paper: {success: 14, trials: 18}}
  - {name: stairs_steep_down_imp_off, table: stairs, row: "steep down", column: "impedance off",
     scenario: stairs_steep_down, impedance: off, velocity: 0.3, trials: 18, paper: {success: 12, trials: 18}}
  - {name: stair_gap_up_blind, table: stair_gap, row: "ascending, 0.3 m/s", column: blind,
     scenario: stair_gap_up, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
  - {name: stair_gap_down_blind, table: stair_gap, row: "descending, 0.3 m/s", column: blind,
     scenario: stair_gap_down, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
  - {name: stairs_moderate_up_blind, table: stairs, row: "moderate up", column: blind,
     scenario: stairs_moderate_up, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
  - {name: stairs_moderate_down_blind, table: stairs, row: "moderate down", column: blind,
     scenario: stairs_moderate_down, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
  - {name: stairs_steep_up_blind, table: stairs, row: "steep up", column: blind,
     scenario: stairs_steep_up, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
  - {name: stairs_steep_down_blind, table: stairs, row: "steep down", column: blind,
     scenario: stairs_steep_down, controller: blind, velocity: 0.3, trials: 3, paper: {text: fails}}
