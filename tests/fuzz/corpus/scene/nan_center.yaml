keys:
  - {shape: sphere, center: [0, .nan, 0], radius: 2}
