# Robot configuration of 'biped7', written by fit_capsules from package://self_collision_avoidance/urdf/biped7.urdf:
#   fit_capsules urdf/biped7.urdf --out config/biped7.yaml
# Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component
# sections copied from package://self_collision_avoidance/config/humanoid.yaml, which documents them.
# Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are
# rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from
# the primitives' surface to the geometry (how far the model stands out of the real body).
# No geometry (no segment): odom WalkXLink WalkYLink Footprint LeftSole RightSole WaistYawLink LeftShoulderPitchLink LeftShoulderRollLink LeftWristYawLink LeftWristPitchLink LeftPalm NeckYawLink RightShoulderPitchLink RightShoulderRollLink RightWristYawLink RightWristPitchLink RightPalm

# Paper Section V (from the template).
zones: {warning: 0.1, yellow: 0.05, red: 0.003}

segments:
  - link: Pelvis  # collision: 1 mesh; trunk link
    coarse: {type: capsule, a: [0, -0.0632, 0], b: [0, 0.0632, 0], radius: 0.1182}  # volume 1.47 x geometry, max protrusion 35.2 mm
    fine:  # 1 primitive: volume 1.47 x geometry, max protrusion 35.2 mm
      - {type: capsule, a: [0, -0.0632, 0], b: [0, 0.0632, 0], radius: 0.1182}
  - link: LeftThigh  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3388], radius: 0.0727}  # volume 1.37 x geometry, max protrusion 22.1 mm
    fine:  # 2 primitives: volume 1.3 x geometry (Monte Carlo), max protrusion 17.7 mm
      - {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3169], radius: 0.0727}
      - {type: sphere, center: [0, 0, -0.3842], radius: 0.0273}
  - link: LeftShin  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3384], radius: 0.0517}  # volume 1.35 x geometry, max protrusion 19 mm
    fine:  # 2 primitives: volume 1.28 x geometry (Monte Carlo), max protrusion 14.8 mm
      - {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3181], radius: 0.0517}
      - {type: sphere, center: [0, 0, -0.3686], radius: 0.0215}
  - link: LeftFoot  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}  # volume 1.63 x geometry, max protrusion 23.9 mm
    fine:  # 1 primitive: volume 1.63 x geometry, max protrusion 23.9 mm
      - {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
  - link: RightThigh  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3388], radius: 0.0727}  # volume 1.37 x geometry, max protrusion 22.1 mm
    fine:  # 2 primitives: volume 1.3 x geometry (Monte Carlo), max protrusion 17.7 mm
      - {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3169], radius: 0.0727}
      - {type: sphere, center: [0, 0, -0.3842], radius: 0.0273}
  - link: RightShin  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3384], radius: 0.0517}  # volume 1.35 x geometry, max protrusion 19 mm
    fine:  # 2 primitives: volume 1.28 x geometry (Monte Carlo), max protrusion 14.8 mm
      - {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3181], radius: 0.0517}
      - {type: sphere, center: [0, 0, -0.3686], radius: 0.0215}
  - link: RightFoot  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}  # volume 1.63 x geometry, max protrusion 23.9 mm
    fine:  # 1 primitive: volume 1.63 x geometry, max protrusion 23.9 mm
      - {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
  - link: Torso  # collision: 1 mesh; trunk link
    coarse: {type: capsule, a: [0, 0, 0.1983], b: [0, 0, 0.3362], radius: 0.2035}  # volume 2.67 x geometry, max protrusion 107.4 mm
    fine:  # 3 primitives: volume 1.37 x geometry (Monte Carlo), max protrusion 35.4 mm
      - {type: capsule, a: [0, -0.0684, 0.1174], b: [0, 0.0684, 0.1174], radius: 0.0975}
      - {type: capsule, a: [0, -0.0744, 0.2117], b: [0, 0.0744, 0.2117], radius: 0.1131}
      - {type: capsule, a: [0, -0.0783, 0.3362], b: [0, 0.0783, 0.3362], radius: 0.1251}
  - link: LeftUpperArm  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2406], radius: 0.0523}  # volume 1.26 x geometry, max protrusion 15.2 mm
    fine:  # 2 primitives: volume 1.2 x geometry (Monte Carlo), max protrusion 11.1 mm
      - {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2258], radius: 0.0522}
      - {type: sphere, center: [0, 0, -0.2748], radius: 0.0181}
  - link: LeftForearm  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2282], radius: 0.042}  # volume 1.29 x geometry, max protrusion 13 mm
    fine:  # 2 primitives: volume 1.23 x geometry (Monte Carlo), max protrusion 10.3 mm
      - {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2152], radius: 0.042}
      - {type: sphere, center: [0, 0, -0.2539], radius: 0.0163}
  - link: LeftHand  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0214], b: [0, 0, -0.1283], radius: 0.0437}  # volume 2.66 x geometry, max protrusion 24.5 mm
    fine:  # 3 primitives: volume 1.44 x geometry (Monte Carlo), max protrusion 11.9 mm
      - {type: capsule, a: [0.0261, 0, -0.0213], b: [0.0246, 0, -0.1372], radius: 0.0175}
      - {type: capsule, a: [0, 0, -0.0186], b: [0, 0, -0.1414], radius: 0.0287}
      - {type: capsule, a: [-0.0262, 0, -0.0214], b: [-0.0246, 0, -0.1371], radius: 0.0174}
  - link: Head  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0125, 0, 0.1038], b: [0.0075, 0, 0.1362], radius: 0.099}  # volume 1.34 x geometry, max protrusion 19.6 mm
    fine:  # 1 primitive: volume 1.34 x geometry, max protrusion 19.6 mm
      - {type: capsule, a: [0.0125, 0, 0.1038], b: [0.0075, 0, 0.1362], radius: 0.099}
  - link: RightUpperArm  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2406], radius: 0.0523}  # volume 1.26 x geometry, max protrusion 15.2 mm
    fine:  # 2 primitives: volume 1.2 x geometry (Monte Carlo), max protrusion 11.1 mm
      - {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2258], radius: 0.0522}
      - {type: sphere, center: [0, 0, -0.2748], radius: 0.0181}
  - link: RightForearm  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2282], radius: 0.042}  # volume 1.29 x geometry, max protrusion 13 mm
    fine:  # 2 primitives: volume 1.23 x geometry (Monte Carlo), max protrusion 10.3 mm
      - {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2152], radius: 0.042}
      - {type: sphere, center: [0, 0, -0.2539], radius: 0.0163}
  - link: RightHand  # collision: 1 mesh
    coarse: {type: capsule, a: [0, 0, -0.0214], b: [0, 0, -0.1283], radius: 0.0437}  # volume 2.66 x geometry, max protrusion 24.5 mm
    fine:  # 3 primitives: volume 1.44 x geometry (Monte Carlo), max protrusion 11.9 mm
      - {type: capsule, a: [0.0261, 0, -0.0213], b: [0.0246, 0, -0.1372], radius: 0.0175}
      - {type: capsule, a: [0, 0, -0.0186], b: [0, 0, -0.1414], radius: 0.0287}
      - {type: capsule, a: [-0.0262, 0, -0.0214], b: [-0.0246, 0, -0.1371], radius: 0.0174}

