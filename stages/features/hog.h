// FMP / Felzenszwalb HOG of one pyramid level (Felzenszwalb et al., PAMI
// 2010, §6; voc-release features.cc, which Yang & Ramanan's FMP uses), on
// colour (I-HOG, §5.2.2) or depth (D-HOG).
//
// Per pixel: the central-difference gradient of each plane, the plane with
// the largest magnitude kept (colour: R, G, B in that order, a later plane
// winning only when strictly larger); its orientation snapped to the nearest
// of 18 directions o * 20 deg (the largest |<(dx, dy), u_o>| over 9 unit
// vectors u_o, with FMP's 4-decimal table and tie rule: the first, the
// positive side before the negative); its magnitude voted into the 4 cells
// around the pixel with bilinear weights (pixel x lies at (x + 0.5) / cell -
// 0.5 in cell units). Gradients at the right/bottom edge reuse the last
// interior pixel (FMP's min(x, dims - 2)). A pixel with an invalid (NaN)
// neighbour votes nothing.
// Per cell, 4 normalisation factors 1 / sqrt(energy + 1e-4) of the 2x2-cell
// blocks that contain it (energy: sum over 9 orientations of the squared
// contrast-insensitive histogram), and 31 features (FMP order):
//   0-17  contrast-sensitive: 0.5 * sum over the 4 blocks of min(h * n, 0.2)
//   18-26 contrast-insensitive: the same on h[o] + h[o + 9]
//   27-30 texture: 0.2357 * sum over the 18 sensitive min(h * n_k, 0.2), per block
// FMP's 32nd (truncation) feature is one `trunc` channel per feature set
// (feature_set.h). Magnitudes are in the planes' units: colour 0..255 as in
// FMP; depth is given in millimetres so that FMP's 1e-4 stays negligible.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stages/features/cell_grid.h"

namespace orpose::features {

inline constexpr int kHogDims = 31;

// `planes`: 1 or 3 CV_32FC1 images of g.width x g.height. Writes kHogDims
// channels of the interior cells in `spans`.
void ComputeHog(const std::vector<cv::Mat>& planes, const LevelGeometry& g, const CellSpans& spans,
                const FeatureTarget& out);

// The same features by a direct, double-precision transcription of the
// algorithm above (per pixel, four bounds-checked votes; per cell, the four
// blocks read from the histogram): the reference the tests and the benchmark
// hold ComputeHog to. Orientation snapping uses the same float arithmetic
// as ComputeHog (a double dot product would snap a few near-tie pixels the
// other way); everything after it is double. Output: out_y x out_x x 31.
std::vector<double> HogReference(const std::vector<cv::Mat>& planes, const LevelGeometry& g);

// ComputeHog as it was before issue #4's second round (hog_pre4.cc): the
// reference the tests and the benchmark hold ComputeHog to, bit for bit.
void ComputeHogReference(const std::vector<cv::Mat>& planes, const LevelGeometry& g, const CellSpans& spans,
                         const FeatureTarget& out);

// FMP's orientation snapping (shared so both implementations agree).
int SnapOrientation(float dx, float dy);

}  // namespace orpose::features
