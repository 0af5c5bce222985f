# The scripted cases of the demo (scripts/demo), after the paper. Targets and via points are
# effector (wrist) positions in the robot's base frame (`feet`: x forward, y left, z up; m).
# expect: the outcome classes that count as the case behaving (see target_run.h).
# obstacles (optional): external obstacles placed after the via point, before the target, and
# removed after the case: id, type (sphere, box, cylinder, cone), dimensions in
# shape_msgs/SolidPrimitive's order (sphere [radius]; box [x, y, z]; cylinder, cone [height,
# radius]; m), position [x, y, z] in the base frame, optional orientation [x, y, z, w].
cases:
  - name: fig6_crossing
    description: "paper Fig. 6: start and target outside the yellow zone, the straight path past the thigh through it; no walking"
    effector: left_arm
    # The crossing of avoidance_fig6.test (test/integration/avoidance_fig6.cpp): past the thigh,
    # where the straight path enters the yellow zone. A path in front of the belly stays outside
    # it (the joint limit avoidance keeps the elbow away), so it would not show Fig. 6.
    via: [0.22, 0.15, 0.55]
    target: [-0.20, 0.15, 0.55]
    expect: [reached]
  - name: obstacle_on_path
    description: "external obstacle (the paper's outlook): the Fig. 6 crossing with a sphere on the straight path, placed once the hand is at the via point: the hand goes around it"
    effector: left_arm
    # The via point further forward than fig6_crossing's: the hand starts outside the sphere's
    # yellow zone. The sphere's centre a little below the path: the virtual force on the hand has
    # a side to push to, over the sphere (one centred on the path pushes straight against the
    # motion: the hand may stall in front of it until the robot walks).
    via: [0.30, 0.15, 0.55]
    target: [-0.20, 0.15, 0.55]
    obstacles:
      - {id: ball, type: sphere, dimensions: [0.06], position: [0.15, 0.15, 0.51]}
    expect: [reached]
  - name: fig5b_inside_yellow
    description: "paper Fig. 5(b): a hand target inside the yellow zone next to the thigh: held at the edge of its task interval until the hand stalls, then walked to"
    effector: left_arm
    # The equilibrium of Fig. 5(b) itself, on a standing robot: avoidance_fig5b.test (walking off).
    target: [0.05, 0.10, 0.64]
    expect: [walked]
  - name: fig7_inside_body
    description: "paper Fig. 7: a left-hand target inside the torso: the avoidance holds the hand back, the robot walks and reaches it"
    effector: left_arm
    target: [0.0, 0.0, 1.0]
    expect: [walked]
  - name: walk_beyond_reach
    description: "Section IV: a target beyond the arm's reach in front of the robot: the stretched hand stalls, the robot walks and reaches it"
    effector: right_arm
    target: [0.85, -0.20, 0.85]
    expect: [walked]
