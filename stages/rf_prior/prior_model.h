// The RF prior's model file (what `orpose train prior` writes and the stage
// `rf_prior` reads): OpenCV FileStorage, YAML (.yaml, .yml) or JSON (.json)
// by the path's extension, holding a header and every auto-context layer's
// cv::ml::RTrees as OpenCV writes it:
//
//   format: "orpose.rf_prior_model"      version: 1
//   feature_layout: "orpose.rf_prior.features.v1"   (prior_features.h)
//   num_base_features: 176               missing_feature: -100.
//   joint_names: [head, neck, ...]       feature_names: [head.x, ..., context]
//   flip: {enabled: 1, mirror_axis: y}   (how the training set was augmented)
//   forest: {trees, max_depth, min_sample_count, active_vars}
//   auto_context: {layers, context, folds, seed}
//   threshold: 0.5                       (the P(valid) the trainer evaluated at)
//   training: {recordings: [...], frames, candidates, positives, negatives,
//              samples (with flipped copies), unlabelled}
//   layers: [ {<RTrees>}, ... ]          layer k reads NumFeatures(k) features
//
// No times or host names: the same training data and seed give the same
// bytes. A reader refuses another format, version, feature layout or joint
// order, and a layer whose forest does not read the expected number of
// features; every error names the file and the field.
#pragma once

#include <string>
#include <vector>

#include "io/status.h"
#include "stages/rf_prior/prior_forest.h"

namespace orpose::rfprior {

inline constexpr const char* kPriorModelFormat = "orpose.rf_prior_model";
inline constexpr int kPriorModelVersion = 1;

struct TrainingCounts {
  std::vector<std::string> recordings;
  int frames = 0;       // frames with at least one labelled candidate
  int candidates = 0;   // labelled candidates (before augmentation)
  int positives = 0;    // of which valid (head, neck, shoulders correct by PCK)
  int negatives = 0;
  int samples = 0;      // training samples, flipped copies included
  int unlabelled = 0;   // candidates of frames without ground truth (left out)
};

struct PriorModel {
  bool flip = true;
  MirrorAxis mirror_axis = MirrorAxis::kY;
  ForestParams forest;
  AutoContextParams auto_context;
  double threshold = 0.5;
  TrainingCounts training;
  std::vector<Forest> layers;  // layer k = layers[k - 1]

  int num_layers() const { return static_cast<int>(layers.size()); }
};

// The file's bytes; `path` picks the format (.yaml, .yml, .json).
Status PriorModelToString(const PriorModel& model, const std::string& path, std::string* out);
// Atomic write (io/atomic_file.h).
Status WritePriorModel(const std::string& path, const PriorModel& model);
Status ReadPriorModel(const std::string& path, PriorModel* model);
// Parses `text` as the file `path` would be (`path` names it in errors).
Status ParsePriorModel(const std::string& text, const std::string& path, PriorModel* model);

// False (with why) unless `path` ends in .yaml, .yml or .json.
bool IsPriorModelPath(const std::string& path, std::string* why);

}  // namespace orpose::rfprior
