#include "stages/rf_prior/prior_candidates.h"

#include "io/atomic_file.h"
#include "io/joints.h"
#include "stages/fusion/candidates_reader.h"

namespace orpose::rfprior {
using nlohmann::json;

Status ReadPriorCandidates(const std::string& path, PriorCandidatesFile* out) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  fusion::CandidatesFile file;
  fusion::CandidatesReadOptions options;
  options.keep_rejected = true;  // the prior re-annotates every candidate of its input
  PriorCandidatesFile f;
  ORPOSE_RETURN_IF_ERROR(fusion::ParseCandidatesJson(text, path, 0, &file, options, &f.doc));
  f.camera = file.camera;
  f.group = file.group;
  for (const fusion::ViewSkeleton& v : file.skeletons) {
    PriorCandidate pc;
    pc.index = v.candidate;
    pc.skeleton.score = v.score;
    pc.skeleton.room = v.room;
    for (int j = 0; j < kNumJoints; ++j) {
      if (v.uv[j].allFinite()) pc.pose[j] = {v.uv[j].x(), v.uv[j].y(), true};
    }
    f.candidates.push_back(std::move(pc));
  }
  *out = std::move(f);
  return Status::Ok();
}

std::string AnnotatedCandidatesJson(PriorCandidatesFile& file, const std::vector<std::vector<double>>& probabilities,
                                    const PriorAnnotation& a, int* rejected) {
  ORPOSE_CHECK(probabilities.size() == file.candidates.size());
  json& doc = file.doc;
  doc["stage"] = "rf_prior";
  const int layers = probabilities.empty() ? 0 : static_cast<int>(probabilities[0].size());
  doc["prior_model"] = {{"model_hash", a.model_hash},
                        {"layer", a.layer},
                        {"layers", layers},
                        {"threshold", a.threshold},
                        {"input_stage", a.input_stage}};
  json& cands = doc["candidates"];
  for (size_t i = 0; i < file.candidates.size(); ++i) {
    const std::vector<double>& p = probabilities[i];
    ORPOSE_CHECK(a.layer >= 1 && a.layer <= static_cast<int>(p.size()));
    const double prior = p[a.layer - 1];
    const bool reject = prior < a.threshold;
    json& c = cands[file.candidates[i].index];
    c["prior"] = prior;
    c["prior_layers"] = p;
    c["prior_rejected"] = reject;
    *rejected += reject;
  }
  return doc.dump(1) + "\n";
}

}  // namespace orpose::rfprior
