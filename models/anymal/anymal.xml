<!--
  ANYmal B (12 DoF, point feet) for idmpc: MuJoCo 2.2.2 MJCF written by hand from the
  figures of ANYbotics anymal_b_simple_description (BSD-3-Clause, Copyright 2019
  ANYbotics AG); same robot as anymal.urdf, see ../README.md.

  Conventions
  - Rigid-body model identical to anymal.urdf: bodies = moving URDF links with their
    fixed children merged (base = base_inertia; *_SHANK = SHANK + ADAPTER (+ massless
    FOOT)); inertials given explicitly with fullinertia (ixx iyy izz ixy ixz iyz) about
    the COM in the body (= URDF link) frame; inertiafromgeom="false", so geoms carry no
    mass. No damping, armature, frictionloss or joint limits: with contacts disabled
    the dynamics equal the URDF rigid-body model exactly.
  - Integrator: Euler (MuJoCo semi-implicit Euler; with zero damping nothing is
    implicit), timestep 0.5 ms. cone="elliptic" impratio="100" only affect contacts:
    with the default pyramidal cone / impratio 1 the soft friction lets the feet creep
    outward by ~4 cm in 3 s of standing; with these settings they hold (< 1 mm).
  - qpos = [base pos (3), base quat w x y z (4), 12 joints]; qvel = [base linear vel
    (world frame, 3), base angular vel (base frame, 3), 12 joints]. Joint / actuator
    order LF, RF, LH, RH (HAA, HFE, KFE per leg) = joint order in anymal.urdf.
    Caution: urdfdom stores sibling joints sorted by name, so a loader that walks
    urdfdom's child_joints gets LF, LH, RF, RH; map joints by name, not by index.
  - Feet: site *_FOOT at the URDF FOOT frame origin (the NMPC point-contact point).
    The contact sphere (r 0.031) is centred 0.031 above the FOOT origin along the world
    vertical of the standing pose (Table 3 joints), so that in that pose its bottom is
    exactly at the FOOT origin (the URDF sphere is centred 0.02325 above it along shank z).
  - Only the foot spheres collide; all other geoms are visual (group 1, contype 0).
