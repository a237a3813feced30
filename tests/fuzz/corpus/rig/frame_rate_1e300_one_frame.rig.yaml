frame_rate: 1e300
