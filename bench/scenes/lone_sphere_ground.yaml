description: "the cheapest exact field: one round key over a ground, where a ray's march is one quadratic; the floor of direct rendering against the mesh path"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: sphere, center: [0, 0, 0], radius: 10, kernel: wyvill, color: [0.8, 0.6, 0.5]}
camera: {position: [30, 20, 40], look_at: [0, 0, 0], fov: 30, resolution: [640, 360]}
lights: [{direction: [-0.5, -1, -0.3]}]
ground: {height: -8}
