# Robot configuration of 'h1_description', written by fit_capsules from package://self_collision_avoidance/test/data/h1/h1.urdf:
#   fit_capsules test/data/h1/h1.urdf --out test/data/h1/h1.yaml
# Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component
# sections copied from package://self_collision_avoidance/config/humanoid.yaml, which documents them.
# Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are
# rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from
# the primitives' surface to the geometry (how far the model stands out of the real body).
# No geometry (no segment): imu_link
# Visual geometry only, not used (the URDF has collision geometry elsewhere): logo_link

# Paper Section V (from the template).
zones: {warning: 0.1, yellow: 0.05, red: 0.003}

# The URDF's root link has mass: its base floats. The paper's walking DOFs (Section IV) are a
# virtual planar base from odom to the root, at the standing height (the lowest
# segment point on z = 0 at the rest posture).
floating_base:
  frame: odom
  joints: {x: walk_x, y: walk_y, yaw: walk_yaw}
  height: 1.0435

segments:
  - link: pelvis  # collision: 1 sphere; trunk link
    coarse: {type: sphere, center: [0, 0, 0], radius: 0.05}  # volume 1 x geometry, max protrusion 0 mm
    fine:  # 1 primitive: volume 1 x geometry, max protrusion 0 mm
      - {type: sphere, center: [0, 0, 0], radius: 0.05}
  - link: left_hip_yaw_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.01, 0, 0], b: [0.03, 0, 0], radius: 0.01}  # volume 1.67 x geometry, max protrusion 9.9 mm
    fine:  # 1 primitive: volume 1.67 x geometry, max protrusion 9.9 mm
      - {type: capsule, a: [0.01, 0, 0], b: [0.03, 0, 0], radius: 0.01}
  - link: left_hip_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0.055, 0], b: [0, 0.065, 0], radius: 0.02}  # volume 3.67 x geometry, max protrusion 19.9 mm; WARNING: the coarse primitive is 3.7 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 3.67 x geometry, max protrusion 19.9 mm
      - {type: capsule, a: [0, 0.055, 0], b: [0, 0.065, 0], radius: 0.02}
  - link: left_hip_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}  # volume 1.33 x geometry, max protrusion 49.6 mm
    fine:  # 1 primitive: volume 1.33 x geometry, max protrusion 49.6 mm
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}
  - link: left_knee_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}  # volume 1.33 x geometry, max protrusion 49.6 mm
    fine:  # 1 primitive: volume 1.33 x geometry, max protrusion 49.6 mm
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}
  - link: left_ankle_link  # collision: 1 box
    coarse: {type: capsule, a: [-0.09, 0, -0.05], b: [0.19, 0, -0.05], radius: 0.0193}  # volume 1.76 x geometry, max protrusion 18.8 mm
    fine:  # 1 primitive: volume 1.76 x geometry, max protrusion 18.8 mm
      - {type: capsule, a: [-0.09, 0, -0.05], b: [0.19, 0, -0.05], radius: 0.0193}
  - link: right_hip_yaw_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.01, 0, 0], b: [0.03, 0, 0], radius: 0.01}  # volume 1.67 x geometry, max protrusion 9.9 mm
    fine:  # 1 primitive: volume 1.67 x geometry, max protrusion 9.9 mm
      - {type: capsule, a: [0.01, 0, 0], b: [0.03, 0, 0], radius: 0.01}
  - link: right_hip_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, -0.055, 0], b: [0, -0.065, 0], radius: 0.02}  # volume 3.67 x geometry, max protrusion 19.9 mm; WARNING: the coarse primitive is 3.7 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 3.67 x geometry, max protrusion 19.9 mm
      - {type: capsule, a: [0, -0.055, 0], b: [0, -0.065, 0], radius: 0.02}
  - link: right_hip_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}  # volume 1.33 x geometry, max protrusion 49.6 mm
    fine:  # 1 primitive: volume 1.33 x geometry, max protrusion 49.6 mm
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}
  - link: right_knee_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}  # volume 1.33 x geometry, max protrusion 49.6 mm
    fine:  # 1 primitive: volume 1.33 x geometry, max protrusion 49.6 mm
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.3], radius: 0.05}
  - link: right_ankle_link  # collision: 1 box
    coarse: {type: capsule, a: [-0.09, 0, -0.05], b: [0.19, 0, -0.05], radius: 0.0193}  # volume 1.76 x geometry, max protrusion 18.8 mm
    fine:  # 1 primitive: volume 1.76 x geometry, max protrusion 18.8 mm
      - {type: capsule, a: [-0.09, 0, -0.05], b: [0.19, 0, -0.05], radius: 0.0193}
  - link: torso_link  # collision: 1 box; trunk link
    coarse: {type: capsule, a: [0, -0.08, 0.15], b: [0, 0.08, 0.15], radius: 0.0661}  # volume 2.66 x geometry, max protrusion 65.7 mm
    fine:  # 8 primitives: volume 1.49 x geometry (Monte Carlo), max protrusion 23.3 mm
      - {type: capsule, a: [-0.02, -0.08, 0.1125], b: [-0.02, 0.08, 0.1125], radius: 0.0236}
      - {type: capsule, a: [0.02, -0.08, 0.1125], b: [0.02, 0.08, 0.1125], radius: 0.0236}
      - {type: capsule, a: [-0.02, -0.08, 0.1375], b: [-0.02, 0.08, 0.1375], radius: 0.0236}
      - {type: capsule, a: [0.02, -0.08, 0.1375], b: [0.02, 0.08, 0.1375], radius: 0.0236}
      - {type: capsule, a: [-0.02, -0.08, 0.1625], b: [-0.02, 0.08, 0.1625], radius: 0.0236}
      - {type: capsule, a: [0.02, -0.08, 0.1625], b: [0.02, 0.08, 0.1625], radius: 0.0236}
      - {type: capsule, a: [-0.02, -0.08, 0.1875], b: [-0.02, 0.08, 0.1875], radius: 0.0236}
      - {type: capsule, a: [0.02, -0.08, 0.1875], b: [0.02, 0.08, 0.1875], radius: 0.0236}
  - link: d435_left_imager_link  # collision: 1 sphere
    coarse: {type: sphere, center: [0, 0, 0], radius: 0.001}  # volume 1 x geometry, max protrusion 0 mm
    fine:  # 1 primitive: volume 1 x geometry, max protrusion 0 mm
      - {type: sphere, center: [0, 0, 0], radius: 0.001}
  - link: d435_rgb_module_link  # collision: 1 sphere
    coarse: {type: sphere, center: [0, 0, 0], radius: 0.001}  # volume 1 x geometry, max protrusion 0 mm
    fine:  # 1 primitive: volume 1 x geometry, max protrusion 0 mm
      - {type: sphere, center: [0, 0, 0], radius: 0.001}
  - link: left_shoulder_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, -0.03, 0], b: [0, -0.07, 0], radius: 0.03}  # volume 2 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 2 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [0, -0.03, 0], b: [0, -0.07, 0], radius: 0.03}
  - link: left_shoulder_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.045], radius: 0.04}  # volume 6.33 x geometry, max protrusion 39.9 mm; WARNING: the coarse primitive is 6.3 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 6.33 x geometry, max protrusion 39.9 mm
      - {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.045], radius: 0.04}
  - link: left_shoulder_yaw_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.105], b: [0, 0, -0.115], radius: 0.04}  # volume 6.33 x geometry, max protrusion 39.9 mm; WARNING: the coarse primitive is 6.3 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 6.33 x geometry, max protrusion 39.9 mm
      - {type: capsule, a: [0, 0, -0.105], b: [0, 0, -0.115], radius: 0.04}
  - link: left_elbow_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.08, 0, 0], b: [0.17, 0, 0], radius: 0.0301}  # volume 1.44 x geometry, max protrusion 29.8 mm
    fine:  # 1 primitive: volume 1.44 x geometry, max protrusion 29.8 mm
      - {type: capsule, a: [0.08, 0, 0], b: [0.17, 0, 0], radius: 0.0301}
  - link: mid360_link  # collision: 1 sphere
    coarse: {type: sphere, center: [0, 0, 0], radius: 0.001}  # volume 1 x geometry, max protrusion 0 mm
    fine:  # 1 primitive: volume 1 x geometry, max protrusion 0 mm
      - {type: sphere, center: [0, 0, 0], radius: 0.001}
  - link: right_shoulder_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0.03, 0], b: [0, 0.07, 0], radius: 0.03}  # volume 2 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 2 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [0, 0.03, 0], b: [0, 0.07, 0], radius: 0.03}
  - link: right_shoulder_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.045], radius: 0.04}  # volume 6.33 x geometry, max protrusion 39.9 mm; WARNING: the coarse primitive is 6.3 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 6.33 x geometry, max protrusion 39.9 mm
      - {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.045], radius: 0.04}
  - link: right_shoulder_yaw_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0, 0, -0.105], b: [0, 0, -0.115], radius: 0.04}  # volume 6.33 x geometry, max protrusion 39.9 mm; WARNING: the coarse primitive is 6.3 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 1 primitive: volume 6.33 x geometry, max protrusion 39.9 mm
      - {type: capsule, a: [0, 0, -0.105], b: [0, 0, -0.115], radius: 0.04}
  - link: right_elbow_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.08, 0, 0], b: [0.17, 0, 0], radius: 0.0301}  # volume 1.44 x geometry, max protrusion 29.8 mm
    fine:  # 1 primitive: volume 1.44 x geometry, max protrusion 29.8 mm
      - {type: capsule, a: [0.08, 0, 0], b: [0.17, 0, 0], radius: 0.0301}

