# Section 6.1 of the paper: the planar two-link arm of Table 2 under conventional SMC, eq. (2.22) in robot
# form, with the paper's gains K1 = K2 = 10, lambda1 = lambda2 = 2. Compare with two_link_table3_ismc.yaml
# (same plant, path and disturbance; only the controller differs):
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
name: two_link_table3_smc
description: Table 3, SMC row - two-link arm of Table 2, K = 10, lambda = 2, 0.1 kg unmodelled payload
plant:
  model: two_link
  payload: {mass: 0.6}          # Table 2's 0.5 kg + the 0.1 kg disturbance
  friction: true                # the built-in arm has no friction; kept on for files that add some
  actuator_limits: true         # no motor limits are published for the two-link arm (none in the model)
controller:
  type: smc
  k: 10                         # K1 = K2 = 10 (rad/s^2)
  lambda: 2                     # lambda1 = lambda2 = 2 (1/s)
  nominal_payload: {mass: 0.5}  # Table 2
trajectory:
  type: circle
  centre: [1.0, 0.0, 0.0]
  radius: 0.5
  normal: [0, 0, 1]
  start_angle: 0                # start at (1.5, 0, 0) m
  period: 10
  ramp: 1
  stop: 11                      # one revolution: omega (stop - ramp) = 2 pi
sim:
  period: 0.001                 # 1 kHz control, torque held between samples
  substep: 0.001
  duration: 12
  integrator: rk4
output:
  trajectory_csv: true
