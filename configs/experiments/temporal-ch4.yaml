# The chapter-4 experiments (thesis §4.3) on the synthetic seq preset:
#   orpose synth configs/synth/seq.yaml --out workspace/synth-seq
#   orpose experiment temporal configs/experiments/temporal-ch4.yaml
# (scripts/experiment_temporal.sh does both.) The per-view chain runs once
# per sequence through seq-temporal.yaml and is cached; the experiments then
# re-solve the MRF under each setting. Paths are relative to this file.
pipeline: seq-temporal.yaml
dataset: ../../workspace/synth-seq
sequences: [day1, day2, day3, day4, day5, day6, day7]   # S1..S7
out: ../../workspace/experiments/temporal-ch4
# pose3dps: blobs from our 3DPS candidates; oracle: the BPD stand-in on the
# rendered depth (stages/temporal/oracle_detector.h).
detectors: [pose3dps, oracle]
misdetection_distance_m: 0.2
oracle:
  miss_rate: 0.15
  clutter_per_frame: 2
# The thesis's parameters (§4.3.1).
theta_m: 0.4
energy: {lambda_k: 3, lambda_t: 3, beta: 5, alpha: 0.1, gamma: 1.01}
# Dense L(1, 0.6), shrinking s by 20 % until the radius is below 5 cm.
schedule: {sampling: dense, samples: 1, initial_radius_m: 0.6, shrink: 0.2, min_radius_m: 0.05}
trws: {max_iterations: 30}
sampling_sweep: {sequence: 1, steps: [0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8], radius_m: 0.8, max_dense_labels: 125}
robust_error: {sequence: 2}
noisy_init: {sequences: [1, 2, 3], noise_m: 0.5, part: right_hip}
# §4.3.1: the thesis tuned lambda, alpha, beta, gamma by grid search on S1;
# Fig. 4.5 gets a column with the best of this grid and one with gamma 2.
grid_search: {sequence: 1, lambda: [1, 3, 10], alpha: [0.1, 0.2], beta: [5], gamma: [1.01, 1.5, 2, 3]}
compare_gamma: 2
