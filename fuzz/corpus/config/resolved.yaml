segmentation:
  outlier:
    enabled: true
    mean_k: 20
    stddev_mul: 1.0
    pixel_neighbours_k: 4
    depth_normalized: true
    wide_window_below_pixels: 76800
    wide_window_k: 8
  plane:
    distance_threshold_m: 0.01
    max_iterations: 100
    subsample_stride: 4
    ground_margin_m: 0.01
    seed: 1
  cluster:
    tolerance_m: 0.01
    min_points: 12
    max_points: 1000000
    neighbour_radius_px: 1
grasp:
  trim_fraction: 0.05
  min_points: 10
  both_orientations: true
  canonical_yaw_when_free: true
  hand:
    max_opening_m: 0.1
    min_width_m: 0.008
    min_height_m: 0.012
    max_height_m: 0.12
    max_length_m: 0.14
filter:
  kappa: 10
  eps_T_m: 0.025
  eps_A_rad: 0.1
  l_min: 5
  half_turn_symmetric: true
pipeline:
  fresh_frames: 10
  max_actions: 40
  target_samples: 0
  allow_push: true
  border_push: true
  failure_memory: true
  heavy_match_m: 0.04
  min_segment_frames: 3
  selection:
    eps_discard_m: 0.05
  push:
    push_length_m: 0.1
    approach_m: 0.04
    tip_height_m: 0.01
    border_depth_m: 0.02
    centre_tolerance_m: 0.03
    max_turn_rad: 1.5707963267948966
    turn_steps: 3
