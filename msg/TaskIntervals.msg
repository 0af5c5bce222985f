Header header                    # frame: root of the kinematic model
TaskInterval[] intervals
