# Component3 case study "plastic cover, rectangular task" (Section 7.3.2 of the dissertation): the
# 0.14 m x 0.08 m rectangle of the plastic-cover scenario (board centre (1.9, 0, 0.5) m in the robot base
# frame, rectangle centre (0, 0.05) m on the board, normal +z), cut with a knife R = 0.25 m. The tip may
# leave the contour by 2 mm in the board plane; the knife window is that of Figure 7.3. The law is the
# "uncomfortable" trapezoid: the tool does not stop at the corners.
name: plastic-cover/rectangle
robot: kr30l16
duration: 24.0
vias: 44
frequency: 500
law: {type: trapezoidal, accel: 0.1, decel: 0.1, blend: 0.5}
task:
  kind: scenario          # the task of the relaxed-task scenario plastic-cover (its contour, 2 mm disk,
  scenario: plastic-cover # knife window of Figure 7.3, tool length 0.25 m); the search starts mid-window
  task: rectangle-140x80
  direction: ccw
