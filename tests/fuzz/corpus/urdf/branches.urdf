<robot name="branches">
  <!-- a root with two branches of two links each -->
  <link name="torso"><inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="r1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="r2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="jl1" type="revolute"><parent link="torso"/><child link="l1"/><origin xyz="0 0.2 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
  <joint name="jl2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 -0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
  <joint name="jr1" type="revolute"><parent link="torso"/><child link="r1"/><origin xyz="0 -0.2 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
  <joint name="jr2" type="revolute"><parent link="r1"/><child link="r2"/><origin xyz="0 0 -0.3"/><axis xyz="0 1 1"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
</robot>
