# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Both wrist F/T sensors: a force bias that walks (~1 N after 100 s) and one read in a hundred
# off by 30 N in a random direction (above the push's 25 N limit, 15 times the 2 N contact).
seed: 1
ft:
  bias_walk_N_per_sqrt_s: 0.1
  spike_probability: 0.01   # per read
  spike_N: 30.0
