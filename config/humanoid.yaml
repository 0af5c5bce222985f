# Robot configuration of the ASIMO-like humanoid (urdf/humanoid.urdf).
# All lengths in metres, angles in radians, points in the frame of the named URDF link.
# Sections: zones, segments, exclusions, effectors, rest_posture (the robot model, read by
# parseRobotConfig, include/self_collision_avoidance/robot_config.h), then one section per
# component (motion_control, collision_avoidance, simulation), each owned by its component.

# Paper Section V: warning zone (coarse -> fine model), yellow zone (avoidance active), red
# zone (emergency stop).
zones: {warning: 0.100, yellow: 0.050, red: 0.003}

# Two-layer capsule model (paper Section II): per segment one coarse primitive that contains
# all of its fine primitives, and the fine primitives, which mirror the URDF <collision>
# elements one to one (cylinder of radius r -> capsule of radius r between its end-cap centres;
# sphere -> sphere).
segments:
  - link: base_link    # pelvis: hip-joint housing and waist
    coarse: {type: capsule, a: [0, -0.06, 0.01], b: [0, 0.06, 0.01], radius: 0.13}
    fine:
      - {type: capsule, a: [0, -0.065, -0.03], b: [0, 0.065, -0.03], radius: 0.075}    # hip-joint housing
      - {type: capsule, a: [-0.01, -0.05, 0.05], b: [-0.01, 0.05, 0.05], radius: 0.085}    # waist
  - link: torso    # torso: belly, chest, shoulder girdle, backpack
    coarse: {type: capsule, a: [-0.04, 0, 0.09], b: [-0.04, 0, 0.22], radius: 0.2}
    fine:
      - {type: capsule, a: [0, -0.045, 0.04], b: [0, 0.045, 0.04], radius: 0.085}    # belly
      - {type: capsule, a: [0.01, -0.07, 0.19], b: [0.01, 0.07, 0.19], radius: 0.1}    # chest
      - {type: capsule, a: [0, -0.09, 0.275], b: [0, 0.09, 0.275], radius: 0.06}    # shoulder girdle
      - {type: capsule, a: [-0.13, -0.06, 0.22], b: [-0.13, 0.06, 0.22], radius: 0.09}    # backpack, upper
      - {type: sphere, center: [-0.12, 0, 0.09], radius: 0.08}    # backpack, lower
  - link: head    # head: helmet sphere
    coarse: {type: sphere, center: [0.01, 0, 0.13], radius: 0.12}
    fine:
      - {type: sphere, center: [0.01, 0, 0.13], radius: 0.12}
  - link: l_upper_arm    # upper arm: shoulder and elbow parts
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.21], radius: 0.055}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.1], radius: 0.055}    # shoulder part
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.21], radius: 0.05}    # elbow part
  - link: l_forearm    # forearm: elbow and wrist parts
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.19], radius: 0.045}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.08], radius: 0.045}    # elbow part
      - {type: capsule, a: [0, 0, -0.08], b: [0, 0, -0.19], radius: 0.04}    # wrist part
  - link: l_hand    # hand: one short capsule from the wrist to the finger tips
    coarse: {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.085], radius: 0.04}
    fine:
      - {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.085], radius: 0.04}
  - link: r_upper_arm    # upper arm: shoulder and elbow parts
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.21], radius: 0.055}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.1], radius: 0.055}    # shoulder part
      - {type: capsule, a: [0, 0, -0.1], b: [0, 0, -0.21], radius: 0.05}    # elbow part
  - link: r_forearm    # forearm: elbow and wrist parts
    coarse: {type: capsule, a: [0, 0, 0], b: [0, 0, -0.19], radius: 0.045}
    fine:
      - {type: capsule, a: [0, 0, 0], b: [0, 0, -0.08], radius: 0.045}    # elbow part
      - {type: capsule, a: [0, 0, -0.08], b: [0, 0, -0.19], radius: 0.04}    # wrist part
  - link: r_hand    # hand: one short capsule from the wrist to the finger tips
    coarse: {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.085], radius: 0.04}
    fine:
      - {type: capsule, a: [0, 0, -0.035], b: [0, 0, -0.085], radius: 0.04}
  - link: l_thigh    # thigh: upper and lower parts
    coarse: {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.24], radius: 0.07}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.12], radius: 0.07}    # upper part
      - {type: capsule, a: [0, 0, -0.12], b: [0, 0, -0.24], radius: 0.06}    # lower part
  - link: l_shin    # shin
    coarse: {type: capsule, a: [0, 0, -0.03], b: [0, 0, -0.22], radius: 0.055}
    fine:
      - {type: capsule, a: [0, 0, -0.03], b: [0, 0, -0.22], radius: 0.055}
  - link: l_foot    # foot: its underside touches the sole plane
    coarse: {type: capsule, a: [-0.05, 0, -0.04], b: [0.11, 0, -0.04], radius: 0.04}
    fine:
      - {type: capsule, a: [-0.05, 0, -0.04], b: [0.11, 0, -0.04], radius: 0.04}
  - link: r_thigh    # thigh: upper and lower parts
    coarse: {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.24], radius: 0.07}
    fine:
      - {type: capsule, a: [0, 0, -0.02], b: [0, 0, -0.12], radius: 0.07}    # upper part
      - {type: capsule, a: [0, 0, -0.12], b: [0, 0, -0.24], radius: 0.06}    # lower part
  - link: r_shin    # shin
    coarse: {type: capsule, a: [0, 0, -0.03], b: [0, 0, -0.22], radius: 0.055}
    fine:
      - {type: capsule, a: [0, 0, -0.03], b: [0, 0, -0.22], radius: 0.055}
  - link: r_foot    # foot: its underside touches the sole plane
    coarse: {type: capsule, a: [-0.05, 0, -0.04], b: [0.11, 0, -0.04], radius: 0.04}
    fine:
      - {type: capsule, a: [-0.05, 0, -0.04], b: [0.11, 0, -0.04], radius: 0.04}

