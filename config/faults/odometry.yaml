# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Odometry drifting five times the default (SimRobotParams: 0.01 per m, 0.005 rad per m).
seed: 1
odometry:
  drift_per_m: 0.05         # extra position error std per metre travelled
  yaw_drift_rad_per_m: 0.025
