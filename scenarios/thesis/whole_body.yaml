# Thesis Figs. 5.10-5.11: whole-body control, the tool 3 m along x, 1 m along y
# and pi/6 about z, with the secondary-task gains of thesis 5.2.2 on the base.
description: "Whole body: tool 3 m x, 1 m y, pi/6 about z (thesis Figs. 5.10-5.11)"
robot: default
duration: 14
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]   # a posture that can hold 100 N along y at the tool (joint 5 at 64 % of 12 Nm)
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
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
variants:
  # Our default: the base follows the set point in the secondary task.
  - name: base follows task
    set: {}
  # The thesis' secondary task (5.2.2): K_p,a = diag(800, 800, 800, 800, 0, 0, 0),
  # K_v = diag(10, 10, 100, 300, ...), no base stiffness. The tool tracks, but the
  # self-motion of base yaw and joints 1, 3, 7 winds up (docs/control.md).
  - name: thesis gains
    set:
      controller:
        posture:
          base_follows_task: false
          kp: [0, 0, 0,  800, 800, 800, 800, 0, 0, 0]
          kd: [10, 10, 100,  300, 300, 300, 300, 300, 300, 300]
