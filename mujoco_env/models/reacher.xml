<!-- Reacher for mdpo, authored from the compiled quantities of Gym's Reacher (MuJoCo 2.2.2): a
     two-link planar arm (joint0 unlimited, joint1 +-3 rad) and a target on two slide joints
     (+-0.27); the arena walls are visual only (no contacts anywhere). -->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4"/>
  <size nstack="1270660"/>
  <!-- Visual only (no compiled quantity of the dynamics depends on it): a checker floor to see
       motion against, a sky, and the bodies' colour. -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="100" height="100"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.12 0.16 0.2" rgb2="0.55 0.6 0.65" width="100" height="100"/>
    <material name="floor" texture="checker" texrepeat="4 4" reflectance="0.2"/>
  </asset>
  <default>
    <geom rgba="0.8 0.6 0.4 1"/>
  </default>
  <worldbody>
    <!-- mdpo's still view for videos (Gym renders this task with a free camera). -->
    <camera name="fixed" pos="0 -0.55 0.75" xyaxes="1 0 0 0 0.75 0.55"/>
    <geom name="ground" type="plane" material="floor" rgba="1 1 1 1" size="1 1 10" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <geom name="sideS" type="capsule" fromto="-0.3 -0.3 0.01 0.3 -0.3 0.01" size="0.02" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <geom name="sideE" type="capsule" fromto="0.3 -0.3 0.01 0.3 0.3 0.01" size="0.02" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <geom name="sideN" type="capsule" fromto="-0.3 0.3 0.01 0.3 0.3 0.01" size="0.02" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <geom name="sideW" type="capsule" fromto="-0.3 -0.3 0.01 -0.3 0.3 0.01" size="0.02" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    <body name="body0" pos="0 0 0.01">
      <joint name="joint0" type="hinge" axis="0 0 1" limited="false" damping="1" armature="1"/>
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" friction="1 0.1 0.1" contype="0"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" limited="true" range="-3 3" damping="1" armature="1"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" friction="1 0.1 0.1" contype="0"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" size="0.01 0 0" friction="1 0.1 0.1" contype="0"/>
        </body>
      </body>
    </body>
    <body name="target" pos="0.1 -0.1 0.01">
      <joint name="target_x" type="slide" axis="1 0 0" limited="true" range="-0.27 0.27" ref="0.1"/>
      <joint name="target_y" type="slide" axis="0 1 0" limited="true" range="-0.27 0.27" ref="-0.1"/>
      <geom name="target" type="sphere" size="0.009 0 0" rgba="0.9 0.2 0.2 1" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint0" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="joint1" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
