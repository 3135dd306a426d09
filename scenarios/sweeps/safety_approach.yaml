# The Safe Motion Unit over where a person comes from and how fast
# (docs/sweeps.md): the base carries a 2.5 m whole-body motion (as in
# scenarios/safety/base_corner_approach.yaml) while a person walks straight
# at the middle of its path from any direction, at 0.2 to 1 m/s (the unit's
# approach_speed), arriving 1 to 5 s after the start (as the robot passes),
# stops 0.3 to 0.9 m short of it, stays 3 s and walks away; every run brings
# the person within the unit's 1 m threshold of some POI.
# What must hold in every run: no plant step with a POI faster than its safe
# speed while the person is within the threshold (safety_violation_steps = 0),
# and the motion completes once the person has left.
#   omniwbc sweep scenarios/sweeps/safety_approach.yaml --out out/safety_sweep
description: "Safe Motion Unit: a person approaches the moving robot from any direction at 0.2-1 m/s"
robot: default
duration: 30
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  posture:
    base_follows_task: true
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40, 40]
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
trajectory:
  start: 0.5
  segments:
    - offset: [2.5, 0, 0]
      law: quintic
      duration: 5
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7
  distance_threshold: 1.0
  approach_speed: 1.0
  humans:
    - approach: {to: [1.25, 0], direction: 0, distance: 3.5, stop: 0.6, speed: 1.0, arrive: 3, stay: 3}
outputs:
  plots: false
  animation: false
sweep:
  samples: 300
  seed: 15066
  tolerance: {final_position: 0.002, final_orientation: 0.01, safety_violation_steps: 0}
  parameters:
    direction:
      path: safety.humans[0].approach.direction
      uniform: [-pi, pi]
    speed:
      path: safety.humans[0].approach.speed
      uniform: [0.2, 1.0]
    stop:
      path: safety.humans[0].approach.stop
      uniform: [0.3, 0.9]
    arrive:
      path: safety.humans[0].approach.arrive
      uniform: [1, 5]
