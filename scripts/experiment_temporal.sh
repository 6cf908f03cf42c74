#!/usr/bin/env bash
# The thesis's chapter-4 experiments (§4.3) on the synthetic seq preset, from
# nothing: build, generate the 7 sequences (~1 min), run the per-view chain
# with the default model on each (~25 min on 2 cores, cached afterwards),
# then `orpose experiment temporal` (Table 4.1, Fig. 4.4-4.6, Table 4.2;
# ~15 min). Resumable: a rerun reuses the dataset and the cache.
#   scripts/experiment_temporal.sh [--set key=value ...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
if [[ ! -f workspace/synth-seq/annotations.json ]]; then
  build/orpose synth configs/synth/seq.yaml --out workspace/synth-seq
fi
build/orpose experiment temporal configs/experiments/temporal-ch4.yaml "$@"
echo "results: workspace/experiments/temporal-ch4/ (temporal-ch4.md, fig-4-*.png)"
