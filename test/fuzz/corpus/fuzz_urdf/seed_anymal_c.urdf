<?xml version="1.0"?>
<!--
  ANYmal C for libperceptive, written from the public figures collected in
  /work/shared/anymal_c_parameters.md (source S1 = ANYbotics/anymal_c_simple_description, BSD-3-Clause,
  (c) 2020 ANYbotics AG). See models/anymal_c/README.md for where every number comes from.

  Conventions (parameters file §1.2 "simplified parameterisation"):
    * every joint origin has rpy = 0, so all link frames are parallel to the base frame at q = 0;
    * axes: HAA (1,0,0), HFE (0,1,0), KFE (0,1,0) for all legs; same q gives the same pose as S1;
    * link COM and inertia tensors (about the COM) are expressed in these unrotated link frames.
  Base frame: x forward, y left, z up, origin at the centre of the main body box. The base is floating
  (the consumer adds the free joint; MuJoCo convention q = [p_WB, quat_WB(w,x,y,z), 12 joints]).
  Feet: link <LEG>_FOOT (massless, fixed to the shank) is the foot point; its contact sphere
  (radius 0.03) is centred 0.0225 above it.

  Joint limits: effort 80 N m, velocity 7.5 rad/s (S1). HAA position limits per side (§3.1),
  HFE/KFE +-9.42478 rad (+-3 pi, S1).
  Joint dynamics NOT in this file (URDF keeps S1's zero damping/friction): the simulator model
  anymal_c.xml adds armature 0.01 kg m^2 (project choice; no public figure exists; the controller adds
  the same armature), damping 1.0 N m s/rad and frictionloss 0.1 N m (S2; unmodelled effects).
-->
<robot name="anymal_c">
  <!-- MuJoCo URDF-import options (urdfdom ignores this element): keep the massless FOOT links massless
       instead of inferring mass from the foot sphere, keep base and FOOT links as separate bodies, and
       drop visuals. -->
  <mujoco>
    <compiler angle="radian" inertiafromgeom="false" fusestatic="false" discardvisual="true"/>
  </mujoco>

  <material name="body"><color rgba="0.85 0.35 0.1 1"/></material>
  <material name="leg"><color rgba="0.25 0.25 0.25 1"/></material>
  <material name="foot"><color rgba="0.1 0.1 0.1 1"/></material>

  <!-- Floating base. One lumped inertial (S1 lumped, parameters file §2.2), COM in the base frame. -->
  <link name="base">
    <inertial>
      <origin xyz="-0.01779 -0.00018 0.0085" rpy="0 0 0"/>
      <mass value="26.37317"/>
      <inertia ixx="0.216712" ixy="0.008224" ixz="0.057933" iyy="1.785162" iyz="-0.001164" izz="1.833699"/>
    </inertial>
    <visual name="base_main">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_main">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
    </collision>
    <visual name="base_side_FL">
      <origin xyz="0.2175 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_side_FL">
      <origin xyz="0.2175 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual name="base_side_FR">
      <origin xyz="0.2175 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_side_FR">
      <origin xyz="0.2175 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual name="base_side_HL">
      <origin xyz="-0.2175 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_side_HL">
      <origin xyz="-0.2175 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual name="base_side_HR">
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_side_HR">
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual name="base_face_front">
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_front">
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual name="base_face_front_L">
      <origin xyz="0.4695 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_front_L">
      <origin xyz="0.4695 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual name="base_face_front_R">
      <origin xyz="0.4695 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_front_R">
      <origin xyz="0.4695 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual name="base_face_rear">
      <origin xyz="-0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_rear">
      <origin xyz="-0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual name="base_face_rear_L">
      <origin xyz="-0.4695 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_rear_L">
      <origin xyz="-0.4695 0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual name="base_face_rear_R">
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_face_rear_R">
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual name="base_lidar_cage">
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
      <material name="body"/>
    </visual>
    <collision name="base_lidar_cage">
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
    </collision>
  </link>

  <!-- ===== LF leg ===== -->
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.2999 0.104 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.05666 0.01739 -0.00046" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.003296" ixy="-4.5e-05" ixz="-9.8e-05" iyy="0.004938" iyz="0.000136" izz="0.005833"/>
    </inertial>
    <visual name="LF_hip_hfe_drive">
      <origin xyz="0.0599 0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_hip_hfe_drive">
      <origin xyz="0.0599 0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.0599 0.08381 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="-5e-05 0.03081 -0.2457" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029904" ixy="-4.4e-05" ixz="-9.4e-05" iyy="0.029564" iyz="0.004142" izz="0.004861"/>
    </inertial>
    <visual name="LF_thigh_hfe_flange">
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_thigh_hfe_flange">
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual name="LF_thigh_link">
      <origin xyz="0 0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_thigh_link">
      <origin xyz="0 0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual name="LF_thigh_kfe_drive">
      <origin xyz="0 0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_thigh_kfe_drive">
      <origin xyz="0 0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="0 0.1003 -0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.06125 0.00546 -0.08066" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.00881" ixy="5.4e-05" ixz="0.001819" iyy="0.010161" iyz="-2.3e-05" izz="0.00155"/>
    </inertial>
    <visual name="LF_shank_kfe_flange">
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_shank_kfe_flange">
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual name="LF_shank_link">
      <origin xyz="0.0575 0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_shank_link">
      <origin xyz="0.0575 0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
    </collision>
    <visual name="LF_shank_adapter">
      <origin xyz="0.08795 0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LF_shank_adapter">
      <origin xyz="0.08795 0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="LF_FOOT_FIXED" type="fixed">
    <parent link="LF_SHANK"/>
    <child link="LF_FOOT"/>
    <origin xyz="0.08795 0.01305 -0.33797" rpy="0 0 0"/>
  </joint>
  <!-- FOOT frame = the foot point used everywhere; massless (no inertial). Contact sphere r 0.03, centre 0.0225 above it. -->
  <link name="LF_FOOT">
    <visual name="LF_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot"/>
    </visual>
    <collision name="LF_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===== RF leg ===== -->
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.2999 -0.104 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.05676 -0.01739 -0.00046" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.003296" ixy="-4.5e-05" ixz="0.0001" iyy="0.00494" iyz="-0.000136" izz="0.005835"/>
    </inertial>
    <visual name="RF_hip_hfe_drive">
      <origin xyz="0.0599 -0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_hip_hfe_drive">
      <origin xyz="0.0599 -0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.0599 -0.08381 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="5e-05 -0.03081 -0.2457" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029904" ixy="-4.4e-05" ixz="0.000115" iyy="0.029564" iyz="-0.004142" izz="0.004861"/>
    </inertial>
    <visual name="RF_thigh_hfe_flange">
      <origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_thigh_hfe_flange">
      <origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual name="RF_thigh_link">
      <origin xyz="0 -0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_thigh_link">
      <origin xyz="0 -0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual name="RF_thigh_kfe_drive">
      <origin xyz="0 -0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_thigh_kfe_drive">
      <origin xyz="0 -0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="0 -0.1003 -0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.06125 -0.00546 -0.08066" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.00881" ixy="-5.4e-05" ixz="0.001819" iyy="0.010161" iyz="2.3e-05" izz="0.00155"/>
    </inertial>
    <visual name="RF_shank_kfe_flange">
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_shank_kfe_flange">
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual name="RF_shank_link">
      <origin xyz="0.0575 -0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_shank_link">
      <origin xyz="0.0575 -0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
    </collision>
    <visual name="RF_shank_adapter">
      <origin xyz="0.08795 -0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RF_shank_adapter">
      <origin xyz="0.08795 -0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="RF_FOOT_FIXED" type="fixed">
    <parent link="RF_SHANK"/>
    <child link="RF_FOOT"/>
    <origin xyz="0.08795 -0.01305 -0.33797" rpy="0 0 0"/>
  </joint>
  <!-- FOOT frame = the foot point used everywhere; massless (no inertial). Contact sphere r 0.03, centre 0.0225 above it. -->
  <link name="RF_FOOT">
    <visual name="RF_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot"/>
    </visual>
    <collision name="RF_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===== LH leg ===== -->
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.2999 0.104 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="-0.05676 0.01739 -0.00046" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.003296" ixy="-4.5e-05" ixz="-0.0001" iyy="0.00494" iyz="0.000136" izz="0.005835"/>
    </inertial>
    <visual name="LH_hip_hfe_drive">
      <origin xyz="-0.0599 0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_hip_hfe_drive">
      <origin xyz="-0.0599 0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="-0.0599 0.08381 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="-5e-05 0.03081 -0.2457" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029904" ixy="-4.4e-05" ixz="-0.000115" iyy="0.029564" iyz="0.004142" izz="0.004861"/>
    </inertial>
    <visual name="LH_thigh_hfe_flange">
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_thigh_hfe_flange">
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual name="LH_thigh_link">
      <origin xyz="0 0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_thigh_link">
      <origin xyz="0 0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual name="LH_thigh_kfe_drive">
      <origin xyz="0 0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_thigh_kfe_drive">
      <origin xyz="0 0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="0 0.1003 -0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="-0.06125 0.00546 -0.08066" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.00881" ixy="-5.4e-05" ixz="-0.001819" iyy="0.010161" iyz="-2.3e-05" izz="0.00155"/>
    </inertial>
    <visual name="LH_shank_kfe_flange">
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_shank_kfe_flange">
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual name="LH_shank_link">
      <origin xyz="-0.0575 0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_shank_link">
      <origin xyz="-0.0575 0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
    </collision>
    <visual name="LH_shank_adapter">
      <origin xyz="-0.08795 0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="LH_shank_adapter">
      <origin xyz="-0.08795 0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="LH_FOOT_FIXED" type="fixed">
    <parent link="LH_SHANK"/>
    <child link="LH_FOOT"/>
    <origin xyz="-0.08795 0.01305 -0.33797" rpy="0 0 0"/>
  </joint>
  <!-- FOOT frame = the foot point used everywhere; massless (no inertial). Contact sphere r 0.03, centre 0.0225 above it. -->
  <link name="LH_FOOT">
    <visual name="LH_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot"/>
    </visual>
    <collision name="LH_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===== RH leg ===== -->
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.2999 -0.104 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="-0.05666 -0.01739 -0.00046" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.003296" ixy="-4.5e-05" ixz="9.8e-05" iyy="0.004938" iyz="-0.000136" izz="0.005833"/>
    </inertial>
    <visual name="RH_hip_hfe_drive">
      <origin xyz="-0.0599 -0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_hip_hfe_drive">
      <origin xyz="-0.0599 -0.01381 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="-0.0599 -0.08381 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="5e-05 -0.03081 -0.2457" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029904" ixy="-4.4e-05" ixz="9.4e-05" iyy="0.029564" iyz="-0.004142" izz="0.004861"/>
    </inertial>
    <visual name="RH_thigh_hfe_flange">
      <origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_thigh_hfe_flange">
      <origin xyz="0 -0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual name="RH_thigh_link">
      <origin xyz="0 -0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_thigh_link">
      <origin xyz="0 -0.03 -0.1413135" rpy="0 0 0"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual name="RH_thigh_kfe_drive">
      <origin xyz="0 -0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_thigh_kfe_drive">
      <origin xyz="0 -0.0303 -0.285" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="0 -0.1003 -0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42478" upper="9.42478" effort="80" velocity="7.5"/>
    <!-- armature (reflected rotor inertia) 0.01 kg m^2: project choice, identical in anymal_c.xml -->
  </joint>
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="-0.06125 -0.00546 -0.08066" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.00881" ixy="5.4e-05" ixz="-0.001819" iyy="0.010161" iyz="2.3e-05" izz="0.00155"/>
    </inertial>
    <visual name="RH_shank_kfe_flange">
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_shank_kfe_flange">
      <origin xyz="0 -0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual name="RH_shank_link">
      <origin xyz="-0.0575 -0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_shank_link">
      <origin xyz="-0.0575 -0.02 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.04 0.0675"/></geometry>
    </collision>
    <visual name="RH_shank_adapter">
      <origin xyz="-0.08795 -0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="leg"/>
    </visual>
    <collision name="RH_shank_adapter">
      <origin xyz="-0.08795 -0.01305 -0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="RH_FOOT_FIXED" type="fixed">
    <parent link="RH_SHANK"/>
    <child link="RH_FOOT"/>
    <origin xyz="-0.08795 -0.01305 -0.33797" rpy="0 0 0"/>
  </joint>
  <!-- FOOT frame = the foot point used everywhere; massless (no inertial). Contact sphere r 0.03, centre 0.0225 above it. -->
  <link name="RH_FOOT">
    <visual name="RH_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="foot"/>
    </visual>
    <collision name="RH_foot">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
