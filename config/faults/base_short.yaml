# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Half the base moves stop after 20-80 % of the way (MoveTo returns false).
seed: 1
base_short:
  probability: 0.5          # per move
  min_fraction: 0.2
  max_fraction: 0.8
