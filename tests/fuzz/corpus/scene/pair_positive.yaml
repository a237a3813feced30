description: >
  Thesis chapter 6: the superellipsoid and the cylinder of the lone examples,
  overlapping, both positive: they fuse into one soft body.
magic: 0.5
voxel_size: 0.25
keys:
  - shape: superellipsoid
    center: [0, 0, 0]
    axes: [10, 10, 15]
    n: 3
    color: [0.85, 0.55, 0.45]
  - shape: cylinder
    center: [12, 0, 0]
    axes: [10, 10, 15]
    n: 3
    rotate: [90, 0, 0]
    color: [0.45, 0.6, 0.85]
camera:
  position: [38, 24, 46]
  look_at: [6, 0, 0]
  fov: 30
  resolution: [640, 360]
lights:
  - direction: [-0.5, -1, -0.3]
