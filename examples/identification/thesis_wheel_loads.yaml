# The thesis' centre-of-mass experiment (sections 3.2.1, 5.1): Tables 3.1-3.4.
# Format: docs/identification.md. Loads are scale readings in kg.
format: omniwbc-wheel-loads/1
# The wheels stand on horizontal scales and wooden wedges: round wheels. Tilted
# about a line parallel to their axles, each touches its support straight below
# its axle, so its vertical reaction acts on a line through the axle
# (docs/identification.md). round_wheel is the default; fixed_contact would
# hold the contact points of Table 3.1 fixed in the chassis.
contact_model: round_wheel
# Table 3.1: contact points on a level floor, in the frame at the chassis'
# geometric centre. Radius 0.127 m: Robotnik's RB-KAIROS+ description files
# (the axles 0.127 m above the floor); axles along the chassis y axis (the
# default, not written).
wheels:
  - {name: wheel_1, contact: [-0.215, -0.2675, -0.345], radius: 0.127}
  - {name: wheel_2, contact: [0.215, -0.2675, -0.345], radius: 0.127}
  - {name: wheel_3, contact: [0.215, 0.2675, -0.345], radius: 0.127}
  - {name: wheel_4, contact: [-0.215, 0.2675, -0.345], radius: 0.127}
# 5.1.2: a bathroom scale with 0.01 kg resolution and readings observed to
# deviate by up to +-0.45 kg.
scale: {resolution: 0.01, deviation: 0.45}
phases:
  - name: level                     # Table 3.2
    loads:
      wheel_1: [54.6, 54.4]
      wheel_2: [51.4, 51.8]
      wheel_3: [58.6, 59.2]
      wheel_4: [41.7, 40.8]
  - name: tilted                    # Table 3.3
    # "front wheels" lifted 90.8 mm over the 430 mm between the contact points
    # (vernier calliper, 0.05 mm). For round wheels 430 mm is also the distance
    # between the axles and 90.8 mm their height difference. In Table 3.1's
    # axes the front is -x: only wheels 1 and 4 raised make the loads
    # physically consistent (the loads shift towards the wheels left on the
    # ground), the same 180-degree turn that flips the signs of Table 5.1's
    # c_x, c_y (docs/identification.md).
    tilt: {elevation: 0.0908, span: 0.430, resolution: 0.00005, raised: [wheel_1, wheel_4]}
    loads:
      wheel_1: [41.9, 42.4]
      wheel_2: [67.2, 66.8]
      wheel_3: [64.5, 64.5]
      wheel_4: [29.2, 30.0]
# Table 3.4: the bars used to hang the robot; the thesis gives no COM for them.
fixtures:
  - {name: bar_1, mass: 3.2}
  - {name: bar_2, mass: 1.4}
subtract: [bar_1, bar_2]
monte_carlo: {samples: 20000, seed: 1}
