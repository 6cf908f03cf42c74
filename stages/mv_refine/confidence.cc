#include "stages/mv_refine/confidence.h"

#include <cmath>

#include "io/status.h"
#include "stages/pose3dps/distance_transform.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose::mvrefine {

CellGridConfidence::CellGridConfidence(cv::Mat values, double stride_px) : stride_(stride_px) {
  ORPOSE_CHECK(!values.empty() && values.channels() == 1 && stride_px > 0);
  values.convertTo(values_, CV_64FC1);
}

double CellGridConfidence::At(double u, double v, double* du, double* dv) const {
  if (du) *du = 0;
  if (dv) *dv = 0;
  if (!std::isfinite(u) || !std::isfinite(v)) return 0;
  const int rows = values_.rows, cols = values_.cols;
  // Continuous cell coordinates (cell centres at integers).
  double x = (u + 0.5) / stride_ - 0.5, y = (v + 0.5) / stride_ - 0.5;
  if (x < -0.5 || y < -0.5 || x > cols - 0.5 || y > rows - 0.5) return 0;
  double sx = 1 / stride_, sy = 1 / stride_;  // d(cell)/d(pixel); 0 where clamped
  if (x < 0) x = 0, sx = 0;
  if (y < 0) y = 0, sy = 0;
  if (x > cols - 1) x = cols - 1, sx = 0;
  if (y > rows - 1) y = rows - 1, sy = 0;
  const int c0 = std::min(static_cast<int>(std::floor(x)), std::max(cols - 2, 0));
  const int r0 = std::min(static_cast<int>(std::floor(y)), std::max(rows - 2, 0));
  const int c1 = std::min(c0 + 1, cols - 1), r1 = std::min(r0 + 1, rows - 1);
  const double fx = x - c0, fy = y - r0;
  const double v00 = values_.at<double>(r0, c0), v01 = values_.at<double>(r0, c1);
  const double v10 = values_.at<double>(r1, c0), v11 = values_.at<double>(r1, c1);
  const double top = v00 + fx * (v01 - v00), bottom = v10 + fx * (v11 - v10);
  if (du) *du = sx * ((1 - fy) * (v01 - v00) + fy * (v11 - v10));
  if (dv) *dv = sy * (bottom - top);
  return top + fy * (bottom - top);
}

std::shared_ptr<CellGridConfidence> ScoreMapConfidence(const std::vector<cv::Mat>& maps, double stride_px,
                                                       const PlattParams& platt, double dt_quad) {
  ORPOSE_CHECK(!maps.empty());
  const int rows = maps[0].rows, cols = maps[0].cols;
  std::vector<double> prob(static_cast<size_t>(rows) * cols, 0.0);
  for (const cv::Mat& m : maps) {
    ORPOSE_CHECK(m.type() == CV_32FC1 && m.rows == rows && m.cols == cols);
    for (int r = 0; r < rows; ++r) {
      const float* row = m.ptr<float>(r);
      for (int c = 0; c < cols; ++c) {
        const double s = row[c];
        // A cell part scoring did not evaluate (-inf: outside the depth-guided
        // pyramid's eval mask, stages/part_scoring/eval_mask.h) or outside the
        // level (NaN) detected nothing: probability 0 whatever the sign of A
        // (Probability(-inf) would be 1 for a degenerate fit with A > 0).
        // The DT below then only sees values in [0, 1], so it stays finite.
        const double p = std::isfinite(s) ? platt.Probability(s) : 0.0;
        double& dst = prob[static_cast<size_t>(r) * cols + c];
        dst = std::max(dst, p);
      }
    }
  }
  cv::Mat out(rows, cols, CV_64FC1);
  if (dt_quad > 0) {
    Gdt2DParams g;
    g.wc1 = g.wr1 = 0;
    g.wc2 = g.wr2 = -dt_quad;
    Gdt2D(prob.data(), rows, cols, g, out.ptr<double>(0), nullptr);
  } else {
    std::copy(prob.begin(), prob.end(), out.ptr<double>(0));
  }
  return std::make_shared<CellGridConfidence>(out, stride_px);
}

int NearestLevel(const ScoreMaps& maps, double scale) {
  ORPOSE_CHECK(!maps.levels.empty() && scale > 0);
  int best = 0;
  for (size_t l = 1; l < maps.levels.size(); ++l) {
    if (std::abs(std::log(maps.levels[l].scale / scale)) < std::abs(std::log(maps.levels[best].scale / scale))) {
      best = static_cast<int>(l);
    }
  }
  return best;
}

}  // namespace orpose::mvrefine
