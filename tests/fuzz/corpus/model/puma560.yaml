# ismc model (docs/model-format.md): SI units, angles in radians
name: puma560
convention: standard_dh
gravity: [0, 0, -9.81]
payload: {mass: 0, com: [0, 0, 0]}
links:
  - a: 0
    d: 0
    alpha: 1.5707963267948966
    theta_offset: 0
    mass: 0
    com: [0, 0, 0]
    inertia: [[0.175, 0, 0], [0, 0.35, 0], [0, 0, 0.175]]
    q_limits: [-2.792526803190927, 2.792526803190927]
    armature: 0.784029968642
    viscous: 5.801821767950799
    coulomb: 25.983606500000004
  - a: 0.4318
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: [[0.13, 0, 0], [0, 0.524, 0], [0, 0, 0.539]]
    q_limits: [-0.7853981633974483, 3.9269908169872414]
    armature: 2.324814845
    viscous: 9.496868641825
    coulomb: 10.6197775
  - a: 0.0203
    d: 0.15005
    alpha: -1.5707963267948966
    theta_offset: 0
    mass: 4.8
    com: [-0.0203, -0.0141, 0.07]
    inertia: [[0.066, 0, 0], [0, 0.086, 0], [0, 0, 0.0125]]
    inertia_triangle_check: false
    q_limits: [-3.9269908169872414, 0.7853981633974483]
    armature: 0.576873331938
    viscous: 3.9804259903721997
    coulomb: 6.36419655
  - a: 0
    d: 0.4318
    alpha: 1.5707963267948966
    theta_offset: 0
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: [[0.0018, 0, 0], [0, 0.0013, 0], [0, 0, 0.0018]]
    q_limits: [-1.9198621771937625, 2.9670597283903604]
    armature: 0.19079062612368
    viscous: 0.411645229697152
    coulomb: 1.06831142
  - a: 0
    d: 0
    alpha: -1.5707963267948966
    theta_offset: 0
    mass: 0.34
    com: [0, 0, 0]
    inertia: [[0.0003, 0, 0], [0, 0.0004, 0], [0, 0, 0.0003]]
    q_limits: [-1.7453292519943295, 1.7453292519943295]
    armature: 0.17070629165700002
    viscous: 0.4272830209354
    coulomb: 0.85444524
  - a: 0
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: [[0.00015, 0, 0], [0, 0.00015, 0], [0, 0, 4e-05]]
    q_limits: [-4.642575810304916, 4.642575810304916]
    armature: 0.19406450566800004
    viscous: 0.2158232532732
    coulomb: 0.55443978
