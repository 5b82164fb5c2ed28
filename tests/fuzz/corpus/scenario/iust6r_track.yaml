# Section 6.2.2 of the paper: trajectory tracking of the IUST 6R arm under the ISMC of eq. (3.3)-(3.4) with
# the gains of Table 6, on the path exactly as printed:
#   x_e = 7/9315 t^5 - 1/1242 t^4 - 5/621 t^3 + 0.5
#   y_e = -14/9315 t^5 + 1/621 t^4 + 10/621 t^3 + 0.1
#   z_e = -7/9315 t^5 + 1/1242 t^4 + 5/621 t^3 + 0.6        (m, t in s)
# Facts about it (docs/trajectories.md): the polynomials trace the straight segment (0.5, 0.1, 0.6) ->
# (0.4, 0.3, 0.7) m, not a circle as the text says, and the velocity returns to zero at t = 3 s while the
# acceleration does not (the path then holds its end point, so the reference acceleration steps there).
# The arm starts at the printed x(0) = (-0.1, -0.44, 0.2, 0.65, -1.1, 0) rad at rest, whose tool point is
# about (0.562, 0.013, 0.484) m, 0.16 m from the path's start: the controller first has to converge. The
# joint reference is differential IK (damped least squares) from IK of the path's first point seeded at x(0).
name: iust6r_track
description: Section 6.2.2, the printed path from the printed x(0), ISMC with the gains of Table 6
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
  initial_q: [-0.1, -0.44, 0.2, 0.65, -1.1, 0]   # x(0), joint speeds zero
sim:
  period: 0.001
  substep: 0.001
  duration: 4
  integrator: rk4
output:
  trajectory_csv: true
