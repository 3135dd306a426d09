# Thesis Fig. 5.4: the base moving 1 m along x is hit by a short push along y
# (500 N for 0.1 s, an impulse of 50 N s) at the chassis, for a soft and a stiff
# impedance: the soft base gives way further and both come back. The base is
# torque-driven here, as in the thesis' Simulink model: a velocity-controlled
# base's own wheel loop would reject a push it cannot measure (docs/simulator.md).
description: "Base only: impulse along y during a motion along x, K = 50 and 5000 (thesis Fig. 5.4)"
robot: default
duration: 20
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: base
  stiffness: [5000, 5000, 5000, 5000, 5000, 5000]
  damping_ratio: 1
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
      duration: 4
disturbances:
  - shape: impulse
    link: rbkairos_chassis
    force: [0, 500, 0]
    start: 2.5
    width: 0.1
variants:
  - {name: K=50, set: {controller: {stiffness: [50, 50, 50, 50, 50, 50]}}}
  - {name: K=5000, set: {controller: {stiffness: [5000, 5000, 5000, 5000, 5000, 5000]}}}
