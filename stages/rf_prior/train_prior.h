// `orpose train prior CONFIG`: learning the RF prior of §6.2.3 from the
// single-view 3DPS candidates of annotated recordings (§6.3.2, Fig. 6.6a).
//
// Per recording (train and held-out), the pipeline `pipeline` is opened with
// `recording=<dataset>/<name>` and run up to `candidates_stage` (cached shards
// are reused, as `orpose run --stage` would), and every candidates file of
// that stage is read (prior_candidates.h). A candidate is labelled against
// the MVOR-style ground truth of its image (the image id from the recording's
// day, camera and frame, stages/fusion/fusion_stage.h MultiviewFrameId): valid
// when its head, neck, left and right shoulders are all correct under the
// thesis's PCK (alpha * max(w, h) of the person's joint box, §5.3.3) for some
// annotated person of the image — stages/eval/prior_accuracy.h
// IsValidSkeleton, the labelling `orpose eval 3d --prior` evaluates with.
// Candidates of images without ground truth are left out (counted).
//
// Training set: every labelled training candidate and, with `flip`, its
// left/right flipped copy (prior_features.h FlipSkeleton, label unchanged).
// Layers: prior_forest.h. Outputs, each written atomically:
//   <model>                the model (prior_model.h) of the configured `flip`
//   <model>.eval.json      held-out accuracy per auto-context layer with and
//                          without flipping (both variants are trained when
//                          `compare_flip`), training accuracy, counts, seconds
//   <model>.eval.png       Fig. 6.6(a): accuracy against the layer, two series
//   <model>.heldout.json   the held-out candidates as COCO results with
//                          "prior": [P per layer] (the model's variant):
//                          `orpose eval 3d --gt <annotations> --prior <it>`
//                          recomputes the same accuracies
// Without held-out recordings only the training accuracy is reported.
#pragma once

#include <string>
#include <vector>

#include "io/options.h"
#include "io/status.h"
#include "pipeline/registry.h"
#include "stages/eval/eval_types.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/prior_accuracy.h"
#include "stages/rf_prior/prior_model.h"

namespace orpose::rfprior {

struct TrainPriorOptions {
  std::string pipeline;                 // pipeline config with the per-view candidates stage
  std::string dataset;                  // folder of the recordings (and annotations.json)
  std::vector<std::string> train;       // recording folders under `dataset` to train on
  std::vector<std::string> heldout;     // recording folders to evaluate on (optional)
  std::string annotations;              // MVOR-style ground truth; default <dataset>/annotations.json
  std::string model;                    // output model file (.yaml, .yml, .json)
  std::string candidates_stage = "pose3dps";
  int threads = 0;                      // pipeline threads (0 = all cores); results do not depend on it
  int mvor_day = 0;                     // day of the MVOR image ids; 0 = from the recording name (_day<D>)
  double alpha = 0.2;                   // PCK threshold factor of the labels (§5.3.3)
  double threshold = 0.5;               // P(valid) at or above which a skeleton counts as kept
  bool flip = true;                     // augment with left/right flipped copies (§6.3.2)
  std::string mirror_axis = "y";        // the flip's room-frame mirror: y (y -> -y), x or none
  bool compare_flip = true;             // also train the other flip variant for the comparison
  ForestParams forest;
  AutoContextParams auto_context;

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
};

// Reads `path` with `overrides` ("key.path=value") applied; paths resolve
// against the file that set them; errors carry file:line and the key.
Status LoadTrainPriorOptions(const std::string& path, const std::vector<std::string>& overrides,
                             TrainPriorOptions* out);

// One candidate with its label.
struct LabelledCandidate {
  std::string recording;
  int group = 0;
  std::string camera;
  int64_t image_id = 0;
  int block = 0;            // frame ordinal over all recordings read
  PriorSkeleton skeleton;
  eval::Pose2D pose{};
  bool valid = false;
};

struct CandidateSet {
  std::vector<LabelledCandidate> candidates;
  std::vector<std::string> recordings;
  int frames = 0;      // frames with at least one labelled candidate
  int unlabelled = 0;  // candidates of images without ground truth
  int positives() const;
};

// Runs `pipeline` over `recording_dir` up to the candidates stage and labels
// its candidates (appends to `set`; `block_base` offsets the frame ordinals).
Status CollectCandidates(const TrainPriorOptions& o, const StageRegistry& registry,
                         const eval::EvalGroundTruth& gt, const std::string& recording_dir, int block_base,
                         CandidateSet* set);

// The training set of `set` (with flipped copies when `flip`).
PriorTrainingData MakeTrainingData(const CandidateSet& set, bool flip, MirrorAxis axis);

// Accuracy of each layer's P(valid) >= threshold against the labels,
// computed by stages/eval/prior_accuracy.h from the candidates' 2D poses.
std::vector<eval::PriorLayerAccuracy> AccuracyByLayer(const eval::EvalGroundTruth& gt, const CandidateSet& set,
                                                      const std::vector<std::vector<double>>& p,
                                                      double threshold, double alpha);

// The candidates with P per layer as COCO results (results_io.h).
std::string CocoResultsWithPrior(const CandidateSet& set, const std::vector<std::vector<double>>& p);

struct TrainPriorReport {
  std::string model, eval_json, plot, heldout_results;
  std::vector<std::vector<double>> heldout_accuracy;  // [variant][layer], percent; variant 0 = the model's
};

Status TrainPrior(const TrainPriorOptions& o, const StageRegistry& registry, TrainPriorReport* report);

}  // namespace orpose::rfprior
