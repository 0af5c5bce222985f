<?xml version="1.0"?>
<!-- ASIMO-like humanoid for self_collision_avoidance (Sugiura et al., Humanoids 2006).
     About 1.3 m tall: soles at z = 0, waist (base_link) at 0.62 m, hip joints at 0.60 m,
     shoulder joints at 1.00 m, top of the head at 1.30 m. x forward, y left, z up.

     The 21 DOF of the paper's whole-body model:
       3 planar walking DOFs  walk_x, walk_y, walk_yaw   (odom -> feet)
       6 virtual body DOFs    body_x/y/z, body_roll/pitch/yaw (feet -> base_link): the
                              upper body relative to the feet, standing for the legs; the
                              legs hang rigidly (fixed joints) from base_link
       2 head DOFs            head_yaw, head_pitch
      10 arm DOFs             {l,r}_shoulder_pitch/roll/yaw, {l,r}_elbow, {l,r}_wrist_yaw

     Arm sign conventions (every axis is a positive unit axis; right-hand rule):
       all zero            arms hang straight down along -z
       shoulder_pitch  -   swings the arm forward (and up); + backward
       shoulder_roll   +   abducts the LEFT arm, adducts the RIGHT arm (limits mirrored)
       shoulder_yaw    -   turns the bent LEFT forearm inwards, + the RIGHT one (mirrored)
       elbow           -   flexes the forearm forward; 0 is the stretched arm
       wrist_yaw           about the forearm axis

     Collision geometry: cylinders and spheres only. config/humanoid.yaml mirrors it as the
     fine capsule model: a cylinder of radius r is the capsule of radius r between its two
     end-cap centres; a sphere is a sphere (test/unit/shipped_model_test.cpp checks this).
     Visual geometry draws the same capsules (cylinder plus two end spheres).
     Generated from one description together with the capsule YAML; edit both together. -->
