// A sweep expanded into units: the folds, the cells (the grid's product, first
// parameter slowest, values in config order) and, per unit, its folder, its
// commands with every placeholder filled in and its digest.
//
// Units and their folders (under the config's workdir):
//   shared/                   the sweep-shared steps ({shared_dir}), once
//   folds/<fold>/             the fold-shared steps ({fold_dir}), once per fold
//   cells/<cell>/<fold>/      a cell's steps for one fold ({cell_dir})
// A unit is done when its folder holds a done.json whose digest matches
// (sweep_state.h). The digest is a hash over the unit's commands (expanded),
// the working directory and the digests of the shared units it depends on —
// a Merkle chain as for pipeline stages, so changing a data-preparation step
// re-runs every cell of its folds, and changing a grid value re-runs only the
// cells whose commands change.
#pragma once

#include <string>
#include <vector>

#include "io/status.h"
#include "stages/sweep/placeholders.h"
#include "stages/sweep/sweep_config.h"

namespace orpose::sweep {

struct Fold {
  std::string name;  // the held-out group (leave_one_group_out), foldK (kfold), all (none)
  std::vector<std::string> test, train;
};

struct Cell {
  std::string slug;   // folder name and {cell}: the labels, lower-case, [a-z0-9._-], '_' between parameters
  std::string label;  // row label: the parameters' labels joined by ", " ("baseline" for an empty grid)
  std::vector<int> value_index;                 // per grid parameter
  std::vector<std::string> value_labels;        // per grid parameter
  std::vector<std::pair<std::string, std::string>> sets;  // key path -> YAML flow text, in grid order
  Vars values;                                  // "value:NAME" -> text
  std::vector<std::string> SetArgs() const;     // {"--set", "k=v", ...}
};

enum class UnitKind { kSweep, kFold, kCell };

struct Unit {
  UnitKind kind = UnitKind::kCell;
  int cell = -1, fold = -1;
  std::string id;   // "shared", "fold day1", "i-hog_4/day1"
  std::string dir;  // absolute
  std::vector<int> steps;                          // indices into SweepConfig::steps
  std::vector<std::vector<std::string>> commands;  // argv after the program, per step
  std::vector<std::string> metric_files;           // cell units: absolute, per SweepConfig::metrics
  std::vector<int> deps;                           // units that must be done first
  std::string digest;                              // of the steps (see the header)
  std::string metrics_digest;                      // of the metric specs (re-read without re-running)
};

struct SweepPlan {
  std::vector<Fold> folds;
  std::vector<Cell> cells;
  std::vector<Unit> units;  // sweep unit, fold units, then cells x folds (cell slowest)
  int CellUnit(int cell, int fold) const;  // -1 if none
  std::vector<int> cell_unit;              // cells.size() x folds.size()
};

// The folds of a spec. kfold: items shuffled with `seed` (a fixed, portable
// Fisher-Yates over a 64-bit mix, same on every platform), then k contiguous
// folds, the first (n mod k) one larger (as scikit-learn's KFold).
std::vector<Fold> MakeFolds(const FoldSpec& spec);

// The grid's product; slugs must be unique (an error names both labels).
Status ExpandCells(const SweepConfig& cfg, std::vector<Cell>* out);

// "I-HOG+HDD" -> "i-hog-hdd".
std::string Slugify(const std::string& label);

Status MakePlan(const SweepConfig& cfg, SweepPlan* out);

}  // namespace orpose::sweep
