# The whole-body motion of thesis Fig. 5.10 with the robot file's eight points
# of interest (tool, hand, elbow, wrist, the four chassis corners) and a person
# standing by the path. Every POI whose person is within the threshold stays
# under its safety curve; the tool motion slows along the same path.
description: "Safe Motion Unit on the whole body: eight POIs (tool, arm, base corners), a person by the path"
robot: default
duration: 36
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
trajectory:
  start: 0.5
  segments:
    - offset: [3, 1, 0]
      rotation: {axis: [0, 0, 1], angle: pi/6}
      law: quintic
      duration: 8
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7      # aim at 70 % of v_safe: room for the tracking error (docs/safety.md)
  distance_threshold: 1.0
  approach_speed: 1.0
  humans:
    - path: [[0, 1.8, 1.5]]   # standing beside the path
variants:
  - name: base follows task
    set: {}
  # The thesis' secondary task (5.2.2), as in scenarios/thesis/whole_body.yaml:
  # the base moves by the admittance alone and the self-motion winds up; the
  # unit's bound there is the measured POI speed (docs/safety.md).
  - name: thesis gains
    set:
      controller:
        posture:
          base_follows_task: false
          kp: [0, 0, 0,  800, 800, 800, 800, 0, 0, 0]
          kd: [10, 10, 100,  300, 300, 300, 300, 300, 300, 300]
