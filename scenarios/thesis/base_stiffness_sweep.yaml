# Thesis Fig. 5.2: the base alone on the motion of Fig. 5.1 for several
# stiffnesses at damping ratio 1. Higher stiffness tracks tighter.
description: "Base only: stiffness sweep, xi = 1 (thesis Fig. 5.2)"
robot: default
duration: 9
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
variants:
  - {name: K=500, set: {controller: {stiffness: [500, 500, 500, 500, 500, 500]}}}
  - {name: K=1000, set: {controller: {stiffness: [1000, 1000, 1000, 1000, 1000, 1000]}}}
  - {name: K=5000, set: {controller: {stiffness: [5000, 5000, 5000, 5000, 5000, 5000]}}}
  - {name: K=20000, set: {controller: {stiffness: [20000, 20000, 20000, 20000, 20000, 20000]}}}
