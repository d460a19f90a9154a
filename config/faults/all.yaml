# Faults injected into the simulated robot: `pushgrasp run --faults FILE` (or the preset of this
# name). Every key is optional; left-out keys are no fault (sim/include/pushgrasp/sim/faults.h has
# the fields, units and ranges; sim/README.md the format). The draws mix `seed` with the trial seed.
# Every fault class of the other files at once.
seed: 1
depth_dropout: {probability: 0.05, max_burst_frames: 8}
ft: {bias_walk_N_per_sqrt_s: 0.1, spike_probability: 0.01, spike_N: 30.0}
odometry: {drift_per_m: 0.05, yaw_drift_rad_per_m: 0.025}
slip: {probability: 0.5, min_delay_s: 0.5, max_delay_s: 3.0, open_s: 0.3}
servo_timeout: {probability: 0.1, min_fraction: 0.3, max_fraction: 0.9}
base_short: {probability: 0.5, min_fraction: 0.2, max_fraction: 0.8}
