# Component3 case study "plastic cover, circular task" (Section 7.3.2): the circle of diameter 0.12 m of
# the plastic-cover scenario (hole-d120, centre (0.24, -0.10) m on the board), knife R = 0.25 m, 2 mm
# position tolerance, the window of Figure 7.3, an unoptimised trapezoidal law.
name: plastic-cover/circle
robot: kr30l16
duration: 12.0
vias: 24
frequency: 500
law: {type: trapezoidal, accel: 0.1, decel: 0.1, blend: 0.5}
task:
  kind: contour
  origin: [1.9, 0.0, 0.5]
  rpy_deg: [0, 0, 0]
  curve: {type: circle, center: [0.24, -0.10], radius: 0.06}
  direction: ccw
  tool_length: 0.25
  tolerance: 0.002
  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}
  nominal_deg: [90, 0, 0]
