# Thesis Fig. 5.12(a), the soft case, on drives without speed limits: K = 50 N/m
# under the 100 N push asks for F/K = 2 m of deflection, more than the arm
# reaches. The tool is pushed to the edge of the workspace, the torques
# saturate, the joints spin up and the run diverges; the simulator reports when
# and in which state and exits with status 3. With the drives' speed limits
# (the default) the same case is stable: whole_body_push.yaml, variant K=50.
description: "Whole body with a 100 N push along y from 3 to 7 s (thesis Fig. 5.12a, K = 50, no drive speed limits: diverges)"
robot: default
duration: 14
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]   # a posture that can hold 100 N along y at the tool (joint 5 at 64 % of 12 Nm)
controller:
  mode: whole
  stiffness: [50, 50, 50, 100, 100, 100]
  damping_ratio: 1
  posture:                  # gains in 1/s^2 and 1/s: the gradient is weighted by M (eq. 3.11)
    base_follows_task: true  # the base part of the posture follows the set point (docs/control.md)
    kp: [16, 16, 16,  400, 400, 400, 400, 400, 400, 400]
    kd: [8, 8, 8,  40, 40, 40, 40, 40, 40, 40]
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
plant:
  velocity_limits: false   # ideal drives: no speed limit
trajectory:
  start: 0.5
  segments:
    - offset: [3, 1, 0]
      rotation: {axis: [0, 0, 1], angle: pi/6}
      law: quintic
      duration: 8
disturbances:
  - shape: trapezoid
    frame: panda_tcp
    force: [0, 100, 0]
    start: 3
    end: 7
    ramp: 0.5
