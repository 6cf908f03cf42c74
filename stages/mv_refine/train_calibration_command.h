// `orpose train calibration CONFIG [--set key=value]... [--threads N]`
// (train_calibration.h; configs/calibration/): Platt parameters of the part
// scores and the mean part lengths for mv_refine (§6.2.4.2, eq. 6.3, 6.5).
// Exit codes: 0 written, 1 fitting failed (the message says where), 2 usage
// or a bad config (file:line and the key).
#pragma once

#include <functional>

#include "pipeline/cli.h"

namespace orpose::mvrefine {

// Adds the `calibration` subcommand to `train` (the `orpose train` app) and
// returns it; `*action` runs it once the command line chose it.
CLI::App* AddTrainCalibrationSubcommand(CLI::App* train, const CliEnv& env, std::function<int()>* action);

}  // namespace orpose::mvrefine
