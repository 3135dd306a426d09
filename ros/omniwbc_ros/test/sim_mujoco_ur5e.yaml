# The UR5e on the RB-KAIROS+ (robots/rbkairos_ur5e.yaml) for the rostest
# sim_mujoco_ur5e: the whole-body gains of scenarios/thesis/whole_body.yaml,
# but 10 Nm/rad of rotational stiffness. The UR5e's wrist 3 has 5.3e-4 kg m^2
# about its axis (the robot file's sphere ASSUMPTION), so 100 Nm/rad puts the
# wrist at sqrt(K/I) = 430 rad/s: through the ROS loop (two processes, a
# millisecond or two of latency and jitter) MuJoCo's arm, which has no drive
# speed limit, diverges within a second (measured; 30 Nm/rad after 3.9 s).
# The built-in engine holds it at 100 Nm/rad: its drives saturate at qd_max.
description: "UR5e: whole body, holding its start pose (rostest sim_mujoco_ur5e)"
robot: ../../../robots/rbkairos_ur5e.yaml
duration: 10
start:
  q: [0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 10, 10, 10]
  damping_ratio: 1
  posture:
    base_follows_task: true
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40]
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
