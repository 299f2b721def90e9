<!--
  The paper's four-link arm (section 4.1) for MuJoCo 2.2.2, as an alternative plant to idmpc's
  own RigidBodySim: links 1 m long along their local z, 0.1 m x 0.1 m, 1 kg, uniform; hinges
  about y; joint4 is passive (no torque is applied to it). Angles are from the upward
  vertical (q = 0 is upright). Same dynamics as buildChain(4, 1); no contacts, no damping.
-->
<mujoco model="arm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0001" gravity="0 0 -9.81" integrator="RK4"><flag contact="disable"/></option>
  <worldbody>
    <light pos="0 -3 5" dir="0 0.5 -1"/>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" axis="0 1 0" limited="false"/>
      <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
      <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0"/>
      <body name="link2" pos="0 0 1">
        <joint name="joint2" type="hinge" axis="0 1 0" limited="false"/>
        <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
        <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0"/>
        <body name="link3" pos="0 0 1">
          <joint name="joint3" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
          <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0"/>
          <body name="link4" pos="0 0 1">
            <joint name="joint4" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
            <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0"/>
            <site name="tip" pos="0 0 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
