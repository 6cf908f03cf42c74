#include "stages/train/mining.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>

#include "stages/features/feature_set.h"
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

// The depth-guided mask (mining.h, DetectFrame), per level of part scoring's
// pyramid (the computed levels of `fp`, in order: ScoringPyramidFromFeatures):
// 1 where a part may be placed. Scoring cell (r, c) is padded cell
// (r + pad - 1, c + pad - 1), border-ring cells clamped onto the interior.
// `rects` gets rectangles covering those cells for part scoring: runs of at
// most kRectRows rows that hold one, each over the columns from the first
// to the last of them (short runs follow the mask's outline; long enough
// for the GEMMs to stay efficient), or the whole level when every cell is
// one. Empty masks: a full pyramid.
constexpr int kRectRows = 8;

int64_t EvalMasks(const features::FeaturePyramid& fp, std::vector<std::vector<uint8_t>>* masks,
                  std::vector<std::vector<CellRect>>* rects) {
  masks->clear();
  rects->clear();
  int64_t evaluated = 0;
  for (const features::FeatureLevel& level : fp.levels) {
    if (!level.computed) continue;
    const features::LevelGeometry& g = level.geometry;
    const int rows = g.out_y + 2, cols = g.out_x + 2;
    std::vector<uint8_t>& m = masks->emplace_back();
    std::vector<CellRect>& rs = rects->emplace_back();
    if (level.eval.empty()) {
      evaluated += int64_t(rows) * cols;
      rs.push_back({0, rows, 0, cols});
      continue;
    }
    m.assign(static_cast<size_t>(rows) * cols, 0);
    const int64_t before = evaluated;
    for (int r = 0; r < rows; ++r) {
      const uint8_t* e = level.eval.data() + static_cast<size_t>(g.pad + std::clamp(r - 1, 0, g.out_y - 1)) * g.cols();
      int first = cols, last = -1;
      for (int c = 0; c < cols; ++c) {
        const uint8_t v = e[g.pad + std::clamp(c - 1, 0, g.out_x - 1)];
        m[static_cast<size_t>(r) * cols + c] = v;
        evaluated += v;
        if (v) first = std::min(first, c), last = c;
      }
      if (last < 0) continue;
      CellRect* b = rs.empty() ? nullptr : &rs.back();
      if (b && b->row_end == r && r - b->row_begin < kRectRows) {
        b->row_end = r + 1;
        b->col_begin = std::min(b->col_begin, first);
        b->col_end = std::max(b->col_end, last + 1);
      } else {
        rs.push_back({r, r + 1, first, last + 1});
      }
    }
    // Every cell: the whole level at once, the full pyramid's GEMMs to the bit.
    if (evaluated - before == int64_t(rows) * cols) rs = {{0, rows, 0, cols}};
  }
  return evaluated;
}

Status Detect(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
              const InferOptions& options, FeaturePyramid* pyramid, std::vector<SkeletonCandidate>* out,
              DetectStats* stats = nullptr) {
  DetectStats local;
  DetectStats& s = stats ? *stats : local;
  s = DetectStats();
  double t = Now(), c = CpuNow();
  // FramePyramid (training_data.h), keeping the features' pyramid for its eval masks.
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
  std::vector<std::vector<uint8_t>> masks;
  std::vector<std::vector<CellRect>> rects;
  s.score_cells_evaluated = EvalMasks(fp, &masks, &rects);
  const bool guided = features.pyramid == "depth_guided";
  const TemplateScorer scorer(model);
  ScoreMaps maps = scorer.Score(*pyramid, 1, guided ? &rects : nullptr);
  const float ninf = -std::numeric_limits<float>::infinity();
  for (size_t l = 0; l < maps.levels.size(); ++l) {
    ScoreLevel& sl = maps.levels[l];
    for (const CellRect& b : rects[l])
      s.score_cells_scored += int64_t(b.row_end - b.row_begin) * (b.col_end - b.col_begin);
    if (masks[l].empty()) continue;
    for (int r = 0; r < sl.rows; ++r) {
      for (int col = 0; col < sl.cols; ++col) {
        if (masks[l][static_cast<size_t>(r) * sl.cols + col]) continue;
        for (cv::Mat& m : sl.maps) m.at<float>(r, col) = ninf;
      }
    }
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
                   const InferOptions& options, std::vector<SkeletonCandidate>* out, DetectStats* stats) {
  FeaturePyramid pyramid;
  return Detect(model, frame, features, options, &pyramid, out, stats);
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
