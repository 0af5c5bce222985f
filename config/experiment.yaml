# The random-target experiment (paper Section V) and the demo cases: how a target run is judged.
# Loaded as ~experiment of sca_experiment by scripts/random_targets and scripts/demo.
target_run:
  reach_tolerance: 0.001   # m: "reached" when the final effector error is below this
  settle_speed: 1.0e-4     # m/s: settled when effector and base move slower than this ...
  settle_window: 0.3       # s: ... over this long
  walk_distance: 0.02      # m: the base moved more than this: the robot walked
  time_limit: 40.0         # s, simulated time (lockstep) or real time: not settled by then: failed
  observe_time: 1.0        # s, observed after settling: joint speed (hover, chatter), yellow-zone entries
  interval_distance: 0.05  # m: an `interval` outcome (Fig. 5b) ends within this of its target (the paper's walking threshold)
rest_time_limit: 15.0      # s: after a target is dropped, how long the arm may take back to rest
interval_epsilon: 1.0e-4   # m: a task interval wider than this (|upper - lower|) counts as non-zero
joint_limit_tolerance: 1.0e-3  # rad or m: a DOF this close to a position limit is at it (the CSV's
                               # `limits`: the arm's DOFs at a limit when the run finished)
reach_search:              # the proof of out_of_reach: no motion of the whole body, walking included,
                           # within the joint limits, brings the effector reach_tolerance closer (target_run.h)
  iterations: 200          # Levenberg-Marquardt steps per start (settled; rest; rest stepped to the target)
  damping: 1.0e-4          # m^2: the first step's damping (then / 10 after a good step, x 10 after a bad one)
stall_timeout: 30.0        # s, wall clock: no joint state for this long: the pipeline stopped, abort
                           # (and a target the avoidance has not taken within this long fails)
republish_period: 1.0      # s, wall clock: a target the avoidance has not reported yet is sent again
trace_period: 0.01         # s, simulated time between the rows of sca_experiment --cores --trace
sampling:
  workspace_samples: 4000  # random arm configurations whose wrist positions span the box
  workspace_margin: 0.25   # m added on every side: space beyond the arm's reach (walking)
