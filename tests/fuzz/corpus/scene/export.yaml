voxel_size: 0.5
keys: [{shape: sphere, center: [0, 0, 0], radius: 3}]
export: {up: z, velocity_unit: frame}
