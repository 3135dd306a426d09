# A safety request (omniwbc safety check): the whole robot moves the tool at
# 0.5 m/s along x, carried by the base, while a person stands 0.8 m from it.
robot: default
q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
twist: [0.5, 0, 0,  0, 0, 0]       # desired tool twist in S [v; omega]
moving: both                       # base | arm | both
base_rates: [0.5, 0, 0]            # the base carries the tool (the controller's posture with base_follows_task);
                                   # without it the split is J-bar's and the corners get ~0.001 m/s
humans: [[-0.2, 0.8, 1.0]]         # positions in S (the distance is taken in the plane)
points_of_interest: robot          # the robot file's list, or a list of its own
curves: iso                        # ISO/TS 15066 (quasi-static), or a curve file
distance_threshold: 1.0
