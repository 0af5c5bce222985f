<?xml version="1.0"?>
<!-- A small upper body for the self-distance unit tests (test/unit/self_distance_test.cpp),
     independent of urdf/humanoid.urdf: a torso on a fixed base, a pelvis with two thighs, a head,
     two 3-DOF arms (shoulder pitch and roll, elbow) and hands. -->
<robot name="self_distance_robot">
  <link name="world"/>
  <link name="torso"/>
  <link name="pelvis"/>
  <link name="l_thigh"/>
  <link name="r_thigh"/>
  <link name="head"/>
  <link name="l_shoulder_link"/>
  <link name="l_upper_arm"/>
  <link name="l_forearm"/>
  <link name="l_hand"/>
  <link name="r_shoulder_link"/>
  <link name="r_upper_arm"/>
  <link name="r_forearm"/>
  <link name="r_hand"/>

  <joint name="torso_joint" type="fixed">
    <parent link="world"/><child link="torso"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
  </joint>
  <joint name="pelvis_joint" type="fixed">
    <parent link="torso"/><child link="pelvis"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
  </joint>
  <joint name="l_hip" type="fixed">
    <parent link="pelvis"/><child link="l_thigh"/>
    <origin xyz="0 0.1 -0.1" rpy="0 0 0"/>
  </joint>
  <joint name="r_hip" type="fixed">
    <parent link="pelvis"/><child link="r_thigh"/>
    <origin xyz="0 -0.1 -0.1" rpy="0 0 0"/>
  </joint>
  <joint name="neck" type="fixed">
    <parent link="torso"/><child link="head"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>

  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="l_shoulder_link"/>
    <origin xyz="0 0.25 0.35" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="2"/>
  </joint>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_link"/><child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/><child link="l_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="10" velocity="2"/>
  </joint>
  <joint name="l_wrist" type="fixed">
    <parent link="l_forearm"/><child link="l_hand"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>

  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/><child link="r_shoulder_link"/>
    <origin xyz="0 -0.25 0.35" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="2"/>
  </joint>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_link"/><child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/><child link="r_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="10" velocity="2"/>
  </joint>
  <joint name="r_wrist" type="fixed">
    <parent link="r_forearm"/><child link="r_hand"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
</robot>