<robot name="humanoid">
  <material name="white"><color rgba="0.93 0.93 0.93 1"/></material>
  <material name="grey"><color rgba="0.55 0.57 0.62 1"/></material>
  <material name="dark"><color rgba="0.25 0.26 0.30 1"/></material>
  <material name="visor"><color rgba="0.05 0.05 0.08 1"/></material>

  <link name="odom">
  </link>

  <!-- planar walking: x of the feet frame in odom -->
  <joint name="walk_x" type="prismatic">
    <parent link="odom"/>
    <child link="walk_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" velocity="0.3" effort="1000"/>
  </joint>
  <link name="walk_x_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- planar walking: y of the feet frame in odom -->
  <joint name="walk_y" type="prismatic">
    <parent link="walk_x_link"/>
    <child link="walk_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-100" upper="100" velocity="0.3" effort="1000"/>
  </joint>
  <link name="walk_y_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- planar walking: heading of the feet frame (+ turns left) -->
  <joint name="walk_yaw" type="revolute">
    <parent link="walk_y_link"/>
    <child link="feet"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" velocity="0.5" effort="1000"/>
  </joint>
  <link name="feet">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- virtual upper-body DOFs (stand for the legs): waist position relative to the feet; origin at the waist height 0.62 m -->
  <joint name="body_x" type="prismatic">
    <parent link="feet"/>
    <child link="body_x_link"/>
    <origin xyz="0 0 0.62" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="0.05" velocity="0.3" effort="1000"/>
  </joint>
  <link name="body_x_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <joint name="body_y" type="prismatic">
    <parent link="body_x_link"/>
    <child link="body_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="0.05" velocity="0.3" effort="1000"/>
  </joint>
  <link name="body_y_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- - lowers the waist (knees bend), + raises it (legs nearly stretched at 0.02) -->
  <joint name="body_z" type="prismatic">
    <parent link="body_y_link"/>
    <child link="body_z_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.02" velocity="0.3" effort="1000"/>
  </joint>
  <link name="body_z_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- waist orientation relative to the feet, rotating about the waist point -->
  <joint name="body_roll" type="revolute">
    <parent link="body_z_link"/>
    <child link="body_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.15" upper="0.15" velocity="1" effort="500"/>
  </joint>
  <link name="body_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- + leans the upper body forward -->
  <joint name="body_pitch" type="revolute">
    <parent link="body_roll_link"/>
    <child link="body_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.4" velocity="1" effort="500"/>
  </joint>
  <link name="body_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- + turns the upper body to the left -->
  <joint name="body_yaw" type="revolute">
    <parent link="body_pitch_link"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="500"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0754667" ixy="0" ixz="0" iyy="0.0676" iyz="0" izz="0.0754667"/>
    </inertial>
    <visual><origin xyz="0 0 -0.03" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.075" length="0.13"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 -0.065 -0.03" rpy="0 0 0"/><geometry><sphere radius="0.075"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0.065 -0.03" rpy="0 0 0"/><geometry><sphere radius="0.075"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.01 0 0.05" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.085" length="0.1"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.01 -0.05 0.05" rpy="0 0 0"/><geometry><sphere radius="0.085"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.01 0.05 0.05" rpy="0 0 0"/><geometry><sphere radius="0.085"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 -0.03" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.075" length="0.13"/></geometry></collision>
    <collision><origin xyz="-0.01 0 0.05" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.085" length="0.1"/></geometry></collision>
  </link>

  <joint name="torso_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="-0.04 0 0.155" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.286125" ixy="0" ixz="0" iyy="0.286125" iyz="0" izz="0.3"/>
    </inertial>
    <visual><origin xyz="0 0 0.04" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.085" length="0.09"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 -0.045 0.04" rpy="0 0 0"/><geometry><sphere radius="0.085"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0.045 0.04" rpy="0 0 0"/><geometry><sphere radius="0.085"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.01 0 0.19" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.14"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.01 -0.07 0.19" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.01 0.07 0.19" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0.275" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.18"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 -0.09 0.275" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0.09 0.275" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.13 0 0.22" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.09" length="0.12"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.13 -0.06 0.22" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.13 0.06 0.22" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.12 0 0.09" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.085" length="0.09"/></geometry></collision>
    <collision><origin xyz="0.01 0 0.19" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.14"/></geometry></collision>
    <collision><origin xyz="0 0 0.275" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.18"/></geometry></collision>
    <collision><origin xyz="-0.13 0 0.22" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.09" length="0.12"/></geometry></collision>
    <collision><origin xyz="-0.12 0 0.09" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>

  <!-- + looks to the left -->
  <joint name="head_yaw" type="revolute">
    <parent link="torso"/>
    <child link="head_yaw_link"/>
    <origin xyz="0 0 0.33" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4" upper="1.4" velocity="2" effort="5"/>
  </joint>
  <link name="head_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry><material name="dark"/></visual>
  </link>

  <!-- + looks down -->
  <joint name="head_pitch" type="revolute">
    <parent link="head_yaw_link"/>
    <child link="head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4" upper="0.6" velocity="2" effort="5"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0.13" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.01728" ixy="0" ixz="0" iyy="0.01728" iyz="0" izz="0.01728"/>
    </inertial>
    <visual><origin xyz="0.01 0 0.13" rpy="0 0 0"/><geometry><sphere radius="0.12"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.095 0 0.13" rpy="0 0 0"/><geometry><box size="0.06 0.18 0.09"/></geometry><material name="visor"/></visual>
    <collision><origin xyz="0.01 0 0.13" rpy="0 0 0"/><geometry><sphere radius="0.12"/></geometry></collision>
  </link>

  <!-- left arm. At 0 the arm hangs down along -z. shoulder_pitch: - swings the arm forward (and up), + backward -->
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder_pitch_link"/>
    <origin xyz="0 0.2 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="1" velocity="2.5" effort="30"/>
  </joint>
  <link name="l_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <!-- shoulder_roll: + abducts the left arm (away from the body), - adducts it (towards the thigh) -->
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_pitch_link"/>
    <child link="l_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="1.6" velocity="2.5" effort="30"/>
  </joint>
  <link name="l_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.058"/></geometry><material name="dark"/></visual>
  </link>

  <!-- shoulder_yaw (about the upper arm): with the elbow bent, - turns the left hand inwards (across the belly), + outwards -->
  <joint name="l_shoulder_yaw" type="revolute">
    <parent link="l_shoulder_roll_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1" velocity="3" effort="15"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.105" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0099125" ixy="0" ixz="0" iyy="0.0099125" iyz="0" izz="0.00226875"/>
    </inertial>
    <visual><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.155" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.21" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.155" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry></collision>
  </link>

  <!-- elbow: - flexes the forearm forward, 0 is the stretched arm (no hyperextension) -->
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" velocity="3" effort="20"/>
  </joint>
  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00510833" ixy="0" ixz="0" iyy="0.00510833" iyz="0" izz="0.0010125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.04" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.08" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.135" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.08" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.19" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.04" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision>
    <collision><origin xyz="0 0 -0.135" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry></collision>
  </link>

  <!-- wrist_yaw: about the forearm axis -->
  <joint name="l_wrist_yaw" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="3" effort="5"/>
  </joint>
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00032"/>
    </inertial>
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 -0.035" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 -0.085" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>

  <!-- effector reference point: the wrist joint centre -->
  <joint name="l_wrist_frame" type="fixed">
    <parent link="l_hand"/>
    <child link="l_wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_wrist">
  </link>

  <!-- right arm. At 0 the arm hangs down along -z. shoulder_pitch: - swings the arm forward (and up), + backward -->
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder_pitch_link"/>
    <origin xyz="0 -0.2 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="1" velocity="2.5" effort="30"/>
  </joint>
  <link name="r_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <!-- shoulder_roll: - abducts the right arm (away from the body), + adducts it (towards the thigh) -->
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_pitch_link"/>
    <child link="r_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="0.35" velocity="2.5" effort="30"/>
  </joint>
  <link name="r_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.058"/></geometry><material name="dark"/></visual>
  </link>

  <!-- shoulder_yaw (about the upper arm): with the elbow bent, + turns the right hand inwards (across the belly), - outwards -->
  <joint name="r_shoulder_yaw" type="revolute">
    <parent link="r_shoulder_roll_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1.6" velocity="3" effort="15"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.105" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0099125" ixy="0" ixz="0" iyy="0.0099125" iyz="0" izz="0.00226875"/>
    </inertial>
    <visual><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.155" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.21" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.155" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry></collision>
  </link>

  <!-- elbow: - flexes the forearm forward, 0 is the stretched arm (no hyperextension) -->
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" velocity="3" effort="20"/>
  </joint>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00510833" ixy="0" ixz="0" iyy="0.00510833" iyz="0" izz="0.0010125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.04" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.08" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.135" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.08" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.19" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.04" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision>
    <collision><origin xyz="0 0 -0.135" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry></collision>
  </link>

  <!-- wrist_yaw: about the forearm axis -->
  <joint name="r_wrist_yaw" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="3" effort="5"/>
  </joint>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00043" iyz="0" izz="0.00032"/>
    </inertial>
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 -0.035" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 -0.085" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>

  <!-- effector reference point: the wrist joint centre -->
  <joint name="r_wrist_frame" type="fixed">
    <parent link="r_hand"/>
    <child link="r_wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist">
  </link>

  <!-- left leg: fixed; the leg motion is represented by the virtual body DOFs -->
  <joint name="l_hip" type="fixed">
    <parent link="base_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0.075 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0329333" ixy="0" ixz="0" iyy="0.0329333" iyz="0" izz="0.0098"/>
    </inertial>
    <visual><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.18" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.24" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.18" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>

  <joint name="l_knee" type="fixed">
    <parent link="l_thigh"/>
    <child link="l_shin"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
  </joint>
  <link name="l_shin">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0143958" ixy="0" ixz="0" iyy="0.0143958" iyz="0" izz="0.00378125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.19"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.22" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.19"/></geometry></collision>
  </link>

  <joint name="l_ankle" type="fixed">
    <parent link="l_shin"/>
    <child link="l_foot"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.03 0 -0.04" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00096" ixy="0" ixz="0" iyy="0.00448" iyz="0" izz="0.00448"/>
    </inertial>
    <visual><origin xyz="0.03 0 -0.04" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.05 0 -0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.11 0 -0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.03 0 -0.04" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry></collision>
  </link>

  <!-- sole frame: on the ground (z = 0) when the body DOFs are 0 -->
  <joint name="l_sole_frame" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="l_sole">
  </link>

  <!-- right leg: fixed; the leg motion is represented by the virtual body DOFs -->
  <joint name="r_hip" type="fixed">
    <parent link="base_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 -0.075 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0329333" ixy="0" ixz="0" iyy="0.0329333" iyz="0" izz="0.0098"/>
    </inertial>
    <visual><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.18" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.24" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.18" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>

  <joint name="r_knee" type="fixed">
    <parent link="r_thigh"/>
    <child link="r_shin"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
  </joint>
  <link name="r_shin">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0143958" ixy="0" ixz="0" iyy="0.0143958" iyz="0" izz="0.00378125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.19"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 -0.22" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.19"/></geometry></collision>
  </link>

  <joint name="r_ankle" type="fixed">
    <parent link="r_shin"/>
    <child link="r_foot"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.03 0 -0.04" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00096" ixy="0" ixz="0" iyy="0.00448" iyz="0" izz="0.00448"/>
    </inertial>
    <visual><origin xyz="0.03 0 -0.04" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="-0.05 0 -0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0.11 0 -0.04" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.03 0 -0.04" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry></collision>
  </link>

  <!-- sole frame: on the ground (z = 0) when the body DOFs are 0 -->
  <joint name="r_sole_frame" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="r_sole">
  </link>
</robot>
