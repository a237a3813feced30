description: "an n = 6 slab carved by twelve negative spheres"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: superellipsoid, center: [0, 0, 0], axes: [16, 4, 16], n: 6, color: [0.7, 0.7, 0.6]}
  - {shape: sphere, center: [-9.06, 3.95, -3.47], radius: 3.17, sign: -1, weight: 0.765}
  - {shape: sphere, center: [-2.41, 1.04, -1.95], radius: 4.26, sign: -1, weight: 1.02}
  - {shape: sphere, center: [-3.55, 1.8, -6.61], radius: 5.22, sign: -1, weight: 1.16}
  - {shape: sphere, center: [0.65, 1.66, 7.24], radius: 4.18, sign: -1, weight: 0.727}
  - {shape: sphere, center: [-8.9, 3.33, 7.43], radius: 4.9, sign: -1, weight: 0.881}
  - {shape: sphere, center: [1.49, 1.68, 11.1], radius: 4.06, sign: -1, weight: 0.983}
  - {shape: sphere, center: [7.65, 3.45, -0.766], radius: 3.88, sign: -1, weight: 0.929}
  - {shape: sphere, center: [-9, 3.5, -3.49], radius: 5.55, sign: -1, weight: 0.76}
  - {shape: sphere, center: [-2.97, 1.76, -1.77], radius: 3.56, sign: -1, weight: 0.602}
  - {shape: sphere, center: [5.32, 1.84, -6.12], radius: 3.91, sign: -1, weight: 0.888}
  - {shape: sphere, center: [-1.72, 2.91, 3.82], radius: 4.09, sign: -1, weight: 1.16}
  - {shape: sphere, center: [8.51, 1.17, 7.87], radius: 5.72, sign: -1, weight: 1.07}
camera: {position: [30, 30, 40], look_at: [0, 0, 0], fov: 30, resolution: [960, 540]}
lights:
  - {direction: [-0.5, -1, -0.3]}
  - {direction: [0.6, -0.4, 0.5], intensity: 0.4}
render: {samples: 16, ambient_occlusion: 8}
ground: {height: -12}
