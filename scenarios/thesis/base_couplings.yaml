# Thesis Figs. 5.5-5.7: the base alone, 1 m along x. The error is expressed in
# D, whose axes are those of the start orientation: from phi = 0 it shows on
# x; from phi = pi/2 on y (Fig. 5.6, J_x rotated). With the couplings of M_v
# (chassis COM off the axis, the arm behind it) an acceleration along x also
# pushes about z, so a yaw error appears (Fig. 5.7).
description: "Base only: 1 m along x from phi = 0 and phi = pi/2, without and with couplings (thesis Figs. 5.5-5.7)"
robot: default
decouple_base: true
duration: 7
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: base
  stiffness: [5000, 5000, 5000, 5000, 5000, 5000]
  damping_ratio: 1
  feed_forward: false   # the thesis' runs: the couplings are not compensated
  posture:
    kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]
plant:
  base_drive: torque
trajectory:
  start: 0.5
  segments:
    - offset: [1, 0, 0]
      law: quintic
      duration: 3
variants:
  - name: phi=0, no couplings
    set: {}
  - name: phi=pi/2, no couplings
    set: {start: {q: [0, 0, pi/2,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]}}
  - name: phi=pi/2, couplings
    set: {decouple_base: false, start: {q: [0, 0, pi/2,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]}}
