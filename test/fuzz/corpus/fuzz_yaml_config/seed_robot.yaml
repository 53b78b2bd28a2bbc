# ANYmal C robot parameters (loaded by perceptive::loadRobotConfig). SI units unless the key names one.
# Sources: /work/shared/anymal_c_parameters.md (S1 = ANYbotics URDF).

# Robot description, relative to the repository root.
urdf: models/anymal_c/anymal_c.urdf

# Reflected rotor inertia per joint type [kg m^2]. No public figure exists; 0.01 is the project's choice
# and must equal the armature of models/anymal_c/anymal_c.xml.
armature_kgm2: {HAA: 0.01, HFE: 0.01, KFE: 0.01}
# Viscous joint damping of the actuators (anymal_c_parameters.md S2; the MJCF's joint damping).
joint_damping_Nms_per_rad: {HAA: 1.0, HFE: 1.0, KFE: 1.0}

# ANYdrive limits (S1 URDF, S5).
torque_limit_Nm: 80.0
velocity_limit_rad_s: 7.5

# Standing joint angles [rad]; left and right legs share them. "X" stance: front knees point back,
# hind knees forward.
standing_pose_rad:
  front: {HAA: 0.0, HFE: 0.6, KFE: -0.9}
  hind:  {HAA: 0.0, HFE: -0.6, KFE: 0.9}

# Base height at which the foot spheres touch flat ground in the standing pose (derived: 0.5406 m).
nominal_base_height_m: 0.54
