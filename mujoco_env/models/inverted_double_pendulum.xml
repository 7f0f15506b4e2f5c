<!-- InvertedDoublePendulum for mdpo, authored from the compiled quantities of Gym's
     InvertedDoublePendulum (MuJoCo 2.2.2): a cart on a rail and two unlimited hinged poles; the
     site "tip" at the top of the second pole is what the reward reads. Gravity tilted by 1e-5. -->
<mujoco model="inverted_double_pendulum">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="1e-05 0 -9.81"/>
  <size nstack="3000"/>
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
    <camera name="fixed" pos="0 -3.6 0.6" xyaxes="1 0 0 0 0 1"/>
    <geom name="floor" type="plane" material="floor" rgba="1 1 1 1" size="40 40 40" pos="0 0 -3" friction="1 0.1 0.1" contype="0"/>
    <geom name="rail" type="capsule" fromto="1 0 -1.2798651e-12 -1 0 1.2798651e-12" size="0.02" friction="1 0.1 0.1" contype="0"/>
    <body name="cart">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1 1" margin="0.01" damping="0.05"/>
      <geom name="cart" type="capsule" fromto="0.1 0 0 -0.1 0 0" size="0.1" friction="1 0.1 0.1" contype="0"/>
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 1 0" limited="false" damping="0.05"/>
        <geom name="cpole" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045" friction="1 0.1 0.1" contype="0"/>
        <body name="pole2" pos="0 0 0.6">
          <joint name="hinge2" type="hinge" axis="0 1 0" limited="false" damping="0.05"/>
          <geom name="cpole2" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045" friction="1 0.1 0.1" contype="0"/>
          <site name="tip" type="sphere" pos="0 0 0.6" quat="1 0 0 0" size="0.01 0.01 0.005"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="slider" gear="500" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
