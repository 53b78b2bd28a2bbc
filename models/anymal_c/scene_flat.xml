<!-- ANYmal C on a flat floor. The robot file holds no terrain; this scene adds a floor plane and lights. -->
<mujoco model="anymal_c_flat">
  <include file="anymal_c.xml"/>

  <statistic center="0 0 0.3" extent="1.5"/>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.45 0.5 0.55" rgb2="0.35 0.4 0.45" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>
    <light name="spot" pos="2 -2 3" dir="-1 1 -1.5" diffuse="0.3 0.3 0.3"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" group="0"/>
  </worldbody>
</mujoco>
