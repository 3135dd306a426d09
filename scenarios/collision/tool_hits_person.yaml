# Real contacts in MuJoCo (docs/collision.md): the tool moves 0.4 m sideways
# into a person's lower arm, a box of the region's effective mass (2 kg) held
# by its ISO/TS 15066 spring (40 N/mm) and a damper. The Safe Motion Unit
# knows where the person is and limits the speed before the contact; the
# momentum observer detects the hit and the reaction runs. Variants: the three
# reactions; the same hit without the Safe Motion Unit (full speed); and a
# rigid shelf in the way instead of the person. Run with --engine mujoco.
description: "Contact in MuJoCo: the tool hits a person's lower arm (stop, reflex, retract) or a rigid shelf"
robot: default
duration: 4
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
    - {offset: [0, 0.4, 0], law: quintic, duration: 1.5}
obstacles:
  - {name: forearm, kind: human, region: lower_arm, center: [-0.637, 0.32, 1.25], radius: 0.04, half_height: 0.08, axis: [0, 1, 0]}
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7
  distance_threshold: 1.0
  approach_speed: 0.0
  humans:
    - path: [[0, -0.637, 0.32]]
variants:
  - name: stop
    set: {}
  - name: reflex
    set:
      controller: {observer: {detection: {reaction: reflex}}}
  - name: retract
    set:
      controller: {observer: {detection: {reaction: {kind: retract, distance: 0.05, time: 0.4}}}}
  - name: no safety unit
    set:
      safety: {humans: [{path: [[0, 20, 20]]}]}   # nobody the unit knows of
  - name: rigid shelf
    set:
      safety: {humans: [{path: [[0, 20, 20]]}]}
      obstacles:
        - {name: shelf, kind: fixed, center: [-0.637, 0.46, 1.25], size: [0.1, 0.1, 0.08]}
