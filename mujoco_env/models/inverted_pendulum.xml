<!-- InvertedPendulum for mdpo, authored from the compiled quantities of Gym's InvertedPendulum
     (MuJoCo 2.2.2): a cart on a rail (slide, range +-1) carrying a pole (hinge, range +-90 deg),
     one motor on the cart with gear 100 and control range +-3. -->
<mujoco model="inverted_pendulum">
  <compiler angle="degree" inertiafromgeom="true"/>
  <size nstack="3000"/>
  <option timestep="0.02" integrator="RK4"/>
  <default>
    <joint damping="1" limited="true"/>
    <geom rgba="0.8 0.6 0.4 1" contype="0" friction="1 0.1 0.1"/>
  </default>
  <!-- Visual only (no compiled quantity of the dynamics depends on it): a sky and the bodies' colour (Gym's
       InvertedPendulum has no floor). -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.5 0.6" rgb2="0 0 0" width="100" height="100"/>
  </asset>
  <worldbody>
    <!-- mdpo's still view for videos (Gym renders this task with a free camera). -->
    <camera name="fixed" pos="0 -2.6 0.4" xyaxes="1 0 0 0 0.1 1"/>
    <geom name="rail" type="capsule" fromto="1 0 0 -1 0 0" size="0.02"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" range="-1 1"/>
      <geom name="cart" type="capsule" fromto="0.1 0 0 -0.1 0 0" size="0.1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0" range="-90 90"/>
        <geom name="cpole" type="capsule" fromto="0 0 0 0.001 0 0.6" size="0.049"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" gear="100" ctrllimited="true" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
