description: "Thesis chapter 6: two overlapping algebraic keys, exponents (1, 2, 3), both positive."
magic: 0.5
voxel_size: 0.25
keys:
  - shape: algebraic
    center: [0, 0, 0]
    axes: [10, 10, 15]
    exponents: [1, 2, 3]
    color: [0.7, 0.75, 0.5]
  - shape: algebraic
    center: [8, 0, 4]
    axes: [10, 10, 15]
    exponents: [1, 2, 3]
    rotate: [0, 60, 0]
    color: [0.8, 0.5, 0.6]
camera:
  position: [36, 24, 44]
  look_at: [4, 0, 2]
  fov: 30
  resolution: [640, 360]
lights:
  - direction: [-0.5, -1, -0.3]
