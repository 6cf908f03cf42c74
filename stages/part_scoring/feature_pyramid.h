// What part scoring needs from the feature stage (MISSION.md stage 2): a
// pyramid of per-cell descriptor vectors. Kept minimal so that part scoring
// does not depend on the feature extractor's internals: an adapter from the
// features stage's output (or a learned scorer's input) fills this struct.
//
// Level geometry (shared with stages/pose3dps/state_space.h): a level with
// `scale` s (level pixels per image pixel) has cell (r, c) centred on image
// pixel ((c + 0.5) * cell_size / s - 0.5, (r + 0.5) * cell_size / s - 0.5).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/status.h"

namespace orpose {

struct FeatureLevel {
  cv::Mat cells;     // CV_32F, 3 dims {rows, cols, dims}, continuous: cell (r, c) at ptr + (r*cols + c)*dims
  double scale = 1;  // level pixels per image pixel (1 = full resolution)
  // Depth-guided pyramids (stages/part_scoring/eval_mask.h): rows x cols,
  // 1 = a part may be placed here (features exist around it); empty = every cell.
  std::vector<uint8_t> eval;

  int rows() const { return cells.dims == 3 ? cells.size[0] : 0; }
  int cols() const { return cells.dims == 3 ? cells.size[1] : 0; }
  int dims() const { return cells.dims == 3 ? cells.size[2] : 0; }
  const float* cell(int r, int c) const {
    return reinterpret_cast<const float*>(cells.data) + (static_cast<size_t>(r) * cols() + c) * dims();
  }
};

// The output cells [row_begin, row_end) x [col_begin, col_end) of a level
// (part scoring's rectangles to score, eval_mask.h).
struct CellRect {
  int row_begin = 0, row_end = 0, col_begin = 0, col_end = 0;
};

struct FeaturePyramid {
  std::vector<std::string> descriptors;  // concatenation order, e.g. {"ihog", "hdd"}
  int feature_dims = 0;                  // per-cell vector length (every level)
  int cell_size = 6;                     // pixels per cell side
  std::vector<FeatureLevel> levels;      // finest first
};

// A zero-filled level of the given shape.
FeatureLevel MakeFeatureLevel(int rows, int cols, int dims, double scale);

// Shapes and types: every level CV_32F, 3-D, continuous, with feature_dims
// values per cell and a positive scale; an eval mask empty or rows x cols. `source` names the input in messages.
Status CheckFeaturePyramid(const FeaturePyramid& pyramid, const std::string& source);

}  // namespace orpose
