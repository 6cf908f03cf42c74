#include "stages/train/mining.h"

#include <algorithm>

#include "stages/part_scoring/template_scorer.h"
#include "stages/train/examples.h"

namespace orpose::train {
namespace {

Status Detect(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
              const InferOptions& options, FeaturePyramid* pyramid, std::vector<SkeletonCandidate>* out) {
  ORPOSE_RETURN_IF_ERROR(FramePyramid(frame, features, pyramid));
  const TemplateScorer scorer(model);
  const ScoreMaps maps = scorer.Score(*pyramid, 1);
  return InferFrame(model, maps, frame.depth_m, frame.cam, frame.cam_to_room, options, out);
}

uint64_t Mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

}  // namespace

Status DetectFrame(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
                   const InferOptions& options, std::vector<SkeletonCandidate>* out) {
  FeaturePyramid pyramid;
  return Detect(model, frame, features, options, &pyramid, out);
}

Status MineFrame(const Pose3dpsModel& model, const WeightLayout& layout, const LoadedFrame& frame,
                 const features::FeatureOptions& features, uint64_t frame_key, const MiningOptions& options,
                 std::vector<MinedNegative>* out) {
  FeaturePyramid pyramid;
  std::vector<SkeletonCandidate> found;
  ORPOSE_RETURN_IF_ERROR(Detect(model, frame, features, options.infer, &pyramid, &found));
  out->clear();
  for (const SkeletonCandidate& c : found) {
    if (static_cast<int>(out->size()) >= options.keep) break;
    bool away = true;
    for (const Box& b : frame.boxes) {
      const double ix = std::max(0.0, std::min(b.x2, c.box.x2) - std::max(b.x1, c.box.x1));
      const double iy = std::max(0.0, std::min(b.y2, c.box.y2) - std::max(b.y1, c.box.y1));
      if (b.area() > 0 && ix * iy / b.area() >= options.away_overlap) away = false;
    }
    if (!away) continue;
    MinedNegative n;
    n.score = c.score;
    uint64_t h = Mix(frame_key, static_cast<uint64_t>(c.level));
    for (const JointCandidate& j : c.joints) {
      h = Mix(h, static_cast<uint64_t>(j.cell_row) * 131071u + static_cast<uint64_t>(j.cell_col));
      h = Mix(h, static_cast<uint64_t>(j.mixture));
    }
    n.key = h;
    n.features = CandidateFeatures(model, layout, pyramid, c);
    out->push_back(std::move(n));
  }
  return Status::Ok();
}

}  // namespace orpose::train
