render: {ambient_occlusion: 1000000000}
keys: []
