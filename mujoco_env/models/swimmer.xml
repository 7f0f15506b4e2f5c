<!-- Swimmer for mdpo, authored from the compiled quantities of Gym's Swimmer (MuJoCo 2.2.2): three
     capsules in a viscous fluid (density 4000, viscosity 0.1) on planar root joints (x, y, yaw)
     and two actuated hinges. collision="predefined": no contacts. -->
<mujoco model="swimmer">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" density="4000" viscosity="0.1" collision="predefined"/>
  <size nstack="1275625"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="40 40 0.1" pos="0 0 -0.1"/>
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
