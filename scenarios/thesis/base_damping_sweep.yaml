# Thesis Fig. 5.3: the base alone, -1 m along x, 1 m along y and -pi/2 about z,
# K = 5000, for several damping ratios. The set point steps, so the response is
# the impedance's own; the couplings are removed (thesis 5.2.1, footnote 2) so
# that the axes are the textbook second-order systems: xi = 1 does not
# overshoot, xi = 0.2 oscillates.
description: "Base only: damping sweep, K = 5000, set-point step (thesis Fig. 5.3)"
robot: default
decouple_base: true
duration: 6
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
  base_drive: torque   # the thesis' Simulink base; velocity base: see base_only.yaml
trajectory:
  start: 0.2
  segments:
    - offset: [-1, 1, 0]
      rotation: {axis: [0, 0, 1], angle: -pi/2}
      law: step
variants:
  - {name: xi=0.2, set: {controller: {damping_ratio: 0.2}}}
  - {name: xi=0.5, set: {controller: {damping_ratio: 0.5}}}
  - {name: xi=1, set: {controller: {damping_ratio: 1}}}
