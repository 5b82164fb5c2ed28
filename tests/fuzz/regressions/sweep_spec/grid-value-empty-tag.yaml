scenario: ../exames/itional)
grid:                        # eombination, tha last axis fast>st
  controller.lambda: [0,  !,2 4]            # %a list eof la