segmentation:
  cluster: {tolerance_m: 0.01}
pipeline: {max_actions: 5, allow_push: false}
