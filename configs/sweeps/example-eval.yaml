# A small sweep that runs today, on the synthetic demo preset (about half a
# minute on two cores):
#   orpose sweep configs/sweeps/example-eval.yaml            # runs it, prints the table
#   orpose sweep configs/sweeps/example-eval.yaml            # again: every unit "cached"
#   orpose sweep configs/sweeps/example-eval.yaml --dry-run  # the units, their state, their commands
#   orpose sweep configs/sweeps/example-eval.yaml --only i-hog_cell_size-6
# The format: stages/sweep/sweep_config.h. Relative paths in steps are relative
# to this file (steps run in its folder).
#
# What it evaluates: the cost of the feature stage (§5.2.2-5.3.2) per
# descriptor set and cell size, over leave-one-day-out folds — each fold runs
# the pipeline (depth decode, features) over its held-out day. No command
# writes 2D pose results yet (3DPS is not in a runnable pipeline), so there is
# no PCK step here; when one exists, add e.g.
#   - [eval, pck, --gt, "{shared_dir}/data/annotations.json", --dt, "{cell_dir}/poses.json",
#      --out, "{cell_dir}/pck"]
# and a metric {name: PCK (%), file: pck.json, path: tables.id=pck.rows.0.Mean, decimals: 1}.
# A training sweep ({train_groups} -> a model per fold) comes with `orpose train`.
name: example-eval
# Units (cells/<cell>/<fold>/), logs, the pipeline workspace and summary.{md,csv,json}.
workdir: ../../workspace/sweeps/example-eval
# Units at once; each pipeline run below uses one thread.
parallel: 2
folds:
  # One fold per recording day, held out in turn: {fold} is it, {train_groups} the others.
  type: leave_one_group_out
  groups: [day1, day2]
# Cells: the product of the parameters, first one slowest (3 x 2 = 6 cells, 12 units).
# A cell whose values the stage refuses (cell_size 8 with HDD's default
# hdd_steps [1, 2, 3], say) fails with the stage's message; the others finish.
grid:
  # Named variants: a label for the table and the config keys they set.
  descriptors:
    - {label: I-HOG, set: {stages.features.descriptors: [ihog]}}
    - {label: HDD, set: {stages.features.descriptors: [hdd]}}
    - {label: I-HOG+HDD, set: {stages.features.descriptors: [ihog, hdd]}}
  # A config key and its values (--set stages.features.cell_size=6, =12).
  stages.features.cell_size: [6, 12]
steps:
  # The data, once for the whole sweep: two synthetic days with ground truth.
  - name: synth
    shared: sweep
    args: [synth, synth-demo-2days.yaml, --out, "{shared_dir}/data"]
  # Per cell and fold: the demo pipeline over the held-out day (camera 1, its
  # first two frames, to keep the example short) with the cell's --set values.
  # Every cell shares one workspace, so depth decode (which no grid key
  # touches) is computed once per day and reused by the other cells; only the
  # features stage runs per cell.
  - name: pipeline
    args: [run, ../demo.yaml,
           --set, "recording={shared_dir}/data/{fold}",
           --set, "workspace={workdir}/workspace",
           "{sets}",
           --views, 0, --frames, "0:2",
           --run-id, "{cell}_{fold}", --threads, 1]
# Read from each unit's run record (<workspace>/runs/<run-id>/shards.jsonl:
# one JSON line per shard with the stage's summary).
metrics:
  - name: feature kB / view-frame
    file: "{workdir}/workspace/runs/{cell}_{fold}/shards.jsonl"
    where: {stage: features}
    path: summary.counts.bytes
    reduce: sum
    per: summary.items_ok
    scale: 0.001
    decimals: 1
  - name: ms / view-frame
    file: "{workdir}/workspace/runs/{cell}_{fold}/shards.jsonl"
    where: {stage: features}
    path: summary.wall_s
    reduce: sum
    per: summary.items_ok
    scale: 1000
    decimals: 0
  # Shows the sharing: the first cell of each day computes depth decode's
  # shard, the other cells find it in the cache (0).
  - name: depth shards computed
    file: "{workdir}/workspace/runs/{cell}_{fold}/shards.jsonl"
    where: {stage: depth_decode, outcome: ran}
    path: outcome
    reduce: count
    decimals: 0
