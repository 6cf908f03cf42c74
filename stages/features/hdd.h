// HDD, the histogram of depth differences (§5.2.3, eq. 5.3, Fig. 5.3,
// §5.3.2), of one pyramid level.
//
// Scale space: scale u is the level's depth image at 1/s_u of its
// resolution (block means of s_u x s_u pixels over their valid depths; a
// block less than half valid is invalid, as in the pyramid), the thesis's
// "depth value at location (x, y) for scale u". Three scales (§5.3.2),
// steps {1, 2, 3} by default; a step must divide the cell size so that a
// cell is a whole number of scale pixels.
// The 4 kernels of Fig. 5.3 take the difference of the two taps either side
// of the centre on the scale image: k0 horizontal (right - left), k1
// diagonal (bottom-right - top-left), k2 vertical (bottom - top), k3
// anti-diagonal (bottom-left - top-right), divided by the centre depth,
// eq. 5.3:   C_ku(x) = (D_u(x + d_k) - D_u(x - d_k)) / D_u(x),
// a ratio of depths and hence depth invariant: scaling the scene's depth by
// any factor leaves every C unchanged (a plane's C depends on its
// orientation and the pixel, not on its distance). C is quantised into
// len(edges) + 1 levels (level = number of edges <= C; ten with the default
// edges, §5.3.2), and each cell of the shared grid (cell_grid.h; the
// thesis's non-overlapping cells) counts the votes of its scale pixels per
// kernel x scale x level, a scale pixel counting s_u^2 (every scale puts the
// cell's pixel count into the histogram). The cell's vector is L2-Hys
// normalised (L2, clip, L2; §5.3.2).
//
// Invalid depth: a response with an invalid tap or centre (or a tap beyond
// the image) votes nothing; a cell without a vote is all zeros. No NaN
// reaches the output.
//
// Channel (k * steps + u) * levels + l.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stages/features/cell_grid.h"

namespace orpose::features {

struct HddParams {
  std::vector<int> steps = {1, 2, 3};  // downsampling factor per scale, dividing the cell size
  std::vector<double> edges;           // increasing quantisation edges, at most 9 (<= 10 levels)
  double clip = 0.2;                   // L2-Hys clip
  int levels() const { return static_cast<int>(edges.size()) + 1; }
  int dims() const { return 4 * static_cast<int>(steps.size()) * levels(); }
  // Steps increasing, dividing `cell`, cell * step <= 63 (vote counters);
  // 1 to 9 increasing edges.
  bool Check(int cell, std::string* why) const;
};

// `depth_m`: CV_32FC1 metres, NaN = invalid, g.width x g.height.
void ComputeHdd(const cv::Mat& depth_m, const LevelGeometry& g, const HddParams& params, const CellSpans& spans,
                const FeatureTarget& out);

// ComputeHdd as it was before issue #4 (hdd_reference.cc): the reference the
// tests and the benchmark hold ComputeHdd to, bit for bit.
void ComputeHddReference(const cv::Mat& depth_m, const LevelGeometry& g, const HddParams& params,
                         const CellSpans& spans, const FeatureTarget& out);

// Whether ComputeHdd votes with its AVX2 kernel (the default where the CPU
// has AVX2; false: the baseline loop, whichever clone the CPU runs). For the
// tests that hold the two to each other; returns the previous setting.
// Not thread-safe: set it while no HDD is being computed.
bool SetHddAvx2(bool enable);

// L2-Hys in place: v / |v|, clipped at `clip`, renormalised (all-zero stays zero).
void L2Hys(float* v, int n, float clip);

}  // namespace orpose::features
