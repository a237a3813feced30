frame_rate: 100000
