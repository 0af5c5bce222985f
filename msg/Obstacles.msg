# The set of external obstacles: each message replaces the set, an empty one clears it.
Header header                    # any tf frame, fixed or moving; transformed at each joint state's stamp
Obstacle[] obstacles
