# A small, quick study for the sweep tests (tests/apps/test_sweep_cli.cpp, the
# Slurm array test): 2 stiffnesses x 6 draws of a payload and a delay, 1.5 s each.
description: "test study: the arm moves 5 cm with an unknown payload"
robot: default
duration: 1.5
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1000, 1000, 1000, 100, 100, 100]
  posture:
    kp: [0, 0, 0,  50, 50, 50, 50, 10, 10, 10]
    kd: [10, 10, 10,  10, 10, 10, 10, 10, 10, 10]
plant:
  base_drive: locked
trajectory:
  start: 0.2
  segments:
    - offset: [0.05, 0, 0]
      law: quintic
      duration: 0.6
outputs:
  plots: false
  animation: false
sweep:
  samples: 6
  seed: 5
  tolerance: {final_position: 0.005}
  parameters:
    K:
      path: controller.stiffness[2]
      values: [500, 3000]
    payload:
      path: plant.payload.mass
      uniform: [0, 2]
    delay:
      path: sensors.delay
      uniform: [0, 0.003]
      quantum: 0.001
