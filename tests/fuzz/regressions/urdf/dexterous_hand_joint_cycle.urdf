<?xml version="1.0"?>
<!--
  Four-finger, 16-joint dexterous hand for the OmniVTLA SDK, proportioned like the Allegro / LEAP
  hands (finger phalanges 16.4 / 54 / 38.4 / 40 mm, Allegro-like joint ranges) with 11 Paxini-style
  tactile pads, written for this project; primitive box geometry only.

  Root hand_base_link = the palm and the mounting flange: z runs from the wrist toward the fingers,
  x is the palm normal (the side the fingers curl toward), y across the palm (index side +y).
  Joints, in the order RobotModel lists them (depth first, siblings by joint name), which is also
  the order of the 16 absolute joint positions in the 25-D hand action:
    index_joint_0..3, middle_joint_0..3, ring_joint_0..3, thumb_joint_0..3
  Finger joint 0 is abduction (about the palm normal x), joints 1-3 flex about local y toward +x.
  Thumb joint 0 swings the thumb from sideways (+y) to in front of the palm, joint 1 tilts it toward
  the fingers, joints 2-3 flex.
  Tactile pads (11; frame at the centre of the contact surface, z = outward normal):
    index_tip_pad, middle_tip_pad, ring_tip_pad, thumb_tip_pad            (distal phalanges)
    index_proximal_pad, middle_proximal_pad, ring_proximal_pad,           (proximal phalanges;
    thumb_proximal_pad                                                     thumb: thumb_link_2)
    palm_upper_pad, palm_mid_pad, palm_lower_pad                          (palm face)
  Other frames: palm_center (centre of the palm face, axes as hand_base_link), <finger>_tip.
