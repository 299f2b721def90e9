<!--
  odd_joints: MuJoCo 2.2.2 MJCF with exactly the rigid-body dynamics of odd_joints.urdf,
  written by hand for idmpc loader tests (see ../README.md).
  - root body welded to the world (no joint); bodies = moving URDF links; the massive
    fixed children `weight` (into arm_a1) and `mount` (into column) are merged into
    their parent body: inertial = merged mass, COM and inertia about the COM in the
    body (= URDF link) frame, fullinertia order ixx iyy izz ixy ixz iyz.
  - every URDF link frame that is not a moving body is a <site> of the same name
    (weight, tool_frame, mount); link_b2 is placed at column * column_to_mount * pitch_b2 origin.
  - all URDF rpy converted to quaternions quat="w x y z" (R = Rz(yaw) Ry(pitch) Rx(roll)).
  - hinge/slide joints with the URDF names and axes (child-link frame); no limits,
    damping, armature or friction; inertiafromgeom="false" and no geoms.
  - qpos order: slide_z, tilt_a, wrist, yaw_b, pitch_b2, pitch_b1, roll_b1 (depth first,
    = joint order in the URDF file).
-->
<mujoco model="odd_joints">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <worldbody>
    <body name="root" pos="0 0 0" quat="1 0 0 0">
      <inertial pos="0.01 -0.02 0.05" mass="2" fullinertia="0.0203866152913211 0.0250581435002579 0.0295552412084209 -0.000426339503081445 -0.0023749218271325 -0.000222531214049798"/>
      <body name="carriage" pos="0.1 0 0.2" quat="0.988771077936042 0 0 0.149438132473599">
        <joint name="slide_z" type="slide" axis="0 0 1" limited="false"/>
        <inertial pos="0 0.02 -0.01" mass="1" fullinertia="0.004 0.005 0.006 0.0002 0 -0.0001"/>
        <body name="arm_a1" pos="0.05 0.03 0.02" quat="0.97296033947176 0.107600839071972 -0.0289291519077171 0.202319898714649">
          <joint name="tilt_a" type="hinge" axis="0.6 0 0.8" limited="false"/>
          <inertial pos="0.214798865184558 0.00588568204368218 -0.00483626153767373" mass="1.3" fullinertia="0.00314141647681823 0.0169627354563841 0.0165309615299876 0.00170353221978824 0.00336117780374752 -0.000550061757931061"/>
          <site name="weight" pos="0.3 0 0" quat="0.949555407501256 0.25785889528427 0.0588567839781649 -0.168490940966118" size="0.01"/>
          <body name="hand" pos="0.3 0.02 0.05" quat="0.978899122102368 -0.154248035459352 0.115710189453273 0.067640256954216">
            <joint name="wrist" type="hinge" axis="0.48 0.6 0.64" limited="false"/>
            <inertial pos="0 0 0.05" mass="0.3" fullinertia="0.0004 0.0004 0.0002 0 2e-05 -1e-05"/>
            <site name="tool_frame" pos="0 0 0.12" quat="0.981856172866081 0.0640713477060719 -0.0911575493429905 0.153439302024222" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="column" pos="-0.1 0.05 0.15" quat="1 0 0 0">
        <joint name="yaw_b" type="hinge" axis="0 0 1" limited="false"/>
        <inertial pos="0.0108926835092467 -0.00814656855164658 0.124037881928975" mass="1.6" fullinertia="0.00947396832078107 0.00988708620777457 0.0033621797194183 0.000487044567227891 -0.00105265193877352 0.000713407929085454"/>
        <site name="mount" pos="0.03 -0.04 0.18" quat="0.958032579640455 -0.0369715856375708 0.144792462830911 0.244625879477739" size="0.01"/>
        <body name="link_b2" pos="0.0771061997807548 -0.0142657657726946 0.184330719449445" quat="0.925637391227236 -0.0731128691677302 0.286333199100669 0.236354029829991">
          <joint name="pitch_b2" type="hinge" axis="0 -1 0" limited="false"/>
          <inertial pos="0.1 0 0" mass="0.4" fullinertia="0.0002 0.0015 0.0014 0 0 0"/>
        </body>
        <body name="link_b1" pos="0 0.06 0.2" quat="0.993760669165504 0.0497294816014618 -0.00498959122946233 -0.0997086508721385">
          <joint name="pitch_b1" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="0 0 0.12" mass="0.6" fullinertia="0.003 0.003 0.0006 5e-05 0 0"/>
          <body name="link_b1b" pos="0 0 0.25" quat="1 0 0 0">
            <joint name="roll_b1" type="hinge" axis="1 0 0" limited="false"/>
            <inertial pos="0.05 0 0" mass="0.2" fullinertia="0.000111325420501482 0.00029880868611758 0.000339865893380937 -5.734136946634e-06 5.67583206004325e-05 1.09995441325193e-06"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
