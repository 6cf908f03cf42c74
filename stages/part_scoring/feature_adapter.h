// The adapter from the features stage (stages/features) to part scoring:
// its pyramid, in memory (streamed) or read back from its mosaic EXR
// (cached), as the minimal FeaturePyramid part scoring reads.
//
// Geometry. The features stage keeps FMP's grid (stages/features/cell_grid.h):
// padded cell (r, c) of a level is histogram cell (r - pad + 1, c - pad + 1),
// whose pixels are [(c - pad + 1) cs, (c - pad + 2) cs) of the level image.
// Part scoring's cell (r, c) is centred on image pixel
// ((c + 0.5) cs / s - 0.5, ...) (feature_pyramid.h), i.e. it IS histogram
// cell (r, c). So the scoring level is the padded grid from padded cell
// (pad - 1, pad - 1) on: histogram cell 0 (FMP drops it: it is padding, with
// the truncation feature set) to the end of the padding on the far side. The
// pad - 1 padding cells before histogram cell 0 are dropped: a state there
// would be centred outside the image; a template overhanging them reads
// part scoring's zeros where FMP has the truncation feature 1 (only templates
// centred on the outermost cell see the difference). The scale is the exact
// width ratio scale_x (cell_grid.h), so cell centres land on the pixels the
// features were computed from.
//
// Depth-guided pyramids: levels the guide did not compute (computed = false)
// are left out (their score maps would be the scores of empty padding).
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
