// `orpose train prior CONFIG [--set key=value]... [--threads N]`
// (train_prior.h; configs/prior/). Exit codes: 0 trained, 1 training failed
// (the message says where), 2 usage or a bad config (file:line and the key).
#pragma once

#include <functional>

#include "pipeline/cli.h"

namespace orpose::rfprior {

// Adds the `prior` subcommand to `train` (the `orpose train` app) and
// returns it; `*action` runs it once the command line chose it.
CLI::App* AddTrainPriorSubcommand(CLI::App* train, const CliEnv& env, std::function<int()>* action);

}  // namespace orpose::rfprior