# Pairs never checked.
# Adjacent (the tree path between them passes through no other segment; the loader excludes them
# anyway): [pelvis, left_hip_yaw_link] [pelvis, right_hip_yaw_link] [pelvis, torso_link]
# [left_hip_yaw_link, left_hip_roll_link] [left_hip_roll_link, left_hip_pitch_link]
# [left_hip_pitch_link, left_knee_link] [left_knee_link, left_ankle_link]
# [right_hip_yaw_link, right_hip_roll_link] [right_hip_roll_link, right_hip_pitch_link]
# [right_hip_pitch_link, right_knee_link] [right_knee_link, right_ankle_link]
# [torso_link, d435_left_imager_link] [torso_link, d435_rgb_module_link]
# [torso_link, left_shoulder_pitch_link] [torso_link, mid360_link]
# [torso_link, right_shoulder_pitch_link] [left_shoulder_pitch_link, left_shoulder_roll_link]
# [left_shoulder_roll_link, left_shoulder_yaw_link] [left_shoulder_yaw_link, left_elbow_link]
# [right_shoulder_pitch_link, right_shoulder_roll_link]
# [right_shoulder_roll_link, right_shoulder_yaw_link] [right_shoulder_yaw_link, right_elbow_link]
# Listed below, each with the rule that excludes it:
# - rigid: no DOF changes their relative pose (every joint between them is fixed): their distance
#   is a constant of the design that the avoidance could not change;
# - neighbours: every joint between them is in one joint group, revolute joints one after the
#   other whose axes pass within 50 mm of one point (a 2- or 3-axis joint; links on fixed
#   joints are one body): they meet at that joint by construction, like adjacent links, whichever
#   parts of the joint carry geometry (the comment gives the nearest they come);
# - inseparable: the largest distance of their fine models over the DOFs on the tree path between
#   them is below the yellow zone (50 mm): no motion takes them out of it (in contact throughout
#   where it is 0 or less).
# Separation search of 198 pairs: a grid over the limits of up to 4 path DOFs, 2000 random samples
# (seed 1) of the path DOFs of the 117 pairs with more, each refined by a coordinate ascent.
exclusions:
  - [pelvis, left_hip_roll_link]  # neighbours: one joint group between them (left_hip_yaw_joint, left_hip_roll_joint; axes within 19.7 mm of one point; nearest 129.2 mm)
  - [pelvis, left_hip_pitch_link]  # neighbours: one joint group between them (left_hip_yaw_joint, left_hip_roll_joint, left_hip_pitch_joint; axes within 19.7 mm of one point; nearest 15.1 mm)
  - [pelvis, right_hip_roll_link]  # neighbours: one joint group between them (right_hip_yaw_joint, right_hip_roll_joint; axes within 19.7 mm of one point; nearest 129.2 mm)
  - [pelvis, right_hip_pitch_link]  # neighbours: one joint group between them (right_hip_yaw_joint, right_hip_roll_joint, right_hip_pitch_joint; axes within 19.7 mm of one point; nearest 15.1 mm)
  - [left_hip_yaw_link, left_hip_pitch_link]  # neighbours: one joint group between them (left_hip_roll_joint, left_hip_pitch_joint; axes within 19.7 mm of one point; nearest 75.2 mm)
  - [right_hip_yaw_link, right_hip_pitch_link]  # neighbours: one joint group between them (right_hip_roll_joint, right_hip_pitch_joint; axes within 19.7 mm of one point; nearest 75.2 mm)
  - [torso_link, left_shoulder_roll_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 176.8 mm)
  - [torso_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest -8.2 mm)
  - [torso_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 176.8 mm)
  - [torso_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest -8.2 mm)
  - [d435_left_imager_link, left_shoulder_pitch_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 283.6 mm)
  - [d435_left_imager_link, left_shoulder_roll_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 219.6 mm)
  - [d435_left_imager_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 15.5 mm)
  - [d435_left_imager_link, right_shoulder_pitch_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 297.2 mm)
  - [d435_left_imager_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 241.7 mm)
  - [d435_left_imager_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 37.5 mm)
  - [d435_rgb_module_link, left_shoulder_pitch_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 278.6 mm)
  - [d435_rgb_module_link, left_shoulder_roll_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 210.9 mm)
  - [d435_rgb_module_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 6.7 mm)
  - [d435_rgb_module_link, right_shoulder_pitch_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 303.2 mm)
  - [d435_rgb_module_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 251.9 mm)
  - [d435_rgb_module_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 47.7 mm)
  - [left_shoulder_pitch_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 121.8 mm)
  - [left_shoulder_pitch_link, mid360_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 259.7 mm)
  - [left_shoulder_roll_link, mid360_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 205.2 mm)
  - [left_shoulder_yaw_link, mid360_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 16.1 mm)
  - [mid360_link, right_shoulder_pitch_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint; axes within 10.3 mm of one point; nearest 259.7 mm)
  - [mid360_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 10.3 mm of one point; nearest 205.2 mm)
  - [mid360_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 16.1 mm)
  - [right_shoulder_pitch_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 10.3 mm of one point; nearest 121.8 mm)
  - [d435_left_imager_link, d435_rgb_module_link]  # rigid: 13 mm apart in every posture (no DOF between them)
  - [d435_left_imager_link, mid360_link]  # rigid: 64.2 mm apart in every posture (no DOF between them)
  - [d435_rgb_module_link, mid360_link]  # rigid: 69.6 mm apart in every posture (no DOF between them)

