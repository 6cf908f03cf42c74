// Hard-negative mining (FMP train.m, Yang & Ramanan 2013): the current model
// runs over a frame exactly as the pose3dps stage does (part scoring, 3DPS,
// NMS) with the mining threshold (-1: only configurations inside the margin
// can become support vectors); in a frame without people every candidate is
// a negative, in a frame with people only those away from every annotated
// person (covering less than `away_overlap` of each person's box).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/infer_frame.h"
#include "stages/train/training_data.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {

struct MinedNegative {
  uint64_t key = 0;  // identity of the configuration (frame, level, cells, mixtures): no duplicates in the cache
  double score = 0;  // S under the model that found it
  SparseVector features;
};

struct MiningOptions {
  InferOptions infer;        // threshold = mining threshold; threads 1 (frames run in parallel)
  int keep = 10;             // per frame, best first
  double away_overlap = 0.1;
};

// Runs `model` over one loaded frame (pyramid from `features`).
// `scorer` is built once from `model` as it is now (DetectFrame below): a
// mining round scores every frame with one model, shared by its threads.
Status MineFrame(const TemplateScorer& scorer, const Pose3dpsModel& model, const WeightLayout& layout,
                 const LoadedFrame& frame, const features::FeatureOptions& features, uint64_t frame_key,
                 const MiningOptions& options, std::vector<MinedNegative>* out);

// What one detection did: wall time per step and, for the depth-guided
// pyramid's savings, how many cells each step touched (summed over levels).
struct DetectStats {
  double features_s = 0;  // ComputeFeaturePyramid and the copy into part scoring's pyramid
  double scoring_s = 0;   // TemplateScorer (and the depth-guided mask)
  double pose3dps_s = 0;  // InferFrame (states, unaries, tree DP, NMS)
  double features_cpu_s = 0, scoring_cpu_s = 0, pose3dps_cpu_s = 0;  // the same steps' process CPU seconds
  int levels = 0;           // levels of the full pyramid
  int levels_computed = 0;  // levels with features (depth-guided: those some block needs)
  int64_t feature_cells = 0;           // interior cells of every level: what the full pyramid computes
  int64_t feature_cells_computed = 0;  // interior cells whose features were computed
  int64_t score_cells = 0;             // part scoring cells of every level (histogram cells, border ring included)
  int64_t score_cells_scored = 0;      // scored: the rectangles part scoring ran on (EvalRects, stages/part_scoring/eval_mask.h)
  int64_t score_cells_evaluated = 0;   // where a part may be placed (full: every scored cell)
  InferStats infer;
};

// Detection on one frame as the pipeline runs it (held-out evaluation).
//
// Depth-guided pyramids (features.pyramid = depth_guided, pyramid.h): a
// level's features exist only around its eval cells and are zero elsewhere;
// a template over zeros scores 0, above most background, so the score maps
// of every cell that is not an eval cell are -inf, and no part is placed
// there (as a gated state, infer_frame.h). Part scoring runs only on
// rectangles around the eval cells (TemplateScorer's rects: scores equal to
// the whole level's up to float rounding). The feature guide's eval cells are
// interior cells; a border-ring cell of part scoring's level (histogram cells
// 0 and out + 1, feature_adapter.h) takes the eval flag of the interior cell
// next to it, whose dilated support covers every feature its templates read,
// so that an everywhere-eval guide gives exactly the full pyramid's result.
// `scoring`: the part scorer's correlation (template_scorer.h; the
// benchmark compares them, bench_detect.cc).
Status DetectFrame(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
                   const InferOptions& options, std::vector<SkeletonCandidate>* out, DetectStats* stats = nullptr,
                   ScoringMethod scoring = kDefaultScoringMethod);
// The same with a scorer built once from `model` by the caller, as the
// part_scoring stage builds one per shard: building one digests the whole
// model (ModelHash, ~15 ms for 60 templates of 5 x 5 x 152) and, per
// frame, that is 5-10 % of a detection. `scorer` must come from `model`
// as it is now (a model changed since gives a stale scorer).
Status DetectFrame(const TemplateScorer& scorer, const Pose3dpsModel& model, const LoadedFrame& frame,
                   const features::FeatureOptions& features, const InferOptions& options,
                   std::vector<SkeletonCandidate>* out, DetectStats* stats = nullptr);

}  // namespace orpose::train
