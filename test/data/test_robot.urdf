<?xml version="1.0"?>
<!-- A small robot that uses every joint kind the kinematics supports: revolute, continuous
     (with and without <limit>), prismatic (also along a skew, non-unit axis), fixed, mimic joints
     (one mimicking a mimic, one sharing its DOF with another joint on the same chain), branches,
     and origins with non-trivial rpy. Used by the kinematics, robot-config and joint-name-map
     tests (test/data/test_robot.yaml is its capsule model). -->
<robot name="test_robot">
  <link name="base"/>
  <link name="pedestal"/>
  <link name="column"/>
  <link name="body"/>
  <link name="upper_arm"/>
  <link name="forearm"/>
  <link name="hand"/>
  <link name="tool"/>
  <link name="finger_l"/>
  <link name="finger_r"/>
  <link name="finger_tip"/>
  <link name="neck_link"/>
  <link name="head"/>
  <link name="rotor"/>
  <link name="carriage"/>

  <joint name="mount" type="fixed">
    <parent link="base"/>
    <child link="pedestal"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="pedestal"/>
    <child link="column"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="100" velocity="0.2"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="column"/>
    <child link="body"/>
    <origin xyz="0.05 0 0.3" rpy="0.1 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="1.5"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper_arm"/>
    <origin xyz="0 0.2 0.1" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="20" velocity="3"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.01 0 -0.25" rpy="0 0.5 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="4"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.1" rpy="0.2 0 0"/>
  </joint>
  <joint name="finger_left" type="prismatic">
    <parent link="hand"/>
    <child link="finger_l"/>
    <origin xyz="0 0.02 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>
  </joint>
  <!-- finger_right = -finger_left; finger_tip_joint = 2 * finger_right + 0.1 = -2 * finger_left + 0.1 -->
  <joint name="finger_right" type="prismatic">
    <parent link="hand"/>
    <child link="finger_r"/>
    <origin xyz="0 -0.02 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" effort="5" velocity="0.1"/>
    <mimic joint="finger_left" multiplier="-1" offset="0"/>
  </joint>
  <joint name="finger_tip_joint" type="revolute">
    <parent link="finger_r"/>
    <child link="finger_tip"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="finger_right" multiplier="2" offset="0.1"/>
  </joint>
  <joint name="neck" type="revolute">
    <parent link="body"/>
    <child link="neck_link"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="5" velocity="2"/>
  </joint>
  <!-- on the same chain as neck and driven by it: the two columns add up -->
  <joint name="head_tilt" type="revolute">
    <parent link="neck_link"/>
    <child link="head"/>
    <origin xyz="0.02 0 0.1" rpy="0 0 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
    <mimic joint="neck" multiplier="0.5" offset="0.2"/>
  </joint>
  <!-- continuous without <limit>: no velocity limit -->
  <joint name="spinner" type="continuous">
    <parent link="body"/>
    <child link="rotor"/>
    <origin xyz="-0.1 0 0.2" rpy="0 0.7 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <origin xyz="0 -0.3 0.05" rpy="0 0 -0.2"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.3" upper="0.3" effort="50" velocity="0.5"/>
  </joint>
</robot>