# Position tasks: the tips of the two longest chains from the trunk 'torso_link'.
effectors:
  - {name: left_arm, frame: left_elbow_link, point: [0.17, 0, 0]}
  - {name: right_arm, frame: right_elbow_link, point: [0.17, 0, 0]}

# Rest posture (the joint center of eq. 4 outside the yellow zone): mid-range.
# Closest checked pair there: left_shoulder_pitch_link - right_shoulder_pitch_link at 0.1238 m (clear of the yellow zone + 0.01 m).
rest_posture:
  walk_x: 0
  walk_y: 0
  walk_yaw: 0
  left_hip_yaw_joint: 0
  left_hip_roll_joint: 0
  left_hip_pitch_joint: 0
  left_knee_joint: 0
  left_ankle_joint: 0
  right_hip_yaw_joint: 0
  right_hip_roll_joint: 0
  right_hip_pitch_joint: 0
  right_knee_joint: 0
  right_ankle_joint: 0
  torso_joint: 0
  left_shoulder_pitch_joint: 0
  left_shoulder_roll_joint: 1.385
  left_shoulder_yaw_joint: 1.575
  left_elbow_joint: 0.68
  right_shoulder_pitch_joint: 0
  right_shoulder_roll_joint: -1.385
  right_shoulder_yaw_joint: -1.575
  right_elbow_joint: 0.68

