keys:
  - {shape: sphere, center: [1e9, 0, 0], radius: 10}
