# Plastic cover (Section 7.2 of the dissertation, Figure 7.4 left), as a job: a moulded board
# 0.90 m x 0.50 m lying flat with its centre at (1.9, 0, 0.5) m in front of a KUKA KR 30 L16. A knife
# (0.25 m along the flange axis) deburrs the border (3 mm position tolerance) and cuts two holes, a
# rectangle, a slot and a third hole (2 mm). Run it with:  racingline plan plastic-cover.yaml --out out/
# Format: docs/job-format.md.
name: plastic-cover
robot: kr30l16
tool: {length: 0.25}                 # m, along the flange (tool0) z axis
home_deg: [0, -90, 90, 0, 0, 0]
workpiece:
  origin: [1.9, 0.0, 0.5]            # m, cell frame (= robot base frame: no base given)
  rpy_deg: [0, 0, 0]
defaults:
  orientation: {a: [30, 150], b: [-15, 15], c: [-5, 5]}   # degrees, the window of Figure 7.3
  tolerance: {type: disk, radius: 0.002}                   # m, in the board plane
  direction: either
  speed: 0.05                        # m/s along the contour (A6 turns a full revolution on each hole)
  law: {type: trapezoidal, accel: 0.2, decel: 0.2}         # fractions of each task's duration
tasks:
  - name: border
    rounded_rectangle: {center: [0, 0], width: 0.90, height: 0.50, corner_radius: 0.06}
    tolerance: {type: disk, radius: 0.003}
    speed: 0.1
  - name: hole-d100
    circle: {center: [-0.30, 0.13], radius: 0.05}
  - name: hole-d80
    circle: {center: [0.28, 0.14], radius: 0.04}
  - name: rectangle-140x80
    # 10 mm corner radii: at a sharp corner the knife must turn 90 degrees about the normal on the spot,
    # which no path at a constant speed does within A6's acceleration bound.
    rounded_rectangle: {center: [0.00, 0.05], width: 0.14, height: 0.08, corner_radius: 0.01}
    speed: 0.03
  - name: slot-160x50
    slot: {center: [-0.22, -0.12], length: 0.16, width: 0.05}
    speed: 0.03
  - name: hole-d120
    circle: {center: [0.24, -0.10], radius: 0.06}
plan:
  strategy: c1-c2                    # c1 | c1-c2 | c1+c2
  metric: time                       # time | cspace
  seed: 0
  sequence: {iterations: 20}
  time_limit: 20                     # s, the whole run: the Smoothed RBA spends each task's share of it
  smooth: {vias: 24, frequency: 100}  # no iteration cap: the time decides (anytime search)
  effective: smoothed
output:
  formats: [json, csv, ros, krl, rapid, urscript, report, png]
