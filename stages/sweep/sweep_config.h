// The sweep config: cross-validation folds x a parameter grid x the steps
// each (cell, fold) unit runs, and the metrics collected from their outputs
// (MISSION.md §10, "leave-one-group-out cross-validation driven by YAML").
// Read strictly: every error names file:line:column and the key, unknown keys
// get a "did you mean". The format, in full:
//
//   name: descriptors-x-pairwise     # title of the summary table
//   workdir: ../../workspace/sweeps/dxp   # relative to this file; units, logs, summary
//   parallel: 2                      # units at once (--parallel overrides)
//   folds:                           # leave_one_group_out | kfold | none
//     type: leave_one_group_out
//     groups: [day1, day2, day3]     # one fold per group, held out in turn
//   # folds: {type: kfold, k: 3, items: [s1, s2, ...], seed: 0}  (shuffled by seed, then
//   #         cut into k contiguous folds, the first (n mod k) one item larger)
//   grid:                            # cells = product of the parameters, in this order
//     stages.features.cell_size: [4, 6]          # plain values: --set KEY=VALUE
//     descriptors:                               # named variants: several keys at once
//       - {label: I-HOG, set: {stages.features.descriptors: [ihog]}}
//       - {label: I-HOG+HDD, set: {stages.features.descriptors: [ihog, hdd]}}
//     alpha: {key: ~, values: [0.1, 0.2]}        # not a config key: only {value:alpha}
//     median: {key: stages.depth_decode.median_window, values: [5, 7]}
//   steps:                           # argv lists for the orpose executable itself
//     - {args: [synth, data.yaml, --out, "{shared_dir}/data"], shared: sweep}
//     - [run, pipeline.yaml, "{sets}", --set, "workspace={workdir}/workspace"]
//     - [eval, pck, --gt, g.json, --dt, "{cell_dir}/dt.json", --alpha, "{value:alpha}",
//        --out, "{cell_dir}/pck"]
//   metrics:                         # read after a unit's steps; a missing one fails the unit
//     - {name: PCK (%), file: pck.json, path: tables.id=pck.rows.0.Mean, decimals: 1}
//     - {name: ms/view-frame, file: "{workdir}/workspace/runs/{cell}_{fold}/shards.jsonl",
//        where: {stage: features}, path: summary.wall_s, reduce: sum, per: summary.items_ok, scale: 1000}
//
// Steps run with the directory of this file as their working directory, so
// relative paths in them read like every relative path in a config. A step is
// a list (per cell and fold) or a map {args, name, shared}; `shared: true` (or
// `fold`) runs it once per fold before that fold's cells (data preparation),
// `shared: sweep` once for the whole sweep. Placeholders (sweep_plan.h):
// {fold} {test_groups} {train_groups} {fold_dir} {cell} {cell_dir} {sets}
// {value:NAME} {workdir} {shared_dir} {config_dir}; `{{` and `}}` are braces.
//
// Intermediates are shared across cells by the pipeline's own cache, so every
// cell must run the pipeline in one workspace: pass it in the steps (e.g.
// `--set workspace={workdir}/workspace`); a stage none of the varied keys
// reaches then has one cache key for all cells and is computed once. A unit
// is redone only when its expanded commands (or a shared unit it needs)
// change; a rebuilt orpose is noted, not redone: `orpose sweep --force`.
// A sweep config may `include:` a base config and takes `--set` like any.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/config_node.h"
#include "io/status.h"

namespace orpose::sweep {

// Which units run a step: each (cell, fold), each fold once, or the sweep once.
enum class StepScope { kCell, kFold, kSweep };
const char* StepScopeName(StepScope s);

struct StepArg {
  std::string text;  // as written, placeholders unexpanded
  SourceLocation loc;
};

struct StepSpec {
  std::string name;  // for messages and logs ("" = the first arguments)
  std::vector<StepArg> args;
  StepScope scope = StepScope::kCell;
  SourceLocation loc;
  std::string Describe(int index) const;  // "step 2 (eval pck)"
};

// One value of a grid parameter.
struct GridValue {
  std::string label;  // part of the cell's row label
  // Plain value: `value` is assigned to the parameter's key (when it has one).
  // Variant: `sets` lists the assignments; `value` is null.
  ConfigNode value;
  bool variant = false;
  std::vector<std::pair<std::string, ConfigNode>> sets;  // key path -> value
  SourceLocation loc;
};

struct GridParam {
  std::string name;
  std::string key;  // config key path of plain values; "" = placeholder only
  std::vector<GridValue> values;
  SourceLocation loc;
};

struct FoldSpec {
  std::string type = "none";  // leave_one_group_out | kfold | none
  std::vector<std::string> groups;  // leave_one_group_out (and none: the groups {train_groups} lists)
  int k = 0;                        // kfold
  std::vector<std::string> items;   // kfold
  int64_t seed = 0;                 // kfold: shuffle seed
  SourceLocation loc;
};

struct MetricSpec {
  std::string name;
  std::string file;    // JSON or JSON Lines; relative to {cell_dir}; placeholders allowed
  std::string path;    // "/a/b/0" (JSON pointer) or "a.b.0"; "key=value" selects in a list
  std::vector<std::pair<std::string, std::string>> where;  // record filters (dotted path -> value)
  std::string reduce;  // "" (exactly one value) | sum | mean | min | max | count
  std::string per;     // "" or a path: the value is divided by the sum of this one (a rate)
  double scale = 1;    // multiplies the value in the summary (not in done.json)
  int decimals = 3;    // printed decimals
  SourceLocation loc;
};

struct SweepConfig {
  std::string name;
  std::string workdir;      // absolute
  std::string config_file;  // as given
  std::string config_dir;   // absolute directory of the config file
  int parallel = 1;
  FoldSpec folds;
  std::vector<GridParam> grid;
  std::vector<StepSpec> steps;
  std::vector<MetricSpec> metrics;
  ConfigNode effective;  // the tree as read, after --set overrides
};

// Loads `path` (with `include:`), applies `overrides` ("key.path=value", as
// `orpose run --set`) and reads it strictly, placeholders included.
Status LoadSweepConfig(const std::string& path, const std::vector<std::string>& overrides, SweepConfig* out);

// Reads an already loaded tree; `path` locates relative paths.
Status ReadSweepConfig(const ConfigNode& root, const std::string& path, SweepConfig* out);

// A value as one line of YAML flow text ("[ihog, hdd]", "{a: 1}", "\"x y\""),
// what `--set key=TEXT` parses back to the same value.
std::string FlowYaml(const ConfigNode& node);

}  // namespace orpose::sweep
