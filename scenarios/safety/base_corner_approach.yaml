# The base carries the motion and a person walks up to a chassis corner.
# Whole-body control moves the tool 2.5 m along x; the posture task makes the
# base carry it (base_follows_task), so the tool barely moves relative to the
# chassis and the corner POIs are what must be limited. A person walks in from
# the side, stands 0.75 m from the front-right corner's path while it passes,
# and leaves. The corners use the ISO/TS 15066 lower-leg curve with the
# reflected mass of the whole robot (Table 2.1: a vehicle POI while both move).
# Variant "thesis gains": the thesis' secondary task (no base stiffness): the
# base moves by the admittance alone, which the unit cannot predict
# algebraically; the measured POI speed is its bound there (docs/safety.md).
description: "Safe Motion Unit: the base carries a 2.5 m motion, a person walks up to a chassis corner"
robot: default
duration: 22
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
  approach_speed: 1.0      # the person walks at 1 m/s or slower: look-ahead = 1.0 / 2 = 0.5 m
  humans:
    # [t, x, y]: at x = 1.5 m, from 3 m beside the corner's line to 0.75 m from it at 1 m/s, stays, then away
    - path: [[0, 1.5, -3.3], [0.5, 1.5, -3.3], [2.74, 1.5, -1.06], [9.0, 1.5, -1.06], [11.24, 1.5, -3.3]]
variants:
  - name: base follows task
    set: {}
  # The thesis' secondary task (5.2.2), as in scenarios/thesis/whole_body.yaml.
  - name: thesis gains
    set:
      controller:
        posture:
          base_follows_task: false
          kp: [0, 0, 0,  800, 800, 800, 800, 0, 0, 0]
          kd: [10, 10, 100,  300, 300, 300, 300, 300, 300, 300]
