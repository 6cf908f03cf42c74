# The temporal MRF experiments of thesis ch. 4 (§4.3) on the synthetic seq
# preset (configs/synth/seq.yaml: 7 single-view sequences, 2-3 people):
# per-view chain with the default model, then the sequence MRF.
#   orpose synth configs/synth/seq.yaml --out workspace/synth-seq
#   for d in 1 2 3 4 5 6 7; do
#     orpose run configs/experiments/seq-temporal.yaml \
#       --set recording=workspace/synth-seq/day$d; done
# (scripts/experiment_temporal.sh does this and the experiments.)
include: ../site-defaults.yaml
workspace: ../../workspace
recording: ../../workspace/synth-seq/day1

shards:
  # A sequence is one shard per stage for the temporal MRF (whole scope);
  # the per-view chain is cut into chunks of 25 frames.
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
    # Keep weaker candidates too (the SVM margin is -1): the temporal stage
    # weighs each candidate's joints by a logistic of its score (blobs.h).
    threshold: -1
  # Stage 8 (ch. 4): every person tracked over the whole sequence, first and
  # last poses from the ground truth as §4.2 takes them from annotation
  # (endpoints: detections needs no annotation file).
  temporal:
    endpoints: annotations
    annotations: ../../workspace/synth-seq/annotations.json
    max_iterations: 30
