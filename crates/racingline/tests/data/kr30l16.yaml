name: KUKA KR 30 L16
angle_unit: deg
opw: {a1: 0.350, a2: -0.145, b: 0.0, c1: 0.815, c2: 1.200, c3: 1.545, c4: 0.158}
offsets: [0, -90, 0, 0, 0, 0]
sign_corrections: [-1, 1, 1, -1, 1, -1]
flange: kuka
joint_limits:
  min: [-185, -135, -120, -350, -130, -350]
  max: [185, 35, 158, 350, 130, 350]
max_velocity: [99.7, 79.6, 79.6, 229.8, 164.4, 248.7]
max_acceleration: [249.8, 249.8, 249.8, 499.6, 499.6, 999.8]
