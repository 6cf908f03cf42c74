// The per-view skeleton candidates files as the RF prior reads and writes
// them (the format of stages/pose3dps/candidates_json.h).
//
// Reading validates the file with fusion's reader (the same errors, naming the
// file and the field) and keeps, per candidate, what the prior needs: the
// room-frame joints and score (features) and the image-plane joints (the PCK
// labels of training). The parsed document is kept so the stage can write the
// same file back with its annotations added:
//   - top level: "stage": "rf_prior" and
//       "prior_model": {"model_hash": <digest of the model file>, "layer": k,
//                       "layers": L, "threshold": t, "input_stage": "pose3dps"}
//   - per candidate: "prior": P(valid) of layer k,
//       "prior_layers": [P of layer 1, ..., P of layer L],
//       "prior_rejected": P < t.
// Every candidate stays in the file, rejected or not; readers of candidates
// that honour the prior (fusion's candidates_reader.h) skip the rejected ones.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/status.h"
#include "stages/eval/eval_types.h"
#include "stages/rf_prior/prior_features.h"

namespace orpose::rfprior {

struct PriorCandidate {
  int index = 0;            // position in the file's "candidates"
  PriorSkeleton skeleton;   // room frame
  eval::Pose2D pose{};      // image pixels: a joint is present when the file gives it
};

struct PriorCandidatesFile {
  std::string camera;
  int group = -1;
  std::vector<PriorCandidate> candidates;  // file order, every candidate
  nlohmann::json doc;                      // the parsed file
};

Status ReadPriorCandidates(const std::string& path, PriorCandidatesFile* out);

struct PriorAnnotation {
  std::string model_hash;
  int layer = 1;       // 1-based
  double threshold = 0.5;
  std::string input_stage;
};

// Adds the annotations to `file.doc` (probabilities[i] = every layer's
// P(valid) of candidates[i]) and returns the text to write; counts the
// rejected candidates into `rejected`.
std::string AnnotatedCandidatesJson(PriorCandidatesFile& file, const std::vector<std::vector<double>>& probabilities,
                                    const PriorAnnotation& a, int* rejected);

}  // namespace orpose::rfprior
