# Capsule model of test/data/self_distance_robot.urdf for the self-distance unit tests. Every
# fine primitive lies inside its segment's coarse primitive (the test checks it), so the
# two-layer result must equal brute-force fine x fine whenever the minimum is inside the warning
# zone. Fine models mix capsules and spheres to exercise every FCL shape pair.
zones: {warning: 0.100, yellow: 0.050, red: 0.003}
segments:
  - link: torso
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, 0.4], radius: 0.16}
    fine:
      - {type: capsule, a: [0, 0.06, 0], b: [0, 0.06, 0.4], radius: 0.09}
      - {type: capsule, a: [0, -0.06, 0], b: [0, -0.06, 0.4], radius: 0.09}
      - {type: capsule, a: [0.05, 0, 0.1], b: [0.05, 0, 0.3], radius: 0.1}
      - {type: sphere, center: [0, 0, 0.2], radius: 0.15}
  - link: pelvis
    coarse: {type: capsule, a: [0, -0.1, 0], b: [0, 0.1, 0], radius: 0.1}
  - link: head
    coarse: {type: sphere, center: [0, 0, 0.08], radius: 0.1}
  - link: l_thigh
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.35], radius: 0.08}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.33], radius: 0.075}
  - link: r_thigh
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.35], radius: 0.08}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.33], radius: 0.075}
  - link: l_upper_arm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.25], radius: 0.06}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.12], radius: 0.055}
      - {type: capsule, a: [0, 0, -0.12], b: [0, 0, -0.25], radius: 0.05}
  - link: l_forearm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.22], radius: 0.05}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.2], radius: 0.045}
      - {type: sphere, center: [0, 0, -0.22], radius: 0.05}
  - link: l_hand
    coarse: {type: sphere, center: [0, 0, -0.04], radius: 0.045}
  - link: r_upper_arm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.25], radius: 0.06}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.12], radius: 0.055}
      - {type: capsule, a: [0, 0, -0.12], b: [0, 0, -0.25], radius: 0.05}
  - link: r_forearm
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.22], radius: 0.05}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.2], radius: 0.045}
      - {type: sphere, center: [0, 0, -0.22], radius: 0.05}
  - link: r_hand
    coarse: {type: sphere, center: [0, 0, -0.04], radius: 0.045}
exclusions:
  - [head, l_hand]  # listed only to exercise exclusions: the test checks it is never evaluated
effectors:
  - {name: left_arm, frame: l_hand}
  - {name: right_arm, frame: r_hand}
rest_posture: {l_elbow: -0.3, r_elbow: -0.3}
