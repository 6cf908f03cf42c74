# The default model (models/sv-ct-ihog-hdd-psi3d4.json): I-HOG + HDD, psi3D^4,
# trained on the sv-ct synthetic preset (configs/synth/sv-ct.yaml, seed 2015),
# half-days 1-6, held-out half-day 7 (thesis §5.3: the SV-RGBD-CT protocol).
#   orpose synth configs/synth/sv-ct.yaml --out workspace/synth-sv-ct
#   orpose train parts configs/train/sv-ct.yaml --threads 2
name: sv-ct I-HOG+HDD psi3d_4
output: ../../models/sv-ct-ihog-hdd-psi3d4.json
workdir: ../../workspace/train/sv-ct-ihog-hdd-psi3d4
dataset:
  root: ../../workspace/synth-sv-ct
  recordings: [day1, day2, day3, day4, day5, day6]
  max_positive_frames: 300   # of ~1100 frames with a full pose in days 1-6
  max_negative_frames: 0     # every frame without people
  flip: true
features:
  descriptors: [ihog, hdd]
  levels_per_octave: 5       # FMP trains with 5 levels per octave
model:
  pairwise: psi3d_4
  mixtures: 6
schedule:
  part_negatives: 300
  joint_rounds: 3            # mine + QP with the clustered mixtures
  latent_rounds: 2           # relabel mixtures + mine + QP
  mine_negative_frames: 50   # of the 241 frames without people, per round
  mine_positive_frames: 25   # frames with people, regions away from them
  negatives_per_frame: 100
  mining_nms: 0.8
evaluation:
  recordings: [day7]
  max_frames: 60
seed: 1
