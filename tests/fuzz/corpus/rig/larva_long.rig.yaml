description: >
  A longer crawl: the seed's larva takes four steps of 14 in 0.8 s each along a
  diagonal of the ground plane, at 30 frames per second.
direction: [1, 0, 0.5]
step_length: 14
step_time: 0.8
steps: 4
frame_rate: 30
