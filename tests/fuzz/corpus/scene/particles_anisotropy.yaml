magic: 0.6
particles:
  - {file: fluid.vtk, radius: 0.025, anisotropy: true}
  - {file: sheet.ply, radius: 0.01, support_radius: 3, anisotropy: {neighbour_radius: 1.5, max_ratio: 6, min_neighbours: 15, smoothing: 0.5}}
  - {file: foam.ply, radius: 0.01, anisotropy: false, volume: rest}
