# ismc model (docs/model-format.md): SI units, angles in radians
name: iust6r
convention: standard_dh
gravity: [0, 0, -9.81]
payload: {mass: 0, com: [0, 0, 0]}
links:
  - a: 0
    d: 0.438
    alpha: -1.5707963267948966
    theta_offset: 0
    mass: 4.7006
    com: [0, 0.102625, 0]
    inertia: [[0.0878182, 0, 0], [0, 0.0129477, 0], [0, 0, 0.0839206]]
    q_limits: [-2.6179938779914944, 2.6179938779914944]
    qd_limit: 1.3
    motor: {stall_torque: 114, no_load_speed: 1.3}
    armature: 0.876923076923077
    viscous: 0
    coulomb: 0
  - a: 0.2515
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 8.75243
    com: [-0.00874156, 0, 0]
    inertia: [[0.0425299, 0, 0], [0, 0.0542062, 0], [0, 0, 0.025871]]
    q_limits: [-2.6179938779914944, 0.7853981633974483]
    qd_limit: 1.04
    motor: {stall_torque: 98, no_load_speed: 1.04}
    armature: 0.9423076923076923
    viscous: 0
    coulomb: 0
  - a: 0.125
    d: 0
    alpha: 0
    theta_offset: 0
    mass: 1.49835
    com: [-0.00793998, 0, 0]
    inertia: [[0.00212866, 0, 0], [0, 0.00293318, 0], [0, 0, 0.00161714]]
    q_limits: [-2.356194490192345, 2.356194490192345]
    qd_limit: 0.73
    motor: {stall_torque: 382.2, no_load_speed: 0.73}
    armature: 5.235616438356165
    viscous: 0
    coulomb: 0
  - a: 0.092
    d: 0
    alpha: 1.5707963267948966
    theta_offset: 0
    mass: 1.43319
    com: [-0.00401823, 0, -0.084827]
    inertia: [[0.00304898, 0, 0.000488511], [0, 0.00333551, 0], [0.000488511, 0, 0.00100139]]
    q_limits: [-2.356194490192345, 2.356194490192345]
    qd_limit: 0.9
    motor: {stall_torque: 40.4, no_load_speed: 0.9}
    armature: 0.44888888888888884
    viscous: 0
    coulomb: 0
  - a: 0
    d: 0
    alpha: -1.5707963267948966
    theta_offset: 0
    mass: 1.4216
    com: [0, 0, 0.0774825]
    inertia: [[0.00225117, 0, 0], [0, 0.00225117, 0], [0, 0, 0.000755829]]
    q_limits: [-2.6179938779914944, 0.7853981633974483]
    qd_limit: 0.9
    motor: {stall_torque: 40.4, no_load_speed: 0.9}
    armature: 0.44888888888888884
    viscous: 0
    coulomb: 0
  - a: 0
    d: 0.1528
    alpha: 0
    theta_offset: 0
    mass: 0.0841656
    com: [0, 0, -0.005]
    inertia: [[2.15797e-05, 0, 0], [0, 2.15797e-05, 0], [0, 0, 4.17567e-05]]
    q_limits: [-2.6179938779914944, 2.6179938779914944]
    qd_limit: 0.9
    motor: {stall_torque: 40.4, no_load_speed: 0.9}
    armature: 0.44888888888888884
    viscous: 0
    coulomb: 0
