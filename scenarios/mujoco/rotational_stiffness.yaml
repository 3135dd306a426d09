# Issue 8's stability claim over the rotational stiffness: the thesis' whole-body
# push (Fig. 5.12) at K_t = 500 and 5000 N/m with 50 and 1000 Nm/rad, where the
# thesis' Gazebo runs needed about 2 Nm/rad and still did not settle:
#
#   omniwbc sim scenarios/mujoco/rotational_stiffness.yaml --engine mujoco --out rot
description: "Whole-body push at 50 and 1000 Nm/rad rotational stiffness (MuJoCo with rollers)"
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
variants:
  - name: K=500, 50 Nm/rad
    set: {controller: {stiffness: [500, 500, 500, 50, 50, 50]}}
  - name: K=5000, 50 Nm/rad
    set: {controller: {stiffness: [5000, 5000, 5000, 50, 50, 50]}}
  - name: K=5000, 1000 Nm/rad
    set: {controller: {stiffness: [5000, 5000, 5000, 1000, 1000, 1000]}}
