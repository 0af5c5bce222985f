Header header                    # frame: root of the kinematic model
EffectorTaskInterval[] intervals
