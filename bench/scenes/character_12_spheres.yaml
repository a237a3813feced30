description: "a character of a dozen spheres with small dark eyes"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: sphere, center: [0, 0, 0], radius: 11.399999999999999, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [0, 8, 0], radius: 8.549999999999999, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [-5, -2, 0], radius: 4.75, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [5, -2, 0], radius: 4.75, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [-2.5, -8, 0], radius: 5.699999999999999, color: [0.3, 0.3, 0.6]}
  - {shape: sphere, center: [2.5, -8, 0], radius: 5.699999999999999, color: [0.3, 0.3, 0.6]}
  - {shape: sphere, center: [-1.4, 9.5, 3.4], radius: 1.71, color: [0.02, 0.02, 0.02]}
  - {shape: sphere, center: [1.4, 9.5, 3.4], radius: 1.71, color: [0.02, 0.02, 0.02]}
  - {shape: sphere, center: [0, 8, 4.2], radius: 2.28, color: [0.9, 0.4, 0.3]}
  - {shape: sphere, center: [-7, 2, 0], radius: 3.8, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [7, 2, 0], radius: 3.8, color: [0.8, 0.6, 0.5]}
  - {shape: sphere, center: [0, 12, 0], radius: 3.8, color: [0.4, 0.2, 0.1]}
camera: {position: [10, 10, 45], look_at: [0, 2, 0], fov: 30, resolution: [960, 540]}
lights:
  - {direction: [-0.5, -1, -0.3]}
  - {direction: [0.6, -0.4, 0.5], intensity: 0.4}
render: {samples: 16, ambient_occlusion: 8}
ground: {height: -12}
