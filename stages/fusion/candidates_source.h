// The per-view candidates of one recording, as commands that learn or
// experiment from them get them (`orpose train prior`, `orpose experiment
// temporal`): the pipeline config opened over that recording, its
// candidates instance run through the engine (or taken from the cache),
// and the output folder of every one of its shards. The files in a folder
// are `frame_<group %06d>.json` (FusionFileName) for the shard's groups;
// a frame the stage reported as an error has none.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/status.h"
#include "pipeline/registry.h"
#include "pipeline/session.h"
#include "pipeline/stage.h"

namespace orpose {

struct CandidateShard {
  ShardId shard;    // its views and groups
  std::string dir;  // its output folder in the cache
};

// `pipeline` with "recording=<recording_dir>" over its `recording:`; errors
// name the config (a missing instance, failed shards with the run record).
// `session` keeps the opened pipeline (its recording, calibration).
Status RunCandidatesStage(const std::string& pipeline, const std::string& recording_dir, const std::string& stage,
                          int threads, const StageRegistry& registry, std::unique_ptr<Session>* session,
                          std::vector<CandidateShard>* shards);

// The same with further "key.path=value" overrides applied after the
// recording's (the --set of `orpose run`: a frame selection, added stage
// instances), for commands that compose a pipeline per fold
// (`orpose experiment multiview`, stages/experiments/multiview.h).
Status RunCandidatesStage(const std::string& pipeline, const std::string& recording_dir,
                          const std::vector<std::string>& overrides, const std::string& stage, int threads,
                          const StageRegistry& registry, std::unique_ptr<Session>* session,
                          std::vector<CandidateShard>* shards);

}  // namespace orpose
