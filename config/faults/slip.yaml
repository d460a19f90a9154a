# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Half the stones lifted 15 cm slip out of the hand during the carry: the grip loosens 0.5-3 s
# after the lift and the hand opens for 0.3 s.
seed: 1
slip:
  probability: 0.5          # per lift
  min_delay_s: 0.5
  max_delay_s: 3.0
  open_s: 0.3
