// `orpose train parts CONFIG [--set key=value]... [--threads N] [--fresh]`
// (trainer.h). Exit codes: 0 trained, 1 training failed (the message says
// where), 2 usage or a bad config (file:line and the key).
// `orpose train parts CONFIG --eval-only [--eval-out PATH]`: the held-out
// evaluation of the trained model alone (eval_only.h); exit 1 when the model
// is missing or the evaluation fails.
// `orpose train prior CONFIG ...`: the RF prior (stages/rf_prior/train_prior.h).
#pragma once

#include "pipeline/cli.h"

namespace orpose::train {

void AddTrainCommands(CommandTable* table);

}  // namespace orpose::train
