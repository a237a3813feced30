description: >
  The seed thesis's example larva: 13 segments (SPEC §4's table), one step of
  16 in 1 s along +x, 24 frames per second. Every field is optional; these are
  the defaults, written out. Run: softvdb worm scenes/larva_seed.rig.yaml -o crawl.yaml
segments:
  - [12.05, 12.05, 3.05]
  - [12.25, 12.25, 3.35]
  - [12.9, 12.9, 3.6]
  - [13.6, 13.6, 4]
  - [14.6, 14.6, 4.6]
  - [14.6, 14.6, 5.5]
  - [15.7, 15.7, 6]
  - [16.6, 16.6, 6.8]
  - [18.2, 18.2, 8.2]
  - [18.8, 18.8, 8.8]
  - [17.5, 17.5, 7.5]
  - [14, 14, 4.8]
  - [6, 6, 6]
direction: [1, 0, 0]
start: [0, 0, 0]
step_length: 16
step_time: 1
steps: 1
frame_rate: 24
groups: {tail: 8, middle: 3, head: 2}
contraction_fraction: 0.3
spacing: 0.62
max_step_fraction: 0.25
ring: {count: 8, radius: 0.5, size: 0.45, weight: 0.35, n: 2.5}
magic: 0.5
kernel: quartic
voxel_size: 0.5
color: [0.82, 0.62, 0.42]
