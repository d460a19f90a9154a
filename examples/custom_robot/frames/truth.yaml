# ground truth for scoring only
scenario: scatter
type: scatter
seed: 3
time_s: 1
stones:
  - {name: stone_0, label: 100, size_m: 0.0337981632, translation: [0.92053619, 0.0989191776, 0.760655578], quaternion: [0.228095111, 0.756236073, -0.210340292, -0.576052588], in_workspace: true, in_container: false}
  - {name: stone_1, label: 101, size_m: 0.0441015235, translation: [0.569004171, 0.117385496, 0.764759283], quaternion: [0.521625138, 0.11852507, -0.0375539459, -0.844066777], in_workspace: true, in_container: false}
  - {name: stone_2, label: 102, size_m: 0.0775106503, translation: [0.766946831, 0.152407602, 0.772495347], quaternion: [0.887070382, 0.195116991, 0.0317976358, 0.417162327], in_workspace: true, in_container: false}
  - {name: stone_3, label: 103, size_m: 0.05344697, translation: [0.715762062, 0.0602687152, 0.766490299], quaternion: [0.745424694, -0.0336446053, 0.0503845239, -0.663830901], in_workspace: true, in_container: false}
  - {name: stone_4, label: 104, size_m: 0.0522808937, translation: [0.783307208, -0.224180376, 0.76265604], quaternion: [0.848248357, -0.0237397047, -0.0603013173, 0.52561859], in_workspace: true, in_container: false}
  - {name: stone_5, label: 105, size_m: 0.0746456736, translation: [0.611622561, -0.00179983647, 0.764540581], quaternion: [0.83675482, -0.367521096, -0.276164526, 0.29749415], in_workspace: true, in_container: false}
  - {name: stone_6, label: 106, size_m: 0.0583833783, translation: [0.963388983, 0.235389548, 0.76337538], quaternion: [0.687701408, 0.0465104784, 0.246986014, 0.681103118], in_workspace: true, in_container: false}
  - {name: stone_7, label: 107, size_m: 0.0328172808, translation: [0.53977766, 0.213830438, 0.762879366], quaternion: [-0.402471504, 0.00359481995, -0.0815140274, 0.911789027], in_workspace: true, in_container: false}
touching: []
dropped: []