# The sections below are copied from package://self_collision_avoidance/config/humanoid.yaml, joint names mapped to this robot:
#   'body_yaw' -> 'torso_joint' (the same role: trunk revolute z)
#   dropped 'body_pitch' (not a DOF of h1_description): motion_control.ik_weights.body_pitch: 4.0
#   dropped 'body_roll' (not a DOF of h1_description): motion_control.ik_weights.body_roll: 4.0
#   dropped 'body_x' (not a DOF of h1_description): motion_control.ik_weights.body_x: 10.0
#   dropped 'body_y' (not a DOF of h1_description): motion_control.ik_weights.body_y: 10.0
#   dropped 'body_z' (not a DOF of h1_description): motion_control.ik_weights.body_z: 10.0

input_checks:
  joint_limit_tolerance: 0.01
  max_target_distance: 5.0
  max_stamp_offset: 10.0

collision_avoidance:
  enabled: true
  red_zone_stop: true
  pairs: all
  spring_constant: 1000.0
  compliance:
    default: 2.5
    joints: {}
    locked: [walk_x, walk_y, walk_yaw]
  compliance_scale: 1.0
  step_width: 0.03
  max_displacement: 0.2
  joint_center_time_constant: 0.05
  interval_time_constant: 0.02
  recovery_tolerance: 0.002
  approach_distance: 0.02
  approach_limit: separate
  activation_band: 0.005
  marker_rate: 10.0

