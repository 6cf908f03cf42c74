# The multi-view experiments of thesis ch. 6 (§6.3) on the synthetic mv-ct
# preset (configs/synth/mv-ct.yaml: 3 fixed ceiling views, 4 half-days of
# ~205 multi-view frames, 1-7 people): the per-view chain with the default
# model, then fusion (§6.2.4.1) of the per-view candidates. The 3DPS model
# was trained on the sv-ct preset, whose recordings are disjoint from these,
# so every mv-ct half-day is held-out data for it.
#   orpose synth configs/synth/mv-ct.yaml --out workspace/synth-mv-ct
#   for d in 1 2 3 4; do
#     orpose run configs/experiments/mv-ct.yaml \
#       --set recording=workspace/synth-mv-ct/day$d; done
# The RF prior (stages/rf_prior) and the multi-view refinement
# (stages/mv_refine) need models fitted on the other folds: see
# configs/prior/ and `orpose train prior`.
include: ../site-defaults.yaml
workspace: ../../workspace
recording: ../../workspace/synth-mv-ct/day1

shards:
  frames_per_shard: 25

stages:
  depth_decode:
    median_window: 7
  features:
    descriptors: [ihog, hdd]
    levels_per_octave: 5
  part_scoring:
    model: ../../models/sv-ct-ihog-hdd-psi3d4.json
  pose3dps:
    model: ../../models/sv-ct-ihog-hdd-psi3d4.json
    # Weaker candidates too (the SVM margin is -1): the RF prior is what
    # separates valid from spurious candidates here (§6.2.3).
    threshold: -1
  fusion:
    merge_distance_m: 0.30   # T_s (§6.2.4.1)
