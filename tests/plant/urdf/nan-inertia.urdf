<?xml version="1.0"?>
<!-- Regression (issue 27): urdfdom logs izz="nan" as an error but keeps link3 with an inertia of
     zeros, and the run went on with other dynamics. Refused with urdfdom's error, naming izz and
     link3. -->
<robot name="nan-inertia">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="nan"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.5 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