# Pairs never checked.
# Adjacent (the tree path between them passes through no other segment; the loader excludes them
# anyway): [Pelvis, LeftThigh] [Pelvis, RightThigh] [Pelvis, Torso] [LeftThigh, LeftShin]
# [LeftShin, LeftFoot] [RightThigh, RightShin] [RightShin, RightFoot] [Torso, LeftUpperArm]
# [Torso, Head] [Torso, RightUpperArm] [LeftUpperArm, LeftForearm] [LeftForearm, LeftHand]
# [RightUpperArm, RightForearm] [RightForearm, RightHand]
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
# Separation search of 70 pairs: a grid over the limits of up to 4 path DOFs, 2000 random samples
# (seed 1) of the path DOFs of the 59 pairs with more, each refined by a coordinate ascent.
exclusions:
  - [LeftThigh, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 124.6 mm)
  - [LeftShin, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 535.4 mm)
  - [LeftFoot, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 923.6 mm)
  - [RightThigh, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 124.6 mm)
  - [RightShin, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 535.4 mm)
  - [RightFoot, Torso]  # neighbours: one joint group between them (WaistYaw, WaistPitch; axes within 0 mm of one point; nearest 923.6 mm)
  - [Pelvis, LeftShin]  # rigid: 312.4 mm apart in every posture (no DOF between them)
  - [Pelvis, LeftFoot]  # rigid: 700.3 mm apart in every posture (no DOF between them)
  - [Pelvis, RightShin]  # rigid: 312.4 mm apart in every posture (no DOF between them)
  - [Pelvis, RightFoot]  # rigid: 700.3 mm apart in every posture (no DOF between them)
  - [LeftThigh, LeftFoot]  # rigid: 356.6 mm apart in every posture (no DOF between them)
  - [LeftThigh, RightThigh]  # rigid: 34.6 mm apart in every posture (no DOF between them)
  - [LeftThigh, RightShin]  # rigid: 89 mm apart in every posture (no DOF between them)
  - [LeftThigh, RightFoot]  # rigid: 391.9 mm apart in every posture (no DOF between them)
  - [LeftShin, RightThigh]  # rigid: 89 mm apart in every posture (no DOF between them)
  - [LeftShin, RightShin]  # rigid: 76.6 mm apart in every posture (no DOF between them)
  - [LeftShin, RightFoot]  # rigid: 100.8 mm apart in every posture (no DOF between them)
  - [LeftFoot, RightThigh]  # rigid: 391.9 mm apart in every posture (no DOF between them)
  - [LeftFoot, RightShin]  # rigid: 100.8 mm apart in every posture (no DOF between them)
  - [LeftFoot, RightFoot]  # rigid: 66.2 mm apart in every posture (no DOF between them)
  - [RightThigh, RightFoot]  # rigid: 356.6 mm apart in every posture (no DOF between them)

