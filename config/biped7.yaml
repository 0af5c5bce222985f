# Robot configuration of 'biped7', written by fit_capsules from package://self_collision_avoidance/urdf/biped7.urdf:
#   fit_capsules urdf/biped7.urdf --out config/biped7.yaml
# Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component
# sections copied from package://self_collision_avoidance/config/humanoid.yaml.
# Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are
# rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from
# the primitives' surface to the geometry (how far the model stands out of the real body).
# No geometry (no segment): odom WalkXLink WalkYLink Footprint LeftSole RightSole WaistYawLink LeftShoulderPitchLink LeftShoulderRollLink LeftWristYawLink LeftWristPitchLink LeftPalm NeckYawLink RightShoulderPitchLink RightShoulderRollLink RightWristYawLink RightWristPitchLink RightPalm

# Paper Section V (from the template).
zones: {warning: 0.1, yellow: 0.05, red: 0.003}

segments:
  - link: Pelvis
    # collision: 1 mesh; trunk link
    # coarse: volume 1.47 x geometry, max protrusion 35.2 mm
    # fine (1): volume 1.47 x geometry, max protrusion 35.2 mm
    coarse: {type: capsule, a: [0, -0.0632, 0], b: [0, 0.0632, 0], radius: 0.1182}
    fine:
      - {type: capsule, a: [0, -0.0632, 0], b: [0, 0.0632, 0], radius: 0.1182}
  - link: LeftThigh
    # collision: 1 mesh
    # coarse: volume 1.37 x geometry, max protrusion 22.1 mm
    # fine (2): volume 1.3 x geometry (Monte Carlo), max protrusion 17.7 mm
    coarse: {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3388], radius: 0.0727}
    fine:
      - {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3169], radius: 0.0727}
      - {type: sphere, center: [0, 0, -0.3842], radius: 0.0273}
  - link: LeftShin
    # collision: 1 mesh
    # coarse: volume 1.35 x geometry, max protrusion 19 mm
    # fine (2): volume 1.28 x geometry (Monte Carlo), max protrusion 14.8 mm
    coarse: {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3384], radius: 0.0517}
    fine:
      - {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3181], radius: 0.0517}
      - {type: sphere, center: [0, 0, -0.3686], radius: 0.0215}
  - link: LeftFoot
    # collision: 1 mesh
    # coarse: volume 1.63 x geometry, max protrusion 23.9 mm
    # fine (1): volume 1.63 x geometry, max protrusion 23.9 mm
    coarse: {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
    fine:
      - {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
  - link: RightThigh
    # collision: 1 mesh
    # coarse: volume 1.37 x geometry, max protrusion 22.1 mm
    # fine (2): volume 1.3 x geometry (Monte Carlo), max protrusion 17.7 mm
    coarse: {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3388], radius: 0.0727}
    fine:
      - {type: capsule, a: [0, 0, -0.0418], b: [0, 0, -0.3169], radius: 0.0727}
      - {type: sphere, center: [0, 0, -0.3842], radius: 0.0273}
  - link: RightShin
    # collision: 1 mesh
    # coarse: volume 1.35 x geometry, max protrusion 19 mm
    # fine (2): volume 1.28 x geometry (Monte Carlo), max protrusion 14.8 mm
    coarse: {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3384], radius: 0.0517}
    fine:
      - {type: capsule, a: [0, 0, -0.0316], b: [0, 0, -0.3181], radius: 0.0517}
      - {type: sphere, center: [0, 0, -0.3686], radius: 0.0215}
  - link: RightFoot
    # collision: 1 mesh
    # coarse: volume 1.63 x geometry, max protrusion 23.9 mm
    # fine (1): volume 1.63 x geometry, max protrusion 23.9 mm
    coarse: {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
    fine:
      - {type: capsule, a: [-0.0395, 0, -0.045], b: [0.1195, 0, -0.045], radius: 0.0569}
  - link: Torso
    # collision: 1 mesh; trunk link
    # coarse: volume 2.67 x geometry, max protrusion 107.4 mm
    # fine (3): volume 1.37 x geometry (Monte Carlo), max protrusion 35.4 mm
    coarse: {type: capsule, a: [0, 0, 0.1983], b: [0, 0, 0.3362], radius: 0.2035}
    fine:
      - {type: capsule, a: [0, -0.0684, 0.1174], b: [0, 0.0684, 0.1174], radius: 0.0975}
      - {type: capsule, a: [0, -0.0744, 0.2117], b: [0, 0.0744, 0.2117], radius: 0.1131}
      - {type: capsule, a: [0, -0.0783, 0.3362], b: [0, 0.0783, 0.3362], radius: 0.1251}
  - link: LeftUpperArm
    # collision: 1 mesh
    # coarse: volume 1.26 x geometry, max protrusion 15.2 mm
    # fine (2): volume 1.2 x geometry (Monte Carlo), max protrusion 11.1 mm
    coarse: {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2406], radius: 0.0523}
    fine:
      - {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2258], radius: 0.0522}
      - {type: sphere, center: [0, 0, -0.2748], radius: 0.0181}
  - link: LeftForearm
    # collision: 1 mesh
    # coarse: volume 1.29 x geometry, max protrusion 13 mm
    # fine (2): volume 1.23 x geometry (Monte Carlo), max protrusion 10.3 mm
    coarse: {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2282], radius: 0.042}
    fine:
      - {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2152], radius: 0.042}
      - {type: sphere, center: [0, 0, -0.2539], radius: 0.0163}
  - link: LeftHand
    # collision: 1 mesh
    # coarse: volume 2.47 x geometry, max protrusion 24.2 mm
    # fine (1): volume 2.47 x geometry, max protrusion 24.2 mm
    coarse: {type: capsule, a: [0, 0, -0.0291], b: [0, 0, -0.1268], radius: 0.0433}
    fine:
      - {type: capsule, a: [0, 0, -0.0291], b: [0, 0, -0.1268], radius: 0.0433}
  - link: Head
    # collision: 1 mesh
    # coarse: volume 1.34 x geometry, max protrusion 19.6 mm
    # fine (1): volume 1.34 x geometry, max protrusion 19.6 mm
    coarse: {type: capsule, a: [0.0125, 0, 0.1038], b: [0.0075, 0, 0.1362], radius: 0.099}
    fine:
      - {type: capsule, a: [0.0125, 0, 0.1038], b: [0.0075, 0, 0.1362], radius: 0.099}
  - link: RightUpperArm
    # collision: 1 mesh
    # coarse: volume 1.26 x geometry, max protrusion 15.2 mm
    # fine (2): volume 1.2 x geometry (Monte Carlo), max protrusion 11.1 mm
    coarse: {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2406], radius: 0.0523}
    fine:
      - {type: capsule, a: [0, 0, -0.0172], b: [0, 0, -0.2258], radius: 0.0522}
      - {type: sphere, center: [0, 0, -0.2748], radius: 0.0181}
  - link: RightForearm
    # collision: 1 mesh
    # coarse: volume 1.29 x geometry, max protrusion 13 mm
    # fine (2): volume 1.23 x geometry (Monte Carlo), max protrusion 10.3 mm
    coarse: {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2282], radius: 0.042}
    fine:
      - {type: capsule, a: [0, 0, -0.0169], b: [0, 0, -0.2152], radius: 0.042}
      - {type: sphere, center: [0, 0, -0.2539], radius: 0.0163}
  - link: RightHand
    # collision: 1 mesh
    # coarse: volume 2.47 x geometry, max protrusion 24.2 mm
    # fine (1): volume 2.47 x geometry, max protrusion 24.2 mm
    coarse: {type: capsule, a: [0, 0, -0.0291], b: [0, 0, -0.1268], radius: 0.0433}
    fine:
      - {type: capsule, a: [0, 0, -0.0291], b: [0, 0, -0.1268], radius: 0.0433}

