# The thesis's Table 5.1 (PCK) and Table 5.3 (VOC AP, normal vs normal +
# difficult) on the synthetic sv-ct preset with its 7-fold leave-one-half-day-
# out protocol (§5.3.1): appearance models x pairwise types, one model trained
# per cell and fold (`orpose train parts`), evaluated on the held-out half-day.
#   orpose synth configs/synth/sv-ct.yaml --out workspace/synth-sv-ct
#   orpose sweep configs/sweeps/table-5-1.yaml --parallel 1
#   orpose sweep configs/sweeps/table-5-1.yaml --only I-HOG+HDD   # one row family
# Each unit trains and evaluates in ~3 min on two cores with the shorter
# schedule of configs/train/sv-ct-sweep.yaml (sv-ct.yaml, the default model's
# schedule, takes ~15 min). The grid is the thesis's whole table (7 appearance
# models x 5 pairwise types, 245 units); the four corners first:
#   orpose sweep configs/sweeps/table-5-1.yaml --only I-HOG --only I-HOG+HDD \
#       --only psi2D --only psi3D4 ... (see results/table-5-1/README.md)
# A rerun completes only the missing units.
name: table-5-1
workdir: ../../workspace/sweeps/table-5-1
parallel: 1
folds:
  type: leave_one_group_out
  groups: [day1, day2, day3, day4, day5, day6, day7]
grid:
  appearance:
    - {label: I-HOG, set: {features.descriptors: [ihog]}}
    - {label: I-HOG+HDD, set: {features.descriptors: [ihog, hdd]}}
    - {label: D-HOG, set: {features.descriptors: [dhog]}}
    - {label: I-HOG+D-HOG, set: {features.descriptors: [ihog, dhog]}}
    - {label: HONV, set: {features.descriptors: [honv]}}
    - {label: I-HOG+HONV, set: {features.descriptors: [ihog, honv]}}
    - {label: HDD, set: {features.descriptors: [hdd]}}
  pairwise:
    - {label: psi2D, set: {model.pairwise: psi2d}}
    - {label: psi3D1, set: {model.pairwise: psi3d_1}}
    - {label: psi3D2, set: {model.pairwise: psi3d_2}}
    - {label: psi3D3, set: {model.pairwise: psi3d_3}}
    - {label: psi3D4, set: {model.pairwise: psi3d_4}}
steps:
  - name: train
    args: [train, parts, ../train/sv-ct-sweep.yaml,
           --set, "output={cell_dir}/model.json",
           --set, "workdir={cell_dir}/work",
           --set, "dataset.recordings=[{train_groups}]",
           --set, "evaluation.recordings=[{fold}]",
           "{sets}", --threads, 2]
metrics:
  - {name: PCK (%), file: model.eval.json, path: pck_thesis.mean, decimals: 1}
  - {name: Head, file: model.eval.json, path: pck_thesis.Head, decimals: 1}
  - {name: Wrist, file: model.eval.json, path: pck_thesis.Wrist, decimals: 1}
  - {name: AP N, file: model.eval.json, path: ap_voc_normal, decimals: 3}
  - {name: AP N+D, file: model.eval.json, path: ap_voc_difficult, decimals: 3}
  # What a unit costs, to plan a sweep: training wall time (data preparation
  # included, held-out evaluation not) and peak resident memory.
  - {name: train s, file: model.train.json, path: seconds, decimals: 0}
  - {name: peak MB, file: model.train.json, path: peak_rss_mb, decimals: 0}
  - {name: detect s/frame, file: model.eval.json, path: seconds_per_frame, decimals: 2}
