#include "stages/fusion/candidates_source.h"

#include "pipeline/runner.h"

namespace orpose {

Status RunCandidatesStage(const std::string& pipeline, const std::string& recording_dir, const std::string& stage,
                          int threads, const StageRegistry& registry, std::unique_ptr<Session>* session,
                          std::vector<CandidateShard>* shards) {
  return RunCandidatesStage(pipeline, recording_dir, {}, stage, threads, registry, session, shards);
}

Status RunCandidatesStage(const std::string& pipeline, const std::string& recording_dir,
                          const std::vector<std::string>& overrides, const std::string& stage, int threads,
                          const StageRegistry& registry, std::unique_ptr<Session>* session,
                          std::vector<CandidateShard>* shards) {
  std::vector<std::string> sets = {"recording=" + recording_dir};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  ORPOSE_RETURN_IF_ERROR(Session::Open(pipeline, sets, registry, session));
  Session& s = **session;
  const int node = s.graph().Find(stage);
  if (node < 0) return Status::Error("'" + pipeline + "': field 'stages': no instance named '" + stage + "'");
  RunRequest request;
  request.only_stage = stage;
  request.threads = threads;
  RunReport report;
  ORPOSE_RETURN_IF_ERROR(RunPipeline(s, request, &report));
  if (!report.ok()) {
    return Status::Error("'" + pipeline + "' over '" + recording_dir + "': some shards failed (see " +
                         report.run_dir + ")");
  }
  shards->clear();
  for (int si : report.plan.by_node[node]) {
    const ShardId& id = report.plan.shards[si].id;
    shards->push_back({id, s.cache().ShardDir(s.type(node), s.key(node), id.Name())});
  }
  return Status::Ok();
}

}  // namespace orpose
