# The sweeping grasp's teach-in trajectory (robot/include/pushgrasp/robot/teach_in.h), relative to
# the pose where the guarded move felt contact. Same samples as DefaultSweepTrajectory().
# columns: t_s, wrist_rotation_rad (about y_G), hand_distance_m (along -z_G), closure (0 open, 1 closed)
samples:
  - [0.0, 0.0, 0.0, 0.0]
  - [0.3, 0.0, -0.0125, 0.3]
  - [0.6, 0.0, -0.0375, 0.6]
  - [0.8, 0.0, -0.0375, 0.85]
  - [1.0, 0.0, -0.025, 1.0]
