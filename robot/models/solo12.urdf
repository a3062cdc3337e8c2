<?xml version="1.0"?>
<!-- Solo-12 quadruped: written for this project from the published physical facts
     (masses, CoMs, inertias, joint offsets of the open-hardware Solo-12; joint limits from its driver).
     SI units. Frames: x forward, y left, z up. Leg order FL, FR, HL, HR; joints HAA (axis x), HFE, KFE (axis y).
     Effort 2.5 N.m is the motor-board saturation at 12 A; velocity 80 rad/s is the driver cut-off.
     Collision: a sphere of radius 0.0155 m on each foot, a box for the base, cylinders along the leg segments. -->
<robot name="solo12">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.16115091"/>
      <inertia ixx="0.00578574" ixy="0" ixz="0" iyy="0.01938108" iyz="0" izz="0.02476124"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.448 0.219 0.053"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.448 0.219 0.053"/></geometry>
    </collision>
  </link>
  <link name="FL_SHOULDER">
    <inertial>
      <origin xyz="-0.078707 0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="3.024e-05" ixy="4.671e-05" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <link name="FL_UPPER_LEG">
    <inertial>
      <origin xyz="1.377e-05 0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="4.671e-05" izz="3.024e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="FL_LOWER_LEG">
    <inertial>
      <origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="3.05e-06" izz="2.16e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="FL_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="5.7e-07" ixy="0" ixz="0" iyy="8.4e-07" iyz="0" izz="5.3e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </collision>
  </link>
  <joint name="FL_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FL_SHOULDER"/>
    <origin xyz="0.1946 0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.1" upper="1.1" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FL_HFE" type="revolute">
    <parent link="FL_SHOULDER"/>
    <child link="FL_UPPER_LEG"/>
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="2.05" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FL_KFE" type="revolute">
    <parent link="FL_UPPER_LEG"/>
    <child link="FL_LOWER_LEG"/>
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FL_ANKLE" type="fixed">
    <parent link="FL_LOWER_LEG"/>
    <child link="FL_FOOT"/>
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FR_SHOULDER">
    <inertial>
      <origin xyz="-0.078707 -0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="3.024e-05" ixy="-4.671e-05" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <link name="FR_UPPER_LEG">
    <inertial>
      <origin xyz="-1.377e-05 -0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-4.671e-05" izz="3.024e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="FR_LOWER_LEG">
    <inertial>
      <origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-3.05e-06" izz="2.16e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="FR_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="5.7e-07" ixy="0" ixz="0" iyy="8.4e-07" iyz="0" izz="5.3e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </collision>
  </link>
  <joint name="FR_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FR_SHOULDER"/>
    <origin xyz="0.1946 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.1" upper="1.1" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FR_HFE" type="revolute">
    <parent link="FR_SHOULDER"/>
    <child link="FR_UPPER_LEG"/>
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="2.05" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FR_KFE" type="revolute">
    <parent link="FR_UPPER_LEG"/>
    <child link="FR_LOWER_LEG"/>
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="2.5" velocity="80"/>
  </joint>
  <joint name="FR_ANKLE" type="fixed">
    <parent link="FR_LOWER_LEG"/>
    <child link="FR_FOOT"/>
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HL_SHOULDER">
    <inertial>
      <origin xyz="0.078707 0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="3.024e-05" ixy="4.671e-05" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <link name="HL_UPPER_LEG">
    <inertial>
      <origin xyz="1.377e-05 0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="4.671e-05" izz="3.024e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="HL_LOWER_LEG">
    <inertial>
      <origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="3.05e-06" izz="2.16e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="HL_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="5.7e-07" ixy="0" ixz="0" iyy="8.4e-07" iyz="0" izz="5.3e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </collision>
  </link>
  <joint name="HL_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="HL_SHOULDER"/>
    <origin xyz="-0.1946 0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.1" upper="1.1" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HL_HFE" type="revolute">
    <parent link="HL_SHOULDER"/>
    <child link="HL_UPPER_LEG"/>
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="2.05" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HL_KFE" type="revolute">
    <parent link="HL_UPPER_LEG"/>
    <child link="HL_LOWER_LEG"/>
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HL_ANKLE" type="fixed">
    <parent link="HL_LOWER_LEG"/>
    <child link="HL_FOOT"/>
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HR_SHOULDER">
    <inertial>
      <origin xyz="0.078707 -0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="3.024e-05" ixy="-4.671e-05" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <link name="HR_UPPER_LEG">
    <inertial>
      <origin xyz="-1.377e-05 -0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-4.671e-05" izz="3.024e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.01935853 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="HR_LOWER_LEG">
    <inertial>
      <origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-3.05e-06" izz="2.16e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.008 -0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="HR_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="5.7e-07" ixy="0" ixz="0" iyy="8.4e-07" iyz="0" izz="5.3e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0155"/></geometry>
    </collision>
  </link>
  <joint name="HR_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="HR_SHOULDER"/>
    <origin xyz="-0.1946 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.1" upper="1.1" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HR_HFE" type="revolute">
    <parent link="HR_SHOULDER"/>
    <child link="HR_UPPER_LEG"/>
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="2.05" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HR_KFE" type="revolute">
    <parent link="HR_UPPER_LEG"/>
    <child link="HR_LOWER_LEG"/>
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="2.5" velocity="80"/>
  </joint>
  <joint name="HR_ANKLE" type="fixed">
    <parent link="HR_LOWER_LEG"/>
    <child link="HR_FOOT"/>
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
  </joint>
</robot>
