# RB-KAIROS+ with a Universal Robots UR5e (the standard RB-KAIROS+ arm),
# described in standard DH. Format: docs/robot-format.md.
#
# Sources:
#  [T]  the thesis, Table 3.1 and eq. 5.11
#  [R]  Robotnik's public RB-KAIROS+ robot description files
#  [UR] Universal Robots, "DH parameters for calculations of kinematics and dynamics"
#  [DS] UR5e datasheet: joint ranges +-360 deg, joint speeds 180 deg/s
#  ASSUMPTION marks values no source gives (see docs/robot-parameters.md).
format: omniwbc-robot/1
name: rbkairos_ur5e
gravity: [0, 0, -9.81]

base:
  name: rbkairos_chassis
  height: 0.345                   # [T] Table 3.1, see rbkairos_panda.yaml
  # Same chassis as rbkairos_panda.yaml (its comments give the derivation).
  inertial:
    mass: 175.65
    com: [-0.0285857, 0.0088398, 0.0361638]
    inertia: [1.95463, 0, 0, 9.62984, 0, 8.60685]
  wheels:
    - {name: wheel_front_left, position: [0.21528, 0.2690, -0.218], radius: 0.127, roller_angle: -pi/4,
       inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}}
    - {name: wheel_front_right, position: [0.21528, -0.2690, -0.218], radius: 0.127, roller_angle: pi/4,
       inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}}
    - {name: wheel_rear_right, position: [-0.21528, -0.2690, -0.218], radius: 0.127, roller_angle: -pi/4,
       inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}}
    - {name: wheel_rear_left, position: [-0.21528, 0.2690, -0.218], radius: 0.127, roller_angle: pi/4,
       inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}}

arm:
  name: ur5e_base                 # frame A
  convention: standard_dh         # T_i = RotZ(theta) TransZ(d) TransX(a) RotX(alpha)
  # Mount (+0.15887, 0, 0.56362) m from base_link, yaw 0 [R]; z in V = 0.56362 + 0.127 - 0.345.
  mount: {xyz: [0.15887, 0, 0.34562], rpy: [0, 0, 0]}
  # DH, masses and COMs (in DH frame i) [UR]; ranges and speeds [DS]; torque
  # limits 150/150/150/28/28/28 Nm (uncertain). UR gives no inertia tensors:
  # each link gets the inertia of a uniform sphere of radius 0.06 m about its
  # COM, I = 2/5 m r^2 (ASSUMPTION).
  joints:
    - name: shoulder_pan_joint
      link: ur5e_link1
      type: revolute
      dh: {a: 0, d: 0.1625, alpha: pi/2, theta: 0}
      limits: {q_min: -2*pi, q_max: 2*pi, qd_max: pi, tau_max: 150}
      inertial: {mass: 3.761, com: [0, -0.02561, 0.00193], inertia: [0.00541584, 0, 0, 0.00541584, 0, 0.00541584]}
    - name: shoulder_lift_joint
      link: ur5e_link2
      type: revolute
      dh: {a: -0.425, d: 0, alpha: 0, theta: 0}
      limits: {q_min: -2*pi, q_max: 2*pi, qd_max: pi, tau_max: 150}
      inertial: {mass: 8.058, com: [0.2125, 0, 0.11336], inertia: [0.01160352, 0, 0, 0.01160352, 0, 0.01160352]}
    - name: elbow_joint
      link: ur5e_link3
      type: revolute
      dh: {a: -0.3922, d: 0, alpha: 0, theta: 0}
      limits: {q_min: -pi, q_max: pi, qd_max: pi, tau_max: 150}
      inertial: {mass: 2.846, com: [0.15, 0, 0.0265], inertia: [0.00409824, 0, 0, 0.00409824, 0, 0.00409824]}
    - name: wrist_1_joint
      link: ur5e_link4
      type: revolute
      dh: {a: 0, d: 0.1333, alpha: pi/2, theta: 0}
      limits: {q_min: -2*pi, q_max: 2*pi, qd_max: pi, tau_max: 28}
      inertial: {mass: 1.37, com: [0, -0.0018, 0.01634], inertia: [0.0019728, 0, 0, 0.0019728, 0, 0.0019728]}
    - name: wrist_2_joint
      link: ur5e_link5
      type: revolute
      dh: {a: 0, d: 0.0997, alpha: -pi/2, theta: 0}
      limits: {q_min: -2*pi, q_max: 2*pi, qd_max: pi, tau_max: 28}
      inertial: {mass: 1.3, com: [0, 0.0018, 0.01634], inertia: [0.001872, 0, 0, 0.001872, 0, 0.001872]}
    - name: wrist_3_joint
      link: ur5e_link6
      type: revolute
      dh: {a: 0, d: 0.0996, alpha: 0, theta: 0}
      limits: {q_min: -2*pi, q_max: 2*pi, qd_max: pi, tau_max: 28}
      inertial: {mass: 0.365, com: [0, 0, -0.001159], inertia: [0.0005256, 0, 0, 0.0005256, 0, 0.0005256]}
  flange: {name: ur5e_flange, xyz: [0, 0, 0], rpy: [0, 0, 0]}   # the DH frame 6 is the tool flange [UR]
  tool: {name: ur5e_tool, xyz: [0, 0, 0], rpy: [0, 0, 0]}
# Points of interest for the Safe Motion Unit (docs/safety.md), as on the
# Panda robot: the tool, the elbow (the DH frame 2 sits on the elbow axis),
# the wrist (frame 4, between wrists 2 and 3) and the chassis corners. The
# sizes and regions are ASSUMPTIONS (the Panda file's choices; the UR5e has
# no hand: the tool is the flange).
points_of_interest:
  - {name: tool, frame: ur5e_tool, along_motion: true, primitive: sphere, size: 0.04, region: chest}
  - {name: elbow, frame: ur5e_link2, along_motion: true, primitive: sphere, size: 0.06, region: chest}
  - {name: wrist, frame: ur5e_link4, along_motion: true, primitive: sphere, size: 0.05, region: chest}
  - {name: base_front_left, frame: rbkairos_chassis, point: [0.34, 0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_front_right, frame: rbkairos_chassis, point: [0.34, -0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_rear_left, frame: rbkairos_chassis, point: [-0.34, 0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_rear_right, frame: rbkairos_chassis, point: [-0.34, -0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