# Pairs never checked, besides the adjacent segments (tree path through no other segment:
# torso-head, torso-upper arms, upper arm-forearm, forearm-hand, pelvis-torso, pelvis-thighs,
# thigh-shin, shin-foot), which are excluded automatically.
exclusions:
  # Rigid relative to each other (torso, pelvis and legs hang on fixed joints): the distance is
  # constant, so no motion could change it (thigh-thigh, torso-thigh are closer than the yellow
  # zone by construction).
  - [base_link, l_shin]
  - [base_link, l_foot]
  - [base_link, r_shin]
  - [base_link, r_foot]
  - [torso, l_thigh]
  - [torso, l_shin]
  - [torso, l_foot]
  - [torso, r_thigh]
  - [torso, r_shin]
  - [torso, r_foot]
  - [l_thigh, l_foot]
  - [l_thigh, r_thigh]
  - [l_thigh, r_shin]
  - [l_thigh, r_foot]
  - [l_shin, r_thigh]
  - [l_shin, r_shin]
  - [l_shin, r_foot]
  - [l_foot, r_thigh]
  - [l_foot, r_shin]
  - [l_foot, r_foot]
  - [r_thigh, r_foot]
  # Cannot meet: the smallest coarse distance over the whole joint range (6000 random
  # arm/head configurations, each of the 8 closest refined by bounded local minimisation) is
  # more than 0.15 m, i.e. these pairs never reach the warning zone. The body and walking DOFs
  # move every segment rigidly and do not change any distance.
  - [base_link, head]
  - [head, l_thigh]
  - [head, r_thigh]
  - [head, l_shin]
  - [head, r_shin]
  - [head, l_foot]
  - [head, r_foot]
  - [l_upper_arm, r_thigh]
  - [r_upper_arm, l_thigh]
  - [l_upper_arm, l_shin]
  - [l_upper_arm, r_shin]
  - [r_upper_arm, l_shin]
  - [r_upper_arm, r_shin]
  - [l_upper_arm, l_foot]
  - [l_upper_arm, r_foot]
  - [r_upper_arm, l_foot]
  - [r_upper_arm, r_foot]
  - [l_forearm, l_shin]
  - [l_forearm, r_shin]
  - [r_forearm, l_shin]
  - [r_forearm, r_shin]
  - [l_forearm, l_foot]
  - [l_forearm, r_foot]
  - [r_forearm, l_foot]
  - [r_forearm, r_foot]
  - [l_hand, l_foot]
  - [l_hand, r_foot]
  - [r_hand, l_foot]
  - [r_hand, r_foot]

