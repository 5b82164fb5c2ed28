# from examples/urdf/ur5.urdf:
#   link 'base_link' (4 kg) does not move with any joint of the chain: left out
# ismc model (docs/model-format.md): SI units, angles in radians
name: ur5
convention: modified_dh
gravity: [0, 0, -9.81]
base: {xyz: [0, 0, 0.089159], rotation: [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]}
tool: {xyz: [0, 0, 0.08230000000000001], rotation: [[-1.7948965647107684e-09, 1, 0], [0, 0, 1], [1, 1.7948965647107684e-09, 0]]}
payload: {mass: 0, com: [0, 0, 0]}
links:
  - a: 0
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 3.7
    com: [0, 0, 0]
    inertia: [[0.0102675, 0, 0], [0, 0.0102675, 0], [0, 0, 0.00666]]
    q_limits: [-6.28318530718, 6.28318530718]
    qd_limit: 3.15
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 0
    d: 0
    alpha: 1.5707963267948966
    theta_offset: 3.141592651794897
    mass: 8.393
    com: [0.28, -5.8776512666964755e-18, 0.13585]
    inertia: [[0.0151074, 2.7662003169206655e-18, 0], [2.7662003209596333e-18, 0.226891, 0], [0, 0, 0.226891]]
    q_limits: [-6.28318530718, 6.28318530718]
    qd_limit: 3.15
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 0.425
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 2.275
    com: [0.25000000000000006, 2.1404874128876505e-18, 0.016149999999999998]
    inertia: [[0.004095, -3.882698400137904e-19, 0], [-3.8826984082158397e-19, 0.0494433, 0], [0, 0, 0.0494433]]
    q_limits: [-3.14159265359, 3.14159265359]
    qd_limit: 3.15
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 0.39225000000000004
    d: 0.10915
    alpha: 0
    theta_offset: 3.141592651794897
    mass: 1.219
    com: [-0, 0, -0.093]
    inertia: [[0.0025599, 0, 0], [0, 0.0021942, 0], [0, 0, 0.0025599]]
    q_limits: [-6.28318530718, 6.28318530718]
    qd_limit: 3.2
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 0
    d: 0.09465
    alpha: 1.5707963267948966
    theta_offset: 3.141592653589793
    mass: 1.219
    com: [4.3998138481280513e-17, -0, -0.09465]
    inertia: [[0.0025599, 0, 0], [0, 0.0025599, 0], [0, 0, 0.0021942]]
    q_limits: [-6.28318530718, 6.28318530718]
    qd_limit: 3.2
    armature: 0
    viscous: 0
    coulomb: 0
  - a: 0
    d: 0
    alpha: 1.5707963267948966
    theta_offset: 0
    mass: 0.1879
    com: [1.1102230246251565e-16, 3.9854709859249846e-25, 1.3877787807814457e-17]
    inertia: [[8.46959e-05, 0, -2.895057892402893e-34], [0, 0.000132117, -1.0392658931425501e-42], [-2.895057892402893e-34, -1.0392658931425501e-42, 8.46959e-05]]
    q_limits: [-6.28318530718, 6.28318530718]
    qd_limit: 3.2
    armature: 0
    viscous: 0
    coulomb: 0
