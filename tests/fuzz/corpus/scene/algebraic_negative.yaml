description: "Thesis chapter 6: an algebraic key (1, 2, 3) with a negative (3, 3, 3) key cutting into it."
magic: 0.5
voxel_size: 0.25
keys:
  - shape: algebraic
    center: [0, 0, 0]
    axes: [10, 10, 15]
    exponents: [1, 2, 3]
    color: [0.7, 0.75, 0.5]
  - shape: algebraic
    center: [0, 6, 6]
    axes: [8, 8, 8]
    exponents: [3, 3, 3]
    sign: -1
    color: [0.3, 0.3, 0.3]
camera:
  position: [28, 18, 36]
  look_at: [0, 0, 0]
  fov: 30
  resolution: [640, 360]
lights:
  - direction: [-0.5, -1, -0.3]
