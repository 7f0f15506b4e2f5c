<!-- Reacher for mdpo, authored from the compiled quantities of Gym's Reacher (MuJoCo 2.2.2): a
     two-link planar arm (joint0 unlimited, joint1 +-3 rad) and a target on two slide joints
     (+-0.27); the arena walls are visual only (no contacts anywhere). -->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4"/>
  <size nstack="1270660"/>
  <worldbody>
    <geom name="ground" type="plane" size="1 1 10" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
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
      <geom name="target" type="sphere" size="0.009 0 0" friction="1 0.1 0.1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint0" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="joint1" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
