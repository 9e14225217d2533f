<robot name="r">
  <link name="base"/><link name="l1"/><link namå="l2"/><link name="tip"/>
  <joint name="(1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="2" effort="3"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l1"/><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="5" upper="0.2" velocity="1" effort="10"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="tep"/><axis xyz="0 1 0"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>
</robot>
