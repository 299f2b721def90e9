<robot name="mixed">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="wheel"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0015"/></inertial></link>
  <link name="payload"><inertial><mass value="0.3"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="sensor"/>
  <joint name="rail" type="prismatic"><parent link="base"/><child link="slider"/><axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="100" velocity="1"/></joint>
  <joint name="spin" type="continuous"><parent link="slider"/><child link="wheel"/><origin xyz="0 0.2 0"/><axis xyz="0 0 1"/><limit effort="5" velocity="30"/></joint>
  <joint name="mount" type="fixed"><parent link="wheel"/><child link="payload"/><origin xyz="0.05 0 0"/></joint>
  <joint name="tool" type="fixed"><parent link="base"/><child link="sensor"/><origin xyz="0 0 0.3" rpy="1.57 0 0"/></joint>
</robot>
