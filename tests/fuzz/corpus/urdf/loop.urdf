<robot name="loop">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="ba" type="continuous"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint>
</robot>
