# "Which stiffness is safe?" on MuJoCo (docs/sweeps.md): the thesis' whole-body
# push (Fig. 5.12, 100 N along y at the tool from 3 to 7 s) over a grid of
# translational K_t and rotational K_r stiffness, on the physics engine with
# mecanum rollers on a floor. The report's success map shows where the robot
# stays stable and recovers (back within 1 cm and 0.05 rad of the goal, at rest).
#   omniwbc sweep scenarios/sweeps/stiffness_map_mujoco.yaml --out out/stiffness_map   (--engine builtin to compare)
description: "Stability map over K_t x K_r: whole-body push on MuJoCo with rollers"
robot: default
duration: 14
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]   # a posture that can hold 100 N along y at the tool (joint 5 at 64 % of 12 Nm)
controller:
  mode: whole
  stiffness: [5000, 5000, 5000, 100, 100, 100]
  damping_ratio: 1
  posture:                  # gains in 1/s^2 and 1/s: the gradient is weighted by M (eq. 3.11)
    base_follows_task: true  # the base part of the posture follows the set point (docs/control.md)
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
disturbances:
  - shape: trapezoid
    frame: panda_tcp
    force: [0, 100, 0]
    start: 3
    end: 7
    ramp: 0.5
outputs:
  plots: false
  animation: false
mujoco:
  frames: false
  video: false
sweep:
  engine: mujoco        # the default of --engine for this study
  samples: 1
  tolerance: {final_position: 0.01, final_orientation: 0.05}
  parameters:
    K_t:
      path:               # one value for the three translational axes
        - controller.stiffness[0]
        - controller.stiffness[1]
        - controller.stiffness[2]
      values: [50, 200, 500, 2000, 5000]
    K_r:
      path:
        - controller.stiffness[3]
        - controller.stiffness[4]
        - controller.stiffness[5]
      values: [2, 10, 50, 200, 1000]
