keys:
  - {shape: sphere, center: [0, 0, 0], radius: 5e-324}
