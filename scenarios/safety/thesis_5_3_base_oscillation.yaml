# Thesis 5.3 (Fig. 5.17): the base oscillates along x, a point of interest on
# the arm (the elbow), and a person walks up to the robot, stays, and leaves.
# Within the threshold (1 m) the elbow may move at most at the ISO/TS 15066
# chest speed of the whole robot's reflected mass (Table 2.1: an arm POI while
# the vehicle moves); the time-law relaxation brings the speed down with a
# bounded deceleration before the person arrives, instead of the step of the
# thesis' figure, and back up after they leave.
description: "Safe Motion Unit: the base oscillates along x, a person walks up (thesis 5.3, Fig. 5.17)"
robot: default
duration: 56
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: base
  stiffness: [5000, 5000, 5000, 5000, 5000, 5000]
  damping_ratio: 1
  posture:
    kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]
trajectory:
  start: 0.5
  segments:
    - &forth {offset: [1.5, 0, 0], law: trapezoid, limits: {v_max: 0.5, a_max: 0.5}, pause: 0.3}
    - &back {offset: [-1.5, 0, 0], law: trapezoid, limits: {v_max: 0.5, a_max: 0.5}, pause: 0.3}
    - *forth
    - *back
    - *forth
    - *back
    - *forth
    - *back
safety:
  points_of_interest:
    - {name: elbow, frame: panda_link4, along_motion: true, primitive: sphere, size: 0.06, region: chest}
  curves: iso
  speed_margin: 0.7      # aim at 70 % of v_safe: room for the tracking error (docs/safety.md)
  distance_threshold: 1.0
  hysteresis: 0.2
  approach_speed: 1.0     # the person walks at 1 m/s: look-ahead = 1.0 / 2 = 0.5 m
  max_rate_change: 2.0
  humans:
    - path: [[0, 0.5, 6.0], [5.3, 0.5, 0.75], [20, 0.5, 0.75], [25, 0.5, 6.0]]
