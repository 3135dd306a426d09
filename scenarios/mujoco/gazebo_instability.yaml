# Why the thesis' Gazebo runs (5.2.3-5.2.4) were unstable, one cause per
# variant, on the MuJoCo engine with mecanum rollers (docs/mujoco.md):
#
#   omniwbc sim scenarios/mujoco/gazebo_instability.yaml --engine mujoco --out study
#
# The base scenario is omniwbc's design: whole-body control on the thesis' 3 m
# path with K_t = 500 N/m and 50 Nm/rad (25 times the thesis' 2 Nm/rad), arm
# torques at 1 kHz, base commands at 100 Hz, measured joint velocities, wheel
# velocity loops of 10 ms. Each variant changes one thing. The last two are
# unstable and chaotic: the arm flails with errors of a metre, and whether a
# joint speed crosses plant.divergence_speed (which ends that variant and makes
# the command exit with status 3) depends on rounding.
description: "Causes of the thesis' Gazebo instability, one per variant (MuJoCo engine)"
robot: default
duration: 12
start:
  q: [0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]
controller:
  mode: whole
  stiffness: [500, 500, 500, 50, 50, 50]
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
mujoco:
  frames_fps: 5
variants:
  - name: omniwbc design
    set: {}
  # Rate mismatch: the base hears from the controller 5 times a second while the
  # arm runs at 1 kHz; the base lags the whole-body law and keeps oscillating.
  - name: base commands at 5 Hz
    set: {mujoco: {base_rate_hz: 5}}
  # An undamped admittance (the thesis' law) behind a slow wheel velocity loop
  # (0.3 s): the base keeps oscillating after the motion ...
  - name: slow wheel loop, undamped admittance
    set: {mujoco: {wheel_time_constant: 0.3}}
  # ... and a virtual damping on the commanded base velocity settles it.
  - name: slow wheel loop, virtual damping
    set: {mujoco: {wheel_time_constant: 0.3}, controller: {base: {virtual_damping: [100, 100, 30]}}}
  # Gazebo gave joint angles only; velocities differentiated from 0.1 mrad
  # encoders are noise that the joint damping feeds back: the robot jitters.
  - name: differentiated joint velocities
    set: {sensors: {velocity: differentiated, quantisation: {q: 1.0e-4}}}
  # 10 ms between measurement and command (a ROS loop in a container): unstable.
  - name: 10 ms loop latency
    set: {sensors: {delay: 0.01}}
  # The thesis' secondary-task gains (5.2.2): the self-motion winds up, unstable.
  - name: thesis secondary gains
    set:
      controller:
        posture:
          base_follows_task: false
          kp: [0, 0, 0,  800, 800, 800, 800, 0, 0, 0]
          kd: [10, 10, 100,  300, 300, 300, 300, 300, 300, 300]
