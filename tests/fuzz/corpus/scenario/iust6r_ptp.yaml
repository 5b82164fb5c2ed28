# Section 6.2.1 of the paper: point-to-point motion of the IUST 6R arm from A(0.0533, 0.4585, 0.4033) m to
# B(0.5264, 0.07115, 0.5885) m in 6 s under the ISMC of eq. (3.3)-(3.4) with the gains of Table 5.
# The joint reference is a rest-to-rest quintic in joint space between position-only IK solutions of A and B,
# each seeded with the paper's x(0) posture of Section 6.2.2 turned to the target's azimuth (elbow up); the
# arm starts at rest at IK(A). One more second at rest after the motion shows the final-point error that the
# paper's DLCC criterion uses (delta = 0.02). Motors of Table 4 clip the torque (eq. (4.1)).
name: iust6r_ptp
description: Section 6.2.1, A to B in 6 s, ISMC with the gains of Table 5
plant:
  model: iust6r
  payload: {mass: 0.0}
  friction: true                 # the built-in model has no published friction (zero)
  actuator_limits: true          # eq. (4.1) with u_s, w_nl of Table 4
controller:
  type: ismc
  #        joint: 1    2    3    4    5    6
  lambda:  [10,  10,  10,  10,  10,  10]
  f_b:     [10,  10,  10,  10,  50,  50]
  alpha:   [2,   2,   2,   2,   2,   2]
  beta:    [10,  10,  10,  10,  10,  10]
  gamma:   [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
  eps:     [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  nominal_payload: {mass: 0.0}
trajectory:
  type: ptp
  from: [0.0533, 0.4585, 0.4033]
  to: [0.5264, 0.07115, 0.5885]
  duration: 6
  interpolation: joint
  ik_seed: [-0.1, -0.44, 0.2, 0.65, -1.1, 0]   # x(0) of Section 6.2.2
  ik_seed_azimuth: true                         # joint 1 of the seed turned to atan2(y, x) of each point
sensors:                         # the board of Section 5.2, all off here (ideal measurement)
  quantize: false                # true: 12-bit ADC over range
  adc_bits: 12
  range: [-3.14159265358979, 3.14159265358979]
  velocity: true                 # or difference: (q_k - q_k-1) / T
  lowpass_hz: 0
  delay_samples: 0
sim:
  period: 0.001
  substep: 0.001
  duration: 7
  integrator: rk4
output:
  trajectory_csv: true
