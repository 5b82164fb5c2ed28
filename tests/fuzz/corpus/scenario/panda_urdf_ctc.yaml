# A URDF arm in closed loop: the Franka Emika Panda with its hand (examples/urdf/panda_hand.urdf, docs/urdf.md),
# read into ismc's model with the hand, the flange and the locked fingers lumped into link 7. The motors are the
# URDF's <limit effort velocity> read as the eq. (4.1) line (plant.urdf.motors_from_limits). Computed torque
# carries a 1 kg payload it was not told about through a 2 s rest-to-rest quintic of every joint.
name: panda_urdf_ctc
description: Panda with hand from URDF, computed torque, 1 kg unknown payload, 2 s joint quintic
plant:
  model: urdf/panda_hand.urdf
  urdf: {motors_from_limits: true}
  payload: {mass: 1.0}
  actuator_limits: true
controller:
  type: ctc
  kp: [100, 100, 100, 100, 100, 100, 100]
  kd: [20, 20, 20, 20, 20, 20, 20]
  nominal_payload: {mass: 0.0}
trajectory:
  type: joint_quintic
  initial_q: [0, -0.4, 0, -2.0, 0, 1.6, 0.8]
  q_end:     [0.6, 0.1, -0.3, -1.4, 0.4, 2.0, 0.2]
  duration: 2
sim:
  period: 0.001
  substep: 0.001
  duration: 2.5
  integrator: rk4
output:
  trajectory_csv: false
