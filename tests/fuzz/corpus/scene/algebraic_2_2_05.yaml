description: "Thesis chapter 6: a lone algebraic (density) key, exponents (2, 2, 0.5), a = b = 10, c = 15."
magic: 0.5
voxel_size: 0.25
keys:
  - shape: algebraic
    center: [0, 0, 0]
    axes: [10, 10, 15]
    exponents: [2, 2, 0.5]
    color: [0.7, 0.75, 0.5]
camera:
  position: [28, 18, 36]
  look_at: [0, 0, 0]
  fov: 30
  resolution: [640, 360]
lights:
  - direction: [-0.5, -1, -0.3]