# Position tasks: the wrist joint centres (REP 120 frames).
effectors:
  - {name: left_arm, frame: l_wrist}
  - {name: right_arm, frame: r_wrist}

# Rest posture: the default joint center (paper eq. 4, Fig. 5a): arms slightly abducted,
# elbows bent forward, hands in front of and beside the hips; away from every joint limit and
# with every checked pair outside the yellow zone (closest: forearm-torso, 0.084 m).
rest_posture:
  walk_x: 0.0
  walk_y: 0.0
  walk_yaw: 0.0
  body_x: 0.0
  body_y: 0.0
  body_z: 0.0
  body_roll: 0.0
  body_pitch: 0.0
  body_yaw: 0.0
  head_yaw: 0.0
  head_pitch: 0.0
  l_shoulder_pitch: -0.2
  l_shoulder_roll: 0.3
  l_shoulder_yaw: -0.4
  l_elbow: -0.9
  l_wrist_yaw: 0.0
  r_shoulder_pitch: -0.2
  r_shoulder_roll: -0.3
  r_shoulder_yaw: 0.4
  r_elbow: -0.9
  r_wrist_yaw: 0.0

# Input checks (include/self_collision_avoidance/input_checks.h, docs/robustness.md): every nodelet refuses
# a bad input with a throttled message naming the field and keeps its last valid value (targets)
# or holds (joint states). Besides these numbers: non-finite values, empty or unknown frames,
# missing, repeated or unknown-length joint arrays, out-of-order or repeated stamps.
input_checks:
  joint_limit_tolerance: 0.01  # rad or m: a measured position further outside its URDF limits is refused
  max_target_distance: 5.0     # m: a target further from the effector's current position is refused
  max_stamp_offset: 10.0       # s: a joint state or target stamped further from now is refused (stamp 0: now)

# Collision avoidance (paper Section III.B-C; include/self_collision_avoidance/collision_avoidance.h
# documents the equations and the equilibrium). Run-time adjustable through dynamic_reconfigure
# (cfg/CollisionAvoidance.cfg), except red_zone_stop and marker_rate; a private parameter of
# the nodelet with the same name overrides the value here. The zones above are start-up values
# only: the self distance and the avoidance judge every pair by the same zones.
# Where the arm settles: eq. 3 tracks the commanded target exactly, so the hand stops where the
# displacement |x_disp| = g (d_yz - d) of eq. 10 balances target - hand. With the gains below g is
# about 4 (hand), 3 (forearm), 2 (upper arm); a target deeper than approach_distance inside
# pulls with approach_distance only, so the penetration of the yellow zone is at most
# approach_distance / g (<= 15 mm): the hand settles >= 35 mm from the body, >= 32 mm outside the
# red zone, however deep the target. Larger k/C: a stronger nullspace push (targets that some
# posture reaches are reached sooner); larger alpha: a smaller penetration but a slower nullspace
# (the push is proportional to the penetration); larger approach_distance: faster approach of
# targets near the body but deeper penetration for deep ones.
collision_avoidance:
  # false: no virtual force, no task interval (the "avoidance off" runs of the comparison
  # experiments only); zone entries are still reported on avoidance_state, and the red-zone stop
  # stays in force.
  enabled: true
  # The red-zone emergency stop. A start-up entry only (never dynamic_reconfigure): false is for
  # the avoidance-off runs that count red-zone entries, in simulation, and the nodelet warns.
  red_zone_stop: true
  # smallest: only the smallest closest point vector p pushes (the paper); all (the default,
  # beyond the paper): the forces of every pair inside the yellow zone add up. With `smallest` a
  # pair gets no force while another is the smallest, and two pairs that alternate as the
  # smallest each push only part of the time. Measured in docs/method.md (departure 1).
  pairs: all
  # k of eq. 6 (N/m): f = k dx, dx = (d_yz - d) n of eq. 5.
  spring_constant: 1000.0
  # C of eqs. 8-9, diagonal (N m/rad; N/m for the prismatic DOFs): dq = C^-1 J_p^T f. A joint
  # listed under `locked` has C^-1 = 0: the joint center never moves it (walking is a decision
  # of the motion control, paper Section IV).
  compliance:
    default: 2.5
    joints: {}
    locked: [walk_x, walk_y, walk_yaw]
  # Multiplies every C (run-time tuning of the joint-center shift: larger is stiffer).
  compliance_scale: 1.0
  # alpha of eq. 10 (convergence step width). Eq. 10 maps the gradient of the motion control's
  # H (motion_control.joint_center_weights) through the motion control's J#
  # (motion_control.ik_weights, motion_control.damping).
  step_width: 0.03
  # Cap on each axis of the displacement x_disp (m).
  max_displacement: 0.2
  # Low-pass time constants (s; 0: none) of the joint center and of the task interval
  # (displacement and box), so that nothing jumps when the pushing pair switches (Fig. 6, t3).
  joint_center_time_constant: 0.05
  interval_time_constant: 0.02
  # After a reset inside the red zone the stop latches again only if the distance falls this far
  # (m) below its value at the reset; the recovery pushes out meanwhile.
  recovery_tolerance: 0.002
  # Inside the yellow zone the target may pull the effector by at most this much (m): a target
  # deep inside the body pulls the hand in no harder than one this far away, so the penetration
  # stays bounded (see above).
  approach_distance: 0.02
  # all: the limit holds in every direction; against: only against the displacement of eq. 10,
  # across it the target pulls freely (faster along the body, but hands come closer to it);
  # separate (the default): against the displacement and across it, each by
  # approach_distance on its own. With `all` a deep target's pull into the body, which eq. 10
  # cancels, uses up the limit, and a hand held off such a target glides along the body toward
  # it at a few mm/s; with `separate` it glides at up to approach_distance per trajectory time
  # constant (docs/method.md, departure 2).
  approach_limit: separate
  # m, beyond the paper: over this much penetration into the yellow zone the joint center moves
  # from the rest posture to q + dq and the approach limit comes in, smoothly (smoothstep), so that
  # a hand on the boundary does not hover in and out of it; 0: the paper's step (docs/method.md).
  activation_band: 0.005
  # Hz, the rviz markers of the avoidance (task_intervals, virtual_force); 0: none.
  marker_rate: 10.0

