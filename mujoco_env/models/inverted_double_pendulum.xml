<!-- InvertedDoublePendulum for mdpo, authored from the compiled quantities of Gym's
     InvertedDoublePendulum (MuJoCo 2.2.2): a cart on a rail and two unlimited hinged poles; the
     site "tip" at the top of the second pole is what the reward reads. Gravity tilted by 1e-5. -->
<mujoco model="inverted_double_pendulum">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="1e-05 0 -9.81"/>
  <size nstack="3000"/>
  <worldbody>
    <geom name="floor" type="plane" size="40 40 40" pos="0 0 -3" friction="1 0.1 0.1" contype="0"/>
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
