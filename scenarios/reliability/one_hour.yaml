# docs/reliability.md "Long runs": one simulated hour (3.6 M plant steps) of
# whole-body control with a 5 s move and a 20 N push, to measure that memory
# stays flat while the CSV log streams:
#   /usr/bin/time -v build/omniwbc sim scenarios/reliability/one_hour.yaml --out DIR --no-plots --quiet
# (set duration: 60 or 600 for the other rows of the table).
description: "one simulated hour: memory stays flat while the log streams"
robot: default
duration: 3600
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: whole
trajectory:
  start: 0.5
  segments:
    - offset: [0.3, 0.2, 0]
      law: quintic
      duration: 5
disturbances:
  - shape: trapezoid
    frame: panda_tcp
    force: [0, 20, 0]
    start: 10
    end: 20
    ramp: 0.5
