keys:
  - {shape: superellipsoid, center: [0, 0, 0], axes: [1, 1, 1], kernel: blinn, blobbiness: 5e-324}
