#include "stages/part_scoring/eval_mask.h"

#include <algorithm>
#include <limits>

namespace orpose {

bool HasEvalMask(const FeaturePyramid& pyramid) {
  for (const FeatureLevel& l : pyramid.levels) {
    if (!l.eval.empty()) return true;
  }
  return false;
}

int64_t EvalRects(const FeaturePyramid& pyramid, std::vector<std::vector<CellRect>>* rects) {
  rects->clear();
  int64_t evaluated = 0;
  for (const FeatureLevel& level : pyramid.levels) {
    const int rows = level.rows(), cols = level.cols();
    std::vector<CellRect>& rs = rects->emplace_back();
    if (level.eval.empty()) {
      evaluated += int64_t(rows) * cols;
      rs.push_back({0, rows, 0, cols});
      continue;
    }
    const int64_t before = evaluated;
    for (int r = 0; r < rows; ++r) {
      const uint8_t* e = level.eval.data() + static_cast<size_t>(r) * cols;
      int first = cols, last = -1;
      for (int c = 0; c < cols; ++c) {
        evaluated += e[c] != 0;
        if (e[c]) first = std::min(first, c), last = c;
      }
      if (last < 0) continue;
      CellRect* b = rs.empty() ? nullptr : &rs.back();
      if (b && b->row_end == r && r - b->row_begin < kEvalRectRows) {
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

void MaskNotEvaluated(const FeaturePyramid& pyramid, ScoreMaps* maps) {
  const float ninf = -std::numeric_limits<float>::infinity();
  for (size_t l = 0; l < maps->levels.size() && l < pyramid.levels.size(); ++l) {
    const std::vector<uint8_t>& mask = pyramid.levels[l].eval;
    if (mask.empty()) continue;
    ScoreLevel& sl = maps->levels[l];
    for (int r = 0; r < sl.rows; ++r) {
      for (int c = 0; c < sl.cols; ++c) {
        if (mask[static_cast<size_t>(r) * sl.cols + c]) continue;
        for (cv::Mat& m : sl.maps) m.at<float>(r, c) = ninf;
      }
    }
  }
}

ScoreMaps ScoreEvaluated(const TemplateScorer& scorer, const FeaturePyramid& pyramid, int threads,
                         std::vector<std::vector<CellRect>>* rects) {
  std::vector<std::vector<CellRect>> local;
  std::vector<std::vector<CellRect>>& rs = rects ? *rects : local;
  EvalRects(pyramid, &rs);
  if (!HasEvalMask(pyramid)) return scorer.Score(pyramid, threads);
  ScoreMaps maps = scorer.Score(pyramid, threads, &rs);
  MaskNotEvaluated(pyramid, &maps);
  return maps;
}

}  // namespace orpose
