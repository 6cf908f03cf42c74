# The multi-view experiments of thesis §6.3 on the synthetic mv-ct preset by
# 4-fold cross-validation (one half-day held out per fold, the RF prior and
# mv_refine's calibration fitted on the other three): Table 6.2 (3D joint
# error by supporting views: initial, refined, without Φdepth), Fig. 6.6a
# (prior accuracy by auto-context layer, with and without flipping) and
# Fig. 6.6b (3D detection PR with and without the prior).
#   orpose synth configs/synth/mv-ct.yaml --out workspace/synth-mv-ct
#   orpose experiment multiview configs/experiments/multiview-mv-ct.yaml
# The 3DPS model (models/sv-ct-ihog-hdd-psi3d4.json) was trained on sv-ct,
# disjoint from these recordings, so no fold leaks into it.
# Paths resolve against this file; `--set key=value` overrides any key.
pipeline: mv-ct.yaml                     # per-view chain + fusion (§6.2.4.1)
dataset: ../../workspace/synth-mv-ct
annotations: ../../workspace/synth-mv-ct/annotations.json
recordings: [day1, day2, day3, day4]
folds: 4
# Frame groups [begin, end) of every recording, for training and evaluation
# alike: the first 25 of ~205 per half-day (one shard of 25 per view) keep
# the per-view chain to 300 view-frames on a 2-core machine (~4 s each when
# shared); [] = every frame. Shards align to 25, so [0, 50] reuses these.
frames: [0, 25]
prior: ../prior/mv-ct.yaml               # forest, auto-context, labels (§6.3.2)
calibration: ../calibration/mv-ct.yaml   # Platt fit, part lengths (§6.2.4.2)
# rf_prior's threshold for the prior-kept fusion; -1 = the model's own (0.5).
prior_threshold: -1
lambda_conf: 2      # λ1 (§6.3.3)
lambda_depth: 0.5   # λ2 (§6.3.3); the w/o Φdepth run uses 0
hit_distance: 0.30  # head and neck both below 30 cm (§6.3.3)
threads: 0
out: ../../workspace/experiments/multiview-mv-ct
results: ../../results/multiview-mv-ct
