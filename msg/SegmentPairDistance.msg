# The closest points between two segments (paper Section II), or between a segment and an
# external obstacle (obstacle true: link_b is the obstacle's id, 'cloud' for obstacle_cloud).
uint8 COARSE=0
uint8 FINE=1

string link_a
string link_b                    # or the obstacle's id
bool obstacle                    # a robot-obstacle pair: B is the obstacle, which does not move
int32 primitive_a                # -1 the coarse primitive, else the index of the fine one
int32 primitive_b
geometry_msgs/Point point_a      # closest point on segment A, root frame (m)
geometry_msgs/Point point_b      # closest point on segment B, root frame (m)
geometry_msgs/Point point_a_local  # the same in link A's frame (m)
geometry_msgs/Point point_b_local  # the same in link B's frame (m); an obstacle's: the root frame
geometry_msgs/Vector3 normal     # unit vector from A towards B (also when in contact)
float64 distance                 # m; <= 0 contact or penetration
uint8 layer                      # COARSE or FINE
