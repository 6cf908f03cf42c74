# The RF prior of thesis §6.2.3 / §6.3.2 (Fig. 6.6a) on the synthetic mv-ct
# preset (configs/synth/mv-ct.yaml: 3 ceiling views, 4 half-days, 1-7
# people): the 3DPS candidates of every view of day1-day3, evaluated on day4.
#   orpose train prior configs/prior/mv-ct.yaml
# `orpose experiment multiview` (configs/experiments/multiview-mv-ct.yaml)
# reads this file for the forest, auto-context and label settings and sets
# pipeline, dataset, train, heldout and model per cross-validation fold.
pipeline: ../experiments/mv-ct.yaml
candidates_stage: pose3dps
dataset: ../../workspace/synth-mv-ct
annotations: ../../workspace/synth-mv-ct/annotations.json
train: [day1, day2, day3]
heldout: [day4]
model: ../../workspace/prior/mv-ct-prior.yaml
threads: 0

# Labels (§6.2.3): valid when head, neck and both shoulders are correct by
# the thesis's PCK. With the shipped 3DPS model (PCK 16 % on sv-ct) hardly a
# candidate passes at the thesis's alpha 0.2 (configs/prior/seq.yaml: 0 of
# 7990 on seq), so the labels use 0.5, as the seq runs did.
alpha: 0.5
threshold: 0.5

# Left/right flip augmentation (§6.3.2); y -> -y mirrors the synthetic room
# across the table's long axis (configs/prior/seq.yaml).
flip: true
mirror_axis: y
compare_flip: true    # also train without flipping: Fig. 6.6(a)

forest:
  trees: 100          # §6.3.2
  max_depth: 10       # §6.3.2
  min_sample_count: 5
  active_vars: 0      # sqrt(#features)
auto_context:
  layers: 4           # §6.3.2: the 4th layer is used
  context: out_of_fold
  folds: 5
  seed: 1
