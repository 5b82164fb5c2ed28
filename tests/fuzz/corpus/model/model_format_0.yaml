name: my_arm
convention: standard_dh            # or modified_dh
gravity: [0, 0, -9.81]
base: {xyz: [0, 0, 0.3], rpy_deg: [0, 0, 90]}
tool: {xyz: [0, 0, 0.12]}
payload: {mass: 0.5, com: [0, 0, 0.05]}
links:
  - a: 0.0
    d: 0.438
    alpha_deg: -90
    mass: 6.0
    com: [0, 0.15, 0]
    inertia: [[0.006, 0, 0], [0, 0.006, 0], [0, 0, 0.006]]
    q_limits: [-3.0, 3.0]
    qd_limit: 1.3
    motor: {stall_torque: 114, no_load_speed: 1.3}
    armature: 0.0
    viscous: 0.0
    coulomb: 0.0
  - {a: 0.2515, d: 0, alpha: 0, mass: 4.0, com: [-0.12, 0, 0],
     inertia: [[0.004, 0, 0], [0, 0.004, 0], [0, 0, 0.004]]}
