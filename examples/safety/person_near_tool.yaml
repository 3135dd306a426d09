# A safety request (omniwbc safety check): the whole robot moves the tool at
# 0.5 m/s along x while a person stands 0.8 m from it.
robot: default
q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
twist: [0.5, 0, 0,  0, 0, 0]       # desired tool twist in S [v; omega]
moving: both                       # base | arm | both
humans: [[-0.2, 0.8, 1.0]]         # positions in S (the distance is taken in the plane)
points_of_interest: robot          # the robot file's list, or a list of its own
curves: iso                        # ISO/TS 15066 (quasi-static), or a curve file
distance_threshold: 1.0
