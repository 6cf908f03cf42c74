#include "stages/train/mining.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>

#include "stages/features/feature_set.h"
#include "stages/part_scoring/eval_mask.h"
#include "stages/part_scoring/feature_adapter.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/train/examples.h"

namespace orpose::train {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double CpuNow() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

Status Detect(const TemplateScorer& scorer, const Pose3dpsModel& model, const LoadedFrame& frame,
              const features::FeatureOptions& features, const InferOptions& options, FeaturePyramid* pyramid,
              std::vector<SkeletonCandidate>* out, DetectStats* stats = nullptr) {
  DetectStats local;
  DetectStats& s = stats ? *stats : local;
  s = DetectStats();
  double t = Now(), c = CpuNow();
  // FramePyramid (training_data.h), keeping the features' pyramid for the stats below.
  features::FeatureInput in{frame.bgr, frame.depth_m, {frame.cam.fx, frame.cam.fy, frame.cam.cx, frame.cam.cy}};
  features::FeaturePyramid fp;
  ORPOSE_RETURN_IF_ERROR(features::ComputeFeaturePyramid(in, features, 1, &fp));
  ORPOSE_RETURN_IF_ERROR(ScoringPyramidFromFeatures(fp, pyramid));
  s.features_s = Now() - t;
  s.features_cpu_s = CpuNow() - c;
  for (const features::FeatureLevel& level : fp.levels) {
    const features::LevelGeometry& g = level.geometry;
    ++s.levels;
    s.levels_computed += level.computed;
    s.feature_cells += int64_t(g.out_x) * g.out_y;
    s.feature_cells_computed += level.computed_cells;
    s.score_cells += int64_t(g.out_x + 2) * (g.out_y + 2);
  }
  t = Now(), c = CpuNow();
  // The depth-guided eval masks (ScoringPyramidFromFeatures carries them):
  // scored only around them, every other cell -inf (eval_mask.h).
  std::vector<std::vector<CellRect>> rects;
  s.score_cells_evaluated = EvalRects(*pyramid, &rects);
  ScoreMaps maps = ScoreEvaluated(scorer, *pyramid, 1);
  for (const std::vector<CellRect>& level : rects) {
    for (const CellRect& b : level)
      s.score_cells_scored += int64_t(b.row_end - b.row_begin) * (b.col_end - b.col_begin);
  }
  s.scoring_s = Now() - t;
  s.scoring_cpu_s = CpuNow() - c;
  t = Now(), c = CpuNow();
  const Status st = InferFrame(model, maps, frame.depth_m, frame.cam, frame.cam_to_room, options, out, &s.infer);
  s.pose3dps_s = Now() - t;
  s.pose3dps_cpu_s = CpuNow() - c;
  return st;
}

uint64_t Mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

}  // namespace

Status DetectFrame(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
                   const InferOptions& options, std::vector<SkeletonCandidate>* out, DetectStats* stats,
                   ScoringMethod scoring) {
  FeaturePyramid pyramid;
  const TemplateScorer scorer(model, scoring);
  return Detect(scorer, model, frame, features, options, &pyramid, out, stats);
}

Status DetectFrame(const TemplateScorer& scorer, const Pose3dpsModel& model, const LoadedFrame& frame,
                   const features::FeatureOptions& features, const InferOptions& options,
                   std::vector<SkeletonCandidate>* out, DetectStats* stats) {
  FeaturePyramid pyramid;
  return Detect(scorer, model, frame, features, options, &pyramid, out, stats);
}

Status MineFrame(const TemplateScorer& scorer, const Pose3dpsModel& model, const WeightLayout& layout,
                 const LoadedFrame& frame, const features::FeatureOptions& features, uint64_t frame_key,
                 const MiningOptions& options, std::vector<MinedNegative>* out) {
  FeaturePyramid pyramid;
  std::vector<SkeletonCandidate> found;
  ORPOSE_RETURN_IF_ERROR(Detect(scorer, model, frame, features, options.infer, &pyramid, &found));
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
