# The simulated ARMAR-6 (sim/robot_model.h), the built-in default of `pushgrasp run --robot`.
# Poses are in the base frame B (x forward, z up, on the floor). Tool poses point the tool down
# with its x axis along x_axis. Keys left out keep the defaults of
# sim/include/pushgrasp/sim/robot_profile.h.
name: armar6_sim
arms: {hand: right, rod: left}  # which arm holds the hand and which the pushing rod
safe_pose:
  q_safe: [0, -1.7, 0, -2.4, 0, 0, 0]     # out of the camera's view, both arms, rad
  duration_s: 1.0                         # per leg: ready, then safe
  ik_seed: [0, -0.5, 0, 2.0, 0, 0.5, 0]   # for solving the ready poses
  ready_hand: {position_m: [0.55, -0.25, 1.05], x_axis: [0, 1, 0]}  # in front, above the walls
  ready_rod: {position_m: [0.55, 0.25, 1.05], x_axis: [1, 0, 0]}
carry_path:                               # the hand's way to the container on the base's back
  - {position_m: [0.45, -0.55, 1.0], x_axis: [1, 0, 0]}   # beside the right shoulder
  - {position_m: [-0.2, -0.5, 1.0], x_axis: [1, 0, 0]}    # behind it
  - {position_m: [-0.2, -0.3, 1.0], x_axis: [1, 0, 0]}    # 8 cm above the container's rim
camera:
  pan_tilt_m: [0.1, 0, 1.6]               # where the pan and tilt axes cross (the camera)
  pan_rad: [-1.5, 1.5]
  tilt_rad: [-0.5, 1.4]                   # positive: looking down
reach_m: 1.0                              # the hand reaches the gravel this far ahead of the base
reach_width_m: 0.8                        # the band the arm works on from one base pose
base:
  standoff_m: 0.45                        # base origin to the bed's near inner edge, scanning
  advance_m: 0.05                         # it may come this much closer (for a grasp)
  strip_depth_m: 0.45                     # the strip it may stand on, from its front back
  side_margin_m: 0.05                     # beyond each end of the bed
  step_m: 0.05                            # placement grid
  min_limit_distance: 0.02                # joint-limit margin at a placement, rad
  speed_mps: 0.25
  drive_around: true                      # nothing beside or behind the bed: views from behind
  clearance_m: 0.5                        # footprint radius (base, arms, container) and margin
