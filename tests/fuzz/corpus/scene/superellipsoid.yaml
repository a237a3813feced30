description: "Thesis chapter 6: a lone superellipsoid key, n = 3, a = b = 10, c = 15."
magic: 0.5
voxel_size: 0.25
keys:
  - shape: superellipsoid
    center: [0, 0, 0]
    axes: [10, 10, 15]
    n: 3
    color: [0.85, 0.55, 0.45]
camera:
  position: [28, 18, 36]
  look_at: [0, 0, 0]
  fov: 30
  resolution: [640, 360]
lights:
  - direction: [-0.5, -1, -0.3]
