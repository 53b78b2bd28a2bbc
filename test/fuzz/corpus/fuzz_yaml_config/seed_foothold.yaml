# Foothold batch search (loaded by perceptive::loadFootholdConfig). SI units unless the key names one.
# Equation numbers refer to Jenelten et al., RA-L 2020, Sec. IV.

search_radius_m: 0.35   # Sec. IV-B: circle about the nominal foothold

# Objective weights, Sec. IV-C, in the paper's descending order of weight.
weights:
  default_leg_configuration: 10.0   # eq. (2)
  foothold_score: 3.8               # eq. (5); a 0.17 m step's edge scores 0.85 (0.4 unscaled at 8.0): ~16 cm of eq. (2)
  push_over: 1.1                    # eq. (6)
  support_area: 1.0                 # eq. (7)
  previous_foothold: 0.5            # eq. (8)
  leg_over_extension: 0.1           # eq. (9)

# Foothold score, eq. (5): lambda_edges + lambda_slope + lambda_roughness must be 1.
score:
  lambda_edges: 0.4
  lambda_slope: 0.3
  lambda_roughness: 0.3
  window_radius_m: 0.07   # neighbourhood (2 cells) for the slope std. dev. and the means
  unobserved_score: 0.0   # a cell never measured (in-painted) scores at least this (0: off, the paper)
  scale_to_max_step_edge: true  # s_f / (eq. (5) at the edge of a max_step_height_m step), clamped: that edge = 1

max_step_height_m: 0.25    # h_max, eq. (10); also normalises the roughness term of eq. (5)
min_foot_distance_m: 0.10  # d_min, eq. (11)
k_o: 0.5                   # obstacle gain, eq. (14) [s/m]
# Scale of the vertical part of eq. (2)'s distances (1 = the paper's 3-D distance). The predicted thighs
# keep today's height while the torso follows the terrain, so with 1 the top of a 0.2 m step costs as
# much as a foothold 0.2 m short of it (include/perceptive/config/foothold_config.hpp).
dlc_vertical_scale: 0.0

# Optional constraints of the search (beyond the paper; its stated failure causes, Sec. VI-E), from the
# analytic leg IK at the predicted base pose of touch-down, and two checks of the map around a candidate.
# Off in the library's defaults (the paper); the pit and drop checks are on here (issue #13, 2026-12-24:
# with mapping.yaml's upper_bound, stair gap down 0/6 -> 5/6 and random_gaps 3/8 -> 8/8; docs/results.md).
constraints:
  reachability: false      # the candidate within the joint limits
  shank_clearance: false   # the knee-foot segment above the map ...
  shank_clearance_m: 0.03  # ... by this much (shank radius 0.0175 m + margin)
  shank_skip_m: 0.05       # the part next to the foot that is not checked
  collision_margin_m: 0.01 # with the URDF's shank collision capsules: clearance beyond their radius
  check_liftoff: false     # also at the predicted base pose of the lift-off that ends the stance
  pit_radius_m: 0.07       # pit check: no map cell within this radius higher than the candidate ... (0 = off)
  pit_depth_m: 0.03        # ... by more than this (a trench between beams, the foot of a riser)
  drop_radius_m: 0.04      # drop check: no map cell within this radius lower than the candidate ... (0 = off)
  drop_depth_m: 0.03       # ... by more than this (a cell straddling the top edge of a step or beam)
