# One self-distance cycle: every segment pair inside the warning zone and the nearest pair, and
# the robot-obstacle pairs inside the obstacle warning zone.
uint8 FREE=0
uint8 WARNING=1
uint8 YELLOW=2
uint8 RED=3

Header header                    # stamp: of the joint state it was computed from; frame: root
float64 min_distance             # m: of the pair that sets `zone` (minimum or obstacle_minimum)
uint8 zone                       # the worse of the self zone and the obstacle zone
string min_link_a                # the pair that sets `zone`
string min_link_b                # (a link, or an obstacle's id)
bool min_obstacle                # the pair that sets `zone` is obstacle_minimum (else minimum)
geometry_msgs/Vector3 min_vector # p: from the closest point on A to the one on B (m)
SegmentPairDistance minimum      # the nearest self pair in full, over all checked pairs
SegmentPairDistance obstacle_minimum  # the nearest robot-obstacle pair; empty names, distance inf: none
SegmentPairDistance[] pairs      # every self pair inside the warning zone, then every
                                 # robot-obstacle pair inside the obstacle warning zone
string obstacle_hold             # non-empty: the obstacle data is stale or cannot be placed (why); the avoidance holds
uint32 coarse_evaluations
uint32 fine_evaluations
sensor_msgs/JointState joint_state  # the joint positions it was computed at (model DOF order)
