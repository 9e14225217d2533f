<robot name="r">
  <link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="nan inf 0" rpy="0 0 1e308"/><axis xyz="0 0 0"/><limit lower="1" upper="-1" velocity="-2" effort="nan"/></joint>
</robot>
