// `orpose experiment multiview CONFIG [--set key=value ...]`: the multi-view
// experiments of thesis §6.3 by cross-validation (multiview.h): Table 6.2,
// Fig. 6.6a, Fig. 6.6b. Exit codes: 0 ok, 1 failure, 2 usage (a config error
// names the file and the field).
#pragma once

#include "pipeline/cli.h"

namespace orpose::experiments {

// The subcommand, for `orpose experiment` (stages/temporal/experiment_command.h).
CommandSpec MultiviewCommand();

}  // namespace orpose::experiments