motion_control:
  control_rate: 1000.0
  joint_state_timeout: 0.05
  guard_timeout: 0.05
  tf_timeout: 0.05
  marker_rate: 10.0
  marker_scale: 0.05
  trajectory:
    time_constant: 0.25
    max_effector_speed: 0.5
    tracking_gain: 20.0
  joint_limit_gain: 50.0
  command_lead: 3.0
  damping: 0.05
  ik_weights:
    default: 1.0
    torso_joint: 4.0
    walk_x: 4.0
    walk_y: 4.0
    walk_yaw: 20.0
  nullspace_gain: 4.0
  joint_center_weights:
    default: 1.0
    walk_x: 0.0
    walk_y: 0.0
    walk_yaw: 0.0
  joint_limit_avoidance:
    border: 0.3
    weight: 8.0
    fade_displacement: 0.02
  walking:
    enabled: true
    dofs: {x: walk_x, y: walk_y, yaw: walk_yaw}
    threshold: 0.0005
    stall_progress: 0.001
    stall_time: 0.3
    re_reach: true
    gain: 2.0
    max_speed: 0.3
    max_yaw_rate: 0.3
    stop_speed: 0.005
    stop_yaw_rate: 0.02
  commanded_joints: [walk_x, walk_y, walk_yaw, torso_joint, left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_joint, right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_joint]

simulation:
  rate: 1000.0
  command_timeout: 0.1
  lockstep_grace: 0.5

self_distance:
  marker_rate: 30.0
  marker_alpha: 0.5
  arrow_diameter: 0.004
  text_height: 0.025

obstacles:
  zones: {warning: 0.100, yellow: 0.050, red: 0.003}
  timeout: 0.0
  transform_tolerance: 0.1
  max_count: 128
  cloud:
    resolution: 0.02
    timeout: 0.5
    self_filter_padding: 0.02
    max_range: 5.0
