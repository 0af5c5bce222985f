# What the collision avoidance did this cycle (for bags and plots, paper Fig. 6).
uint8 NORMAL=0
uint8 STOPPED=1                  # red zone: emergency stop latched
uint8 RECOVERY=2                 # after a forced reset: targets ignored until out of the yellow zone
uint8 DISABLED=3                 # avoidance switched off (experiments only)

Header header
float64 min_distance             # m
uint8 zone                       # SelfDistance constants
string link_a                    # the active (smallest) pair
string link_b                    # or the id of an obstacle ("cloud": obstacle_cloud)
geometry_msgs/Vector3 min_vector # p (m)
geometry_msgs/Vector3 delta_x    # eq. 5 (m)
geometry_msgs/Vector3 virtual_force  # eq. 6 (N)
float64 delta_q_norm             # |dq| of eq. 9
bool emergency_stop
uint8 mode
string reason                    # why motion stopped, empty when it did not
