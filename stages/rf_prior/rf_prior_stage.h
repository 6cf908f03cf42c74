// rf_prior: the random-forest prior that flags spurious skeleton candidates
// (MISSION.md stage 5, §6.2.3; trained by `orpose train prior`,
// train_prior.h).
//
// Per view-frame (ShardScope::kPerView; input: the per-view candidates stage,
// "pose3dps" unless `candidates_input` renames it): the upstream
// `frame_<group %06d>.json` (stages/pose3dps/candidates_json.h) -> every
// candidate's P(valid) from every auto-context layer (prior_forest.h) ->
// `<output>/frame_<group %06d>.json`: the SAME candidates file with
// "prior", "prior_layers" and "prior_rejected" added to each candidate and a
// "prior_model" header (prior_candidates.h) recording the threshold in
// effect. Candidates below `threshold` (by default the model file's own, the
// one the trainer reported accuracies at) are flagged, not removed: nothing
// is lost, and fusion (its candidates reader skips "prior_rejected": true)
// takes this stage as its input with
//   fusion: { inputs: [rf_prior], candidates_input: rf_prior }
//
// A frame whose upstream file is missing (pose3dps reported an error for it)
// or corrupt is an item error naming the file; the rest of the shard goes on.
// A model file that cannot be read fails the shard (the message names the
// file and the field). The model's content is in the cache key, its path is
// not.
//
// Summary: items_ok (frames written); counts "candidates", "rejected",
// "kept"; timings_s "model" (digest, and parsing the first time in a process), "read", "predict", "write".
#pragma once

#include <string>
#include <vector>

#include "pipeline/stage.h"

namespace orpose {

struct RfPriorOptions {
  std::string model;                          // prior model (prior_model.h); content in the cache key
  // P(valid) below this: "prior_rejected". Negative (the default) = the
  // model's own `threshold` (prior_model.h: the P(valid) `orpose train
  // prior` evaluated its accuracies at), so a model trained for another
  // operating point is applied at it without repeating the number here.
  double threshold = -1;
  int layer = 0;                              // auto-context layer whose P decides; 0 = the model's last
  std::string candidates_input = "pose3dps";  // the upstream instance with per-view candidates

  void Describe(OptionsDescriber& d) {
    d.Field("model", &model, "RF prior model file (OpenCV YAML/JSON, stages/rf_prior/prior_model.h)")
        .Path()
        .NotInKey();
    d.Field("threshold", &threshold,
            "candidates whose P(valid) is below this are flagged prior_rejected; negative = the model's threshold")
        .Range(-1, 1);
    d.Field("layer", &layer, "auto-context layer whose P(valid) decides (1-based); 0 = the model's last").Min(0);
    d.Field("candidates_input", &candidates_input,
            "name of the upstream instance with per-view candidates, when the pipeline's inputs: rename it")
        .NotInKey();
  }
  bool Check(std::string* why) const;
  // The threshold in effect for `model`: `threshold`, or the model's own when negative.
  double EffectiveThreshold(double model_threshold) const { return threshold < 0 ? model_threshold : threshold; }
};

class RfPriorStage : public StageWithOptions<RfPriorOptions> {
 public:
  const char* type() const override { return "rf_prior"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  std::vector<std::string> default_inputs() const override { return {"pose3dps"}; }
  std::vector<std::string> KeyFiles() const override { return {options_.model}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;
};

// "frame_000012.json"
std::string RfPriorFileName(int group);

}  // namespace orpose
