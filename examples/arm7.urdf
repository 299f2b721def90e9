<?xml version="1.0"?>
<!-- A 7-joint arm for the example examples/reach_target.cpp: revolute joints alternating
     between yaw (z) and pitch (y), links modelled as solid cylinders along z. The figures
     are made up for this example (1.4 m from the base to the tool when straight, 13 kg moving); the model is not used elsewhere. -->
<robot name="arm7">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="5.0"/><inertia ixx="0.02" iyy="0.02" izz="0.025" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.0"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0 0.100"/><mass value="3.5"/><inertia ixx="0.014817" iyy="0.014817" izz="0.006300" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.20" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="80" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0 0 0.175"/><mass value="3.0"/><inertia ixx="0.032500" iyy="0.032500" izz="0.003750" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2.5"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0 0 0.075"/><mass value="2.0"/><inertia ixx="0.005000" iyy="0.005000" izz="0.002500" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="2.6" effort="40" velocity="2.5"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0 0 0.150"/><mass value="2.0"/><inertia ixx="0.016012" iyy="0.016012" izz="0.002025" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="3.0"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="0 0 0.060"/><mass value="1.2"/><inertia ixx="0.001920" iyy="0.001920" izz="0.000960" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="12" velocity="3.0"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0 0 0.050"/><mass value="1.0"/><inertia ixx="0.001233" iyy="0.001233" izz="0.000800" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="3.0"/>
  </joint>
  <link name="link7">
    <inertial><origin xyz="0 0 0.030"/><mass value="0.5"/><inertia ixx="0.000303" iyy="0.000303" izz="0.000306" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link7"/><child link="tool0"/><origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
