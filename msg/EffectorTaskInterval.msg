# (Named EffectorTaskInterval: the core type self_collision_avoidance::TaskInterval is the same idea in Eigen.)
# The task interval of one effector (paper Section III.C, Figs. 2-3). Root frame, metres.
string effector
bool has_target
geometry_msgs/Point target       # the user's target
geometry_msgs/Vector3 lower      # box offsets from the target, lower <= 0 <= upper
geometry_msgs/Vector3 upper
geometry_msgs/Vector3 displacement  # eq. 10, filtered
