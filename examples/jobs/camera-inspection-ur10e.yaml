# Camera inspection on a Universal Robots UR10e (the camera-inspection job moved into a UR10e's reach;
# URScript is the UR controller's program). Camera inspection: a camera on the flange (working distance 0.30 m, taken as the tool length) looks at
# eight inspection points of a housing 0.40 m x 0.30 m x 0.20 m standing in front of the robot: four on
# the top face, two on the face towards the robot, one on each side. At each point the robot stands still
# for the exposure (dwell 0.5 s). The camera may tilt 20 deg off the surface normal, and turn freely about
# its axis; the viewpoint may move 5 mm in any direction (sphere tolerance). Format: docs/job-format.md.
name: camera-inspection-ur10e
robot: ur10e
home_deg: [0, -90, 90, -90, -90, 0]
tool: {length: 0.30}
workpiece:
  origin: [0.95, 0.0, 0.35]   # centre of the top face, m (within the UR10e's 1.3 m reach)
  rpy_deg: [0, 0, 0]
defaults:
  orientation: {a: [70, 110], b: [-20, 20], c: [-180, 180]}
  tolerance: {type: sphere, radius: 0.005}
  dwell: 0.5
tasks:
  - name: top-front-right
    point: {at: [-0.12, -0.08, 0.0], normal: [0, 0, 1]}
  - name: top-back-right
    point: {at: [0.12, -0.08, 0.0], normal: [0, 0, 1]}
  - name: top-back-left
    point: {at: [0.12, 0.08, 0.0], normal: [0, 0, 1]}
  - name: top-front-left
    point: {at: [-0.12, 0.08, 0.0], normal: [0, 0, 1]}
  - name: front-right
    point: {at: [-0.20, -0.08, -0.10], normal: [-1, 0, 0]}
  - name: front-left
    point: {at: [-0.20, 0.08, -0.10], normal: [-1, 0, 0]}
  - name: side-right
    point: {at: [0.0, -0.15, -0.10], normal: [0, -1, 0]}
  - name: side-left
    point: {at: [0.0, 0.15, -0.10], normal: [0, 1, 0]}
    dwell: 1.0                # a longer exposure here
plan:
  strategy: c1-c2
  metric: time
  effective: nominal          # nothing to smooth: point tasks only
output:
  formats: [json, csv, urscript, report]
