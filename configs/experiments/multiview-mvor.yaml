# The multi-view experiments of thesis §6.3 (Table 6.2, Fig. 6.6a/b) on the
# mvor geometry preset (configs/synth/mvor.yaml: MVOR's 3 calibrated cameras
# and real 3D poses rendered in a synthetic C-arm room; image ids equal
# MVOR's). The generator writes one recording per MVOR day with 3D poses
# (day1-day4: 57, 330, 223 and 122 multi-view frames), so the folds are
# MVOR's days, as §6.3's 4-fold protocol: each day held out once, the RF
# prior and mv_refine's calibration fitted on the other three.
#   orpose synth configs/synth/mvor.yaml --out workspace/synth-mvor
#   orpose experiment multiview configs/experiments/multiview-mvor.yaml
# The per-view chain and its settings are mv-ct's (mv-ct.yaml; the 3DPS
# model was trained on sv-ct, disjoint from MVOR); the trainers' settings
# are mv-ct's (configs/prior/mv-ct.yaml: its mirror axis y was chosen for
# the synthetic CT room; the C-arm room is not symmetric in the same way,
# so the flip comparison here says how much the augmentation still helps).
include: multiview-mv-ct.yaml
dataset: ../../workspace/synth-mvor
annotations: ../../workspace/synth-mvor/annotations.json
recordings: [day1, day2, day3, day4]
folds: 4
frames: [0, 25]   # day1 has 57 frames: [0, 25] keeps every day's share equal
out: ../../workspace/experiments/multiview-mvor
results: ../../results/multiview-mvor
