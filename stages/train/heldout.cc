#include "stages/train/heldout.h"

#include <chrono>
#include <cstdio>
#include <random>
#include <set>

#include "io/atomic_file.h"
#include "stages/eval/ap_voc.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/pck.h"
#include "stages/eval/results_io.h"
#include "stages/train/mining.h"
#include "stages/train/training_data.h"

namespace orpose::train {
namespace {
using json = nlohmann::json;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

json PckJson(const eval::PckResult& r) {
  json j;
  j["mean"] = r.mean;
  for (int g = 0; g < eval::kNumPckGroups; ++g) j[eval::kPckGroupNames[g]] = r.groups[g];
  for (int k = 0; k < kNumJoints; ++k) j["joints"][kJointNames[k]] = r.pck[k];
  j["persons"] = r.persons;
  j["matched"] = r.matched;
  return j;
}

}  // namespace

Status EvaluateHeldOut(const Pose3dpsModel& model, const TrainPartsOptions& o, const std::string& results_path,
                       json* out) {
  std::unique_ptr<Dataset> data;
  ORPOSE_RETURN_IF_ERROR(Dataset::Open(o.dataset, &data, o.evaluation.recordings));
  std::vector<int> frames;
  for (size_t f = 0; f < data->frames().size(); ++f) frames.push_back(static_cast<int>(f));
  if (o.evaluation.max_frames > 0 && o.evaluation.max_frames < static_cast<int>(frames.size())) {
    std::mt19937_64 rng(static_cast<uint64_t>(o.seed) * 4099 + 7);
    std::shuffle(frames.begin(), frames.end(), rng);
    frames.resize(o.evaluation.max_frames);
    std::sort(frames.begin(), frames.end());
  }
  InferOptions infer;
  infer.detection.threshold = o.evaluation.threshold;
  infer.threads = o.threads;
  std::vector<std::vector<SkeletonCandidate>> found(frames.size());
  const TemplateScorer scorer(model, kDefaultScoringMethod);  // once, as the pipeline's per shard
  DetectStats sum;
  double load_s = 0;
  const double t0 = Now();
  double last = t0;
  for (size_t i = 0; i < frames.size(); ++i) {
    LoadedFrame frame;
    const double tl = Now();
    Status st = LoadFrame(*data, data->frames()[frames[i]], false, &frame);
    load_s += Now() - tl;
    DetectStats ds;
    if (st.ok()) st = DetectFrame(scorer, model, frame, o.features, infer, &found[i], &ds);
    sum.features_s += ds.features_s;
    sum.scoring_s += ds.scoring_s;
    sum.pose3dps_s += ds.pose3dps_s;
    sum.features_cpu_s += ds.features_cpu_s;
    sum.scoring_cpu_s += ds.scoring_cpu_s;
    sum.pose3dps_cpu_s += ds.pose3dps_cpu_s;
    sum.levels += ds.levels;
    sum.levels_computed += ds.levels_computed;
    sum.feature_cells += ds.feature_cells;
    sum.feature_cells_computed += ds.feature_cells_computed;
    sum.score_cells += ds.score_cells;
    sum.score_cells_scored += ds.score_cells_scored;
    sum.score_cells_evaluated += ds.score_cells_evaluated;
    sum.infer.states += ds.infer.states;
    sum.infer.invalid_states += ds.infer.invalid_states;
    if (!st.ok()) return Status::Error("held-out frame " + std::to_string(data->frames()[frames[i]].image_id) + ": " +
                                       st.message());
    if (Now() - last > 10 || i + 1 == frames.size()) {
      last = Now();
      std::fprintf(stderr, "train: held-out detection %zu/%zu frames (%.2f s/frame)\n", i + 1, frames.size(),
                   (Now() - t0) / (i + 1));
    }
  }
  const double per_frame = (Now() - t0) / std::max<size_t>(frames.size(), 1);
  json results = json::array();
  std::set<int64_t> ids;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int64_t id = data->frames()[frames[i]].image_id;
    ids.insert(id);
    for (const SkeletonCandidate& c : found[i]) {
      json kp = json::array();
      for (int j = 0; j < kNumJoints; ++j) {
        int part = -1;
        for (int p = 0; p < model.num_parts(); ++p) {
          if (model.parts[p].joint == kJointNames[j]) part = p;
        }
        if (part < 0) {
          kp.insert(kp.end(), {0.0, 0.0, 0});
        } else {
          kp.insert(kp.end(), {c.joints[part].u, c.joints[part].v, 2});
        }
      }
      // FMP's detection box: the union of the part boxes.
      const json bbox = {c.box.x1, c.box.y1, c.box.x2 - c.box.x1, c.box.y2 - c.box.y1};
      results.push_back({{"image_id", id}, {"category_id", 1}, {"score", c.score}, {"keypoints", kp}, {"bbox", bbox}});
    }
  }
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(results_path, results.dump() + "\n"));
  eval::EvalGroundTruth gt;
  ORPOSE_RETURN_IF_ERROR(eval::ReadEvalGroundTruth(data->annotations_path(), &gt));
  std::vector<eval::GtPerson2D> persons;
  for (const eval::GtPerson2D& p : gt.persons) {
    if (ids.count(p.image_id)) persons.push_back(p);
  }
  std::vector<eval::Detection2D> dets;
  ORPOSE_RETURN_IF_ERROR(eval::ReadDetections2D(results_path, gt, &dets));
  eval::PckOptions pck;
  pck.protocol = eval::PckProtocol::kThesis;
  const eval::PckResult thesis = eval::EvaluatePck(persons, dets, pck);
  pck.protocol = eval::PckProtocol::kMvor;
  const eval::PckResult mvor = eval::EvaluatePck(persons, dets, pck);
  eval::VocApOptions ap;
  ap.count_difficult = false;
  const eval::VocApResult normal = eval::EvaluateVocAp(persons, dets, ap);
  ap.count_difficult = true;
  const eval::VocApResult difficult = eval::EvaluateVocAp(persons, dets, ap);
  json& j = *out;
  j["recordings"] = o.evaluation.recordings;
  j["frames"] = frames.size();
  j["persons"] = thesis.persons;
  j["detections"] = dets.size();
  j["pck_thesis"] = PckJson(thesis);
  j["pck_mvor"] = PckJson(mvor);
  j["ap_voc_normal"] = normal.ap;
  j["ap_voc_difficult"] = difficult.ap;
  j["seconds_per_frame"] = per_frame;
  // Per frame, means over the frames (DetectStats, mining.h): wall seconds
  // of each step (load = reading and decoding the frame, not part of
  // detection) and the cells each step touched, with the fractions of the
  // full pyramid's.
  const double n = static_cast<double>(std::max<size_t>(frames.size(), 1));
  auto frac = [](int64_t a, int64_t b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  j["timing_s_per_frame"] = {{"load", load_s / n},
                             {"features", sum.features_s / n},
                             {"scoring", sum.scoring_s / n},
                             {"pose3dps", sum.pose3dps_s / n},
                             {"detect", (sum.features_s + sum.scoring_s + sum.pose3dps_s) / n}};
  // CPU seconds of the process over the same steps: less sensitive than wall
  // time to other jobs on a shared machine.
  j["cpu_s_per_frame"] = {{"features", sum.features_cpu_s / n},
                          {"scoring", sum.scoring_cpu_s / n},
                          {"pose3dps", sum.pose3dps_cpu_s / n},
                          {"detect", (sum.features_cpu_s + sum.scoring_cpu_s + sum.pose3dps_cpu_s) / n}};
  j["cells_per_frame"] = {{"levels", sum.levels / n},
                          {"levels_computed", sum.levels_computed / n},
                          {"feature_cells", sum.feature_cells / n},
                          {"feature_cells_computed", sum.feature_cells_computed / n},
                          {"score_cells", sum.score_cells / n},
                          {"score_cells_scored", sum.score_cells_scored / n},
                          {"score_cells_evaluated", sum.score_cells_evaluated / n},
                          {"states", sum.infer.states / n},
                          {"states_without_depth", sum.infer.invalid_states / n},
                          {"features_fraction", frac(sum.feature_cells_computed, sum.feature_cells)},
                          {"scored_fraction", frac(sum.score_cells_scored, sum.score_cells)},
                          {"evaluated_fraction", frac(sum.score_cells_evaluated, sum.score_cells)}};
  j["threads"] = o.threads;
  j["results"] = results_path;
  std::fprintf(stderr, "train: held-out %zu frames: PCK (thesis) %.1f %%, PCK (MVOR) %.1f %%, AP N %.3f, N+D %.3f\n",
               frames.size(), thesis.mean, mvor.mean, normal.ap, difficult.ap);
  return Status::Ok();
}

}  // namespace orpose::train
