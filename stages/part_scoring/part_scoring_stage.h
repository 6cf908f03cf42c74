// part_scoring: the model's linear templates over each view-frame's feature
// pyramid -> one score-map EXR per view-frame (MISSION.md stage 3;
// stages/pose3dps/score_maps.h is the output contract).
//
// The features come through a FeatureSource; the registered stage reads the
// features stage's mosaic EXRs (FeaturesExrSource, feature_adapter.h), tests
// may hand it another source.
//
// Per view-frame: source->Load; the pyramid must match the model
// (CheckFeatureContract: descriptors, feature_dims, cell_size; a mismatch
// fails the shard, it is a configuration error); ScoreEvaluated (eval_mask.h:
// TemplateScorer::Score by option `method`, for a depth-guided pyramid only
// around its eval cells, every other cell -inf) with ctx.threads(); `<output>/frame_<group %06d>.exr` with metadata stage,
// stage_version, camera, camera_index, group, frame, model_file plus the
// contract's keys. A frame the source cannot give is an item error.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pipeline/stage.h"
#include "stages/part_scoring/feature_pyramid.h"
#include "stages/part_scoring/template_scorer.h"

namespace orpose {

class FeatureSource {
 public:
  virtual ~FeatureSource() = default;
  // The pyramid of (view, group); input_dirs are ctx.InputDirs("features").
  virtual Status Load(const std::vector<std::string>& input_dirs, int view, int group, FeaturePyramid* out) = 0;
};

struct PartScoringOptions {
  std::string model;                 // 3DPS model JSON (model_io.h); its content is in the cache key
  std::string compression = "zip";   // EXR compression (lossless)
  // Correlation (template_scorer.h): "fft" (FFLD, fft_scorer.h) or "gemm".
  // Their scores differ by float rounding (~1e-6 of the maps' magnitude),
  // so it is in the cache key.
  std::string method = ScoringMethodName(kDefaultScoringMethod);

  void Describe(OptionsDescriber& d) {
    // The file's content is in the cache key (KeyFiles), its path is not.
    d.Field("model", &model, "3DPS model file (JSON, stages/pose3dps/model_io.h)").Path().NotInKey();
    d.Field("compression", &compression, "EXR compression (lossless)").OneOf({"zip", "piz", "none"});
    d.Field("method", &method, "template correlation: fft (FFLD) or gemm (one GEMM per template offset)")
        .OneOf({"fft", "gemm"});
  }
  bool Check(std::string* why) const;
};

class PartScoringStage : public StageWithOptions<PartScoringOptions> {
 public:
  PartScoringStage();  // reads the features stage's EXRs (feature_adapter.h)
  explicit PartScoringStage(std::shared_ptr<FeatureSource> source) : source_(std::move(source)) {}
  const char* type() const override { return "part_scoring"; }
  // 2: depth-guided features are scored only around their eval cells, the
  // rest -inf (eval_mask.h); full pyramids score exactly as in version 1.
  // 3: option `method`, default fft (FFLD): scores change by float rounding.
  int version() const override { return 3; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  std::vector<std::string> default_inputs() const override { return {"features"}; }
  std::vector<std::string> KeyFiles() const override { return {options_.model}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;

 private:
  std::shared_ptr<FeatureSource> source_;
};

// "frame_000012.exr"
std::string PartScoringFileName(int group);

}  // namespace orpose
