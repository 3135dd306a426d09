# Thesis Figs. 5.8-5.9: the arm alone (the base locked), the tool 0.3 m along x
# and y and pi/6 about z. Without the null-space task the 7-dof arm keeps
# moving after the tool has arrived (self-motion); with the posture task of
# thesis 5.2.1 (K_p,a on the elbow, K_v,a = 30 on all joints) it settles. The
# thesis asks for q_a4 = 3 pi/4, outside the Panda's range [-3.07, -0.07]: the
# elbow target here is -3 pi/4, the same bend in the Panda's convention. The
# thesis' Fig. 5.9 moves 1 m, beyond the arm's reach: 0.3 m is used for both.
description: "Arm only: 0.3 m x, 0.3 m y, pi/6 about z; without and with the null-space task (thesis Figs. 5.8-5.9)"
robot: default
duration: 8
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
  qd: [0, 0, 0,  0, 0, 0.05, 0, 0, 0, 0]   # a small initial self-motion to reveal the drift
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 60, 60, 60]
  damping_ratio: 1
  posture:
    enabled: false
    q: [0, 0, 0,  0, -0.6, 0, -2.356, 0, 1.6, 0.8]
    kp: [0, 0, 0,  0, 0, 0, 40, 0, 0, 0]
    kd: [0, 0, 0,  30, 30, 30, 30, 30, 30, 30]
plant:
  base_drive: locked
trajectory:
  start: 0.5
  segments:
    - offset: [0.3, 0.3, 0]
      rotation: {axis: [0, 0, 1], angle: pi/6}
      law: quintic
      duration: 3
variants:
  - name: no null-space task
    set: {}
  - name: null-space task
    set: {controller: {posture: {enabled: true}}}
