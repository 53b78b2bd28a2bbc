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
  joint_damping_feedforward: true   # tau_ff += robot.yaml joint damping x qd_des (off: inverse dynamics without it) ...
  joint_damping_feedforward_downhill_only: true  # ... faded by the downhill weight: only where the plane falls along the heading (everywhere it cost the steep stairs up, docs/results.md); with the impedance on only (off: everywhere, the only damping compensation left)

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
  # Shaped swings next to mapped obstacles (perceptive only, locomotion.swing_clearance;
  # include/perceptive/gait/swing_clearance.hpp): the least shaped swing, between the nominal splines and
  # a "box" (rise, move at the apex, descend), whose foot stays clearance_m above the terrain within
  # window_m of it: lift first in front of a riser. Land-last shapes (stop moving, then descend past an
  # edge) are off: on blocks they dropped feet vertically onto footholds next to a block (6/8 vs 8/8 of
  # seeds 1-8 without them); set xy_end_min 0.8, apex_end_max 0.7 to allow them.
  path_clearance:
    clearance_m: 0.03            # foot's lowest point above nearby terrain
    window_m: 0.06               # terrain this close to the foot centre counts (foot radius 0.03 + 0.03)
    lateral_m: 0.03              # half-width of the sampled corridor (the foot radius)
    endpoint_tolerance_m: 0.02   # next to an end point, terrain this little above its ground is ground
    xy_begin_max: 0.2            # boxiest shape, fractions of the swing: horizontal motion from 0.2 ...
    xy_end_min: 1.0              # ... to the end (1.0: no land-last shapes; 0.8 allows them)
    apex_begin_min: 0.3          # apex reached at 0.3 ...
    apex_end_max: 0.4            # ... and left at the nominal apex (0.4: no hold; 0.7 with land-last)
    levels: 4                    # shapes per side between nominal and boxiest

# Torso and default leg configuration, eqs. (3)-(4).
torso:
  nominal_height_m: 0.52
  kappa: 0.3       # eq. (3), in [0, 1]; < 1 leans the robot back when climbing (paper Sec. VI-E: fewer knee collisions)
  kappa_downhill: 1.0  # eq. (3) where the plane falls along the heading: feet under the hips (0.3 put the COM over the front feet on the steep stairs down: docs/results.md)
  l_nom_m: 0.52    # eq. (3), nominal leg extension
  k_v: 0.1         # eq. (4), velocity feedback gain [s]
  max_leg_extension_m: 0.55   # lower the torso so no stance foot (nor early swing's lift-off point) is farther than this from its hip (0 = off)
  height_rate_mps: 0.5        # ... at most this fast
  downhill_height_gain_m: 0.08 # taller going down: + this x sin(downhill slope along the heading) (0: off, the paper)
  downhill_pitch_scale: 1.0   # torso pitch follows this fraction of the torso plane's downhill slope along the heading (1: the paper)
  downhill_full_slope_deg: 15.0 # the downhill-only blend and damping feed-forward fade in with the slope, fully from this slope on (0: no fade)
  torso_plane_swing_blend: true  # true: a swinging leg's torso-plane point slides from lift-off to its foothold with the swing phase (off: the paper, the foothold at once)
  torso_plane_swing_blend_downhill_only: true  # with the blend: only as much as the plane falls along the heading

# ZMP-constrained COM planner.
zmp:
  horizon_s: 0.8             # one trot cycle
  support_margin_m: 0.02
  line_tolerance_m: 0.01     # band around two-foot (trot) support segments
  samples_per_phase: 5
  acceleration_weight: 1.0e-3
  path_weight: 1.0
  max_iterations: 100
  max_wall_time_s: 0.02      # real-time deadline of one solve (the app's planner thread enforces it)
  lockstep_latency_ticks: 3  # lockstep: a plan requested at tick k is usable from tick k + 3: the real-time
                             # planner thread's measured latency (mean 2.56 ticks, median 2-3, max 8 over
                             # 4350 plans; docs/results.md); at most locomotion.plan_every_n_ticks

# The locomotion controller (perceptive::LocomotionController): start-up, plan hand-off, command
# smoothing, touch-down handling, swing shaping, safe state.
locomotion:
  gait: trot                     # name in config/gaits.yaml
  stand_up_duration_s: 1.0       # stand controller ramp after reset
  settle_duration_s: 0.5         # WBC standing before the gait may start
  plan_every_n_ticks: 8          # ZMP plan request period (8 ticks at 400 Hz = 50 Hz)
  max_plan_age_s: 0.3            # older plans are stale (fallback COM reference)
  max_map_age_s: 2.0             # an older map is not used: blind footholds and swings (0: never stale).
                                 # 2 s = 12 camera periods: the mapper is gone, not a few clouds late or
                                 # lost (0.5 s turned half-dropped clouds into blind steps on the stairs)
  max_plan_deviation_m: 0.15     # plans this far from the measured COM are rejected
  plan_merge_s: 0.005            # support-phase boundaries closer than this merge
  max_linear_acceleration_mps2: 1.0   # command smoothing
  max_yaw_acceleration_radps2: 2.0
  stop_threshold: 0.02           # |vx| + |vy| + |wz| below this stops the gait
  fallback_time_constant_s: 0.5  # fallback COM relaxes toward the stance centroid
  max_yaw_lead_rad: 0.3          # integrated yaw target kept this close to the measured yaw
  # Perceptive pipeline only; `--controller blind` turns both off (paper footnote 4: no map-dependent
  # tasks and no gait adaptation).
  terrain_normals: true          # friction cones along the terrain normal at each foot
  gait_adaptation: true          # eqs. (13)-(14): swing extension from the swing-over heights
  swing_clearance: true          # shaped swings next to mapped obstacles (swing.path_clearance)
  # Stance-reach speed limit: the commanded speed is lowered so that every stance foot is within this
  # of its hip (HFE) at its scheduled lift-off (0 = off). Eq. (14) lengthens the stance of the legs that
  # wait for an extended swing; at full speed the body would stretch them backwards.
  reach_limit_m: 0.55
  reach_limit_min_speed_mps: 0.05
  early_touchdown: true          # a measured contact late in the swing ends it
  early_touchdown_min_phase: 0.6
  late_touchdown: true           # keep swinging down when no contact at the scheduled touch-down
  late_touchdown_max_s: 0.1
  late_touchdown_speed_mps: 0.2
  late_touchdown_min_drop_m: 0.05 # ... only for a swing whose target is at least this far below its lift-off point (0: all)
  foot_point_height_m: 0.0075    # foot point above the surface in contact
  touchdown_penetration_m: 0.015 # the swing aims this far below the foothold
  blind_obstacle_height_m: 0.08  # no terrain: assumed obstacle above the higher swing end point
  swing_apex_fraction: 0.4       # apex time as a fraction of the swing
  kd_damping: 5.0                # damping gain of the safe command [N m s/rad]
