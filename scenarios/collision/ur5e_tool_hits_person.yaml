# Real contacts in MuJoCo on the second shipped robot (docs/collision.md): the
# UR5e on the RB-KAIROS+ moves its tool 0.4 m sideways into a person's lower
# arm, the same body-region model as tool_hits_person.yaml (2 kg behind its
# ISO/TS 15066 spring, 40 N/mm). The arm moves (base locked); the momentum
# observer detects the hit and the reaction runs. The rotational stiffness is
# 10 Nm/rad, as in the other UR5e scenarios (the wrist 3's small inertia rings
# at a stiffer one, docs/mujoco.md). Variants: stop, retract, and the stop
# without the Safe Motion Unit (full speed). Run with --engine mujoco.
description: "Contact in MuJoCo, UR5e: the tool hits a person's lower arm (stop, retract)"
robot: ../../robots/rbkairos_ur5e.yaml
duration: 4
start:
  q: [0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 10, 10, 10]
  damping_ratio: 1
  posture:
    kp: [0, 0, 0,  100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 5, 5, 5]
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
  - {name: forearm, kind: human, region: lower_arm, center: [-0.333, 0.19, 1.178], radius: 0.04, half_height: 0.08, axis: [0, 1, 0]}
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7
  distance_threshold: 1.0
  approach_speed: 0.0
  humans:
    - path: [[0, -0.333, 0.19]]
variants:
  - name: stop
    set: {}
  - name: retract
    set:
      controller: {observer: {detection: {reaction: {kind: retract, distance: 0.05, time: 0.4}}}}
  - name: no safety unit
    set:
      safety: {humans: [{path: [[0, 20, 20]]}]}   # nobody the unit knows of
