# The demo's whole-body push (thesis Fig. 5.12, K = 500 N/m) over what a user
# of the real robot does not know exactly (docs/sweeps.md): the chassis mass
# and COM (drawn with the covariance of the wheel-load identification, thesis
# section 5.1), a payload of 0 to 3 kg at the tool, a sensor delay of 0 to 5
# ms and the base command rate from 50 to 1000 Hz. The controller keeps the
# robot file's model; the simulated robot carries the error.
#   omniwbc sweep scenarios/sweeps/whole_body_push_uncertainty.yaml --out out/push_sweep
description: "Whole-body push, K = 500 N/m, over chassis mass/COM, payload, delay and base rate"
robot: default
duration: 14
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]
controller:
  mode: whole
  stiffness: [500, 500, 500, 100, 100, 100]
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
sweep:
  samples: 200          # per base rate: 5 x 200 = 1000 runs
  seed: 2026
  # The task: the tool back within 2 cm and 0.05 rad of its goal. An unmodelled payload m
  # sags the tool by m g / K (3 kg: 5.9 cm at K = 500 N/m), which the report shows.
  tolerance: {final_position: 0.02, final_orientation: 0.05}
  parameters:
    chassis:            # columns chassis.mass, chassis.com_x, .com_y, .com_z: deviations from the robot file
      identification: ../../examples/identification/thesis_wheel_loads.yaml
      method: gum
    payload:
      path: plant.payload.mass
      uniform: [0, 3]
    delay:
      path: sensors.delay
      uniform: [0, 0.005]
      quantum: 0.001    # whole plant steps
    base_rate:
      path: controller.base.rate_hz
      values: [50, 100, 250, 500, 1000]
