# One external obstacle (the paper's outlook: external objects as obstacles), in the frame of
# the Obstacles message that carries it.
string id                        # unique in its set; names the obstacle in self_distance pairs
shape_msgs/SolidPrimitive shape  # SPHERE, BOX, CYLINDER or CONE (ROS 1's SolidPrimitive has no CAPSULE)
geometry_msgs/Pose pose          # the shape's centre and orientation (SolidPrimitive's convention)
