# Real contacts in MuJoCo (docs/collision.md): the base carries a 1.5 m tool
# motion and its front-left chassis corner clips a person's lower leg, a
# cylinder of the region's effective mass (75 kg) behind its ISO/TS 15066
# contact spring (60 N/mm). The arm's momentum observer cannot feel a force on
# the chassis; the base's collision detector compares the measured base
# velocity with what its velocity loop was commanded. Variants: with the Safe
# Motion Unit (it knows where the person stands), the same with the stop
# backing the chassis off the leg, and without the unit. Run with
# --engine mujoco.
description: "Contact in MuJoCo: a chassis corner clips a person's lower leg"
robot: default
duration: 6
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  posture:
    base_follows_task: true
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40, 40]
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
  observer:
    # MuJoCo's chassis pitches on its rollers when the base accelerates, which
    # the planar model does not have: the arm's residual floor is 4.6 N m here.
    # The chassis: its measured velocity against the wheel servos' response to the commands.
    detection: {threshold: 10, hold: 2, reaction: stop, stop_rate: 4, base_threshold: 0.05}
trajectory:
  start: 0.5
  segments:
    - {offset: [1.5, 0, 0], law: quintic, duration: 4}
obstacles:
  - {name: shin, kind: human, region: lower_leg, center: [0.50, 0.25, 0.35], radius: 0.06, half_height: 0.2, axis: [1, 0, 0]}
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7
  distance_threshold: 1.0
  approach_speed: 0.0
  humans:
    - path: [[0, 0.50, 0.25]]
variants:
  - name: with the safety unit
    set: {}
  # At full speed the hit and the base's own push spin the robot off the leg and
  # MuJoCo diverges after about 5 s: the run ends at 3 s, 1.6 s after the hit.
  # The same, and the stop backs the chassis off the leg: 0.1 m against its
  # motion at the detection, at 0.1 m/s (docs/collision.md).
  - name: with the safety unit, backing off
    set:
      controller: {observer: {detection: {reaction: {kind: stop, stop_rate: 4, base_back_off: 0.1, base_back_off_speed: 0.1}}}}
  - name: no safety unit
    set:
      duration: 3
      safety: {humans: [{path: [[0, 20, 20]]}]}
