scenario: ../examples/iust6r_ptp.yaml
seed: 3
runs: 100
measure: dlcc
dlcc: {tolerance: 0.005}
random:
  plant.perturb.mass_scale: {uniform: [0.7, 1.3], per_joint: true}
  plant.perturb.com_scale: {uniform: [0.7, 1.3], per_joint: true}
  plant.perturb.armature_tau_m: {uniform: [0.005, 0.020]}
