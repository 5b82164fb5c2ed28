# Section 6.2.2 of the paper, started ON the path: the same arm, law, gains and printed path as
# iust6r_track.yaml, but the arm starts at the reference's first sample (IK of the path's first point, seeded at
# the printed x(0), and the reference's speed there) instead of at the printed x(0), whose tool point is 0.16 m
# off the path. This is the start whose tracking DLCC measures the capacity on the path:
#   ismc dlcc examples/iust6r_track_on_path.yaml
# judges the eq. (4.1) torque bounds from t = 0 and the 10 mm path error from t = 0 (docs/dlcc.md). From the
# printed x(0) (iust6r_track.yaml) the first command is already beyond joint 1's bound at t = 0, so that file's
# tracking DLCC is 0 kg; both are reported by `ismc reproduce`.
name: iust6r_track_on_path
description: Section 6.2.2, the printed path started on the path, ISMC with the gains of Table 6
plant:
  model: iust6r
  payload: {mass: 0.0}
  friction: true
  actuator_limits: true
controller:
  type: ismc
  #        joint: 1     2     3     4     5     6
  lambda:  [10,   10,   10,   10,   10,   10]
  f_b:     [100,  100,  100,  100,  150,  150]
  alpha:   [2,    2,    2,    2,    2,    2]
  beta:    [10,   10,   10,   10,   10,   10]
  gamma:   [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
  eps:     [0.5,  0.5,  0.5,  0.5,  0.5,  0.5]
  nominal_payload: {mass: 0.0}
trajectory:
  type: cartesian_polynomial
  paper_6r_tracking: true
  ik_seed: [-0.1, -0.44, 0.2, 0.65, -1.1, 0]   # the printed x(0), as the seed of the IK of the first point only
sim:
  period: 0.001
  substep: 0.001
  duration: 4
  integrator: rk4
output:
  trajectory_csv: true
