# The RF prior of thesis §6.2.3 / §6.3.2 (Fig. 6.6a) on the synthetic seq
# preset (configs/synth/seq.yaml: 7 recordings, 2-3 people, every frame
# annotated): trained on the 3DPS candidates of day1-day5, evaluated on
# day6-day7.
#   orpose synth configs/synth/seq.yaml --out workspace/synth-seq
#   orpose train prior configs/prior/seq.yaml
# Writes the model and <model>.eval.json (held-out accuracy per auto-context
# layer with and without flipping), <model>.eval.png (Fig. 6.6a) and
# <model>.heldout.json (check: orpose eval 3d --gt ... --prior <it>).
# Paths resolve against this file; `--set key=value` overrides any key (a
# --set path resolves against the working directory).

# The per-view chain up to pose3dps (cached shards are reused): the same
# pipeline as the temporal experiments, run once per recording.
pipeline: ../experiments/seq-temporal.yaml
candidates_stage: pose3dps
dataset: ../../workspace/synth-seq
annotations: ../../workspace/synth-seq/annotations.json
train: [day1, day2, day3, day4, day5]
heldout: [day6, day7]
model: ../../workspace/prior/seq-prior.yaml
threads: 0

# Labels (§6.2.3): valid when head, neck and both shoulders are correct by
# the thesis's PCK (alpha * max(w, h) of the person's joint box). With the
# shipped 3DPS model (models/README.md: PCK 16 % on sv-ct) not one candidate
# of this preset passes at the thesis's 0.2 (0 of 7990 in day1-day5), so
# training stops with that message; `--set alpha=0.5` (501 of 10550
# candidates valid over all days) is what the first reported run used.
alpha: 0.2
# P(valid) at or above which a skeleton is kept, for the accuracies.
threshold: 0.5

# Left/right flip augmentation (§6.3.2). The synthetic room's table lies
# along x (datasets/scene.h): y -> -y mirrors the room across the table's
# long axis, mapping the two sides of the table onto each other; the CT
# gantry at the head end (+x) rules out x -> -x.
flip: true
mirror_axis: y
# Also train without flipping, for the comparison of Fig. 6.6(a).
compare_flip: true

forest:
  trees: 100          # §6.3.2
  max_depth: 10       # §6.3.2
  min_sample_count: 5
  active_vars: 0      # sqrt(#features)
auto_context:
  layers: 4           # §6.3.2: the 4th layer is used
  context: in_sample  # or out_of_fold (prior_forest.h)
  folds: 5
  seed: 1
