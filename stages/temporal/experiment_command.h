// `orpose experiment temporal CONFIG`: the chapter-4 experiments
// (temporal_experiments.h). Exit codes: 0 ok, 1 failure, 2 usage (a config
// error names the file, line and field).
#pragma once

#include "pipeline/cli.h"

namespace orpose::temporal {

void AddExperimentCommands(CommandTable* table);

}  // namespace orpose::temporal
