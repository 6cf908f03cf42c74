// The depth-guided pyramid's eval mask in part scoring (stages/features:
// `pyramid: depth_guided` computes features only around its eval cells, the
// rest are zero, and a template over zeros scores 0, which beats most
// background). FeatureLevel::eval (feature_pyramid.h, filled by
// ScoringPyramidFromFeatures) marks the cells where a part may be placed;
// these helpers score only rectangles around them and set every other cell
// to -inf ("not evaluated"). Shared by the pipeline (part_scoring_stage.cc)
// and the held-out / mining detection path (stages/train/mining.cc).
#pragma once

#include <cstdint>
#include <vector>

#include "stages/part_scoring/feature_pyramid.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {

// Whether any level of `pyramid` carries an eval mask.
bool HasEvalMask(const FeaturePyramid& pyramid);

// Per level of `pyramid`, rectangles covering its eval cells for
// TemplateScorer::Score: runs of at most kEvalRectRows rows that hold one,
// each over the columns from the first to the last of them (short runs
// follow the mask's outline; long enough for the GEMMs to stay efficient),
// or the whole level when every cell is one or the level has no mask.
// Returns the number of eval cells (a level without mask: all its cells).
constexpr int kEvalRectRows = 8;
int64_t EvalRects(const FeaturePyramid& pyramid, std::vector<std::vector<CellRect>>* rects);

// Sets every map of every cell outside its level's eval mask to -inf
// (levels without mask are untouched). `maps` must be the pyramid's.
void MaskNotEvaluated(const FeaturePyramid& pyramid, ScoreMaps* maps);

// Score honouring the eval masks: without any mask exactly
// scorer.Score(pyramid, threads); with masks scored over EvalRects, cells
// outside the masks -inf. `rects` (optional) gets the rectangles used.
// With the FFT method the scorer picks, per level, the FFT of the whole
// level or the rectangles' GEMMs, by cost (TemplateScorer::Score).
ScoreMaps ScoreEvaluated(const TemplateScorer& scorer, const FeaturePyramid& pyramid, int threads = 1,
                         std::vector<std::vector<CellRect>>* rects = nullptr);

}  // namespace orpose
