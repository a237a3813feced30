description: "eight n = 0.8 and n = 1 stars on a ring: creases everywhere"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: superellipsoid, center: [10, 0, 0], axes: [5, 5, 5], n: 1.0, kernel: wyvill, color: [1, 0.5, 0.5]}
  - {shape: superellipsoid, center: [7.07, 0, 7.07], axes: [5, 5, 5], n: 0.8, kernel: quartic, color: [0.854, 0.5, 0.854]}
  - {shape: superellipsoid, center: [6.12e-16, 0, 10], axes: [5, 5, 5], n: 1.0, kernel: hermite, color: [0.5, 0.5, 1]}
  - {shape: superellipsoid, center: [-7.07, 0, 7.07], axes: [5, 5, 5], n: 0.8, kernel: blinn, color: [0.146, 0.5, 0.854]}
  - {shape: superellipsoid, center: [-10, 0, 1.22e-15], axes: [5, 5, 5], n: 1.0, kernel: wyvill, color: [0, 0.5, 0.5]}
  - {shape: superellipsoid, center: [-7.07, 0, -7.07], axes: [5, 5, 5], n: 0.8, kernel: quartic, color: [0.146, 0.5, 0.146]}
  - {shape: superellipsoid, center: [-1.84e-15, 0, -10], axes: [5, 5, 5], n: 1.0, kernel: hermite, color: [0.5, 0.5, 0]}
  - {shape: superellipsoid, center: [7.07, 0, -7.07], axes: [5, 5, 5], n: 0.8, kernel: blinn, color: [0.854, 0.5, 0.146]}
camera: {position: [25, 25, 35], look_at: [0, 0, 0], fov: 30, resolution: [960, 540]}
lights:
  - {direction: [-0.5, -1, -0.3]}
  - {direction: [0.6, -0.4, 0.5], intensity: 0.4}
render: {samples: 16, ambient_occlusion: 8}
ground: {height: -12}
