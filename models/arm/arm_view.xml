<!--
  A view of the four-link arm for videos (docs/video.md), never simulated: the same bodies,
  hinges and boxes as arm.xml (whose dynamics stay as they are: it is a plant used in the
  tests), plus a floor below the hanging arm, a sky, lights and a large offscreen buffer. The
  swing-up sets qpos = q (angles from the upward vertical) and runs mj_kinematics only.
-->
<mujoco model="arm_view">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option><flag contact="disable"/></option>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <!-- Rendered in software (OSMesa): a 1024 shadow map and 2x multisampling instead of
         MuJoCo's 4096 and 4x take 32 ms a 640 x 480 frame instead of 71 (docs/video.md). -->
    <quality shadowsize="1024" offsamples="2"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.28 0.3" rgb2="0.35 0.38 0.4" width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="8 8"/>
    <material name="link" rgba="0.8 0.5 0.1 1"/>
    <material name="tip" rgba="0.2 0.4 0.8 1"/>
  </asset>
  <worldbody>
    <light pos="0 -6 8" dir="0 0.6 -0.8" directional="true"/>
    <geom name="floor" type="plane" pos="0 0 -4.3" size="8 8 0.1" material="floor" contype="0" conaffinity="0"/>
    <!-- The fixed pivot: a short axle along y. -->
    <geom name="pivot" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.08 0.1" rgba="0.3 0.3 0.3 1" contype="0" conaffinity="0"/>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" axis="0 1 0" limited="false"/>
      <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
      <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" material="link" contype="0" conaffinity="0"/>
      <body name="link2" pos="0 0 1">
        <joint name="joint2" type="hinge" axis="0 1 0" limited="false"/>
        <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
        <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" material="link" contype="0" conaffinity="0"/>
        <body name="link3" pos="0 0 1">
          <joint name="joint3" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
          <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" material="link" contype="0" conaffinity="0"/>
          <!-- The passive tip link in another colour. -->
          <body name="link4" pos="0 0 1">
            <joint name="joint4" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="0 0 0.5" mass="1" diaginertia="0.084166666666666667 0.084166666666666667 0.0016666666666666668"/>
            <geom type="box" pos="0 0 0.5" size="0.05 0.05 0.5" material="tip" contype="0" conaffinity="0"/>
            <site name="tip" pos="0 0 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
