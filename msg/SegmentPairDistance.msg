# The closest points between two segments (paper Section II).
uint8 COARSE=0
uint8 FINE=1

string link_a
string link_b
int32 primitive_a                # -1 the coarse primitive, else the index of the fine one
int32 primitive_b
geometry_msgs/Point point_a      # closest point on segment A, root frame (m)
geometry_msgs/Point point_b      # closest point on segment B, root frame (m)
geometry_msgs/Point point_a_local  # the same in link A's frame (m)
geometry_msgs/Point point_b_local  # the same in link B's frame (m)
geometry_msgs/Vector3 normal     # unit vector from A towards B (also when in contact)
float64 distance                 # m; <= 0 contact or penetration
uint8 layer                      # COARSE or FINE
