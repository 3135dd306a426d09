# After the contact (docs/control.md, "Collision detection"): the momentum
# observer's residual detects an unexpected hit and isolates the link, and the
# simulator's stop reaction brings the set point to rest at a bounded
# deceleration. The arm (base locked) moves its tool 0.4 m sideways; at 1.2 s
# something in its way hits the elbow link (panda_link4) with 60 N for 50 ms,
# unexpected. Variants hit the forearm (panda_link5) and the wrist
# (panda_link6); another declares a 30 N push on the tool as expected
# interaction (a person guiding it): no detection. A hit on the elbow from the
# side loads joints 1 and 3 only (none after them at this posture), so it is
# isolated to link 3 "or later": the residual cannot tell link 3 from link 4.
description: "Collision detection and stop: an unexpected hit on the elbow while the arm moves"
robot: default
duration: 5
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  posture:
    kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]
  observer:
    gain: 100
    detection: {threshold: 5, hold: 2, reaction: stop, stop_rate: 4}
plant:
  base_drive: locked
trajectory:
  start: 0.5
  segments:
    - {offset: [0, 0.4, 0], law: quintic, duration: 2}
disturbances:
  - {shape: trapezoid, link: panda_link4, point: [0.08, 0, 0], force: [0, -60, 0], start: 1.2, end: 1.25, ramp: 0.005, expected: false}
variants:
  - name: elbow hit
    set: {}
  - name: forearm hit
    set:
      disturbances:
        - {shape: trapezoid, link: panda_link5, point: [0.06, 0, -0.1], force: [0, -60, 0], start: 1.2, end: 1.25, ramp: 0.005, expected: false}
  - name: wrist hit
    set:
      disturbances:
        - {shape: trapezoid, link: panda_link6, point: [0.08, 0, 0], force: [0, 0, -60], start: 1.2, end: 1.25, ramp: 0.005, expected: false}
  - name: expected push
    set:
      disturbances:
        - {shape: trapezoid, frame: panda_tcp, force: [0, 30, 0], start: 1.0, end: 2.5, ramp: 0.2, expected: true}
