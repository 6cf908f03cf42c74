// `orpose experiment temporal CONFIG`: the chapter-4 experiments
// (temporal_experiments.h). Exit codes: 0 ok, 1 failure, 2 usage (a config
// error names the file, line and field).
#pragma once

#include <vector>

#include "pipeline/cli.h"

namespace orpose::temporal {

// `more`: further `orpose experiment` subcommands from other libraries
// (stages/experiments/), each a subcommand of `experiment` with its own flags.
void AddExperimentCommands(CommandTable* table, std::vector<CommandSpec> more = {});

}  // namespace orpose::temporal
