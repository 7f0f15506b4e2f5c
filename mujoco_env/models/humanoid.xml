<!-- Humanoid for mdpo, authored from the compiled quantities of Gym's Humanoid (MuJoCo 2.2.2):
     a torso on a free joint, abdomen (3 hinges), legs (hip x/z/y, knee), arms (2 shoulder hinges,
     elbow); two fixed tendons couple each hip_y with its knee. PGS solver, 50 iterations. -->
<mujoco model="humanoid">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.003" integrator="RK4" solver="PGS" iterations="50"/>
  <size nstack="1370045" nuser_geom="1"/>
  <default>
    <geom rgba="0.8 0.6 0.4 1" condim="1" margin="0.001"/>
  </default>
  <!-- Visual only (no compiled quantity of the dynamics depends on it): a checker floor to see
       motion against, a sky, and the bodies' colour. -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="100" height="100"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.12 0.16 0.2" rgb2="0.55 0.6 0.65" width="100" height="100"/>
    <material name="floor" texture="checker" texrepeat="30 30" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" material="floor" rgba="1 1 1 1" size="20 20 0.125" friction="1 0.1 0.1" condim="3"/>
    <body name="torso" pos="0 0 1.4">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <camera name="side" mode="trackcom" pos="0 -4 0" xyaxes="1 0 0 0 0 1"/>
      <joint name="root" type="free" armature="0" damping="0" margin="0" limited="false"/>
      <geom name="torso1" type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.07"/>
      <geom name="head" type="sphere" size="0.09 0 0" pos="0 0 0.19"/>
      <geom name="uwaist" type="capsule" fromto="-0.01 -0.06 -0.12 -0.01 0.06 -0.12" size="0.06"/>
      <body name="lwaist" pos="-0.01 0 -0.26" quat="0.999998000006 0 -0.00199999600001 0">
        <joint name="abdomen_z" type="hinge" pos="0 0 0.065" axis="0 0 1" limited="true" range="-0.785398163397 0.785398163397" stiffness="20" damping="5" armature="0.02"/>
        <joint name="abdomen_y" type="hinge" pos="0 0 0.065" axis="0 1 0" limited="true" range="-1.308996939 0.523598775598" stiffness="10" damping="5" armature="0.02"/>
        <geom name="lwaist" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.06"/>
        <body name="pelvis" pos="0 0 -0.165" quat="0.999998000006 0 -0.00199999600001 0">
          <joint name="abdomen_x" type="hinge" pos="0 0 0.1" axis="1 0 0" limited="true" range="-0.610865238198 0.610865238198" stiffness="10" damping="5" armature="0.02"/>
          <geom name="butt" type="capsule" fromto="-0.02 -0.07 0 -0.02 0.07 0" size="0.09"/>
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" type="hinge" axis="1 0 0" limited="true" range="-0.436332312999 0.0872664625997" stiffness="10" damping="5" armature="0.01"/>
            <joint name="right_hip_z" type="hinge" axis="0 0 1" limited="true" range="-1.0471975512 0.610865238198" stiffness="10" damping="5" armature="0.01"/>
            <joint name="right_hip_y" type="hinge" axis="0 1 0" limited="true" range="-1.91986217719 0.349065850399" stiffness="20" damping="5" armature="0.008"/>
            <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -0.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <joint name="right_knee" type="hinge" pos="0 0 0.02" axis="0 -1 0" limited="true" range="-2.79252680319 -0.0349065850399" damping="1" armature="0.006"/>
              <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45">
                <geom name="right_foot" type="sphere" size="0.075 0 0" pos="0 0 0.1"/>
              </body>
            </body>
          </body>
          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" type="hinge" axis="-1 0 0" limited="true" range="-0.436332312999 0.0872664625997" stiffness="10" damping="5" armature="0.01"/>
            <joint name="left_hip_z" type="hinge" axis="0 0 -1" limited="true" range="-1.0471975512 0.610865238198" stiffness="10" damping="5" armature="0.01"/>
            <joint name="left_hip_y" type="hinge" axis="0 1 0" limited="true" range="-1.91986217719 0.349065850399" stiffness="20" damping="5" armature="0.01"/>
            <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -0.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <joint name="left_knee" type="hinge" pos="0 0 0.02" axis="0 -1 0" limited="true" range="-2.79252680319 -0.0349065850399" stiffness="1" damping="1" armature="0.006"/>
              <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45">
                <geom name="left_foot" type="sphere" size="0.075 0 0" pos="0 0 0.1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <joint name="right_shoulder1" type="hinge" axis="0.816496580928 0.408248290464 0.408248290464" limited="true" range="-1.4835298642 1.0471975512" stiffness="1" damping="1" armature="0.0068"/>
        <joint name="right_shoulder2" type="hinge" axis="0 -0.707106781187 0.707106781187" limited="true" range="-1.4835298642 1.0471975512" stiffness="1" damping="1" armature="0.0051"/>
        <geom name="right_uarm1" type="capsule" fromto="0 0 0 0.16 -0.16 -0.16" size="0.04"/>
        <body name="right_lower_arm" pos="0.18 -0.18 -0.18">
          <joint name="right_elbow" type="hinge" axis="0 -0.707106781187 0.707106781187" limited="true" range="-1.57079632679 0.872664625997" damping="1" armature="0.0028"/>
          <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 0.17 0.17 0.17" size="0.031"/>
          <geom name="right_hand" type="sphere" size="0.04 0 0" pos="0.18 0.18 0.18"/>
        </body>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <joint name="left_shoulder1" type="hinge" axis="0.816496580928 -0.408248290464 0.408248290464" limited="true" range="-1.0471975512 1.4835298642" stiffness="1" damping="1" armature="0.0068"/>
        <joint name="left_shoulder2" type="hinge" axis="0 0.707106781187 0.707106781187" limited="true" range="-1.0471975512 1.4835298642" stiffness="1" damping="1" armature="0.0051"/>
        <geom name="left_uarm1" type="capsule" fromto="0 0 0 0.16 0.16 -0.16" size="0.04"/>
        <body name="left_lower_arm" pos="0.18 0.18 -0.18">
          <joint name="left_elbow" type="hinge" axis="0 -0.707106781187 -0.707106781187" limited="true" range="-1.57079632679 0.872664625997" damping="1" armature="0.0028"/>
          <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 0.17 -0.17 0.17" size="0.031"/>
          <geom name="left_hand" type="sphere" size="0.04 0 0" pos="0.18 -0.18 0.18"/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="left_hipknee" limited="false" range="0 0" stiffness="0" damping="0">
      <joint joint="left_hip_y" coef="-1"/>
      <joint joint="left_knee" coef="1"/>
    </fixed>
    <fixed name="right_hipknee" limited="false" range="0 0" stiffness="0" damping="0">
      <joint joint="right_hip_y" coef="-1"/>
      <joint joint="right_knee" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <motor joint="abdomen_y" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="abdomen_z" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="abdomen_x" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_hip_x" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_hip_z" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_hip_y" gear="300" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_knee" gear="200" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_hip_x" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_hip_z" gear="100" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_hip_y" gear="300" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_knee" gear="200" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_shoulder1" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_shoulder2" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="right_elbow" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_shoulder1" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_shoulder2" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <motor joint="left_elbow" gear="25" ctrllimited="true" ctrlrange="-0.4 0.4"/>
  </actuator>
  <!-- Five keyframes, all the initial pose: the compiled model has five. -->
  <keyframe>
    <key name="initial"/>
    <key name="initial_copy_1"/>
    <key name="initial_copy_2"/>
    <key name="initial_copy_3"/>
    <key name="initial_copy_4"/>
  </keyframe>
</mujoco>
