#include "stages/part_scoring/part_scoring_stage.h"

#include <chrono>
#include <cstdio>

#include "io/recording.h"
#include "stages/part_scoring/eval_mask.h"
#include "stages/part_scoring/feature_adapter.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {

bool PartScoringOptions::Check(std::string* why) const {
  if (model.empty()) {
    *why = "model: a model file is required";
    return false;
  }
  ScoringMethod m;
  if (!ParseScoringMethod(method, &m)) {
    *why = "method: '" + method + "' is neither fft nor gemm";
    return false;
  }
  return true;
}

PartScoringStage::PartScoringStage() : source_(std::make_shared<FeaturesExrSource>()) {}

std::string PartScoringFileName(int group) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.exr", group);
  return buf;
}

ShardSummary PartScoringStage::Run(StageContext& ctx, const ShardId& shard) {
  if (shard.views.size() != 1) return ShardSummary::Failed("part_scoring runs per view; shard " + shard.Name());
  if (!source_) return ShardSummary::Failed("part_scoring: no feature source");
  Pose3dpsModel model;
  Status st = ReadModelJson(options_.model, &model);
  if (!st.ok()) return ShardSummary::Failed(st.message());
  ScoringMethod method = kDefaultScoringMethod;
  ORPOSE_CHECK(ParseScoringMethod(options_.method, &method));  // Check() accepted it
  const TemplateScorer scorer(model, method);
  const Recording& rec = ctx.recording();
  const int view = shard.views[0];
  const std::string camera = rec.calibration().cameras.at(view).name;
  const std::vector<std::string> dirs = ctx.InputDirs("features");
  ShardSummary s;
  double t_load = 0, t_score = 0, t_write = 0;
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  for (int g = shard.begin; g < shard.end; ++g) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    const std::string where = "group " + std::to_string(g) + ", " + camera;
    const FrameRef* f = rec.Frame(g, view);
    if (!f) {
      s.item_errors.push_back(where + ": missing view");
      ctx.Progress(1);
      continue;
    }
    FeaturePyramid pyr;
    auto t0 = now();
    st = source_->Load(dirs, view, g, &pyr);
    if (st.ok()) st = CheckFeaturePyramid(pyr, where + " features");
    t_load += secs(t0, now());
    if (!st.ok()) {
      s.item_errors.push_back(where + ": " + st.message());
      ctx.Progress(1);
      continue;
    }
    st = CheckFeatureContract(model, options_.model, pyr.descriptors, pyr.feature_dims, pyr.cell_size);
    if (!st.ok()) return ShardSummary::Failed(st.message());
    t0 = now();
    const ScoreMaps maps = ScoreEvaluated(scorer, pyr, ctx.threads());
    t_score += secs(t0, now());
    std::map<std::string, std::string> meta = {{"stage", type()},
                                               {"stage_version", std::to_string(version())},
                                               {"camera", camera},
                                               {"camera_index", std::to_string(view)},
                                               {"group", std::to_string(g)},
                                               {"frame", f->stem},
                                               {"model_file", options_.model}};
    t0 = now();
    st = WriteScoreMapsExr(ctx.output_dir() + "/" + PartScoringFileName(g), maps, meta, options_.compression);
    t_write += secs(t0, now());
    if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.timings_s["load"] = t_load;
  s.timings_s["score"] = t_score;
  s.timings_s["write"] = t_write;
  s.message = std::to_string(s.items_ok) + " frames scored, " + std::to_string(s.item_errors.size()) + " frame errors";
  return s;
}

}  // namespace orpose
