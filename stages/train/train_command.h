// `orpose train parts CONFIG [--set key=value]... [--threads N] [--fresh]`
// (trainer.h). Exit codes: 0 trained, 1 training failed (the message says
// where), 2 usage or a bad config (file:line and the key).
#pragma once

#include "pipeline/cli.h"

namespace orpose::train {

void AddTrainCommands(CommandTable* table);

}  // namespace orpose::train
