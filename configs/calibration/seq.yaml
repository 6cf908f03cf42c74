# mv_refine's calibration (thesis §6.2.4.2): Platt parameters that turn the
# part templates' scores into the conf of Φconf (eq. 6.3) and the mean part
# lengths μij of Ψ (eq. 6.5, "computed over the entire training dataset"),
# on the synthetic seq preset (configs/synth/seq.yaml: 7 recordings, 2-3
# people, every frame annotated): fitted on day1-day5, checked on day6-day7.
#   orpose synth configs/synth/seq.yaml --out workspace/synth-seq
#   orpose train calibration configs/calibration/seq.yaml
# Writes the two files mv_refine reads (`platt_file:`, `lengths_file:`) and
# <report>.json / .md: counts, per-joint (A, B), AUC, and the held-out
# reliability table (predicted probability bins against observed frequency).
# Paths resolve against this file; `--set key=value` overrides any key (a
# --set path resolves against the working directory).

# The per-view chain up to part_scoring (cached shards are reused): the same
# pipeline as the temporal experiments and `orpose train prior`
# (configs/prior/seq.yaml), so its score maps are computed once.
pipeline: ../experiments/seq-temporal.yaml
scores_stage: part_scoring   # the instance writing score maps (stages/pose3dps/score_maps.h)
depth_stage: depth_decode    # the instance writing depth.Z (a person's depth picks its level)
dataset: ../../workspace/synth-seq
annotations: ../../workspace/synth-seq/annotations.json
train: [day1, day2, day3, day4, day5]
heldout: [day6, day7]
platt: ../../workspace/calibration/seq-platt.json
lengths: ../../workspace/calibration/seq-part-lengths.json
# report: defaults to <platt minus .json>.report(.json|.md)
threads: 0

# The level a person is sampled at: the one its positives were trained at
# (stages/train/training_data.h): scale = model_height_px * Z / (fy *
# reference_height_m), Z the median filtered depth at its labelled joints;
# the nearest pyramid level, the rule mv_refine applies to a detection's
# scale. The shipped model (models/README.md) was trained at 200 px for a
# 1.7 m person; a model trained otherwise needs its own values here.
model_height_px: 200
reference_height_m: 1.7
# 0: positives from that level only (what mv_refine reads); 1: the best of
# it and its two neighbours (optimistic: negatives stay at the level).
level_window: 0

# Positives: the max over mixtures at every visible (v = 2) joint's cell.
# Negatives: cells farther than margin_cells (Chebyshev) from every labelled
# joint of the image and outside box-only annotations, at most
# negatives_per_frame per view-frame, drawn with `seed`. Cells part scoring
# did not evaluate (-inf, depth-guided pyramid) are neither.
margin_cells: 3
negatives_per_frame: 100
seed: 1

# A joint gets its own (A, B) with at least this many positives; the others
# use the global pair fitted over all joints.
min_joint_positives: 30
# balanced: B without the sampled positive:negative ratio, so P = 0.5 where
# a score is as likely at the joint as in the background (independent of
# negatives_per_frame); sampled: Platt's B as fitted.
class_prior: balanced

# Part lengths over the training recordings' annotations3D: median (robust to
# a few mislabelled joints; the mean moves by their whole error) or mean.
lengths_estimator: median
reliability_bins: 10
