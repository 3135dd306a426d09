# Thesis Fig. 5.12 and the README's main demo: whole-body control on the tool
# path of Fig. 5.10, with a 100 N trapezoidal push along y at the tool from 3 s
# to 7 s, for the thesis' soft and stiff translational impedances and one in
# between. K = 50 N/m asks for F/K = 2 m of deflection, more than the arm can
# give: the joints hit their torque and speed limits, the tool gives way as far
# as the arm's strength allows and comes back after the push. Without drive
# speed limits the same run diverges (whole_body_push_k50.yaml).
description: "Whole body with a 100 N push along y from 3 to 7 s (thesis Fig. 5.12)"
robot: default
duration: 14
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]   # a posture that can hold 100 N along y at the tool (joint 5 at 64 % of 12 Nm)
controller:
  mode: whole
  stiffness: [5000, 5000, 5000, 100, 100, 100]
  damping_ratio: 1
  posture:                  # gains in 1/s^2 and 1/s: the gradient is weighted by M (eq. 3.11)
    base_follows_task: true  # the base part of the posture follows the set point (docs/control.md)
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40, 40]
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
trajectory:
  start: 0.5
  segments:
    - offset: [3, 1, 0]
      rotation: {axis: [0, 0, 1], angle: pi/6}
      law: quintic
      duration: 8
disturbances:
  - shape: trapezoid
    frame: panda_tcp
    force: [0, 100, 0]
    start: 3
    end: 7
    ramp: 0.5
variants:
  - name: K=50
    set: {controller: {stiffness: [50, 50, 50, 100, 100, 100]}}
  - name: K=500
    set: {controller: {stiffness: [500, 500, 500, 100, 100, 100]}}
  - name: K=5000
    set: {controller: {stiffness: [5000, 5000, 5000, 100, 100, 100]}}
