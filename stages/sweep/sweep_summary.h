// The sweep's aggregate table, as Table 5.1 of the thesis: one row per cell,
// one column per metric with its mean ± std over the folds, and a column of
// the folds done. The per-fold values are kept: a second table (one column per
// metric and fold) in summary.csv and summary.json, and under "cells" in
// summary.json. A two-parameter grid adds its pivot tables (Table 5.1's
// layout) and their bar chart, summary.png (sweep_pivot.h). Written to
// <workdir>/summary.{md,csv,json,png} (stages/eval/tables.h).
//
// std is the sample standard deviation (n - 1 in the denominator; n/a for one
// fold). A fold whose unit is not done, or whose value is undefined (null), is
// left out of the mean; the cell then says over how many folds it is, "(n=2)".
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stages/eval/tables.h"
#include "stages/sweep/sweep_config.h"
#include "stages/sweep/sweep_plan.h"
#include "stages/sweep/sweep_state.h"

namespace orpose::sweep {

struct MeanStd {
  double mean = 0, std = 0;
  int n = 0;  // values that entered (NaN ones do not)
};
MeanStd Aggregate(const std::vector<double>& values);

// `done` is parallel to plan.units (a value for each done cell unit).
struct SweepSummary {
  std::vector<eval::Table> tables;  // [0] the aggregate, [1] per fold, then the pivots (sweep_pivot.h)
  nlohmann::json extra;             // sweep, folds, cells (with per-fold values)
};
SweepSummary Summarize(const SweepConfig& cfg, const SweepPlan& plan, const std::vector<std::optional<DoneRecord>>& done);

Status WriteSummary(const SweepConfig& cfg, const SweepSummary& s);

}  // namespace orpose::sweep
