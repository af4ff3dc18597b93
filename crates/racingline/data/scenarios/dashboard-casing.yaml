# Dashboard casing (Section 7.2 of the dissertation, Figure 7.4 right): a panel 1.40 m x 0.60 m tilted 20 deg
# towards the robot (its normal leans to -x), centre at (1.8, 0, 0.7) m in the robot base frame, 15 closed
# contours cut with the knife of the plastic cover (R = 0.25 m, window of Figure 7.3). Panel coordinates in
# m: x along the 1.40 m width (world +y), y across the 0.60 m depth (towards the robot and down the tilt).
# Layout (no two contours overlap; the closest pair, the cluster opening and the second vent, are 15 mm
# apart; the near side of the panel, y > 0, faces the robot):
#
#   vent  cluster  vent hazard vent  rect-vent  vent        y = +0.16 .. +0.10
#   rect-vent      sw sw  radio  bt bt  glovebox            y = -0.10 .. -0.12
name: dashboard-casing
robot: kr30l16
tool_length: 0.25
home_deg: [0, -90, 90, 0, 0, 0]
workpiece:
  origin: [1.8, 0.0, 0.7]
  rpy_deg: [-20, 0, 90]   # panel x along world y, then tilted: the normal leans towards the robot (-x)
defaults:
  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}
  tolerance: {type: disk, radius: 0.002}
  direction: either
tasks:
  - name: border
    kind: contour
    curve: {type: rounded_rectangle, center: [0, 0], width: 1.40, height: 0.60, corner_radius: 0.08}
    tolerance: {type: disk, radius: 0.003}
  - name: instrument-cluster
    kind: contour
    curve: {type: rounded_rectangle, center: [-0.35, 0.10], width: 0.32, height: 0.14, corner_radius: 0.03}
  - name: glovebox
    kind: contour
    curve: {type: rounded_rectangle, center: [0.38, -0.12], width: 0.36, height: 0.20, corner_radius: 0.04}
  - name: radio
    kind: contour
    curve: {type: rounded_rectangle, center: [0.00, 0.00], width: 0.20, height: 0.10, corner_radius: 0.01}
  - name: vent-1
    kind: contour
    curve: {type: circle, center: [-0.58, 0.16], radius: 0.045}
  - name: vent-2
    kind: contour
    curve: {type: circle, center: [-0.13, 0.16], radius: 0.045}
  - name: vent-3
    kind: contour
    curve: {type: circle, center: [0.13, 0.16], radius: 0.045}
  - name: vent-4
    kind: contour
    curve: {type: circle, center: [0.58, 0.16], radius: 0.045}
  - name: rect-vent-1
    kind: contour
    curve: {type: rounded_rectangle, center: [0.38, 0.12], width: 0.16, height: 0.06, corner_radius: 0.005}
  - name: rect-vent-2
    kind: contour
    curve: {type: rounded_rectangle, center: [-0.38, -0.10], width: 0.16, height: 0.06, corner_radius: 0.005}
  - name: switch-1
    kind: contour
    curve: {type: circle, center: [-0.12, -0.12], radius: 0.015}
  - name: switch-2
    kind: contour
    curve: {type: circle, center: [-0.05, -0.12], radius: 0.015}
  - name: button-1
    kind: contour
    curve: {type: rounded_rectangle, center: [0.05, -0.12], width: 0.05, height: 0.03, corner_radius: 0.003}
  - name: button-2
    kind: contour
    curve: {type: rounded_rectangle, center: [0.12, -0.12], width: 0.05, height: 0.03, corner_radius: 0.003}
  - name: hazard-switch
    kind: contour
    curve: {type: circle, center: [0.00, 0.12], radius: 0.0125}
