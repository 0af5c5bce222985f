# The performance probe (LatencyProbeNodelet, src/benchmark/latency_probe_nodelet.cpp) of
# scripts/bench and launch/bench.launch. Units: s.
warmup: 5.0               # s from the probe's start to the measurement window (start-up, first targets)
duration: 60.0            # s, the measurement window (scripts/bench --duration overrides)
repeat: false             # true: a new window starts when one ends, until stopped (scripts/soak)
# A control deadline is missed when no joint_command arrives for more than this many control
# periods (motion_control.control_rate); a gap of g periods counts round(g) - 1 missed periods.
deadline_tolerance: 1.5
# A gap longer than this many control periods is also a stall, reported apart (stalls and the
# deadlines missed in them): a few long freezes and many late cycles need different remedies.
stall_tolerance: 10.0
target_period: 3.0        # s between two targets of targets_file (the targets keep moving)
target_frame: feet        # frame of the targets in targets_file
# targets_file: set by launch/bench.launch (config/demo_cases.yaml: the paper's cases)
