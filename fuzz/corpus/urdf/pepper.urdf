<?xml version="1.0"?>
<!--
  vsgrasp model of SoftBank Pepper for the Bullet simulator and the nominal kinematic model.
  Written from the public kinematic facts (NAOqi documentation, joint names, origins, axes,
  limits and velocity limits of the Apache-2.0 Pepper URDF) with primitive shapes only: the
  Aldebaran meshes are not free and are not used. Masses are approximate.
  Simplifications: HipRoll, HipPitch and KneePitch are fixed at 0 (torso 0.820 m above the floor,
  so the right shoulder is at 0.907 m and HeadYaw at 0.990 m); the omnidirectional base is three
  virtual joints BaseX, BaseY (prismatic) and BaseYaw; the left arm is a fixed link at rest.
  RHand (1 open .. 0 closed) is a virtual actuator: the 4 fingers x 3 phalanges and the 2-phalanx
  thumb mimic it (target = multiplier * RHand + offset) and are what the physics moves.
  Frames used by vsgrasp: torso (t), r_wrist (e), r_gripper (h, grasp frame, palm underside),
  RHandPlate (m, roundel plate on the back of the hand, z out of the hand),
  CameraBottom_optical_frame (c, z forward, x right, y down).
-->
<robot name="pepper">
  <link name="odom">
  </link>
  <link name="base_x">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="base_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="BaseX" type="prismatic">
    <parent link="odom"/>
    <child link="base_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-50" upper="50" effort="600" velocity="0.55"/>
  </joint>
  <joint name="BaseY" type="prismatic">
    <parent link="base_x"/>
    <child link="base_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-50" upper="50" effort="600" velocity="0.55"/>
  </joint>
  <link name="base_footprint">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="18.0"/>
      <inertia ixx="0.8" ixy="0" ixz="0" iyy="0.8" iyz="0" izz="0.5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.22" length="0.22"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.22" length="0.22"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.29" rpy="0 0 0"/>
      <geometry><cylinder radius="0.13" length="0.1"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.29" rpy="0 0 0"/>
      <geometry><cylinder radius="0.13" length="0.1"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.55" rpy="0 0 0"/>
      <geometry><cylinder radius="0.095" length="0.42"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.55" rpy="0 0 0"/>
      <geometry><cylinder radius="0.095" length="0.42"/></geometry>
    </collision>
  </link>
  <joint name="BaseYaw" type="continuous">
    <parent link="base_y"/>
    <child link="base_footprint"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="300" velocity="2.0"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="-0.02 0 0.0" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.0657" ixy="0" ixz="0" iyy="0.051" iyz="0" izz="0.0417"/>
    </inertial>
    <visual>
      <origin xyz="-0.025 0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.17 0.24 0.3"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.025 0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.17 0.24 0.3"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.063 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.012 0.25 0.17"/></geometry>
      <material name="tablet"/>
    </visual>
    <collision>
      <origin xyz="0.063 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.012 0.25 0.17"/></geometry>
    </collision>
  </link>
  <joint name="HipFixed" type="fixed">
    <parent link="base_footprint"/>
    <child link="torso"/>
    <origin xyz="0 0 0.820" rpy="0 0 0"/>
  </joint>
  <link name="Neck">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="HeadYaw" type="revolute">
    <parent link="torso"/>
    <child link="Neck"/>
    <origin xyz="-0.038 0 0.1699" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" effort="1.547" velocity="7.2"/>
  </joint>
  <link name="Head">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.095"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.095"/></geometry>
    </collision>
  </link>
  <joint name="HeadPitch" type="revolute">
    <parent link="Neck"/>
    <child link="Head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.706858" upper="0.637045" effort="1.532" velocity="9.2"/>
  </joint>
  <link name="CameraBottom_frame">
  </link>
  <joint name="CameraBottom_sensor_fixed_joint" type="fixed">
    <parent link="Head"/>
    <child link="CameraBottom_frame"/>
    <origin xyz="0.09262 0 0.06177" rpy="0 0.698132 0"/>
  </joint>
  <link name="CameraBottom_optical_frame">
  </link>
  <joint name="CameraBottom_optical_frame_fixed_joint" type="fixed">
    <parent link="CameraBottom_frame"/>
    <child link="CameraBottom_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="LArm">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.32"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.32"/></geometry>
    </collision>
  </link>
  <joint name="LArmFixed" type="fixed">
    <parent link="torso"/>
    <child link="LArm"/>
    <origin xyz="-0.057 0.16 0.08682" rpy="0 0 0"/>
  </joint>
  <link name="RShoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.31"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
    </collision>
  </link>
  <joint name="RShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="RShoulder"/>
    <origin xyz="-0.057 -0.14974 0.08682" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="5.947" velocity="7.33998"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="RBicep">
    <inertial>
      <origin xyz="0.09 0 0" rpy="0 0 0"/>
      <mass value="0.28"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0012"/>
    </inertial>
    <visual>
      <origin xyz="0.09 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.034" length="0.13"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.09 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.034" length="0.13"/></geometry>
    </collision>
  </link>
  <joint name="RShoulderRoll" type="revolute">
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" effort="5.947" velocity="9.22756"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="RElbow">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.034"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.034"/></geometry>
    </collision>
  </link>
  <joint name="RElbowYaw" type="revolute">
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <origin xyz="0.1812 -0.015 0.00013" rpy="0 -0.157079 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.6" velocity="7.33998"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="RForeArm">
    <inertial>
      <origin xyz="0.08 0 0" rpy="0 0 0"/>
      <mass value="0.28"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0006"/>
    </inertial>
    <visual>
      <origin xyz="0.085 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.085 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="RElbowRoll" type="revolute">
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" effort="2.6" velocity="9.22756"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="r_wrist">
    <inertial>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="6.41e-05" ixy="0" ixz="0" iyy="8.36e-05" iyz="0" izz="0.000128"/>
    </inertial>
    <visual>
      <origin xyz="0.0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.026"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.026"/></geometry>
    </collision>
  </link>
  <joint name="RWristYaw" type="revolute">
    <parent link="RForeArm"/>
    <child link="r_wrist"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" effort="0.9" velocity="17.3835"/>
    <dynamics damping="0.02" friction="0"/>
  </joint>
  <link name="RHand">
  </link>
  <joint name="RHand" type="revolute">
    <parent link="r_wrist"/>
    <child link="RHand"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.02" upper="0.98" effort="0.144" velocity="12.56"/>
  </joint>
  <link name="RHandPlate">
    <visual>
      <origin xyz="0 0 -0.0005" rpy="0 0 0"/>
      <geometry><box size="0.058 0.056 0.001"/></geometry>
      <material name="vsgrasp_hand_plate"/>
    </visual>
  </link>
  <joint name="RHandPlateFixed" type="fixed">
    <parent link="r_wrist"/>
    <child link="RHandPlate"/>
    <origin xyz="0.05 0 0.014" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper">
  </link>
  <joint name="RGripperFixed" type="fixed">
    <parent link="r_wrist"/>
    <child link="r_gripper"/>
    <origin xyz="0.05 0 -0.013" rpy="0 0 0"/>
  </joint>
  <link name="RFinger11_link">
    <inertial>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="2.09e-07" iyz="0" izz="2.18e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger11" type="revolute">
    <parent link="r_wrist"/>
    <child link="RFinger11_link"/>
    <origin xyz="0.082 0.0225 -0.006" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger12_link">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.81e-07" iyz="0" izz="1.9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger12" type="revolute">
    <parent link="RFinger11_link"/>
    <child link="RFinger12_link"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger13_link">
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.33e-07" iyz="0" izz="1.42e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger13" type="revolute">
    <parent link="RFinger12_link"/>
    <child link="RFinger13_link"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger21_link">
    <inertial>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="2.09e-07" iyz="0" izz="2.18e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger21" type="revolute">
    <parent link="r_wrist"/>
    <child link="RFinger21_link"/>
    <origin xyz="0.082 0.0075 -0.006" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger22_link">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.81e-07" iyz="0" izz="1.9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger22" type="revolute">
    <parent link="RFinger21_link"/>
    <child link="RFinger22_link"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger23_link">
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.33e-07" iyz="0" izz="1.42e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger23" type="revolute">
    <parent link="RFinger22_link"/>
    <child link="RFinger23_link"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger31_link">
    <inertial>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="2.09e-07" iyz="0" izz="2.18e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger31" type="revolute">
    <parent link="r_wrist"/>
    <child link="RFinger31_link"/>
    <origin xyz="0.082 -0.0075 -0.006" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger32_link">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.81e-07" iyz="0" izz="1.9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger32" type="revolute">
    <parent link="RFinger31_link"/>
    <child link="RFinger32_link"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger33_link">
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.33e-07" iyz="0" izz="1.42e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger33" type="revolute">
    <parent link="RFinger32_link"/>
    <child link="RFinger33_link"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger41_link">
    <inertial>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="2.09e-07" iyz="0" izz="2.18e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger41" type="revolute">
    <parent link="r_wrist"/>
    <child link="RFinger41_link"/>
    <origin xyz="0.082 -0.0225 -0.006" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger42_link">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.81e-07" iyz="0" izz="1.9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger42" type="revolute">
    <parent link="RFinger41_link"/>
    <child link="RFinger42_link"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RFinger43_link">
    <inertial>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="1.04e-07" ixy="0" ixz="0" iyy="1.33e-07" iyz="0" izz="1.42e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.008 0 0" rpy="0 0 0"/>
      <geometry><box size="0.016 0.013 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RFinger43" type="revolute">
    <parent link="RFinger42_link"/>
    <child link="RFinger43_link"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.3" effort="0.144" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.3" offset="1.3"/>
  </joint>
  <link name="RThumb1_link">
    <inertial>
      <origin xyz="-0.011 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.95e-07" ixy="0" ixz="0" iyy="2.62e-07" iyz="0" izz="3.37e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.018 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="-0.011 0 0" rpy="0 0 0"/>
      <geometry><box size="0.022 0.018 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RThumb1" type="revolute">
    <parent link="r_wrist"/>
    <child link="RThumb1_link"/>
    <origin xyz="0.018 0 -0.010" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.0" effort="0.2" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-2.0" offset="2.0"/>
  </joint>
  <link name="RThumb2_link">
    <inertial>
      <origin xyz="-0.009 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.95e-07" ixy="0" ixz="0" iyy="1.95e-07" iyz="0" izz="2.7e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.009 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.012"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="-0.009 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.012"/></geometry>
    </collision>
  </link>
  <joint name="RThumb2" type="revolute">
    <parent link="RThumb1_link"/>
    <child link="RThumb2_link"/>
    <origin xyz="-0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.0" effort="0.2" velocity="12.56"/>
    <dynamics damping="0.001" friction="0"/>
    <mimic joint="RHand" multiplier="-1.0" offset="1.0"/>
  </joint>
  <material name="white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="grey"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="tablet"><color rgba="0.05 0.05 0.06 1"/></material>
  <material name="vsgrasp_hand_plate"><color rgba="1 1 1 1"/></material>
</robot>
