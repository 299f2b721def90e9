<robot name="m">
  <link name="base"/><link name="f"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j" type="prismatic"><parent link="base"/><child link="f"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="k" multiplier="-1"/></joint>
</robot>
