# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# One joint-space arm move in ten stops short: its setpoint freezes after 30-90 % of the move.
seed: 1
servo_timeout:
  probability: 0.1          # per joint-space move
  min_fraction: 0.3
  max_fraction: 0.9
