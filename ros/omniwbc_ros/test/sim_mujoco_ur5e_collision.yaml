# The UR5e on the RB-KAIROS+ on MuJoCo for the rostest sim_mujoco_ur5e_collision:
# after the contact through ROS on the second robot (test_collision.py, as
# ros.sim_collision does with the Panda on the built-in engine). The arm moves
# (base locked) with scenarios/collision/ur5e_tool_hits_person.yaml's gains
# and detection (5 N m, 2 cycles, the stop at 4/s); the test hits its wrist.
description: "UR5e on MuJoCo: collision detection and stop through ROS (rostest sim_mujoco_ur5e_collision)"
robot: ../../../robots/rbkairos_ur5e.yaml
duration: 30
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
