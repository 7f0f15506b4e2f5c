<!-- Swimmer for mdpo, authored from the compiled quantities of Gym's Swimmer (MuJoCo 2.2.2): three
     capsules in a viscous fluid (density 4000, viscosity 0.1) on planar root joints (x, y, yaw)
     and two actuated hinges. collision="predefined": no contacts. -->
<mujoco model="swimmer">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" density="4000" viscosity="0.1" collision="predefined"/>
  <size nstack="1275625"/>
  <!-- Visual only (no compiled quantity of the dynamics depends on it): a checker floor to see
       motion against, a sky, and the bodies' colour. -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="100" height="100"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.12 0.16 0.2" rgb2="0.55 0.6 0.65" width="100" height="100"/>
    <material name="floor" texture="checker" texrepeat="60 60" reflectance="0.2"/>
  </asset>
  <default>
    <geom rgba="0.8 0.6 0.4 1"/>
  </default>
  <worldbody>
    <!-- mdpo's still view for videos (Gym renders this task with a free camera). -->
    <camera name="fixed" pos="1 -6 6" xyaxes="1 0 0 0 1 1"/>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="floor" rgba="1 1 1 1" size="40 40 0.1" pos="0 0 -0.1"/>
    <body name="torso">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <joint name="slider1" type="slide" axis="1 0 0" limited="false" armature="0.1"/>
      <joint name="slider2" type="slide" axis="0 1 0" limited="false" armature="0.1"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1" limited="false" armature="0.1"/>
      <geom type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" condim="1"/>
      <body name="mid" pos="0.5 0 0">
        <joint name="motor1_rot" type="hinge" axis="0 0 1" limited="true" range="-1.74532925199 1.74532925199" armature="0.1"/>
        <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" condim="1"/>
        <body name="back" pos="-1 0 0">
          <joint name="motor2_rot" type="hinge" axis="0 0 1" limited="true" range="-1.74532925199 1.74532925199" armature="0.1"/>
          <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" condim="1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="motor1_rot" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="motor2_rot" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
