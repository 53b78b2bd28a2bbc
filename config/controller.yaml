# Locomotion controller parameters (loaded by perceptive::loadControllerConfig). SI units unless the key
# names one. Equation numbers refer to Jenelten et al., RA-L 2020.

control_rate_hz: 400.0        # Sec. VI: control and state estimation at 400 Hz
friction_coefficient: 0.6     # mu of the contact friction cones used by the WBC

# Whole-body controller tasks: PD gains per task axis (x, y, z) and task weights.
wbc:
  torso_position:
    kp: [100.0, 100.0, 200.0]   # [1/s^2]
    kd: [20.0, 20.0, 28.0]      # [1/s]
    weight: 1.0
  torso_orientation:
    kp: [200.0, 200.0, 100.0]   # [1/s^2]
    kd: [28.0, 28.0, 20.0]      # [1/s]
    weight: 1.0
  swing_foot:
    kp: [400.0, 400.0, 400.0]   # [1/s^2]
    kd: [40.0, 40.0, 40.0]      # [1/s]
    weight: 10.0
  force_regularization_weight: 1.0e-4
  min_normal_force_N: 5.0

# Joint impedance on top of the WBC torques, eq. (15); gains per joint type.
impedance:
  enabled: true
  kp: {HAA: 40.0, HFE: 40.0, KFE: 40.0}   # [N m/rad]
  kd: {HAA: 1.0, HFE: 1.0, KFE: 1.0}      # [N m s/rad]

# Swing trajectory: apex above the higher end point, clearance over h_obstacle along the path.
swing:
  apex_height_m: 0.10
  obstacle_clearance_m: 0.05
  touchdown_velocity_mps: 0.05   # downward foot speed at touch-down

# Torso and default leg configuration, eqs. (3)-(4).
torso:
  nominal_height_m: 0.52
  kappa: 0.5       # eq. (3), in [0, 1]; < 1 leans the robot back when climbing
  l_nom_m: 0.52    # eq. (3), nominal leg extension
  k_v: 0.1         # eq. (4), velocity feedback gain [s]

# ZMP-constrained COM planner.
zmp:
  horizon_s: 0.8             # one trot cycle
  support_margin_m: 0.02
  line_tolerance_m: 0.01     # band around two-foot (trot) support segments
  samples_per_phase: 5
  acceleration_weight: 1.0e-3
  path_weight: 1.0
  max_iterations: 100
  max_wall_time_s: 0.02
