<!-- Ant for mdpo, authored from the compiled quantities of Gym's Ant (MuJoCo 2.2.2): a sphere
     torso on a free joint and four two-hinge legs (hip about z, ankle). Density 5. -->
<mujoco model="ant">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4"/>
  <size nstack="1322460"/>
  <default>
    <geom rgba="0.8 0.6 0.4 1" density="5"/>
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
    <geom name="floor" type="plane" material="floor" rgba="1 1 1 1" size="40 40 40" friction="1 0.5 0.5" margin="0.01"/>
    <body name="torso" pos="0 0 0.75">
      <camera name="track" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <joint name="root" type="free" armature="0" damping="0" margin="0.01" limited="false"/>
      <geom name="torso_geom" type="sphere" size="0.25 0 0" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
      <body name="front_left_leg">
        <geom name="aux_1_geom" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
        <body name="aux_1" pos="0.2 0.2 0">
          <joint name="hip_1" type="hinge" axis="0 0 1" limited="true" range="-0.523598775598 0.523598775598" damping="1" armature="1"/>
          <geom name="left_leg_geom" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          <body name="" pos="0.2 0.2 0">
            <joint name="ankle_1" type="hinge" axis="-0.707106781187 0.707106781187 0" limited="true" range="0.523598775598 1.2217304764" damping="1" armature="1"/>
            <geom name="left_ankle_geom" type="capsule" fromto="0 0 0 0.4 0.4 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          </body>
        </body>
      </body>
      <body name="front_right_leg">
        <geom name="aux_2_geom" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
        <body name="aux_2" pos="-0.2 0.2 0">
          <joint name="hip_2" type="hinge" axis="0 0 1" limited="true" range="-0.523598775598 0.523598775598" damping="1" armature="1"/>
          <geom name="right_leg_geom" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          <body name="" pos="-0.2 0.2 0">
            <joint name="ankle_2" type="hinge" axis="0.707106781187 0.707106781187 0" limited="true" range="-1.2217304764 -0.523598775598" damping="1" armature="1"/>
            <geom name="right_ankle_geom" type="capsule" fromto="0 0 0 -0.4 0.4 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          </body>
        </body>
      </body>
      <body name="back_leg">
        <geom name="aux_3_geom" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
        <body name="aux_3" pos="-0.2 -0.2 0">
          <joint name="hip_3" type="hinge" axis="0 0 1" limited="true" range="-0.523598775598 0.523598775598" damping="1" armature="1"/>
          <geom name="back_leg_geom" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          <body name="" pos="-0.2 -0.2 0">
            <joint name="ankle_3" type="hinge" axis="-0.707106781187 0.707106781187 0" limited="true" range="-1.2217304764 -0.523598775598" damping="1" armature="1"/>
            <geom name="third_ankle_geom" type="capsule" fromto="0 0 0 -0.4 -0.4 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          </body>
        </body>
      </body>
      <body name="right_back_leg">
        <geom name="aux_4_geom" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
        <body name="aux_4" pos="0.2 -0.2 0">
          <joint name="hip_4" type="hinge" axis="0 0 1" limited="true" range="-0.523598775598 0.523598775598" damping="1" armature="1"/>
          <geom name="rightback_leg_geom" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          <body name="" pos="0.2 -0.2 0">
            <joint name="ankle_4" type="hinge" axis="0.707106781187 0.707106781187 0" limited="true" range="0.523598775598 1.2217304764" damping="1" armature="1"/>
            <geom name="fourth_ankle_geom" type="capsule" fromto="0 0 0 0.4 -0.4 0" size="0.08" friction="1 0.5 0.5" conaffinity="0" margin="0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="hip_4" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_4" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_1" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_1" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_2" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_2" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_3" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_3" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
