scenario: ../examples/iust6r_ptp.yaml       # relative to the spec file
seed: 1                                     # of the random draws (default 1)
runs: 200                                   # draws per grid point; without random axes it may be left out (1)
set: [sim.duration=6.5]                     # fixed overrides of every run (optional)
grid:                                       # every combination, the last axis fastest
  controller.lambda: [1, 2, 4]              # a list of values (a value may itself be a list: per joint)
  sim.period: {linspace: [0.001, 0.004, 4]} # or {logspace: [a, b, n]}
random:                                     # fresh draws for every run
  plant.payload.mass: {uniform: [0, 2]}
  controller.f_b: {normal: [10, 1]}
  plant.perturb.mass_scale: {uniform: [0.7, 1.3], per_joint: true}   # one draw per joint
traces: false                               # also write every run's trajectory.csv
measure: simulate                           # or dlcc: each run is a DLCC search (below)
