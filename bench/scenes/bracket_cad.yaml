description: "a CAD-like bracket of n = 4 cylinders, negative holes and algebraic keys"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: cylinder, center: [0, 0, 0], axes: [12, 3, 2], n: 4, rotate: [0, 0, 0], color: [0.6, 0.6, 0.65]}
  - {shape: cylinder, center: [-10, 6, 0], axes: [3, 2, 8], n: 4, rotate: [90, 0, 0], color: [0.6, 0.6, 0.65]}
  - {shape: cylinder, center: [10, 6, 0], axes: [3, 2, 8], n: 4, rotate: [90, 0, 0], color: [0.6, 0.6, 0.65]}
  - {shape: algebraic, center: [0, 2, 0], axes: [6, 5, 3], exponents: [4, 2, 4], color: [0.7, 0.5, 0.3]}
  - {shape: cylinder, center: [-10, 10, 0], axes: [1.2, 1.2, 4], n: 2, rotate: [0, 0, 0], sign: -1}
  - {shape: cylinder, center: [10, 10, 0], axes: [1.2, 1.2, 4], n: 2, rotate: [0, 0, 0], sign: -1}
  - {shape: cylinder, center: [0, 0, 0], axes: [1.5, 1.5, 4], n: 2, rotate: [90, 0, 0], sign: -1}
  - {shape: algebraic, center: [0, -1, 0], axes: [14, 1.5, 3], exponents: [8, 2, 8], color: [0.5, 0.5, 0.55]}
camera: {position: [30, 25, 40], look_at: [0, 4, 0], fov: 30, resolution: [960, 540]}
lights:
  - {direction: [-0.5, -1, -0.3]}
  - {direction: [0.6, -0.4, 0.5], intensity: 0.4}
render: {samples: 16, ambient_occlusion: 8}
ground: {height: -12}