-->
<robot name="dexterous_hand">
  <link name="hand_base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="6.6667e-04" ixy="0" ixz="0" iyy="3.6333e-04" iyz="0" izz="3.6333e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.1 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.1 0.1"/></geometry>
    </collision>
  </link>
  <!-- palm_center: on the palm face (x = 0.015), the frame a grasp target refers to -->
  <joint name="palm_center_joint" type="fixed">
    <parent link="hand_base_link"/>
    <child link="palm_center"/>
    <origin xyz="0.015 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="palm_center"/>
  <!-- three palm pads on the palm face, top (near the fingers) to bottom (near the wrist) -->
  <joint name="palm_upper_pad_joint" type="fixed">
    <parent link="hand_base_link"/>
    <child link="palm_upper_pad"/>
    <origin xyz="0.018 0 0.08" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="palm_upper_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="1.6023e-06" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="1.7563e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </collision>
  </link>
  <joint name="palm_mid_pad_joint" type="fixed">
    <parent link="hand_base_link"/>
    <child link="palm_mid_pad"/>
    <origin xyz="0.018 0 0.05" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="palm_mid_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="1.6023e-06" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="1.7563e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </collision>
  </link>
  <joint name="palm_lower_pad_joint" type="fixed">
    <parent link="hand_base_link"/>
    <child link="palm_lower_pad"/>
    <origin xyz="0.018 0 0.02" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="palm_lower_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="1.6023e-06" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="1.7563e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.08 0.003"/></geometry>
    </collision>
  </link>
  <!-- index: joint 0 abduction, joints 1-3 flexion toward local +x -->
  <joint name="index_joint_0" type="revolute">
    <parent link="hand_base_link"/>
    <child link="index_link_0"/>
    <origin xyz="0 0.04 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="index_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="6.6896e-07" ixy="0" ixz="0" iyy="6.6896e-07" iyz="0" izz="8.0000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="index_joint_1" type="revolute">
    <parent link="index_link_0"/>
    <child link="index_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="index_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.7962e-05" ixy="0" ixz="0" iyy="1.7962e-05" iyz="0" izz="4.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="index_joint_2" type="revolute">
    <parent link="index_link_2"/>
    <child link="index_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="index_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.036"/>
      <inertia ixx="5.6237e-06" ixy="0" ixz="0" iyy="5.6237e-06" iyz="0" izz="2.4000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="index_joint_3" type="revolute">
    <parent link="index_link_2"/>
    <child link="index_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="index_link_3">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="4.5000e-06" ixy="0" ixz="0" iyy="4.5000e-06" iyz="0" izz="1.8000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </collision>
  </link>
  <joint name="index_proximal_pad_joint" type="fixed">
    <parent link="index_link_1"/>
    <child link="index_proximal_pad"/>
    <origin xyz="0.013 0 0.027" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="index_proximal_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="2.2725e-07" iyz="0" izz="3.0600e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_pad_joint" type="fixed">
    <parent link="index_link_3"/>
    <child link="index_tip_pad"/>
    <origin xyz="0.013 0 0.022" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="index_tip_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="2.3725e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link_3"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="index_tip"/>
  <!-- middle: joint 0 abduction, joints 1-3 flexion toward local +x -->
  <joint name="middle_joint_0" type="revolute">
    <parent link="hand_base_link"/>
    <child link="middle_link_0"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="middle_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="6.6896e-07" ixy="0" ixz="0" iyy="6.6896e-07" iyz="0" izz="8.0000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="middle_joint_1" type="revolute">
    <parent link="middle_link_0"/>
    <child link="middle_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="middle_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.7962e-05" ixy="0" ixz="0" iyy="1.7962e-05" iyz="0" izz="4.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="middle_joint_2" type="revolute">
    <parent link="middle_link_1"/>
    <child link="middle_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="middle_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.036"/>
      <inertia ixx="5.6237e-06" ixy="0" ixz="0" iyy="5.6237e-06" iyz="0" izz="2.4000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="middle_joint_3" type="revolute">
    <parent link="middle_link_2"/>
    <child link="middle_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="middle_link_3">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="4.5000e-06" ixy="0" ixz="0" iyy="4.5000e-06" iyz="0" izz="1.8000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </collision>
  </link>
  <joint name="middle_proximal_pad_joint" type="fixed">
    <parent link="middle_link_1"/>
    <child link="middle_proximal_pad"/>
    <origin xyz="0.013 0 0.027" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="middle_proximal_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="2.2725e-07" iyz="0" izz="3.0600e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_pad_joint" type="fixed">
    <parent link="middle_link_3"/>
    <child link="middle_tip_pad"/>
    <origin xyz="0.013 0 0.022" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="middle_tip_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="2.3725e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_link_3"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip"/>
  <!-- ring: joint 0 abduction, joints 1-3 flexion toward local +x -->
  <joint name="ring_joint_0" type="revolute">
    <parent link="hand_base_link"/>
    <child link="ring_link_0"/>
    <origin xyz="0 -0.04 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="ring_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="6.6896e-07" ixy="0" ixz="0" iyy="6.6896e-07" iyz="0" izz="8.0000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0164"/></geometry>
    </collision>
  </link>
  <joint name="ring_joint_1" type="revolute">
    <parent link="ring_link_0"/>
    <child link="ring_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="ring_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.7962e-05" ixy="0" ixz="0" iyy="1.7962e-05" iyz="0" izz="4.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="ring_joint_2" type="revolute">
    <parent link="ring_link_1"/>
    <child link="ring_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="ring_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.036"/>
      <inertia ixx="5.6237e-06" ixy="0" ixz="0" iyy="5.6237e-06" iyz="0" izz="2.4000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="ring_joint_3" type="revolute">
    <parent link="ring_link_2"/>
    <child link="ring_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="ring_link_3">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="4.5000e-06" ixy="0" ixz="0" iyy="4.5000e-06" iyz="0" izz="1.8000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </collision>
  </link>
  <joint name="ring_proximal_pad_joint" type="fixed">
    <parent link="ring_link_1"/>
    <child link="ring_proximal_pad"/>
    <origin xyz="0.013 0 0.027" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="ring_proximal_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="2.2725e-07" iyz="0" izz="3.0600e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_pad_joint" type="fixed">
    <parent link="ring_link_3"/>
    <child link="ring_tip_pad"/>
    <origin xyz="0.013 0 0.022" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="ring_tip_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="2.3725e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_link_3"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip"/>
  <!-- thumb: joint 0 opposition, joints 1-3 flexion toward local +x -->
  <joint name="thumb_joint_0" type="revolute">
    <parent link="hand_base_link"/>
    <child link="thumb_link_0"/>
    <origin xyz="0 0.05 0.03" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="thumb_link_0">
    <inertial>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <mass value="0.018"/>
      <inertia ixx="1.0699e-06" ixy="0" ixz="0" iyy="1.0699e-06" iyz="0" izz="1.2000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0177"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0177"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_1" type="revolute">
    <parent link="thumb_link_0"/>
    <child link="thumb_link_1"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="thumb_link_1">
    <inertial>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.8440e-06" ixy="0" ixz="0" iyy="1.8440e-06" iyz="0" izz="8.0000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.038"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.038"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_2" type="revolute">
    <parent link="thumb_link_1"/>
    <child link="thumb_link_2"/>
    <origin xyz="0 0 0.038" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="thumb_link_2">
    <inertial>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <mass value="0.038"/>
      <inertia ixx="9.6329e-06" ixy="0" ixz="0" iyy="9.6329e-06" iyz="0" izz="2.5333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.0514"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.054"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_3" type="revolute">
    <parent link="thumb_link_2"/>
    <child link="thumb_link_3"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="6.0"/>
  </joint>
  <link name="thumb_link_3">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.027"/>
      <inertia ixx="4.5000e-06" ixy="0" ixz="0" iyy="4.5000e-06" iyz="0" izz="1.8000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
    </collision>
  </link>
  <joint name="thumb_proximal_pad_joint" type="fixed">
    <parent link="thumb_link_2"/>
    <child link="thumb_proximal_pad"/>
    <origin xyz="0.013 0 0.0257" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="thumb_proximal_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="2.2725e-07" iyz="0" izz="3.0600e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_pad_joint" type="fixed">
    <parent link="thumb_link_3"/>
    <child link="thumb_tip_pad"/>
    <origin xyz="0.013 0 0.022" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="thumb_tip_pad">
    <inertial>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="8.3250e-08" ixy="0" ixz="0" iyy="1.5850e-07" iyz="0" izz="2.3725e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0015" rpy="0 0 0"/>
      <geometry><box size="0.025 0.018 0.003"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_3"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip"/>
</robot>
