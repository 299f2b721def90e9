<?xml version="1.0" encoding="utf-8"?>
<!--
  odd_joints: small fixed-base test robot for the idmpc URDF loader (hand-made,
  no physical meaning). Load with a FIXED base: the root link `root` (2 kg) is
  welded to the world (no world link, no floating base).

  Tree (depth-first; file order = MuJoCo order in odd_joints.xml):
    root (2 kg)
    |- slide_z   prismatic  axis 0 0 1, [-0.5, 0.5]     -> carriage
    |  `- tilt_a revolute   axis 0.6 0 0.8 (tilted)     -> arm_a1
    |     |- arm_a1_to_weight  fixed (rpy != 0)         -> weight (0.5 kg, merged into arm_a1)
    |     `- wrist revolute axis 0.48 0.6 0.64 (unit)   -> hand
    |        `- hand_to_tool   fixed (rpy != 0)         -> tool_frame (massless operational frame)
    `- yaw_b     continuous axis 0 0 1                  -> column
       |- column_to_mount  fixed (rpy != 0)             -> mount (0.4 kg, merged into column)
       |  `- pitch_b2 revolute axis 0 -1 0              -> link_b2 (moving joint below a fixed child)
       `- pitch_b1 revolute axis 0 1 0                  -> link_b1
          `- roll_b1 revolute axis 1 0 0                -> link_b1b

  7 moving joints, in depth-first order: slide_z, tilt_a, wrist, yaw_b, pitch_b2,
  pitch_b1, roll_b1. Siblings are written in alphabetical order of their joint names,
  so file order = urdfdom child_joints order (urdfdom sorts sibling joints by name).
  Several inertial frames have rpy != 0 and non-zero products of inertia (root,
  arm_a1, weight, link_b1b, mount). All inertias positive definite and satisfy the
  triangle inequality. Joint limits are never active in the reference MJCF.
-->
<robot name="odd_joints">

  <link name="root">
    <inertial>
      <origin xyz="0.01 -0.02 0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.0005" iyy="0.025" iyz="0.0008" izz="0.03"/>
    </inertial>
    <visual>
      <geometry><box size="0.3 0.3 0.1"/></geometry>
    </visual>
  </link>

  <!-- ============ branch A: prismatic + tilted revolutes ============ -->
  <joint name="slide_z" type="prismatic">
    <parent link="root"/>
    <child link="carriage"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="1.0"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0.02 -0.01" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.005" iyz="-0.0001" izz="0.006"/>
    </inertial>
  </link>

  <joint name="tilt_a" type="revolute">
    <parent link="carriage"/>
    <child link="arm_a1"/>
    <origin xyz="0.05 0.03 0.02" rpy="0.2 -0.1 0.4"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-2.0" upper="2.0" effort="50" velocity="5.0"/>
  </joint>
  <link name="arm_a1">
    <inertial>
      <origin xyz="0.15 0.01 0" rpy="0 0.4 -0.2"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0.0001" iyy="0.008" iyz="0" izz="0.0085"/>
    </inertial>
  </link>

  <!-- fixed joint to a child WITH mass: must be merged into arm_a1 -->
  <joint name="arm_a1_to_weight" type="fixed">
    <parent link="arm_a1"/>
    <child link="weight"/>
    <origin xyz="0.3 0 0" rpy="0.5 0.2 -0.3"/>
  </joint>
  <link name="weight">
    <inertial>
      <origin xyz="0.02 0 -0.01" rpy="0.3 0 0.1"/>
      <mass value="0.5"/>
      <inertia ixx="0.0006" ixy="0.00005" ixz="-0.00003" iyy="0.0005" iyz="0.00002" izz="0.0004"/>
    </inertial>
  </link>

  <joint name="wrist" type="revolute">
    <parent link="arm_a1"/>
    <child link="hand"/>
    <origin xyz="0.3 0.02 0.05" rpy="-0.3 0.25 0.1"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-3.0" upper="3.0" effort="20" velocity="8.0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0" ixz="0.00002" iyy="0.0004" iyz="-0.00001" izz="0.0002"/>
    </inertial>
  </link>

  <!-- fixed joint to a MASSLESS child: operational frame -->
  <joint name="hand_to_tool" type="fixed">
    <parent link="hand"/>
    <child link="tool_frame"/>
    <origin xyz="0 0 0.12" rpy="0.1 -0.2 0.3"/>
  </joint>
  <link name="tool_frame"/>

  <!-- ============ branch B: continuous joint, branching again ============ -->
  <joint name="yaw_b" type="continuous">
    <parent link="root"/>
    <child link="column"/>
    <origin xyz="-0.1 0.05 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="6.0"/>
  </joint>
  <link name="column">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.006" ixy="0.0001" ixz="0.0002" iyy="0.0062" iyz="-0.0003" izz="0.002"/>
    </inertial>
  </link>

  <!-- sub-branch B2: massive fixed child that itself carries a moving joint -->
  <joint name="column_to_mount" type="fixed">
    <parent link="column"/>
    <child link="mount"/>
    <origin xyz="0.03 -0.04 0.18" rpy="0 0.3 0.5"/>
  </joint>
  <link name="mount">
    <inertial>
      <origin xyz="0.01 0 0.02" rpy="-0.2 0 0.4"/>
      <mass value="0.4"/>
      <inertia ixx="0.0003" ixy="-0.00002" ixz="0.00001" iyy="0.0004" iyz="0.00003" izz="0.0005"/>
    </inertial>
  </link>

  <joint name="pitch_b2" type="revolute">
    <parent link="mount"/>
    <child link="link_b2"/>
    <origin xyz="0.05 0 0.02" rpy="0 0.3 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="6.0"/>
  </joint>
  <link name="link_b2">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.0014"/>
    </inertial>
  </link>

  <!-- sub-branch B1 -->
  <joint name="pitch_b1" type="revolute">
    <parent link="column"/>
    <child link="link_b1"/>
    <origin xyz="0 0.06 0.2" rpy="0.1 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="6.0"/>
  </joint>
  <link name="link_b1">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.003" ixy="0.00005" ixz="0" iyy="0.003" iyz="0" izz="0.0006"/>
    </inertial>
  </link>

  <joint name="roll_b1" type="revolute">
    <parent link="link_b1"/>
    <child link="link_b1b"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="6.0"/>
  </joint>
  <link name="link_b1b">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0.2 0.3 0.1"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0.00001" ixz="-0.00002" iyy="0.0003" iyz="0.00001" izz="0.00035"/>
    </inertial>
  </link>

</robot>
