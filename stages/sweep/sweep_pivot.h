// A two-parameter grid laid out as the thesis lays out Table 5.1: one table
// per metric with the first parameter's values as rows and the second's as
// columns (mean ± std over the folds), and the first metric drawn as a
// grouped bar chart (one group per row value, one bar per column value).
// Rows and columns without a single finished unit are left out, so a sweep
// run on a corner of its grid (`orpose sweep --only`) shows just that corner.
#pragma once

#include <string>
#include <vector>

#include "stages/eval/tables.h"
#include "stages/sweep/sweep_config.h"
#include "stages/sweep/sweep_summary.h"

namespace orpose::sweep {

// Empty unless the grid has exactly two parameters and some cell is done.
std::vector<eval::Table> PivotTables(const SweepConfig& cfg, const SweepSummary& summary);

// Writes the bar chart of the first metric to `path` (.png or .svg); false
// in `*written` (and Ok) when there is no pivot to draw.
Status WritePivotPlot(const std::string& path, const SweepConfig& cfg, const SweepSummary& summary, bool* written);

}  // namespace orpose::sweep