# Position tasks: the tips of the two longest chains from the trunk 'Torso'.
effectors:
  - {name: left_arm, frame: LeftPalm}
  - {name: right_arm, frame: RightPalm}

# Rest posture (the joint center of eq. 4 outside the yellow zone): mid-range.
# Closest checked pair there: LeftUpperArm - Head at 0.1669 m (clear of the yellow zone + 0.01 m).
rest_posture:
  WalkX: 0
  WalkY: 0
  WalkYaw: 0
  WaistYaw: 0
  WaistPitch: 0.175
  LeftShoulderPitch: -1
  LeftShoulderRoll: 0.975
  LeftShoulderYaw: 0
  LeftElbow: 1.2
  LeftWristYaw: 0
  LeftWristPitch: 0
  LeftWristRoll: 0
  NeckYaw: 0
  NeckPitch: 0.1
  RightShoulderPitch: -1
  RightShoulderRoll: -0.975
  RightShoulderYaw: 0
  RightElbow: 1.2
  RightWristYaw: 0
  RightWristPitch: 0
  RightWristRoll: 0

# The sections below are copied from package://self_collision_avoidance/config/humanoid.yaml, joint names mapped to this robot:
#   'walk_x' -> 'WalkX' (the same role: walking x)
#   'walk_y' -> 'WalkY' (the same role: walking y)
#   'walk_yaw' -> 'WalkYaw' (the same role: walking yaw)
#   'body_pitch' -> 'WaistPitch' (the same role: trunk revolute y)
#   'body_yaw' -> 'WaistYaw' (the same role: trunk revolute z)
#   dropped 'body_roll' (not a DOF of biped7): motion_control.ik_weights.body_roll: 4.0
#   dropped 'body_x' (not a DOF of biped7): motion_control.ik_weights.body_x: 10.0
#   dropped 'body_y' (not a DOF of biped7): motion_control.ik_weights.body_y: 10.0
#   dropped 'body_z' (not a DOF of biped7): motion_control.ik_weights.body_z: 10.0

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
    locked: [WalkX, WalkY, WalkYaw]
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
    WaistPitch: 4.0
    WaistYaw: 4.0
    WalkX: 4.0
    WalkY: 4.0
    WalkYaw: 20.0
  nullspace_gain: 4.0
  joint_center_weights:
    default: 1.0
    WalkX: 0.0
    WalkY: 0.0
    WalkYaw: 0.0
  joint_limit_avoidance:
    border: 0.3
    weight: 8.0
    fade_displacement: 0.02
  walking:
    enabled: true
    dofs: {x: WalkX, y: WalkY, yaw: WalkYaw}
    threshold: 0.0005
    stall_progress: 0.001
    stall_time: 0.3
    re_reach: true
    gain: 2.0
    max_speed: 0.3
    max_yaw_rate: 0.3
    stop_speed: 0.005
    stop_yaw_rate: 0.02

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
