# RB-KAIROS+ mobile base (Robotnik) carrying a Franka Emika Panda: the default
# robot of omniwbc, embedded in the library. Format: docs/robot-format.md.
# Frames (thesis section 3.1.2): V = chassis geometric centre, A = arm base
# (panda_link0), E = the tool frame. SI units, angles in rad.
#
# Sources:
#  [T]   the thesis (../shared/reference/thesis.txt), Table 3.1 and eq. 5.11
#  [R]   Robotnik's public RB-KAIROS+ robot description files (not a datasheet)
#  [FCI] Franka FCI documentation "Robot and interface specifications"
#  [G]   Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, IEEE RA-L 2019 (dynamic
#        identification of the Panda); same values in franka_description
#  [FD]  franka_description joint_limits.yaml / libfranka rate_limiting.h
#  ASSUMPTION marks values that no source gives (see docs/robot-parameters.md).
format: omniwbc-robot/1
name: rbkairos_panda
gravity: [0, 0, -9.81]

base:
  name: rbkairos_chassis          # frame V
  # h of eq. 2.32: V sits at the chassis geometric centre, 0.345 m above the
  # floor (wheel contact points at z = -0.345 m in V, [T] Table 3.1).
  height: 0.345
  # Chassis without the four wheels. [T] eq. 5.11 identifies 201.65 kg for the
  # whole base (wheels included); minus 4 x 6.5 kg wheels [R] = 175.65 kg.
  # COM: the whole base's (-0.0249, 0.0077) m of [T] Table 5.2 (in V, x
  # forward: the thesis' signs) and z = +0.0033929 m identified by
  # `omniwbc identify com` from [T] Table 3.3 with round wheels (reactions
  # below the axles, 0.127 m above the contacts; docs/identification.md; the
  # thesis' +0.0811 is not reproducible; bars included, their COM unknown),
  # with the wheels removed:
  #   c = (201.65 * c_total - 26 * (0, 0, -0.218)) / 175.65
  # Inertia: ASSUMPTION, Robotnik's simulation values (125 kg: 1.391, 6.853,
  # 6.125 kg m^2 [R]) scaled by 175.65/125.
  inertial:
    mass: 175.65
    com: [-0.0285857, 0.0088398, 0.0361638]
    inertia: [1.95463, 0, 0, 9.62984, 0, 8.60685]
  # Wheel centres at (+-0.21528, +-0.2690) m, 0.127 m above the floor [R],
  # radius 0.127 m [R]; roller angle 45 deg (standard, ASSUMPTION). Numbering
  # and roller angles as in eq. 2.30: 1 front-left, 2 front-right,
  # 3 rear-right, 4 rear-left. Wheel mass 6.5 kg [R]; inertia of a solid disc
  # of width 0.087 m (ASSUMPTION): I_axle = m r^2 / 2, I_other = m (3 r^2 + w^2) / 12.
  wheels:
    - name: wheel_front_left
      position: [0.21528, 0.2690, -0.218]
      radius: 0.127
      roller_angle: -pi/4
      inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}
    - name: wheel_front_right
      position: [0.21528, -0.2690, -0.218]
      radius: 0.127
      roller_angle: pi/4
      inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}
    - name: wheel_rear_right
      position: [-0.21528, -0.2690, -0.218]
      radius: 0.127
      roller_angle: -pi/4
      inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}
    - name: wheel_rear_left
      position: [-0.21528, 0.2690, -0.218]
      radius: 0.127
      roller_angle: pi/4
      inertial: {mass: 6.5, com: [0, 0, 0], inertia: [0.0303095, 0, 0, 0.0524193, 0, 0.0303095]}

