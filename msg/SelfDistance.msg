# One self-distance cycle: every segment pair inside the warning zone and the nearest pair.
uint8 FREE=0
uint8 WARNING=1
uint8 YELLOW=2
uint8 RED=3

Header header                    # stamp: of the joint state it was computed from; frame: root
float64 min_distance             # m, over all checked pairs
uint8 zone                       # zone of min_distance
string min_link_a                # the nearest pair
string min_link_b
geometry_msgs/Vector3 min_vector # p: from the closest point on A to the one on B (m)
SegmentPairDistance minimum      # the nearest pair in full
SegmentPairDistance[] pairs      # every pair inside the warning zone
uint32 coarse_evaluations
uint32 fine_evaluations
sensor_msgs/JointState joint_state  # the joint positions it was computed at (model DOF order)
