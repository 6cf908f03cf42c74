// Running a sweep: every unit the selected cells need, in plan order, `parallel`
// at once, each unit's steps in order as child processes of the orpose
// executable (working directory: the sweep config's folder; stdout and stderr
// to <unit>/logs/stepN.{out,err}).
//
// A unit whose done.json matches its digest is "cached" and not run; one whose
// metric specs alone changed has its metrics read again ("re-read"); anything
// else runs. A failed step stops its unit, writes failed.json and blocks the
// units that need it (a failed fold-shared unit blocks that fold's cells); the
// rest go on. Ctrl-C starts no new unit; a unit cut short writes no done.json,
// so the next run redoes it. One sweep at a time per workdir (a lock file).
//
// Intermediates are shared across cells through the pipeline's own cache:
// steps that run `orpose run` should give every cell the same workspace (e.g.
// `--set workspace={workdir}/workspace`), so a stage whose options and inputs
// do not depend on the varied keys is computed once and reused by every cell.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "io/status.h"
#include "stages/sweep/sweep_config.h"
#include "stages/sweep/sweep_plan.h"
#include "stages/sweep/sweep_state.h"

namespace orpose::sweep {

struct SweepRunOptions {
  std::string program;             // the executable steps run; "" = this one (SelfExecutable)
  int parallel = 0;                // units at once; 0 = the config's `parallel`
  std::vector<std::string> only;   // cells by slug, label or one value's label ("HDD"); empty = all
  bool force = false;              // re-run every needed unit, done or not
  bool progress = true;            // a progress bar on a terminal, a line every interval otherwise
  double progress_interval_s = 10;
  std::FILE* out = stdout;         // one line per unit
};

enum class UnitOutcome { kSkipped, kCached, kReread, kRan, kFailed, kBlocked, kInterrupted };
const char* UnitOutcomeName(UnitOutcome o);

struct UnitResult {
  UnitOutcome outcome = UnitOutcome::kSkipped;  // kSkipped: not needed by the selected cells
  std::string message;                          // why it failed or was blocked
  double wall_s = 0;
};

struct SweepReport {
  std::vector<UnitResult> units;                // parallel to plan.units
  std::vector<std::optional<DoneRecord>> done;  // parallel to plan.units: every unit done now
  int Count(UnitOutcome o) const;
  bool ok() const;
};

// Which cells `only` selects (all when empty): a cell's slug or label, or the
// label of one of its values ("HDD", "cell_size=6": every cell with it); an
// unknown name is an error with the nearest cell suggested.
Status SelectCells(const SweepPlan& plan, const std::vector<std::string>& only, std::vector<bool>* selected);

// The units the selected cells need (their cell units and the shared units
// those depend on), as flags parallel to plan.units.
std::vector<bool> NeededUnits(const SweepPlan& plan, const std::vector<bool>& selected);

// `--dry-run`: every needed unit with its state and its commands (shell-quoted).
std::string DescribePlan(const SweepConfig& cfg, const SweepPlan& plan, const std::vector<bool>& needed,
                         const std::string& program);

// Runs the sweep. A Status error is a problem of the sweep itself (the workdir
// cannot be written, another sweep holds it); failed units are in the report.
Status RunSweep(const SweepConfig& cfg, const SweepPlan& plan, const SweepRunOptions& options, SweepReport* report);

// The done records of every unit, without running anything (for the summary
// of a sweep that is not run, and of the cells not selected).
std::vector<std::optional<DoneRecord>> CollectDone(const SweepPlan& plan);

}  // namespace orpose::sweep
