// `orpose sweep CONFIG [--set K=V]... [--dry-run] [--only CELL]... [--parallel N] [--force]`:
// runs a cross-validation sweep (sweep_config.h), prints one line per unit
// and the aggregate table, and writes <workdir>/summary.{md,csv,json}.
// Exit codes: 0 every unit done, 1 a unit failed or was blocked, 2 usage (bad
// flags or config), 130 interrupted (what finished is kept; run again to resume).
#pragma once

#include "pipeline/cli.h"

namespace orpose::sweep {

void AddSweepCommands(CommandTable* table);

}  // namespace orpose::sweep
