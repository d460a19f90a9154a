width: 640
height: 480
fx: 525.0
fy: 525.0
cx: 319.5
cy: 239.5
depth_scale: 0.001
X_WC:
  translation: [0.5, 0.0, 1.2]
  quaternion: [0.0, 1.0, 0.0, 0.0]
