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
  kind: scenario          # the task of the relaxed-task scenario plastic-cover (its contour, 2 mm disk,
  scenario: plastic-cover # knife window of Figure 7.3, tool length 0.25 m); the search starts mid-window
  task: hole-d120
  direction: ccw
