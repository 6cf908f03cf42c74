# mv_refine's calibration (thesis §6.2.4.2: Platt parameters for Φconf,
# eq. 6.3; part lengths μij for Ψ, eq. 6.5) on the synthetic mv-ct preset:
# fitted on day1-day3, checked on day4.
#   orpose train calibration configs/calibration/mv-ct.yaml
# `orpose experiment multiview` reads this file for the sampling and fit
# settings and sets pipeline, dataset, train and outputs per fold.
# The settings are those of configs/calibration/seq.yaml (see there).
pipeline: ../experiments/mv-ct.yaml
scores_stage: part_scoring
depth_stage: depth_decode
dataset: ../../workspace/synth-mv-ct
annotations: ../../workspace/synth-mv-ct/annotations.json
train: [day1, day2, day3]
heldout: [day4]
platt: ../../workspace/calibration/mv-ct-platt.json
lengths: ../../workspace/calibration/mv-ct-part-lengths.json
threads: 0
model_height_px: 200      # the shipped model's training height (models/README.md)
reference_height_m: 1.7
level_window: 0
margin_cells: 3
negatives_per_frame: 100
seed: 1
min_joint_positives: 30
class_prior: balanced
lengths_estimator: median
reliability_bins: 10
