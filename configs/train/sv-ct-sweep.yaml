# The training schedule of the Table 5.1 sweep (configs/sweeps/table-5-1.yaml):
# the default model's config (sv-ct.yaml) with a shorter schedule, so that one
# (appearance, pairwise, fold) unit trains and evaluates in ~3 min on two
# cores instead of ~15 (the table needs 7 folds per cell). On the default
# model's own fold (held out day7) this schedule gives PCK 14.1 % / AP N 0.110
# on 40 frames, against 16.4 % / 0.045 for the full one on 60 frames.
include: sv-ct.yaml
name: sv-ct sweep unit
dataset:
  max_positive_frames: 120   # of ~1100 frames with a full pose in the 6 training half-days
schedule:
  joint_rounds: 1
  latent_rounds: 1
  mine_negative_frames: 25
  mine_positive_frames: 10
evaluation:
  max_frames: 40             # per held-out half-day (fold)