# Whole-body motion control (paper Section III.A eqs. 1-4, Section IV), read by
# parseMotionControlConfig (include/self_collision_avoidance/motion_control.h, which documents
# the control law). Units: m, rad, s.
motion_control:
  control_rate: 1000.0         # Hz, control cycle of the MotionControlNodelet (dt = 1/rate)
  joint_state_timeout: 0.05    # s, joint states older than this: hold the last command
  guard_timeout: 0.05          # s, the newest avoidance output (task_intervals, joint_center) computed
                               # from a joint state older than this, or none yet: hold the last
                               # command (no motion without a working guard; ~require_guard)
  tf_timeout: 0.05             # s, how long a target waits for its tf transform
  marker_rate: 10.0            # Hz, target markers (yellow spheres, namespace targets)
  marker_scale: 0.05           # m, diameter of a target marker
  trajectory:                  # Section IV: the trajectory is a low pass toward the target
    time_constant: 0.25        # s, tau of the trajectory low pass
    max_effector_speed: 0.5    # m/s, bound on the trajectory and on the task velocity
    tracking_gain: 20.0        # 1/s, feedback of (trajectory - actual position)
  joint_limit_gain: 50.0       # 1/s, a DOF nears a position limit at most this times its distance
  command_lead: 3.0           # control periods at the velocity limit: a step starts from the last
                              # command, at most this far ahead of the joint state (which lags the
                              # command by the loop's latency; motion_control.h, step 1); 0: from the joint state
  damping: 0.05                # lambda of J# = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1
  ik_weights:                  # W of J# per DOF: a larger weight moves that DOF less
    default: 1.0
    body_x: 10.0               # the upper body shifts relative to the feet only a little
    body_y: 10.0
    body_z: 10.0
    body_roll: 4.0
    body_pitch: 4.0
    body_yaw: 4.0
    walk_x: 4.0                # walking DOFs: in the IK only while walking
    walk_y: 4.0
    walk_yaw: 20.0             # turning is expensive: while walking the base mostly steps
  nullspace_gain: 4.0          # 1/s, xi = -nullspace_gain W_c (q - q~) (eqs. 3, 4)
  joint_center_weights:        # W_c of eq. 4 per DOF (walking DOFs have no joint center)
    default: 1.0
    walk_x: 0.0
    walk_y: 0.0
    walk_yaw: 0.0
  # Section III.A: "a joint limit avoidance cost function is used". Adds to eq. 4's H, for every
  # DOF with limits except the walking DOFs, 1/2 weight (q - clamp(q, e_lo, e_hi))^2: zero over
  # the middle of the range, rising in a border of `border` times the range next to either
  # limit (never nearer the middle than the joint center, so a joint center is still reached
  # exactly; motion_control.h). In the nullspace only: the redundancy keeps the arm out of its
  # limits instead of letting the task drive the shoulder roll into its limit, where a high
  # target beside the shoulder was left out of reach although another posture reaches it
  # (docs/method.md, departure 3). border 0: off.
  joint_limit_avoidance:
    border: 0.3                # fraction of each DOF's range, [0, 0.5)
    weight: 8.0                # w (the unit of joint_center_weights); nullspace_gain (max W_c + w) < control_rate
    fade_displacement: 0.02    # m: the term fades out as a task interval's displacement (eq. 10) grows to this;
                               # in the yellow zone the joint center belongs to the avoidance (motion_control.h)
  walking:                     # Section IV: walk when the target cannot be reached
    enabled: true
    dofs: {x: walk_x, y: walk_y, yaw: walk_yaw}
    # A hand walks when it has stalled short of its target: the distance to the target stays
    # above `threshold` and shrinks by less than stall_progress over stall_time, held back by the
    # avoidance (paper Fig. 7) or at the end of its reach. The paper's threshold is 50 mm; a hand
    # 1-50 mm short would stay there (include/self_collision_avoidance/motion_control.h,
    # docs/method.md, departure 4).
    threshold: 0.0005          # m
    stall_progress: 0.001      # m, a hand that gets closer by less than this ...
    stall_time: 0.3            # s, ... over this long has stalled
    re_reach: true             # a walk that cannot help releases the hand once to reach again
                               # from where its rest position is above or below the target
    gain: 2.0                  # 1/s, base velocity per metre of the anchor's horizontal offset from the target
    max_speed: 0.3             # m/s, per walking x/y DOF
    max_yaw_rate: 0.3          # rad/s
    stop_speed: 0.005          # m/s, walking stops once no hand is stalled and the base is slower
    stop_yaw_rate: 0.02        # rad/s, and turns slower than this

