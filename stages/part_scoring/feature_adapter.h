// The adapter from the features stage (stages/features) to part scoring:
// its pyramid, in memory (streamed) or read back from its mosaic EXR
// (cached), as the minimal FeaturePyramid part scoring reads.
//
// Geometry. The features stage keeps FMP's grid (stages/features/cell_grid.h):
// padded cell (r, c) of a level is histogram cell (r - pad + 1, c - pad + 1),
// whose pixels are [(c - pad + 1) cs, (c - pad + 2) cs) of the level image.
// Part scoring's cell (r, c) is centred on image pixel
// ((c + 0.5) cs / s - 0.5, ...) (feature_pyramid.h), i.e. it IS histogram
// cell (r, c). So the scoring level is the padded grid's histogram cells
// 0 .. blocks - 1, padded cells (pad - 1 + r, pad - 1 + c): the cells whose
// pixels lie in the image, the outer ring of them FMP's border ring (padding
// features, truncation 1). The padding beyond is dropped: FMP lets parts sit
// there (people cut by the image border), but no state outside the image has
// a depth, and with the invalid-depth fill (state_space.h) a psi3D model
// trained with them placed whole skeletons in the padding beyond the right
// border (held-out PCK 0.2 % on sv-ct, every top detection at x > 640). A
// template overhanging the level reads part scoring's zeros where FMP has
// the truncation feature 1. The scale is the exact
// width ratio scale_x (cell_grid.h), so cell centres land on the pixels the
// features were computed from.
//
// Depth-guided pyramids: levels the guide did not compute (computed = false)
// are left out (their score maps would be the scores of empty padding).
// Their eval masks (stages/features/pyramid.h, the file's `eval` channel)
// become FeatureLevel::eval: scoring cell (r, c) is padded cell
// (r + pad - 1, c + pad - 1), border-ring cells clamped onto the interior
// (taking the flag of the nearest interior cell). Scored by
// eval_mask.h's ScoreEvaluated.
//
// descriptors are the feature set's names without the truncation channel
// ("ihog", "hdd"); feature_dims counts it (a model trained on [ihog, hdd]
// has 31 + 120 + 1 = 152 values per cell).
#pragma once

#include <string>
#include <vector>

#include "stages/features/feature_set.h"
#include "stages/part_scoring/feature_pyramid.h"
#include "stages/part_scoring/part_scoring_stage.h"

namespace orpose {

// Copies (does not alias) `in` into `out`.
Status ScoringPyramidFromFeatures(const features::FeaturePyramid& in, FeaturePyramid* out);

// Reads `frame_<group %06d>.exr` (stages/features/features_stage.h) from the
// first of the features stage's output folders that has it.
class FeaturesExrSource : public FeatureSource {
 public:
  Status Load(const std::vector<std::string>& input_dirs, int view, int group, FeaturePyramid* out) override;
};

}  // namespace orpose
