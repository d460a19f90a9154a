# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Frames without any valid depth: a burst of 1-8 of them starts at 5 % of the frames.
seed: 1
depth_dropout:
  probability: 0.05         # per frame outside a burst
  max_burst_frames: 8       # burst length drawn in [1, 8] frames
