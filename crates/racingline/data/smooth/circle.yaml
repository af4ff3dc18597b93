# Component3 case study "plastic cover, circular task" (Section 7.3.2): the circle of diameter 0.12 m of
# the plastic-cover scenario (hole-d120, centre (0.24, -0.10) m on the board), knife R = 0.25 m, 2 mm
# position tolerance, the window of Figure 7.3, an unoptimised trapezoidal law.
name: plastic-cover/circle
robot: kr30l16
duration: 12.0
vias: 16                  # 16 intervals of 22.5 degrees (the dissertation gives no count for this case). At equal work
                          # (trapezoidal, 500 Hz, seed 0, --evaluations N): 24 vias 53.1 % at 20 000, 64.8 % at 60 000;
                          # 16 vias 67.8 % at 20 000, 70.9 % at 30 000, 73.2 % at 60 000; 12 vias 70.3 % at 30 000, 74.7 % at
                          # 60 000; 32 vias 18.7 % at 20 000 (benchmarks/RESULTS.md, Round 7). Fewer free
                          # variables let the search converge within the default budget; the circle needs no
                          # more to stay inside its 2 mm disk (max deviation 0 at every output sample).
frequency: 500
law: {type: trapezoidal, accel: 0.1, decel: 0.1, blend: 0.5}
task:
  kind: scenario          # the task of the relaxed-task scenario plastic-cover (its contour, 2 mm disk,
  scenario: plastic-cover # knife window of Figure 7.3, tool length 0.25 m); the search starts mid-window
  task: hole-d120
  direction: ccw
