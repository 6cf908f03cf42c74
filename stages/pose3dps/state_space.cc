#include "stages/pose3dps/state_space.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "io/status.h"

namespace orpose {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The lower median of n values (the ((n - 1) / 2)-th smallest): one of the
// values, so selecting among floats gives the same number as among their
// doubles, with half the memory traffic (the depth map is float).
template <class T>
double LowerMedian(T* v, size_t n) {
  const size_t m = (n - 1) / 2;
  std::nth_element(v, v + m, v + n);
  return v[m];
}

void Backproject(const PinholeCamera& cam, StateSpace* ss, int s, double depth) {
  const int r = s / ss->cols, c = s % ss->cols;
  const double yn = (ss->v(r) - cam.cy) / cam.fy;
  const double xn = (ss->u(c) - cam.cx - cam.skew * yn) / cam.fx;
  ss->x[s] = depth * xn;
  ss->y[s] = depth * yn;
  ss->z[s] = depth;
}

StateSpace Empty(int rows, int cols, double scale, int cell_size) {
  ORPOSE_CHECK(rows > 0 && cols > 0 && scale > 0 && cell_size > 0);
  StateSpace ss;
  ss.rows = rows;
  ss.cols = cols;
  ss.scale = scale;
  ss.stride_px = cell_size / scale;
  const size_t n = static_cast<size_t>(rows) * cols;
  ss.x.assign(n, kNaN);
  ss.y.assign(n, kNaN);
  ss.z.assign(n, kNaN);
  ss.kind.assign(n, DepthKind::kInvalid);
  return ss;
}

// Image pixel range [lo, hi) whose centres fall in cell index i along an axis.
void Footprint(int i, double stride, int limit, int* lo, int* hi) {
  *lo = std::max(0, static_cast<int>(std::ceil(i * stride - 0.5)));
  *hi = std::min(limit, static_cast<int>(std::ceil((i + 1) * stride - 0.5)));
  if (*hi <= *lo) {  // a cell smaller than a pixel: its nearest pixel
    *lo = std::clamp(static_cast<int>(std::lround((i + 0.5) * stride - 0.5)), 0, limit - 1);
    *hi = *lo + 1;
  }
}

}  // namespace

StateSpace StateSpaceFromCellDepth(const std::vector<double>& depth, const PinholeCamera& cam, int rows, int cols,
                                   double scale, int cell_size) {
  StateSpace ss = Empty(rows, cols, scale, cell_size);
  ORPOSE_CHECK(static_cast<int>(depth.size()) == ss.size());
  for (int s = 0; s < ss.size(); ++s) {
    if (!(depth[s] > 0) || !std::isfinite(depth[s])) continue;
    ss.kind[s] = DepthKind::kMeasured;
    Backproject(cam, &ss, s, depth[s]);
  }
  return ss;
}

StateSpace BuildStateSpace(const cv::Mat& depth, const PinholeCamera& cam, int rows, int cols, double scale,
                           int cell_size, const StateSpaceOptions& options, const uint8_t* needed) {
  StateSpace ss = Empty(rows, cols, scale, cell_size);
  if (depth.empty()) return ss;
  ORPOSE_CHECK(depth.type() == CV_32FC1);
  std::vector<double> cell_depth(ss.size(), kNaN);
  const int R = options.fill_radius_cells;
  // The cells whose median is read: the needed ones and, for their fill,
  // every cell within R of one (the mask dilated by a (2R + 1)^2 square).
  cv::Mat read;
  if (needed) {
    const cv::Mat mask(rows, cols, CV_8U, const_cast<uint8_t*>(needed));
    const int Rd = std::max(R, 0);
    cv::dilate(mask, read, cv::getStructuringElement(cv::MORPH_RECT, {2 * Rd + 1, 2 * Rd + 1}));
  }
  // Column footprints once per level; samples in a buffer sized for the
  // largest footprint (no push_back in the pixel loop).
  std::vector<int> fx0(cols), fx1(cols);
  int max_w = 0, max_h = 0;
  for (int c = 0; c < cols; ++c) {
    Footprint(c, ss.stride_px, depth.cols, &fx0[c], &fx1[c]);
    max_w = std::max(max_w, fx1[c] - fx0[c]);
  }
  for (int r = 0; r < rows; ++r) {
    int y0, y1;
    Footprint(r, ss.stride_px, depth.rows, &y0, &y1);
    max_h = std::max(max_h, y1 - y0);
  }
  std::vector<float> pix(static_cast<size_t>(max_w) * max_h);
  for (int r = 0; r < rows; ++r) {
    int y0, y1;
    Footprint(r, ss.stride_px, depth.rows, &y0, &y1);
    for (int c = 0; c < cols; ++c) {
      if (needed && !read.at<uint8_t>(r, c)) continue;
      const int x0 = fx0[c], x1 = fx1[c];
      size_t n = 0;
      for (int y = y0; y < y1; ++y) {
        const float* row = depth.ptr<float>(y);
        for (int x = x0; x < x1; ++x) {
          const float v = row[x];
          pix[n] = v;
          n += v > 0 && std::isfinite(v);  // valid: finite and > 0
        }
      }
      const double total = double(y1 - y0) * (x1 - x0);
      if (n > 0 && n >= options.min_valid_fraction * total) cell_depth[r * cols + c] = LowerMedian(pix.data(), n);
    }
  }
  std::vector<double> samples;
  // The fallback for cells without a measured depth (header comment).
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int s = r * cols + c;
      if (std::isfinite(cell_depth[s])) {
        ss.kind[s] = DepthKind::kMeasured;
        Backproject(cam, &ss, s, cell_depth[s]);
        continue;
      }
      if (R <= 0 || (needed && !needed[s])) continue;
      samples.clear();
      for (int rr = std::max(0, r - R); rr <= std::min(rows - 1, r + R); ++rr) {
        for (int cc = std::max(0, c - R); cc <= std::min(cols - 1, c + R); ++cc) {
          if (std::isfinite(cell_depth[rr * cols + cc])) samples.push_back(cell_depth[rr * cols + cc]);
        }
      }
      if (samples.empty()) continue;
      ss.kind[s] = DepthKind::kFilled;
      Backproject(cam, &ss, s, LowerMedian(samples.data(), samples.size()));
    }
  }
  return ss;
}

}  // namespace orpose