-->
<mujoco model="anymal">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0005" gravity="0 0 -9.81" integrator="Euler" cone="elliptic" impratio="100"/>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid" friction="1 0.005 0.0001" condim="3"/>

    <body name="base" pos="0 0 0.48">
      <freejoint name="root"/>
      <inertial pos="-0.001960558279 -0.001413217745 0.050207125344" mass="16.793507758" fullinertia="0.217391101503 0.639432546734 0.62414077654 -0.00132873239126 -0.00228200226173 -0.00138078263145"/>
      <geom name="base_box" type="box" pos="0 0 0.08" size="0.2655 0.135 0.12" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>

      <!-- LF leg -->
      <body name="LF_HIP" pos="0.277 0.116 0">
        <joint name="LF_HAA" type="hinge" axis="1 0 0" limited="false"/>
        <inertial pos="0.064516258147 -0.003787101702 -0.000152184388" mass="1.42462064" fullinertia="0.00243023349564 0.00230257239103 0.0019806759227 -1.53023971e-05 -2.1819095354e-05 2.6473021273e-05"/>
        <geom name="LF_HIP_vis" type="cylinder" fromto="-0.05 0 0 0.07 0 0" size="0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
        <body name="LF_THIGH" pos="0.0635 0.041 0">
          <joint name="LF_HFE" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="-0.003897968082 0.054226618537 -0.214583373795" mass="1.634976467" fullinertia="0.0120367944369 0.0120643637939 0.00249422574881 6.762065206e-05 0.000287806340448 -0.00140610131218"/>
          <geom name="LF_THIGH_vis" type="capsule" fromto="0 0 0 0 0.109 -0.25" size="0.035" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
          <body name="LF_SHANK" pos="0 0.109 -0.25">
            <joint name="LF_KFE" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="0.0587332367226867 -0.0108243960345024 -0.0980642384180747" mass="0.347375069" fullinertia="0.00685813393859364 0.0077043140742717 0.00101942295770201 3.22290297948186e-05 0.00142868592226884 -0.000316237235516046"/>
            <geom name="LF_SHANK_vis" type="capsule" fromto="0 0 0 0.1 -0.02 -0.29025" size="0.02" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
            <geom name="LF_FOOT_sphere" type="sphere" pos="0.112237 -0.019024 -0.292784" size="0.031" friction="1 0.005 0.0001" condim="3" rgba="0.1 0.1 0.1 1"/>
            <site name="LF_FOOT" pos="0.1 -0.02 -0.32125" size="0.01" rgba="1 0 0 1"/>
          </body>
        </body>
      </body>

      <!-- RF leg -->
      <body name="RF_HIP" pos="0.277 -0.116 0">
        <joint name="RF_HAA" type="hinge" axis="1 0 0" limited="false"/>
        <inertial pos="0.064516258147 0.003787101702 -0.000152184388" mass="1.42462064" fullinertia="0.00243023349564 0.00230257239103 0.0019806759227 1.53023971e-05 -2.1819095354e-05 -2.6473021273e-05"/>
        <geom name="RF_HIP_vis" type="cylinder" fromto="-0.05 0 0 0.07 0 0" size="0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
        <body name="RF_THIGH" pos="0.0635 -0.041 0">
          <joint name="RF_HFE" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="-0.003897968082 -0.054226618537 -0.214583373795" mass="1.634976467" fullinertia="0.0120367944369 0.0120643637939 0.00249422574881 -6.762065206e-05 0.000287806340448 0.00140610131218"/>
          <geom name="RF_THIGH_vis" type="capsule" fromto="0 0 0 0 -0.109 -0.25" size="0.035" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
          <body name="RF_SHANK" pos="0 -0.109 -0.25">
            <joint name="RF_KFE" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="0.0587332367226867 0.0108243948465566 -0.0980642384180747" mass="0.347375069" fullinertia="0.00685813393102078 0.0077043140742717 0.00101942295012915 -3.22290146295634e-05 0.00142868592226884 0.000316237210277117"/>
            <geom name="RF_SHANK_vis" type="capsule" fromto="0 0 0 0.1 0.02 -0.29025" size="0.02" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
            <geom name="RF_FOOT_sphere" type="sphere" pos="0.112237 0.019024 -0.292784" size="0.031" friction="1 0.005 0.0001" condim="3" rgba="0.1 0.1 0.1 1"/>
            <site name="RF_FOOT" pos="0.1 0.02 -0.32125" size="0.01" rgba="1 0 0 1"/>
          </body>
        </body>
      </body>

      <!-- LH leg -->
      <body name="LH_HIP" pos="-0.277 0.116 0">
        <joint name="LH_HAA" type="hinge" axis="1 0 0" limited="false"/>
        <inertial pos="-0.064516258147 -0.003787101702 -0.000152184388" mass="1.42462064" fullinertia="0.00243023349564 0.00230257239103 0.0019806759227 1.53023971e-05 2.1819095354e-05 2.6473021273e-05"/>
        <geom name="LH_HIP_vis" type="cylinder" fromto="0.05 0 0 -0.07 0 0" size="0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
        <body name="LH_THIGH" pos="-0.0635 0.041 0">
          <joint name="LH_HFE" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="0.003897968082 0.054226618537 -0.214583373795" mass="1.634976467" fullinertia="0.0120367944369 0.0120643637939 0.00249422574881 -6.762065206e-05 -0.000287806340448 -0.00140610131218"/>
          <geom name="LH_THIGH_vis" type="capsule" fromto="0 0 0 0 0.109 -0.25" size="0.035" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
          <body name="LH_SHANK" pos="0 0.109 -0.25">
            <joint name="LH_KFE" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="-0.0587332374215733 -0.0108243960345024 -0.0980642384180747" mass="0.347375069" fullinertia="0.00685813393859364 0.00770431409430884 0.00101942297773915 -3.22290338864332e-05 -0.00142868593700244 -0.000316237235516046"/>
            <geom name="LH_SHANK_vis" type="capsule" fromto="0 0 0 -0.1 -0.02 -0.29025" size="0.02" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
            <geom name="LH_FOOT_sphere" type="sphere" pos="-0.112237 -0.019024 -0.292784" size="0.031" friction="1 0.005 0.0001" condim="3" rgba="0.1 0.1 0.1 1"/>
            <site name="LH_FOOT" pos="-0.1 -0.02 -0.32125" size="0.01" rgba="1 0 0 1"/>
          </body>
        </body>
      </body>

      <!-- RH leg -->
      <body name="RH_HIP" pos="-0.277 -0.116 0">
        <joint name="RH_HAA" type="hinge" axis="1 0 0" limited="false"/>
        <inertial pos="-0.064516258147 0.003787101702 -0.000152184388" mass="1.42462064" fullinertia="0.00243023349564 0.00230257239103 0.0019806759227 -1.53023971e-05 2.1819095354e-05 -2.6473021273e-05"/>
        <geom name="RH_HIP_vis" type="cylinder" fromto="0.05 0 0 -0.07 0 0" size="0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
        <body name="RH_THIGH" pos="-0.0635 -0.041 0">
          <joint name="RH_HFE" type="hinge" axis="0 1 0" limited="false"/>
          <inertial pos="0.003897968082 -0.054226618537 -0.214583373795" mass="1.634976467" fullinertia="0.0120367944369 0.0120643637939 0.00249422574881 6.762065206e-05 -0.000287806340448 0.00140610131218"/>
          <geom name="RH_THIGH_vis" type="capsule" fromto="0 0 0 0 -0.109 -0.25" size="0.035" rgba="0.8 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
          <body name="RH_SHANK" pos="0 -0.109 -0.25">
            <joint name="RH_KFE" type="hinge" axis="0 1 0" limited="false"/>
            <inertial pos="-0.0587332374215733 0.0108243948465566 -0.0980642384180747" mass="0.347375069" fullinertia="0.00685813393102078 0.00770431409430884 0.00101942297016629 3.22290149931776e-05 -0.00142868593700244 0.000316237210277117"/>
            <geom name="RH_SHANK_vis" type="capsule" fromto="0 0 0 -0.1 0.02 -0.29025" size="0.02" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
            <geom name="RH_FOOT_sphere" type="sphere" pos="-0.112237 0.019024 -0.292784" size="0.031" friction="1 0.005 0.0001" condim="3" rgba="0.1 0.1 0.1 1"/>
            <site name="RH_FOOT" pos="-0.1 0.02 -0.32125" size="0.01" rgba="1 0 0 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="LF_HAA" joint="LF_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="LF_HFE" joint="LF_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="LF_KFE" joint="LF_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RF_HAA" joint="RF_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RF_HFE" joint="RF_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RF_KFE" joint="RF_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="LH_HAA" joint="LH_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="LH_HFE" joint="LH_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="LH_KFE" joint="LH_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RH_HAA" joint="RH_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RH_HFE" joint="RH_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="RH_KFE" joint="RH_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
  </actuator>

  <keyframe>
    <!-- standing reference: base (0, 0, 0.48), quat w x y z = 1 0 0 0; joints LF, RF, LH, RH -->
    <key name="standing"
         qpos="0 0 0.48  1 0 0 0
               0.0315 0.4 -0.806
               -0.0315 0.4 -0.806
               0.0315 -0.4 0.806
               -0.0315 -0.4 0.806"/>
  </keyframe>
</mujoco>
