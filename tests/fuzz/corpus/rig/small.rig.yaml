segments: [[2, 2, 1], [3, 3, 1.5], [2, 2, 1]]
ring: {count: 4}
steps: 2
frame_rate: 4
step_length: 0.8
