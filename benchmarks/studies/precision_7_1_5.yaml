# Section 7.1.5 of the dissertation (Figures 7.1 and 7.2): the influence of the precision parameters
# ε (tour length) and μ (point placement) on CIH and on C3-Opt from a random initial tour, all combinations of
# {0.01, 1, 10, 20, 30}, on the 24 Gentilini instances of Section 7.1.2. ε and μ are absolute, in the
# instances' length unit, as in the dissertation; every algorithm ends with an mRBA polish.
#
#   racingline batch benchmarks/studies/precision_7_1_5.yaml --out benchmarks/results/precision --workers 2
#   racingline batch report benchmarks/results/precision
name: precision_7_1_5
instances:
  - ../instances/gentilini/*.dat
algorithms: [cih, rand+c3opt]
params:
  eps: [0.01, 1, 10, 20, 30]
  mu: [0.01, 1, 10, 20, 30]
seeds: [0]
time_limit: 60
# Runs take 0.1-10 ms: each is solved 5 times and `seconds` is the median.
repeat: 5
