<?xml version="1.0"?>
<!--
  UR5 (CB3) arm written for the OmniVTLA SDK from Universal Robots' published standard DH parameters
  (see README.md in this directory). Not derived from any other URDF.

  Kinematics: a DH link transform is A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Each link frame
  here is the DH frame i-1 rotated by theta_i (the joint motion), so joint i+1's origin is the fixed
  remainder Tz(d_i) Tx(a_i) Rx(alpha_i) = xyz="a_i 0 d_i" rpy="alpha_i 0 0", every joint turns about
  its local z, and base_link -> tool0 equals the closed-form DH product A_1 ... A_6 exactly.

    i   d_i [m]    a_i [m]    alpha_i
    1   0.089159   0          pi/2
    2   0          -0.425     0
    3   0          -0.39225   0
    4   0.10915    0          pi/2
    5   0.09465    0          -pi/2
    6   0.0823     0          0

  Limits: +-2 pi on every joint (the UR5 data sheet's +-360 deg), 180 deg/s (pi rad/s); torque
  150 N m for the size-3 joints (base, shoulder, elbow), 28 N m for the size-1 wrist joints.
  Masses are UR's published link masses; centres of mass are UR's published values (given in DH
  frame i) moved into these link frames; inertia tensors are solid-cylinder approximations.
  Geometry: primitive cylinders only.
-->
<robot name="ur5">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.004433" ixy="0" ixz="0" iyy="0.004433" iyz="0" izz="0.0072"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>

  <!-- Link 1: turns about the base z axis; carries the shoulder motor at height d1. -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.063549" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010268" ixy="0" ixz="0" iyy="0.010268" iyz="0" izz="0.00666"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- Link 2 (upper arm): DH step 1 = Tz(d1) Rx(pi/2); the arm extends along -x by |a2|. -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.010491" ixy="0" ixz="0" iyy="0.131577" iyz="0" izz="0.131577"/>
    </inertial>
    <visual>
      <origin xyz="-0.2125 0 0.13585" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.425"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.2125 0 0.13585" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.425"/></geometry>
    </collision>
  </link>

  <!-- Link 3 (forearm): DH step 2 = Tx(a2). -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.00182" ixy="0" ixz="0" iyy="0.030079" iyz="0" izz="0.030079"/>
    </inertial>
    <visual>
      <origin xyz="-0.196125 0 0.01615" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.39225"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.196125 0 0.01615" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.39225"/></geometry>
    </collision>
  </link>

  <!-- Link 4 (wrist 1): DH step 3 = Tx(a3). -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.001503" ixy="0" ixz="0" iyy="0.001503" iyz="0" izz="0.000975"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.054575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.054575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </collision>
  </link>

  <!-- Link 5 (wrist 2): DH step 4 = Tz(d4) Rx(pi/2). -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.001503" ixy="0" ixz="0" iyy="0.001503" iyz="0" izz="0.000975"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.047325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.047325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
    </collision>
  </link>

  <!-- Link 6 (wrist 3, the flange): DH step 5 = Tz(d5) Rx(-pi/2). -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.0000801" ixy="0" ixz="0" iyy="0.0000801" iyz="0" izz="0.000132"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0823"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.04115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0823"/></geometry>
    </collision>
  </link>

  <!-- Tool flange frame: DH step 6 = Tz(d6); z points out of the flange. -->
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
