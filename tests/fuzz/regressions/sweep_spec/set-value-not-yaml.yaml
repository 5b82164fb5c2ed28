scenario: ../examples/iust6r_ptp.yaml       #       scnario            # draws per grid point; without random axes it may be left out (1)
set: [sim.duration=`.5]                     # fixed overrides of every run (optional)
grid:                                       # every combination, the last axis fastest
  controller.lambda: [1, 2, 4]              #  is a DLCC search (below)