# Pairs never checked.
# Adjacent (the tree path between them passes through no other segment; the loader excludes them
# anyway): [Pelvis, LeftThigh] [Pelvis, RightThigh] [Pelvis, Torso] [LeftThigh, LeftShin] [LeftShin, LeftFoot] [RightThigh, RightShin] [RightShin, RightFoot] [Torso, LeftUpperArm] [Torso, Head] [Torso, RightUpperArm] [LeftUpperArm, LeftForearm] [LeftForearm, LeftHand] [RightUpperArm, RightForearm] [RightForearm, RightHand]
exclusions:
  # Rigid: no DOF changes their relative pose (every joint between them is fixed), so their distance
  # is a constant of the design and the avoidance could not change it.
  - [Pelvis, LeftShin]
  - [Pelvis, LeftFoot]
  - [Pelvis, RightShin]
  - [Pelvis, RightFoot]
  - [LeftThigh, LeftFoot]
  - [LeftThigh, RightThigh]
  - [LeftThigh, RightShin]
  - [LeftThigh, RightFoot]
  - [LeftShin, RightThigh]
  - [LeftShin, RightShin]
  - [LeftShin, RightFoot]
  - [LeftFoot, RightThigh]
  - [LeftFoot, RightShin]
  - [LeftFoot, RightFoot]
  - [RightThigh, RightFoot]

