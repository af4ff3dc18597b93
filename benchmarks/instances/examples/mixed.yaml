# A small racingline instance mixing region kinds (docs/instance-format.md describes every field).
# Lengths in the instance's unit (metres for a robot cell), angles in radians.
name: mixed
dim: 2
depot: 4                 # index into regions: the point at (0, 0)
regions:
  # Axis-aligned ellipse: centre (x, y), semi-axes a (along x) and b (along y).
  - {kind: ellipse, center: [4.0, 1.0], a: 1.5, b: 0.5}
  # Rotated ellipse: angle is the rotation of its a-axis from the x axis, radians.
  - {kind: ellipse, center: [6.0, 5.0], a: 2.0, b: 0.75, angle: 0.7853981633974483}
  # Disk: centre and radius (a Close-Enough TSP target).
  - {kind: disk, center: [1.0, 6.0], radius: 1.0}
  - kind: disk
    center: [-3.0, 3.0]
    radius: 0.5
  # Point: a radius-0 region the tour passes through exactly; `at` is always 3 numbers.
  - {kind: point, at: [0.0, 0.0, 0.0]}
