# Section 6.1 of the paper: the planar two-link arm of Table 2 under the paper's ISMC, eq. (3.3)-(3.4), with
# its gains f_b = 250, alpha = 50, beta = 500, gamma = 10, eps = 0.5, lambda = 2 on both joints. Compare with
# two_link_table3_smc.yaml (same plant, path and disturbance; only the controller differs):
#   ismc compare examples/two_link_table3_smc.yaml examples/two_link_table3_ismc.yaml
#
# Choices the paper leaves open (docs/scenario-format.md, "The shipped examples"):
# - Disturbance: Table 2 lists m_p = 0.5 kg as a parameter of the arm, and the text takes "m_p = 0.1 kg as
#   the external disturbance". The controller's model is Table 2's arm with its 0.5 kg payload; the simulated
#   arm carries 0.1 kg more (0.6 kg at the tip) that the controller does not know about.
# - Path: the paper does not print it (Fig. 8 only shows it). Section 6.2.2 says the 6R tracking "has also been
#   performed in a circular path", so the planar example is taken to be a circle too: radius 0.5 m about
#   (1, 0) m in the plane of the arm (reach 0.5 to 1.5 m, elbow angle 83 to 151 degrees: away from the
#   stretched and folded singularities), one revolution in 10 s, starting and ending at rest with 1 s
#   quintic ramps of the angular speed (so the arm starts at rest on the path and the reference has no
#   velocity jump), then 1 s at rest.
name: "escaped\_space"
description: Table 3, ISMC row - two-link arm of Table 2, Section 6.1 gains, 0.1 kg unmodelled payload
plant:
  model: two_link
  payload: {mass: 0.6}          # Table 2's 0.5 kg + the 0.1 kg disturbance
  friction: true
  actuator_limits: true
controller:
  type: ismc
  lambda: 2                     # 1/s
  f_b: 250                      # rad/s^2
  alpha: 50                     # rad/s^2
  beta: 500                     # rad/s
  gamma: 10                     # 1/s
  eps: 0.5                      # rad/s
  nominal_payload: {mass: 0.5}  # Table 2
trajectory:
  type: circle
  centre: [1.0, 0.0, 0.0]
  radius: 0.5
  normal: [0, 0, 1]
  start_angle: 0
  period: 10
  ramp: 1
  stop: 11
sim:
  period: 0.001
  substep: 0.001
  duration: 12
  integrator: rk4
output:
  trajectory_csv: true
