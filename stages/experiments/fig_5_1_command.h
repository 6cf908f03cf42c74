// `orpose experiment fig-5-1 [--out DIR] [--gaps ...] [--offsets ...]`: the
// situation of the thesis's Fig. 5.1, psi2D vs psi3D^4 on rendered frames
// (fig_5_1.h). Exit codes: 0 ok, 1 failure, 2 usage.
#pragma once

#include "pipeline/cli.h"

namespace orpose::experiments {

// The subcommand, for `orpose experiment` (stages/temporal/experiment_command.h).
CommandSpec Fig51Command();

}  // namespace orpose::experiments
