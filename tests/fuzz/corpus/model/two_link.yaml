# ismc model (docs/model-format.md): SI units, angles in radians
name: two_link
convention: standard_dh
gravity: [0, 0, -9.81]
payload: {mass: 0.5, com: [0, 0, 0]}
links:
  - a: 1
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 2
    com: [-0.5, 0, 0]
    inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]]
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 1
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 2
    com: [-0.5, 0, 0]
    inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]]
    armature: 0
    viscous: 0
    coulomb: 0
