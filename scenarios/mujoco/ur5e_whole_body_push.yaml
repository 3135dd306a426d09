# The UR5e on the RB-KAIROS+ (robots/rbkairos_ur5e.yaml) through the thesis'
# whole-body motion of Fig. 5.10 with a 60 N push along y at the tool from 3 s
# to 7 s (Fig. 5.12's test on the second shipped robot), on either engine:
#
#   omniwbc sim scenarios/mujoco/ur5e_whole_body_push.yaml --engine mujoco --out ur5e
#
# K_t = 1200 N/m asks for F/K = 0.05 m. The rotational stiffness is 10 Nm/rad:
# the UR5e's wrist 3 has 5.3e-4 kg m^2 about its axis (the robot file's sphere
# ASSUMPTION), so a stiff wrist rings at sqrt(K/I) (docs/mujoco.md).
description: "UR5e: whole body on the thesis path with a 60 N push along y (Fig. 5.12 on the UR5e)"
robot: ../../robots/rbkairos_ur5e.yaml
duration: 14
start:
  q: [0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]
controller:
  mode: whole
  stiffness: [1200, 1200, 1200, 10, 10, 10]
  damping_ratio: 1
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
disturbances:
  - shape: trapezoid
    frame: ur5e_tool
    force: [0, 60, 0]
    start: 3
    end: 7
    ramp: 0.5