arm:
  name: panda_link0               # frame A
  convention: modified_dh         # eq. 2.21, the link frames of [FCI]
  # Mount (-0.2731, 0, 0.56162) m from base_link, yawed by -pi [R]; base_link
  # is 0.127 m above the floor [R], so z in V = 0.56162 + 0.127 - 0.345.
  mount: {xyz: [-0.2731, 0, 0.34362], rpy: [0, 0, -pi]}
  # DH [FCI]; limits [FD]; inertials [G] (COM in the link frame, inertia about
  # the COM: ixx, ixy, ixz, iyy, iyz, izz).
  joints:
    - name: panda_joint1
      link: panda_link1
      type: revolute
      dh: {a: 0, d: 0.333, alpha: 0, theta: 0}
      limits: {q_min: -2.8973, q_max: 2.8973, qd_max: 2.1750, qdd_max: 15, tau_max: 87, taud_max: 1000}
      inertial: {mass: 4.970684, com: [3.875e-3, 2.081e-3, -4.762e-2],
                 inertia: [0.70337, -1.39e-4, 6.772e-3, 0.70661, 1.9169e-2, 9.117e-3]}
    - name: panda_joint2
      link: panda_link2
      type: revolute
      dh: {a: 0, d: 0, alpha: -pi/2, theta: 0}
      limits: {q_min: -1.7628, q_max: 1.7628, qd_max: 2.1750, qdd_max: 7.5, tau_max: 87, taud_max: 1000}
      inertial: {mass: 0.646926, com: [-3.141e-3, -2.872e-2, 3.495e-3],
                 inertia: [7.962e-3, -3.925e-3, 1.0254e-2, 2.811e-2, 7.04e-4, 2.5995e-2]}
    - name: panda_joint3
      link: panda_link3
      type: revolute
      dh: {a: 0, d: 0.316, alpha: pi/2, theta: 0}
      limits: {q_min: -2.8973, q_max: 2.8973, qd_max: 2.1750, qdd_max: 10, tau_max: 87, taud_max: 1000}
      inertial: {mass: 3.228604, com: [2.7518e-2, 3.9252e-2, -6.6502e-2],
                 inertia: [3.7242e-2, -4.761e-3, -1.1396e-2, 3.6155e-2, -1.2805e-2, 1.083e-2]}
    - name: panda_joint4
      link: panda_link4
      type: revolute
      dh: {a: 0.0825, d: 0, alpha: pi/2, theta: 0}
      limits: {q_min: -3.0718, q_max: -0.0698, qd_max: 2.1750, qdd_max: 12.5, tau_max: 87, taud_max: 1000}
      inertial: {mass: 3.587895, com: [-5.317e-2, 1.04419e-1, 2.7454e-2],
                 inertia: [2.5853e-2, 7.796e-3, -1.332e-3, 1.9552e-2, 8.641e-3, 2.8323e-2]}
    - name: panda_joint5
      link: panda_link5
      type: revolute
      dh: {a: -0.0825, d: 0.384, alpha: -pi/2, theta: 0}
      limits: {q_min: -2.8973, q_max: 2.8973, qd_max: 2.6100, qdd_max: 15, tau_max: 12, taud_max: 1000}
      inertial: {mass: 1.225946, com: [-1.1953e-2, 4.1065e-2, -3.8437e-2],
                 inertia: [3.5549e-2, -2.117e-3, -4.037e-3, 2.9474e-2, 2.29e-4, 8.627e-3]}
    - name: panda_joint6
      link: panda_link6
      type: revolute
      dh: {a: 0, d: 0, alpha: pi/2, theta: 0}
      limits: {q_min: -0.0175, q_max: 3.7525, qd_max: 2.6100, qdd_max: 20, tau_max: 12, taud_max: 1000}
      inertial: {mass: 1.666555, com: [6.0149e-2, -1.4117e-2, -1.0517e-2],
                 inertia: [1.964e-3, 1.09e-4, -1.158e-3, 4.354e-3, 3.41e-4, 5.433e-3]}
    - name: panda_joint7
      link: panda_link7
      type: revolute
      dh: {a: 0.088, d: 0, alpha: pi/2, theta: 0}
      limits: {q_min: -2.8973, q_max: 2.8973, qd_max: 2.6100, qdd_max: 20, tau_max: 12, taud_max: 1000}
      inertial: {mass: 0.735522, com: [1.0517e-2, -4.252e-3, 6.1597e-2],
                 inertia: [1.2516e-2, -4.28e-4, -1.196e-3, 1.0027e-2, -7.41e-4, 4.815e-3]}
  # Flange: d = 0.107 m along z of link 7 [FCI].
  flange: {name: panda_flange, xyz: [0, 0, 0.107], rpy: [0, 0, 0]}
  # Tool centre point: 0.1034 m along the hand's z (uncertain, [FCI]).
  tool: {name: panda_tcp, parent: panda_hand, xyz: [0, 0, 0.1034], rpy: [0, 0, 0]}

frames:
  # Franka Hand: flange rotated -pi/4 about z (uncertain, [FCI]); its inertial
  # from franka_description only (uncertain).
  - name: panda_hand
    parent: panda_flange
    xyz: [0, 0, 0]
    rpy: [0, 0, -pi/4]
    inertial: {mass: 0.73, com: [-0.01, 0, 0.03], inertia: [0.001, 0, 0, 0.0025, 0, 0.0017]}

# Points of interest of the Safe Motion Unit (docs/safety.md): where a contact
# with a person could hurt, the most harmful direction (here: along the
# point's own motion), the contact shape and the body region it may hit.
# The chassis corners are taken from the wheel layout (+-0.215 m, +-0.269 m,
# wheel radius 0.127 m, width 0.087 m): about +-0.34 m by +-0.31 m.
points_of_interest:
  - {name: tool, frame: panda_tcp, along_motion: true, primitive: sphere, size: 0.03, region: chest}
  - {name: hand, frame: panda_hand, point: [0, 0, 0.05], along_motion: true, primitive: edge, size: 0.01, region: chest}
  - {name: elbow, frame: panda_link4, along_motion: true, primitive: sphere, size: 0.06, region: chest}
  - {name: wrist, frame: panda_link6, along_motion: true, primitive: sphere, size: 0.05, region: chest}
  - {name: base_front_left, frame: rbkairos_chassis, point: [0.34, 0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_front_right, frame: rbkairos_chassis, point: [0.34, -0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_rear_left, frame: rbkairos_chassis, point: [-0.34, 0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
  - {name: base_rear_right, frame: rbkairos_chassis, point: [-0.34, -0.31, 0], along_motion: true, primitive: edge, region: lower_leg}
