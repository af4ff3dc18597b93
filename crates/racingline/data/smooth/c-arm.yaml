# Component3 case study "C-arm robot for 3D angiography" (Section 7.3.1): the robot carries an X-ray source
# whose axis (the flange z axis) points at the isocentre. The source sweeps an arc of 160 deg about the
# isocentre in the vertical plane x = 1.5 m (the patient lies along x), from the robot's right (-y) over the
# top to its left, at a nominal distance of 0.6 m. Relaxation (truncated-cone via-volumes, Figure 7.8):
# +-0.02 m along the approach axis, and the approach vector within 6 deg of the nominal one; the rotation
# about the axis is fixed. Placement checked: the KR 30 L16 reaches the whole arc on one branch.
name: c-arm
robot: kr30l16
duration: 8.0
vias: 16
frequency: 500
law: {type: trapezoidal, accel: 0.15, decel: 0.15, blend: 0.5}
task:
  kind: arc
  isocentre: [1.5, 0.0, 0.9]
  axis: [-1, 0, 0]
  start: [0, -0.984807753012208, 0.17364817766693]
  sweep_deg: 160
  distance: 0.6
  radial_tolerance: 0.02
  cone_deg: 6