# Kinematic simulator (KinematicSimNodelet, include/self_collision_avoidance/simulation/kinematic_sim.h).
simulation:
  rate: 1000.0                 # Hz, integration step and joint_states rate
  command_timeout: 0.1         # s, joint_command older than this: the joints hold
  lockstep_grace: 0.5          # s (wall clock), lockstep: no joint_command for the current step
                               # within this long: re-publish its joint states and warn

# Self distance (SelfDistanceNodelet, paper Section II): presentation only; the zones above drive
# the computation. Run-time markers on sca/markers while someone subscribes.
self_distance:
  marker_rate: 30.0            # Hz, at most this many MarkerArrays per second (rviz needs no more)
  marker_alpha: 0.5            # opacity of the capsule/sphere markers (distances are opaque)
  arrow_diameter: 0.004        # m, shaft of the closest-point arrows (namespace distances)
  text_height: 0.025           # m, height of the distance labels in mm

# External obstacles (the paper's outlook; topics obstacles and obstacle_cloud, docs/obstacles.md):
# their zones (the self zones unless given), when their data is stale, the point cloud's octree.
obstacles:
  zones: {warning: 0.100, yellow: 0.050, red: 0.003}
  timeout: 0.0               # s; 0: a set holds until replaced (a static scene published once)
  transform_tolerance: 0.1   # s; the latest tf may stand in for the stamp's when at most this older
  max_count: 128
  cloud:
    resolution: 0.02         # m, voxel edge
    timeout: 0.5             # s; a cloud older than this at a joint state: the avoidance holds
    self_filter_padding: 0.02  # m around each fine primitive: the robot's own points
    max_range: 5.0           # m from the root frame's origin
