description: "30 random superellipsoids, n from 0.8 to 6, every kernel"
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: superellipsoid, center: [-10.5, 1.81, -12.8], axes: [4.14, 3.46, 2.23], n: 2.48, kernel: wyvill, rotate: [91.3, 6.75, 78.1], color: [0.0699, 0.0907, 0.425]}
  - {shape: superellipsoid, center: [-11.3, -3.32, 3.82], axes: [5.79, 4.31, 3.59], n: 5.1, kernel: quartic, rotate: [176, 8.38, 155], color: [0.29, 0.144, 0.118]}
  - {shape: superellipsoid, center: [9.48, -3.83, 2.45], axes: [4.56, 3.49, 4.19], n: 2.4, kernel: hermite, rotate: [11.3, 10.7, 37.1], color: [0.68, 0.428, 0.314]}
  - {shape: superellipsoid, center: [-1.4, -2.4, 8.83], axes: [4.8, 2.98, 4.3], n: 3.84, kernel: blinn, rotate: [94.5, 158, 131], color: [0.288, 0.98, 0.118]}
  - {shape: superellipsoid, center: [7.71, -4.18, -0.331], axes: [2.16, 4.67, 5.06], n: 2.97, kernel: wyvill, rotate: [103, 158, 56.5], color: [0.695, 0.594, 0.58]}
  - {shape: superellipsoid, center: [10.2, 5.34, -0.777], axes: [4.66, 2.24, 4.81], n: 3.17, kernel: quartic, rotate: [116, 179, 148], color: [0.285, 0.386, 0.669]}
  - {shape: superellipsoid, center: [-1.15, -3.98, -11.5], axes: [2.24, 5.07, 2.52], n: 0.917, kernel: hermite, rotate: [44.6, 70.4, 157], color: [0.0806, 0.449, 0.549]}
  - {shape: superellipsoid, center: [9.58, 4.37, -6.65], axes: [3.66, 3.44, 5.54], n: 5.39, kernel: blinn, rotate: [172, 27.2, 31.7], color: [0.232, 0.233, 0.485]}
  - {shape: superellipsoid, center: [-7.12, -5.95, -2.43], axes: [3.48, 4.27, 5.81], n: 3.86, kernel: wyvill, rotate: [124, 92.8, 111], color: [0.676, 0.054, 0.9]}
  - {shape: superellipsoid, center: [11.2, 3.57, -3.23], axes: [3.6, 2.41, 4.54], n: 4.86, kernel: quartic, rotate: [11.2, 12.1, 37.6], color: [0.162, 0.34, 0.0526]}
  - {shape: superellipsoid, center: [-10.5, -4.78, -4.09], axes: [2.1, 5.5, 4.46], n: 0.801, kernel: hermite, rotate: [26.7, 45.4, 62.5], color: [0.364, 0.123, 0.849]}
  - {shape: superellipsoid, center: [-1.02, -0.194, -12.4], axes: [2.41, 3.37, 3.06], n: 5.96, kernel: blinn, rotate: [149, 29.1, 4.16], color: [0.951, 0.528, 0.147]}
  - {shape: superellipsoid, center: [-14.2, 0.337, 14.4], axes: [5.45, 4.78, 3.04], n: 3.62, kernel: wyvill, rotate: [66, 30.1, 139], color: [0.533, 0.779, 0.33]}
  - {shape: superellipsoid, center: [9.35, 5.82, 10.6], axes: [5.22, 5.27, 4.96], n: 1.96, kernel: quartic, rotate: [40.8, 93.2, 64], color: [0.029, 0.0279, 0.279]}
  - {shape: superellipsoid, center: [5.78, 5.48, -1.58], axes: [5.75, 5.95, 5.82], n: 2.15, kernel: hermite, rotate: [65.6, 39.7, 40.8], color: [0.197, 0.204, 0.624]}
  - {shape: superellipsoid, center: [10.2, -0.246, 4.59], axes: [5.2, 2.34, 4.64], n: 5.48, kernel: blinn, rotate: [164, 141, 135], color: [0.478, 0.179, 0.789]}
  - {shape: superellipsoid, center: [9.02, 5.66, -3.12], axes: [3.61, 5.79, 4.9], n: 2.53, kernel: wyvill, rotate: [30.6, 22.9, 27.2], color: [0.905, 0.807, 0.146]}
  - {shape: superellipsoid, center: [14.4, 1.89, -4.49], axes: [4.19, 2.52, 2.06], n: 5.1, kernel: quartic, rotate: [175, 117, 94.8], color: [0.934, 0.434, 0.872]}
  - {shape: superellipsoid, center: [-8.67, -2.98, -6.21], axes: [2.96, 4.35, 3.04], n: 5.1, kernel: hermite, rotate: [75.4, 23.6, 164], color: [0.354, 0.458, 0.583]}
  - {shape: superellipsoid, center: [-2.38, 5.01, 0.0495], axes: [4.13, 4.09, 2.07], n: 5.5, kernel: blinn, rotate: [79.2, 33, 0.708], color: [0.799, 0.172, 0.473]}
  - {shape: superellipsoid, center: [1.69, -2.09, 0.55], axes: [4.22, 5.14, 2.42], n: 4.57, kernel: wyvill, rotate: [101, 44.7, 49.8], color: [0.772, 0.508, 0.562]}
  - {shape: superellipsoid, center: [12.4, -0.681, 3.38], axes: [4.02, 4.05, 4.77], n: 4.75, kernel: quartic, rotate: [81.4, 96, 86], color: [0.942, 0.699, 0.877]}
  - {shape: superellipsoid, center: [-7.21, 0.714, 13.3], axes: [5.36, 2.55, 2.49], n: 5.7, kernel: hermite, rotate: [79.6, 13.1, 43.3], color: [0.0731, 0.669, 0.784]}
  - {shape: superellipsoid, center: [-10.4, 2.59, 4.81], axes: [2.57, 5.53, 5.87], n: 5.46, kernel: blinn, rotate: [39.5, 171, 71.7], color: [0.487, 0.99, 0.832]}
  - {shape: superellipsoid, center: [-2.05, 0.187, -4.83], axes: [2.78, 3.27, 4.89], n: 1.64, kernel: wyvill, rotate: [3.51, 99.7, 79.3], color: [0.0181, 0.331, 0.624]}
  - {shape: superellipsoid, center: [-13.1, 5.82, 8.65], axes: [5.89, 2.42, 3.06], n: 3.46, kernel: quartic, rotate: [7.13, 140, 48.7], color: [0.13, 0.422, 0.911]}
  - {shape: superellipsoid, center: [-7.24, -4.21, 12.6], axes: [4.28, 4.8, 2.36], n: 5.06, kernel: hermite, rotate: [10.4, 124, 76.6], color: [0.0724, 0.938, 0.634]}
  - {shape: superellipsoid, center: [-12.5, 4.27, -13], axes: [5.45, 3.82, 3.36], n: 4.97, kernel: blinn, rotate: [99.6, 167, 48.2], color: [0.129, 0.527, 0.238]}
  - {shape: superellipsoid, center: [-10.2, -5.4, -8.95], axes: [3.25, 3.22, 5.04], n: 1.37, kernel: wyvill, rotate: [52.2, 90, 32], color: [0.347, 0.0182, 0.25]}
  - {shape: superellipsoid, center: [6.99, 0.613, -9.32], axes: [3.9, 5.74, 2.43], n: 0.88, kernel: quartic, rotate: [147, 77.8, 89.1], color: [0.835, 0.393, 0.507]}
camera: {position: [40, 30, 60], look_at: [0, 0, 0], fov: 30, resolution: [960, 540]}
lights:
  - {direction: [-0.5, -1, -0.3]}
  - {direction: [0.6, -0.4, 0.5], intensity: 0.4}
render: {samples: 16, ambient_occlusion: 8}
ground: {height: -12}
