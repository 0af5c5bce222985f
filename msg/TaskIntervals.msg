# The avoidance's output for the motion control, one entry per effector. The motion control moves
# only while it receives these from a joint state younger than motion_control.guard_timeout, so
# the stop state travels with the same guarantee as the intervals.
Header header                    # stamp: of the joint state they were computed from; frame: root
EffectorTaskInterval[] intervals
bool emergency_stop              # the red-zone stop is latched: every DOF holds until reset
bool hold                        # the avoidance refused its input (see reason): every DOF holds
string reason                    # why motion stops or holds; empty otherwise
