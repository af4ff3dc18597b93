# Companion of precision_7_1_5.yaml: CIH with its trial insertions at the study's ε (trial_eps = ε), as in the
# dissertation's Algorithm 4.3, instead of racingline's default 50 ε (the Section 7.1.4 speed-up). Compare the
# rows where trial_eps equals eps.
#
#   racingline batch benchmarks/studies/precision_7_1_5_cih_trial.yaml --out benchmarks/results/precision_cih_trial
name: precision_7_1_5_cih_trial
instances:
  - ../instances/gentilini/*.dat
algorithms: [cih]
params:
  eps: [0.01, 30]
  mu: [0.01, 30]
  trial_eps: [0.01, 30]
seeds: [0]
repeat: 5