# Position tasks: the tips of the two longest chains from the trunk 'Torso'.
effectors:
  - {name: left_arm, frame: LeftPalm}
  - {name: right_arm, frame: RightPalm}

# Rest posture (the joint center of eq. 4 outside the yellow zone): mid-range.
# Closest checked pair there: LeftThigh - Torso at 0.1227 m (clear of the yellow zone + 0.01 m).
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
#   dropped 'body_roll' (not a DOF of biped7): body_roll: 4.0
#   dropped 'body_x' (not a DOF of biped7): body_x: 10.0               # the upper body shifts relative to the feet only a little
#   dropped 'body_y' (not a DOF of biped7): body_y: 10.0
#   dropped 'body_z' (not a DOF of biped7): body_z: 10.0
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
    locked: [WalkX, WalkY, WalkYaw]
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
    # (no DOF 'body_x' in biped7) body_x: 10.0               # the upper body shifts relative to the feet only a little
    # (no DOF 'body_y' in biped7) body_y: 10.0
    # (no DOF 'body_z' in biped7) body_z: 10.0
    # (no DOF 'body_roll' in biped7) body_roll: 4.0
    WaistPitch: 4.0
    WaistYaw: 4.0
    WalkX: 4.0                # walking DOFs: in the IK only while walking
    WalkY: 4.0
    WalkYaw: 20.0             # turning is expensive: while walking the base mostly steps
  nullspace_gain: 4.0          # 1/s, xi = -nullspace_gain W_c (q - q~) (eqs. 3, 4)
  joint_center_weights:        # W_c of eq. 4 per DOF (walking DOFs have no joint center)
    default: 1.0
    WalkX: 0.0
    WalkY: 0.0
    WalkYaw: 0.0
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
    dofs: {x: WalkX, y: WalkY, yaw: WalkYaw}
    threshold: 0.05            # m, horizontal deviation that starts walking (paper: 50 mm)
    delay: 0.5                 # s, the deviation must stay above the threshold this long
    gain: 1.0                  # 1/s, base velocity per metre of horizontal deviation
    max_speed: 0.3             # m/s, per walking x/y DOF
    max_yaw_rate: 0.3          # rad/s
    stop_speed: 0.005          # m/s, walking stops below the threshold once the base is slower
    stop_yaw_rate: 0.02        # rad/s, and turns slower than this
    # Stall trigger (not in the paper): a hand stopped short of its target, which the paper's
    # 50 mm threshold would leave there, walks too (include/self_collision_avoidance/motion_control.h).
    stall_threshold: 0.002     # m, horizontal distance to the commanded target that still counts as short
    stall_progress: 0.001      # m, a hand that gets closer by less than this ...
    stall_time: 1.0            # s, ... over this long has stalled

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

