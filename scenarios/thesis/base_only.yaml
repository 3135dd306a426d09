# Thesis Fig. 5.1: the mobile base alone (the arm held by gravity compensation
# and a joint PD), 1 m along x and y and pi/3 about z, K = 5000, damping ratio 1.
description: "Base only: 1 m x, 1 m y, pi/3 about z; K = diag(5000), xi = 1 (thesis Fig. 5.1)"
robot: default
duration: 10
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: base
  stiffness: [5000, 5000, 5000, 5000, 5000, 5000]
  damping_ratio: 1
  posture:          # holds the arm: joint PD to the start posture
    kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]
trajectory:
  start: 0.5
  segments:
    - offset: [1, 1, 0]
      rotation: {axis: [0, 0, 1], angle: pi/3}
      law: quintic
      duration: 4
