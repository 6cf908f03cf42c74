// Part scoring (MISSION.md stage 3): every linear template w_i^{t_i} of the
// model correlated with every pyramid level, the appearance term of eq. 5.2:
//
//   score_{i,k}(r, c) = sum_{dr, dc, d} w_{i,k}[dr][dc][d] * F(r - fr/2 + dr, c - fc/2 + dc, d)
//
// (the template centred on the cell, integer division; features outside
// the level are zero). The mixture bias is not included (score_maps.h).
//
// Fast path: one GEMM per template offset. With the level zero-padded to
// Hp x Wp cells (Wp = W + fc - 1) and stored row-major as (Hp*Wp) x D, the
// features under offset (dr, dc) for all output cells (r, c'), c' in [0, Wp),
// are the contiguous block of H*Wp rows starting at row dr*Wp + dc, so
//   Out[(H*Wp) x T] += Fpad[block] (H*Wp x D) * W_{dr,dc} (D x T)
// for all T templates of one size at once (Eigen GEMM; the columns c' >= W
// are discarded). No im2col copy: fr*fc GEMMs over a view of the padded level.
// Levels run in parallel; each level's result does not depend on threads.
#pragma once

#include <vector>

#include "stages/part_scoring/feature_pyramid.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {

// The output cells [row_begin, row_end) x [col_begin, col_end) of a level.
struct CellRect {
  int row_begin = 0, row_end = 0, col_begin = 0, col_end = 0;
};

class TemplateScorer {
 public:
  explicit TemplateScorer(const Pose3dpsModel& model);
  // The pyramid must match the model (CheckFeatureContract, model_io.h).
  // `rects` (optional, one list per level, disjoint): score only the cells
  // of those rectangles, each as without the list up to float rounding;
  // every other cell is -inf, "not evaluated". A rectangle is scored as a
  // level of its own: the cells it reads (the rectangle grown by the
  // template support, zero outside the level) copied into a padded block,
  // then the GEMMs above over that block (Eigen sums a different-sized
  // block in another order: hence the rounding; the whole level as one
  // rectangle is exactly the GEMM without the list). For a depth-guided
  // pyramid, whose features exist only around its eval cells
  // (stages/part_scoring/eval_mask.h, ScoreEvaluated).
  ScoreMaps Score(const FeaturePyramid& pyramid, int threads = 1,
                  const std::vector<std::vector<CellRect>>* rects = nullptr) const;

 private:
  struct Group {  // the templates of one filter size
    int rows = 0, cols = 0;
    std::vector<int> map_index;      // ScoreMaps::Index of each template
    std::vector<float> weights;      // [(dr*cols + dc) * D * T + d * T + t]: D x T row-major per offset
  };
  ScoreLevel ScoreLevelFast(const FeatureLevel& level, const std::vector<CellRect>* rects) const;

  ScoreMaps layout_;  // joints, mixtures, cell size, hash (no levels)
  int dims_ = 0;
  std::vector<Group> groups_;
};

// Direct 5-loop correlation in double, for the tests.
ScoreMaps ScoreNaive(const Pose3dpsModel& model, const FeaturePyramid& pyramid);

}  // namespace orpose
