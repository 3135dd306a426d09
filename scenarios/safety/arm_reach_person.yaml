# The Safe Motion Unit in arm mode (the base locked, docs/safety.md): the tool
# reaches 0.4 m sideways and back, fast (0.8 s each way: 0.9 m/s at its peak), while a person walks up to 0.7 m from the
# far end of the reach, stays and leaves. Only the arm moves, so the arm POIs
# carry the arm's reflected mass (Table 2.1: an arm POI while the arm moves)
# and the chassis corners do not move (no SMU row). Variant "UR5e": the same
# on the second shipped robot, with POIs of its own.
description: "Safe Motion Unit, arm mode: the tool reaches sideways towards a person (Panda and UR5e)"
robot: default
duration: 16
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  posture:
    kp: [0, 0, 0,  100, 100, 100, 100, 30, 30, 30]
    kd: [0, 0, 0,  20, 20, 20, 20, 5, 5, 5]
plant:
  base_drive: locked
trajectory:
  start: 0.5
  segments:
    - {offset: [0, 0.4, 0], law: quintic, duration: 0.8, pause: 1}
    - {offset: [0, -0.4, 0], law: quintic, duration: 0.8}
safety:
  points_of_interest: robot
  curves: iso
  speed_margin: 0.7
  distance_threshold: 1.0
  approach_speed: 1.0      # look-ahead 0.5 m
  humans:
    # [t, x, y]: from 3 m beside the robot to about 0.6 m from the far end of the reach at 1 m/s, stays, leaves
    - path: [[0, -0.4, 3.0], [0.5, -0.4, 3.0], [2.55, -0.4, 0.95], [10, -0.4, 0.95], [12.05, -0.4, 3.0]]
variants:
  - name: Panda
    set: {}
  - name: UR5e
    set:
      robot: ../../robots/rbkairos_ur5e.yaml
      start:
        q: [0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]
      controller:
        stiffness: [1200, 1200, 1200, 10, 10, 10]
        posture:
          kp: [0, 0, 0,  0, 0, 0, 0, 0, 0]
          kd: [0, 0, 0,  10, 10, 10, 2, 2, 2]
      safety:
        points_of_interest:
          - {name: tool, frame: ur5e_tool, along_motion: true, primitive: edge, size: 0.01, region: hand}
          - {name: wrist, frame: ur5e_link5, along_motion: true, primitive: sphere, size: 0.05, region: hand}
          - {name: elbow, frame: ur5e_link3, along_motion: true, primitive: sphere, size: 0.06, region: chest}
