camera: {position: [0, 0, 9], look_at: [0, 0, 0], resolution: [65536, 65536]}
keys: []
