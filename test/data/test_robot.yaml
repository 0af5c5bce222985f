# Capsule model of test_robot.urdf for the robot-config tests (schema: robot_config.h).
# Segments: column, body, upper_arm, forearm, hand, head, carriage, finger_tip (8 segments,
# 28 pairs). Adjacent (tree path through no other segmented link): column-body,
# column-carriage (through pedestal and base), body-upper_arm, body-head (through neck_link),
# upper_arm-forearm, forearm-hand, hand-finger_tip (through finger_r). Listed below:
# body-forearm, head-hand. 28 - 7 - 2 = 19 checked pairs.
zones: {warning: 0.1, yellow: 0.05, red: 0.003}
segments:
  - link: column
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, 0.3], radius: 0.06}
  - link: body
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, 0.4], radius: 0.15}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, 0.2], radius: 0.12}
      - {type: sphere, center: [0, 0, 0.3], radius: 0.14}
  - link: upper_arm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.3], radius: 0.05}
    fine: []
  - link: forearm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.25], radius: 0.045}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.1], radius: 0.045}
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.25], radius: 0.04}
      - {type: capsule, a: [0.01, 0, -0.2], b: [0.01, 0, -0.2], radius: 0.03}   # zero length: a sphere
  - link: hand
    coarse: {type: sphere, center: [0, 0, -0.05], radius: 0.06}
  - link: head
    coarse: {type: sphere, center: [0, 0, 0.1], radius: 0.11}
  - link: carriage
    coarse: {type: capsule, a: [-0.1, 0, 0], b: [0.1, 0, 0], radius: 0.05}
  - link: finger_tip
    coarse: {type: sphere, center: [0, 0, -0.01], radius: 0.01}
exclusions:
  - [body, forearm]
  - [hand, head]
effectors:
  - {name: arm, frame: tool}
  - {name: gaze, frame: head}
rest_posture: {shoulder: 0.3, elbow: -0.5, lift: 0.25}
# A section of another component: parseRobotConfig ignores it.
motion_control: {gain: 1.0}
