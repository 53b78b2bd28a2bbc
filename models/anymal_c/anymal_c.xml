<!--
  ANYmal C simulator model (MuJoCo 2.2 MJCF) for libperceptive: the same robot as anymal_c.urdf, with the
  same frames, inertials (numbers identical to the URDF) and limits, plus simulator-only items: torque
  motors, joint armature/damping/friction, foot contact parameters, depth camera, IMU, standing keyframe.
  Numbers: /work/shared/anymal_c_parameters.md (S1 ANYbotics URDF, S2 MuJoCo Menagerie; both BSD-3-Clause);
  see README.md. Robot only, no floor: include it in a terrain scene (see scene_flat.xml).
-->
<mujoco model="anymal_c">
  <compiler angle="radian" autolimits="true"/>
  <!-- 1 ms step. Euler: MuJoCo's default; it already integrates joint damping implicitly, and with pure
       torque motors there are no actuator velocity terms that would need the "implicit" integrator. -->
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="100"/>
  <visual>
    <quality offsamples="0"/>
    <global offwidth="848" offheight="480"/>
  </visual>

  <default>
    <default class="anymal">
      <!-- Joint effects the controller does not model ("unmodelled" joint dynamics of the simulator):
           damping 1.0 N m s/rad and frictionloss 0.1 N m (S2). Armature 0.01 kg m^2 is a project choice
           (no public rotor-inertia figure); the controller adds the same armature. -->
      <joint type="hinge" damping="1.0" frictionloss="0.1" armature="0.01"/>
      <motor gear="1" ctrllimited="true" ctrlrange="-80 80"/>
      <site group="5" size="0.01" rgba="1 0 0 1"/>
      <default class="haa_left">
        <joint axis="1 0 0" range="-0.72 0.49"/>
      </default>
      <default class="haa_right">
        <joint axis="1 0 0" range="-0.49 0.72"/>
      </default>
      <default class="hfe_kfe">
        <joint axis="0 1 0" range="-9.42478 9.42478"/>
      </default>
      <!-- Robot geoms: group 3 = collision (hidden by default), group 2 = visual only. Terrain should use
           groups 0-1, so a depth renderer that hides groups 2 and 3 sees terrain only (the depth camera
           sits inside the front face box). -->
      <default class="collision">
        <geom group="3" contype="1" conaffinity="1" condim="3"/>
        <default class="foot">
          <!-- Foot friction (S2) wins over the terrain's through priority 1. condim 3: point contact
               with a friction cone, as the controller assumes. Contact softness: MuJoCo defaults
               (solref 0.02 1, solimp 0.9 0.95 0.001), ~1 mm penetration when standing. S2's rubber-like
               solimp (0.015 1 0.03) lets the standing robot sink ~17 mm, which would bias foot-point
               heights against the terrain. -->
          <geom type="sphere" size="0.03" condim="3" priority="1" friction="0.8 0.02 0.01"/>
        </default>
      </default>
      <default class="visual_body">
        <geom group="2" contype="0" conaffinity="0" rgba="0.85 0.35 0.1 1"/>
      </default>
      <default class="visual_leg">
        <geom group="2" contype="0" conaffinity="0" rgba="0.25 0.25 0.25 1"/>
      </default>
      <default class="visual_foot">
        <geom group="2" contype="0" conaffinity="0" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- qpos0 puts the zero-joint robot with its feet 9.5 mm above z = 0; use keyframe "standing". -->
    <body name="base" pos="0 0 0.64" childclass="anymal">
      <freejoint name="base_free"/>
      <inertial pos="-0.01779 -0.00018 0.0085" mass="26.37317" fullinertia="0.216712 1.785162 1.833699 0.008224 0.057933 -0.001164"/>
      <geom name="base_main" class="collision" type="box" size="0.29 0.07 0.09" pos="0 0 0"/>
      <geom name="base_side_FL" class="collision" type="cylinder" size="0.09 0.0725" pos="0.2175 0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_FR" class="collision" type="cylinder" size="0.09 0.0725" pos="0.2175 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_HL" class="collision" type="cylinder" size="0.09 0.0725" pos="-0.2175 0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_HR" class="collision" type="cylinder" size="0.09 0.0725" pos="-0.2175 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_front" class="collision" type="box" size="0.055 0.07 0.09" pos="0.4695 0 0"/>
      <geom name="base_face_front_L" class="collision" type="cylinder" size="0.09 0.055" pos="0.4695 0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_front_R" class="collision" type="cylinder" size="0.09 0.055" pos="0.4695 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_rear" class="collision" type="box" size="0.055 0.07 0.09" pos="-0.4695 0 0"/>
      <geom name="base_face_rear_L" class="collision" type="cylinder" size="0.09 0.055" pos="-0.4695 0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_rear_R" class="collision" type="cylinder" size="0.09 0.055" pos="-0.4695 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_lidar_cage" class="collision" type="cylinder" size="0.07 0.06" pos="-0.364 0 0.1335"/>
      <geom name="base_main_visual" class="visual_body" type="box" size="0.29 0.07 0.09" pos="0 0 0"/>
      <geom name="base_side_FL_visual" class="visual_body" type="cylinder" size="0.09 0.0725" pos="0.2175 0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_FR_visual" class="visual_body" type="cylinder" size="0.09 0.0725" pos="0.2175 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_HL_visual" class="visual_body" type="cylinder" size="0.09 0.0725" pos="-0.2175 0.07 0" zaxis="1 0 0"/>
      <geom name="base_side_HR_visual" class="visual_body" type="cylinder" size="0.09 0.0725" pos="-0.2175 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_front_visual" class="visual_body" type="box" size="0.055 0.07 0.09" pos="0.4695 0 0"/>
      <geom name="base_face_front_L_visual" class="visual_body" type="cylinder" size="0.09 0.055" pos="0.4695 0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_front_R_visual" class="visual_body" type="cylinder" size="0.09 0.055" pos="0.4695 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_rear_visual" class="visual_body" type="box" size="0.055 0.07 0.09" pos="-0.4695 0 0"/>
      <geom name="base_face_rear_L_visual" class="visual_body" type="cylinder" size="0.09 0.055" pos="-0.4695 0.07 0" zaxis="1 0 0"/>
      <geom name="base_face_rear_R_visual" class="visual_body" type="cylinder" size="0.09 0.055" pos="-0.4695 -0.07 0" zaxis="1 0 0"/>
      <geom name="base_lidar_cage_visual" class="visual_body" type="cylinder" size="0.07 0.06" pos="-0.364 0 0.1335"/>
      <!-- IMU position (S1); the site is base-aligned (the physical IMU is yawed +90 deg). -->
      <site name="imu" pos="0.2488 0.00835 0.04628"/>
      <!-- Front depth camera (RealSense D435), S1 left-imager reference frame, pitched 30 deg down.
           MuJoCo cameras look along their -z with +y up: x = (0,-1,0), y = (sin 30, 0, cos 30).
           fovy 58 = D435 depth vertical field of view. The site has the same frame. -->
      <camera name="depth_camera" pos="0.48373 0.0175 -0.04195" xyaxes="0 -1 0 0.5 0 0.8660254037844386" fovy="58"/>
      <site name="depth_camera" pos="0.48373 0.0175 -0.04195" xyaxes="0 -1 0 0.5 0 0.8660254037844386"/>
      <body name="LF_HIP" pos="0.2999 0.104 0">
        <inertial pos="0.05666 0.01739 -0.00046" mass="2.781" fullinertia="0.003296 0.004938 0.005833 -4.5e-05 -9.8e-05 0.000136"/>
        <joint name="LF_HAA" class="haa_left"/>
        <geom name="LF_hip_hfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 0.01381 0" zaxis="0 1 0"/>
        <geom name="LF_hip_hfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0.0599 0.01381 0" zaxis="0 1 0"/>
        <body name="LF_THIGH" pos="0.0599 0.08381 0">
          <inertial pos="-5e-05 0.03081 -0.2457" mass="3.071" fullinertia="0.029904 0.029564 0.004861 -4.4e-05 -9.4e-05 0.004142"/>
          <joint name="LF_HFE" class="hfe_kfe"/>
          <geom name="LF_thigh_hfe_flange" class="collision" type="cylinder" size="0.065 0.04" pos="0 0.04 0" zaxis="0 1 0"/>
          <geom name="LF_thigh_link" class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0 0.03 -0.1413135"/>
          <geom name="LF_thigh_kfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0 0.0303 -0.285" zaxis="0 1 0"/>
          <geom name="LF_thigh_hfe_flange_visual" class="visual_leg" type="cylinder" size="0.065 0.04" pos="0 0.04 0" zaxis="0 1 0"/>
          <geom name="LF_thigh_link_visual" class="visual_leg" type="box" size="0.0375 0.03 0.1413135" pos="0 0.03 -0.1413135"/>
          <geom name="LF_thigh_kfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0 0.0303 -0.285" zaxis="0 1 0"/>
          <body name="LF_SHANK" pos="0 0.1003 -0.285">
            <inertial pos="0.06125 0.00546 -0.08066" mass="0.58842" fullinertia="0.00881 0.010161 0.00155 5.4e-05 0.001819 -2.3e-05"/>
            <joint name="LF_KFE" class="hfe_kfe"/>
            <geom name="LF_shank_kfe_flange" class="collision" type="cylinder" size="0.06 0.02" pos="0 0.02 0" zaxis="0 1 0"/>
            <geom name="LF_shank_link" class="collision" type="box" size="0.0575 0.02 0.03375" pos="0.0575 0.02 0"/>
            <geom name="LF_shank_adapter" class="collision" type="cylinder" size="0.0175 0.141252" pos="0.08795 0.01305 -0.168985"/>
            <geom name="LF_shank_kfe_flange_visual" class="visual_leg" type="cylinder" size="0.06 0.02" pos="0 0.02 0" zaxis="0 1 0"/>
            <geom name="LF_shank_link_visual" class="visual_leg" type="box" size="0.0575 0.02 0.03375" pos="0.0575 0.02 0"/>
            <geom name="LF_shank_adapter_visual" class="visual_leg" type="cylinder" size="0.0175 0.141252" pos="0.08795 0.01305 -0.168985"/>
            <site name="LF_FOOT" pos="0.08795 0.01305 -0.33797"/>
            <geom name="LF_foot" class="foot" pos="0.08795 0.01305 -0.31547"/>
            <geom name="LF_foot_visual" class="visual_foot" type="sphere" size="0.03" pos="0.08795 0.01305 -0.31547"/>
          </body>
        </body>
      </body>
      <body name="RF_HIP" pos="0.2999 -0.104 0">
        <inertial pos="0.05676 -0.01739 -0.00046" mass="2.781" fullinertia="0.003296 0.00494 0.005835 -4.5e-05 0.0001 -0.000136"/>
        <joint name="RF_HAA" class="haa_right"/>
        <geom name="RF_hip_hfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 -0.01381 0" zaxis="0 1 0"/>
        <geom name="RF_hip_hfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0.0599 -0.01381 0" zaxis="0 1 0"/>
        <body name="RF_THIGH" pos="0.0599 -0.08381 0">
          <inertial pos="5e-05 -0.03081 -0.2457" mass="3.071" fullinertia="0.029904 0.029564 0.004861 -4.4e-05 0.000115 -0.004142"/>
          <joint name="RF_HFE" class="hfe_kfe"/>
          <geom name="RF_thigh_hfe_flange" class="collision" type="cylinder" size="0.065 0.04" pos="0 -0.04 0" zaxis="0 1 0"/>
          <geom name="RF_thigh_link" class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0 -0.03 -0.1413135"/>
          <geom name="RF_thigh_kfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0 -0.0303 -0.285" zaxis="0 1 0"/>
          <geom name="RF_thigh_hfe_flange_visual" class="visual_leg" type="cylinder" size="0.065 0.04" pos="0 -0.04 0" zaxis="0 1 0"/>
          <geom name="RF_thigh_link_visual" class="visual_leg" type="box" size="0.0375 0.03 0.1413135" pos="0 -0.03 -0.1413135"/>
          <geom name="RF_thigh_kfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0 -0.0303 -0.285" zaxis="0 1 0"/>
          <body name="RF_SHANK" pos="0 -0.1003 -0.285">
            <inertial pos="0.06125 -0.00546 -0.08066" mass="0.58842" fullinertia="0.00881 0.010161 0.00155 -5.4e-05 0.001819 2.3e-05"/>
            <joint name="RF_KFE" class="hfe_kfe"/>
            <geom name="RF_shank_kfe_flange" class="collision" type="cylinder" size="0.06 0.02" pos="0 -0.02 0" zaxis="0 1 0"/>
            <geom name="RF_shank_link" class="collision" type="box" size="0.0575 0.02 0.03375" pos="0.0575 -0.02 0"/>
            <geom name="RF_shank_adapter" class="collision" type="cylinder" size="0.0175 0.141252" pos="0.08795 -0.01305 -0.168985"/>
            <geom name="RF_shank_kfe_flange_visual" class="visual_leg" type="cylinder" size="0.06 0.02" pos="0 -0.02 0" zaxis="0 1 0"/>
            <geom name="RF_shank_link_visual" class="visual_leg" type="box" size="0.0575 0.02 0.03375" pos="0.0575 -0.02 0"/>
            <geom name="RF_shank_adapter_visual" class="visual_leg" type="cylinder" size="0.0175 0.141252" pos="0.08795 -0.01305 -0.168985"/>
            <site name="RF_FOOT" pos="0.08795 -0.01305 -0.33797"/>
            <geom name="RF_foot" class="foot" pos="0.08795 -0.01305 -0.31547"/>
            <geom name="RF_foot_visual" class="visual_foot" type="sphere" size="0.03" pos="0.08795 -0.01305 -0.31547"/>
          </body>
        </body>
      </body>
      <body name="LH_HIP" pos="-0.2999 0.104 0">
        <inertial pos="-0.05676 0.01739 -0.00046" mass="2.781" fullinertia="0.003296 0.00494 0.005835 -4.5e-05 -0.0001 0.000136"/>
        <joint name="LH_HAA" class="haa_left"/>
        <geom name="LH_hip_hfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="-0.0599 0.01381 0" zaxis="0 1 0"/>
        <geom name="LH_hip_hfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="-0.0599 0.01381 0" zaxis="0 1 0"/>
        <body name="LH_THIGH" pos="-0.0599 0.08381 0">
          <inertial pos="-5e-05 0.03081 -0.2457" mass="3.071" fullinertia="0.029904 0.029564 0.004861 -4.4e-05 -0.000115 0.004142"/>
          <joint name="LH_HFE" class="hfe_kfe"/>
          <geom name="LH_thigh_hfe_flange" class="collision" type="cylinder" size="0.065 0.04" pos="0 0.04 0" zaxis="0 1 0"/>
          <geom name="LH_thigh_link" class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0 0.03 -0.1413135"/>
          <geom name="LH_thigh_kfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0 0.0303 -0.285" zaxis="0 1 0"/>
          <geom name="LH_thigh_hfe_flange_visual" class="visual_leg" type="cylinder" size="0.065 0.04" pos="0 0.04 0" zaxis="0 1 0"/>
          <geom name="LH_thigh_link_visual" class="visual_leg" type="box" size="0.0375 0.03 0.1413135" pos="0 0.03 -0.1413135"/>
          <geom name="LH_thigh_kfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0 0.0303 -0.285" zaxis="0 1 0"/>
          <body name="LH_SHANK" pos="0 0.1003 -0.285">
            <inertial pos="-0.06125 0.00546 -0.08066" mass="0.58842" fullinertia="0.00881 0.010161 0.00155 -5.4e-05 -0.001819 -2.3e-05"/>
            <joint name="LH_KFE" class="hfe_kfe"/>
            <geom name="LH_shank_kfe_flange" class="collision" type="cylinder" size="0.06 0.02" pos="0 0.02 0" zaxis="0 1 0"/>
            <geom name="LH_shank_link" class="collision" type="box" size="0.0575 0.02 0.03375" pos="-0.0575 0.02 0"/>
            <geom name="LH_shank_adapter" class="collision" type="cylinder" size="0.0175 0.141252" pos="-0.08795 0.01305 -0.168985"/>
            <geom name="LH_shank_kfe_flange_visual" class="visual_leg" type="cylinder" size="0.06 0.02" pos="0 0.02 0" zaxis="0 1 0"/>
            <geom name="LH_shank_link_visual" class="visual_leg" type="box" size="0.0575 0.02 0.03375" pos="-0.0575 0.02 0"/>
            <geom name="LH_shank_adapter_visual" class="visual_leg" type="cylinder" size="0.0175 0.141252" pos="-0.08795 0.01305 -0.168985"/>
            <site name="LH_FOOT" pos="-0.08795 0.01305 -0.33797"/>
            <geom name="LH_foot" class="foot" pos="-0.08795 0.01305 -0.31547"/>
            <geom name="LH_foot_visual" class="visual_foot" type="sphere" size="0.03" pos="-0.08795 0.01305 -0.31547"/>
          </body>
        </body>
      </body>
      <body name="RH_HIP" pos="-0.2999 -0.104 0">
        <inertial pos="-0.05666 -0.01739 -0.00046" mass="2.781" fullinertia="0.003296 0.004938 0.005833 -4.5e-05 9.8e-05 -0.000136"/>
        <joint name="RH_HAA" class="haa_right"/>
        <geom name="RH_hip_hfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="-0.0599 -0.01381 0" zaxis="0 1 0"/>
        <geom name="RH_hip_hfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="-0.0599 -0.01381 0" zaxis="0 1 0"/>
        <body name="RH_THIGH" pos="-0.0599 -0.08381 0">
          <inertial pos="5e-05 -0.03081 -0.2457" mass="3.071" fullinertia="0.029904 0.029564 0.004861 -4.4e-05 9.4e-05 -0.004142"/>
          <joint name="RH_HFE" class="hfe_kfe"/>
          <geom name="RH_thigh_hfe_flange" class="collision" type="cylinder" size="0.065 0.04" pos="0 -0.04 0" zaxis="0 1 0"/>
          <geom name="RH_thigh_link" class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0 -0.03 -0.1413135"/>
          <geom name="RH_thigh_kfe_drive" class="collision" type="cylinder" size="0.05 0.07" pos="0 -0.0303 -0.285" zaxis="0 1 0"/>
          <geom name="RH_thigh_hfe_flange_visual" class="visual_leg" type="cylinder" size="0.065 0.04" pos="0 -0.04 0" zaxis="0 1 0"/>
          <geom name="RH_thigh_link_visual" class="visual_leg" type="box" size="0.0375 0.03 0.1413135" pos="0 -0.03 -0.1413135"/>
          <geom name="RH_thigh_kfe_drive_visual" class="visual_leg" type="cylinder" size="0.05 0.07" pos="0 -0.0303 -0.285" zaxis="0 1 0"/>
          <body name="RH_SHANK" pos="0 -0.1003 -0.285">
            <inertial pos="-0.06125 -0.00546 -0.08066" mass="0.58842" fullinertia="0.00881 0.010161 0.00155 5.4e-05 -0.001819 2.3e-05"/>
            <joint name="RH_KFE" class="hfe_kfe"/>
            <geom name="RH_shank_kfe_flange" class="collision" type="cylinder" size="0.06 0.02" pos="0 -0.02 0" zaxis="0 1 0"/>
            <geom name="RH_shank_link" class="collision" type="box" size="0.0575 0.02 0.03375" pos="-0.0575 -0.02 0"/>
            <geom name="RH_shank_adapter" class="collision" type="cylinder" size="0.0175 0.141252" pos="-0.08795 -0.01305 -0.168985"/>
            <geom name="RH_shank_kfe_flange_visual" class="visual_leg" type="cylinder" size="0.06 0.02" pos="0 -0.02 0" zaxis="0 1 0"/>
            <geom name="RH_shank_link_visual" class="visual_leg" type="box" size="0.0575 0.02 0.03375" pos="-0.0575 -0.02 0"/>
            <geom name="RH_shank_adapter_visual" class="visual_leg" type="cylinder" size="0.0175 0.141252" pos="-0.08795 -0.01305 -0.168985"/>
            <site name="RH_FOOT" pos="-0.08795 -0.01305 -0.33797"/>
            <geom name="RH_foot" class="foot" pos="-0.08795 -0.01305 -0.31547"/>
            <geom name="RH_foot_visual" class="visual_foot" type="sphere" size="0.03" pos="-0.08795 -0.01305 -0.31547"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="LF_THIGH"/>
    <exclude body1="base" body2="RF_THIGH"/>
    <exclude body1="base" body2="LH_THIGH"/>
    <exclude body1="base" body2="RH_THIGH"/>
  </contact>

  <!-- Torque motors at the S1 torque limit, order LF, RF, LH, RH x HAA, HFE, KFE (= qpos/qvel order). -->
  <actuator>
    <motor name="LF_HAA" class="anymal" joint="LF_HAA"/>
    <motor name="LF_HFE" class="anymal" joint="LF_HFE"/>
    <motor name="LF_KFE" class="anymal" joint="LF_KFE"/>
    <motor name="RF_HAA" class="anymal" joint="RF_HAA"/>
    <motor name="RF_HFE" class="anymal" joint="RF_HFE"/>
    <motor name="RF_KFE" class="anymal" joint="RF_KFE"/>
    <motor name="LH_HAA" class="anymal" joint="LH_HAA"/>
    <motor name="LH_HFE" class="anymal" joint="LH_HFE"/>
    <motor name="LH_KFE" class="anymal" joint="LH_KFE"/>
    <motor name="RH_HAA" class="anymal" joint="RH_HAA"/>
    <motor name="RH_HFE" class="anymal" joint="RH_HFE"/>
    <motor name="RH_KFE" class="anymal" joint="RH_KFE"/>
  </actuator>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accelerometer" site="imu"/>
    <framequat name="imu_orientation" objtype="site" objname="imu"/>
  </sensor>

  <!-- Standing: level base, HAA 0, front HFE +0.6 / KFE -0.9, hind HFE -0.6 / KFE +0.9; base height from
       the kinematics so that the lowest point of every foot sphere is exactly at z = 0. -->
  <keyframe>
    <key name="standing" qpos="0 0 0.5406096502978484 1 0 0 0 0 0.6 -0.9 0 0.6 -0.9 0 -0.6 0.9 0 -0.6 0.9"/>
  </keyframe>
</mujoco>
