keys:
  - {shape: "sph\nere", center: [0, 0, 0], radius: 1}
