# Plastic cover (Section 7.2 of the dissertation, Figure 7.4 left): a moulded board 0.90 m x 0.50 m,
# horizontal, centre at (1.9, 0, 0.5) m in the robot base frame, normal +z. The robot deburrs the outer
# border (position tolerance 3 mm) and cuts five holes (2 mm) with a knife, R = 0.25 m along the flange z
# axis. Coordinates below are board coordinates in m; the orientation window is that of Figure 7.3.
name: plastic-cover
robot: kr30l16
tool_length: 0.25
home_deg: [0, -90, 90, 0, 0, 0]
workpiece:
  origin: [1.9, 0.0, 0.5]
  rpy_deg: [0, 0, 0]
defaults:
  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}
  tolerance: {type: disk, radius: 0.002}
  direction: either
tasks:
  - name: border
    kind: contour
    curve: {type: rounded_rectangle, center: [0, 0], width: 0.90, height: 0.50, corner_radius: 0.06}
    tolerance: {type: disk, radius: 0.003}
  - name: hole-d100
    kind: contour
    curve: {type: circle, center: [-0.30, 0.13], radius: 0.05}
  - name: hole-d80
    kind: contour
    curve: {type: circle, center: [0.28, 0.14], radius: 0.04}
  - name: rectangle-140x80
    kind: contour
    curve: {type: rounded_rectangle, center: [0.00, 0.05], width: 0.14, height: 0.08, corner_radius: 0.0}
  - name: slot-160x50
    kind: contour
    curve: {type: stadium, center: [-0.22, -0.12], length: 0.16, width: 0.05}
  - name: hole-d120
    kind: contour
    curve: {type: circle, center: [0.24, -0.10], radius: 0.06}
