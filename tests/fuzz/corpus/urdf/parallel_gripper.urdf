<?xml version="1.0"?>
<!--
  Two-finger parallel gripper for the OmniVTLA SDK, sized like a Robotiq 2F-85 (85 mm stroke,
  ~0.9 kg, ~0.14 m from flange to fingertips), with a Paxini Gen2-like tactile pad (20 x 30 mm) on
  the inner face of each finger. Written for this project from those published sizes; primitive
  geometry only.

  Frames (root gripper_base_link = the mounting flange, z out of the flange toward the fingers,
  fingers closing along y):
    left_finger_joint   prismatic along +y, 0 (closed, pads touching) .. 0.0425 m (fully open)
    right_finger_joint  prismatic along -y, <mimic> of left_finger_joint (multiplier 1): the
                        opening between the pads is left + right = 2 * left, 0 .. 85 mm.
    left_pad, right_pad pad frames at the centre of each pad's contact surface; z = the outward
                        surface normal (toward the other finger), y = along the finger (30 mm),
                        x = across the finger (20 mm).
    tcp                 midway between the pad centres, 0.125 m from the flange, same axes as the
                        flange.
-->
<robot name="parallel_gripper">
  <link name="gripper_base_link">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00135" ixy="0" ixz="0" iyy="0.00135" iyz="0" izz="0.00064"/>
    </inertial>
    <!-- coupling and actuator housing -->
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.07"/></geometry>
    </visual>
    <!-- finger guide rail -->
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.12 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.12 0.02"/></geometry>
    </collision>
  </link>

  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.0425" effort="235.0" velocity="0.075"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="0 0.010 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.0000110" ixy="0" ixz="0" iyy="0.0000121" iyz="0" izz="0.0000023"/>
    </inertial>
    <visual>
      <origin xyz="0 0.010 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.010 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_pad_joint" type="fixed">
    <parent link="left_finger"/>
    <child link="left_pad"/>
    <origin xyz="0 0 0.035" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="left_pad">
    <inertial>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="0.000000382" ixy="0" ixz="0" iyy="0.000000173" iyz="0" izz="0.000000542"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.004"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.004"/></geometry>
    </collision>
  </link>

  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.0425" effort="235.0" velocity="0.075"/>
    <mimic joint="left_finger_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0 -0.010 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.0000110" ixy="0" ixz="0" iyy="0.0000121" iyz="0" izz="0.0000023"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.010 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.010 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_pad_joint" type="fixed">
    <parent link="right_finger"/>
    <child link="right_pad"/>
    <origin xyz="0 0 0.035" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="right_pad">
    <inertial>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="0.000000382" ixy="0" ixz="0" iyy="0.000000173" iyz="0" izz="0.000000542"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.004"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.02 0.03 0.004"/></geometry>
    </collision>
  </link>

  <joint name="tcp_joint" type="fixed">
    <parent link="gripper_base_link"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.125" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
