// The irregular 3D state space of §5.2.5: every cell of a pyramid level is a
// state; 3D models back-project it with the (median-filtered, §6.2.4.2)
// depth map, so the state space holds as many 3D nodes as 2D locations where
// the detector is evaluated and no appearance information is lost.
//
// Geometry. A level with scale s (level pixels per image pixel) and cell size
// cs has cell (row r, col c) centred on image pixel
//   u = (c + 0.5) * cs / s - 0.5,  v = (r + 0.5) * cs / s - 0.5
// (OpenCV convention: pixel (0,0) is the centre of the top-left pixel). Its
// footprint is the image pixels whose centres fall in the cell. The camera
// is a pinhole K (fx, fy, cx, cy, skew): the distortion is not applied at the
// cell level (MVOR's importer turns it off; see io/calibration.h), and the
// same K bounds Alg. 5.1's search window, so the window stays exact.
//
// Depth of a cell: the median of the valid (finite, > 0) depth pixels in
// its footprint, when at least `min_valid_fraction` of the footprint is
// valid: "measured".
//
// Invalid-depth fallback (the thesis's 3D terms need a depth; it does not
// say what happens without one): a cell without a measured depth takes the
// median of the measured cells within `fill_radius_cells` (Chebyshev) on the
// same level — "filled" — which keeps joints over small sensor holes (hair,
// dark or specular cloth, depth shadows at silhouettes) reachable. A cell
// with no measured neighbour in that radius is "invalid": 3D models give it
// score -inf (a joint cannot be placed there), 2D models ignore depth. The
// skeleton output says, per joint, which of the three it was.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace orpose {

struct PinholeCamera {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5, skew = 0;
};

enum class DepthKind : uint8_t { kInvalid = 0, kMeasured = 1, kFilled = 2 };

struct StateSpaceOptions {
  double min_valid_fraction = 0.25;  // of a cell footprint's pixels, for a measured depth
  int fill_radius_cells = 2;         // 0 = no filling: cells without depth are invalid
};

struct StateSpace {
  int rows = 0, cols = 0;
  double scale = 1;      // level pixels per image pixel
  double stride_px = 6;  // cell size in image pixels: cell_size / scale
  std::vector<double> x, y, z;  // camera frame, metres; NaN when invalid (size rows*cols)
  std::vector<DepthKind> kind;

  int size() const { return rows * cols; }
  bool valid(int s) const { return kind[s] != DepthKind::kInvalid; }
  double u(int col) const { return (col + 0.5) * stride_px - 0.5; }  // image pixel of a cell centre
  double v(int row) const { return (row + 0.5) * stride_px - 0.5; }
};

// `depth`: CV_32FC1 metres at image resolution, NaN/<= 0 = invalid (the
// depth_decode stage's depth.Z). Empty depth gives every state kInvalid
// (fine for psi2d).
//
// `needed` (optional, rows*cols, nonzero = needed): only these cells need their
// state; every needed cell gets exactly the state it has without the mask
// (its median, or its fill from the measured cells within
// fill_radius_cells, which are read for it), the others may be left
// kInvalid. For 3DPS on a depth-guided pyramid, whose cells outside the
// eval mask score -inf for every part (infer_frame.cc): their states are
// in no configuration, and the medians of a level read every pixel.
StateSpace BuildStateSpace(const cv::Mat& depth, const PinholeCamera& cam, int rows, int cols, double scale,
                           int cell_size, const StateSpaceOptions& options = {}, const uint8_t* needed = nullptr);

// A state space with given per-cell depths (tests and benchmarks): `depth`
// is rows*cols metres, NaN = invalid.
StateSpace StateSpaceFromCellDepth(const std::vector<double>& depth, const PinholeCamera& cam, int rows, int cols,
                                   double scale, int cell_size);

}  // namespace orpose
