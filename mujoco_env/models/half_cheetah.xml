<!-- HalfCheetah for mdpo, authored from the compiled quantities of Gym's HalfCheetah (MuJoCo 2.2.2):
     a planar cat-like runner, root joints x, z and pitch, a back and a front leg of three
     hinges each (stiff, damped joints). Euler integration; total mass scaled to 14 kg. -->
<mujoco model="half_cheetah">
  <compiler angle="radian" inertiafromgeom="true" settotalmass="14"/>
  <option timestep="0.01" integrator="Euler"/>
  <size nstack="300000" nuser_geom="1"/>
  <default>
    <joint solimplimit="0 0.8 0.03 0.5 2"/>
    <geom rgba="0.8 0.6 0.4 1" friction="0.4 0.1 0.1" conaffinity="0" solimp="0 0.8 0.01 0.5 2"/>
  </default>
  <!-- Visual only (no compiled quantity of the dynamics depends on it): a checker floor to see
       motion against, a sky, and the bodies' colour. -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="100" height="100"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.12 0.16 0.2" rgb2="0.55 0.6 0.65" width="100" height="100"/>
    <material name="floor" texture="checker" texrepeat="60 60" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="floor" rgba="1 1 1 1" size="40 40 40" conaffinity="1"/>
    <body name="torso" pos="0 0 0.7">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <joint name="rootx" type="slide" axis="1 0 0" limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false"/>
      <geom name="torso" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" type="capsule" fromto="0.714649341 0 0.196723982 0.485350659 0 0.00327601791" size="0.046"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" type="hinge" axis="0 1 0" limited="true" range="-0.52 1.05" stiffness="240" damping="6" armature="0.1"/>
        <geom name="bthigh" type="capsule" pos="0.1 0 -0.13" axisangle="0 1 0 -3.8" size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" type="hinge" axis="0 1 0" limited="true" range="-0.785 0.785" stiffness="180" damping="4.5" armature="0.1"/>
          <geom name="bshin" type="capsule" fromto="-0.274460861 0 -0.136485162 -0.00553913883 0 -0.00351483765" size="0.046"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" type="hinge" axis="0 1 0" limited="true" range="-0.4 0.785" stiffness="120" damping="3" armature="0.1"/>
            <geom name="bfoot" type="capsule" fromto="0.00492724495 0 -0.00640553574 0.055072755 0 -0.187594464" size="0.046"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" type="hinge" axis="0 1 0" limited="true" range="-1 0.7" stiffness="180" damping="4.5" armature="0.1"/>
        <geom name="fthigh" type="capsule" fromto="-0.00391494167 0 -0.0045800491 -0.136085058 0 -0.235419951" size="0.046"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" type="hinge" axis="0 1 0" limited="true" range="-1.2 0.87" stiffness="120" damping="3" armature="0.1"/>
          <geom name="fshin" type="capsule" fromto="0.00514789782 0 -0.00251442482 0.124852102 0 -0.177485575" size="0.046"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" type="hinge" axis="0 1 0" limited="true" range="-0.5 0.5" stiffness="60" damping="1.5" armature="0.1"/>
            <geom name="ffoot" type="capsule" fromto="0.00547502686 0 -0.012226507 0.0845249731 0 -0.127773493" size="0.046"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="bthigh" gear="120" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="bshin" gear="90" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="bfoot" gear="60" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="fthigh" gear="120" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="fshin" gear="60" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ffoot" gear="30" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
