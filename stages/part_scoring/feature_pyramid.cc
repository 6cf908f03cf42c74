#include "stages/part_scoring/feature_pyramid.h"

#include <cmath>

namespace orpose {

FeatureLevel MakeFeatureLevel(int rows, int cols, int dims, double scale) {
  FeatureLevel level;
  const int sizes[3] = {rows, cols, dims};
  level.cells = cv::Mat(3, sizes, CV_32F, cv::Scalar(0));
  level.scale = scale;
  return level;
}

Status CheckFeaturePyramid(const FeaturePyramid& p, const std::string& source) {
  if (p.levels.empty()) return Status::Error(source + ": the feature pyramid has no levels");
  if (p.feature_dims <= 0 || p.cell_size <= 0) {
    return Status::Error(source + ": feature_dims and cell_size must be positive");
  }
  for (size_t l = 0; l < p.levels.size(); ++l) {
    const FeatureLevel& f = p.levels[l];
    const std::string at = source + ": level " + std::to_string(l);
    if (f.cells.type() != CV_32F || f.cells.dims != 3 || !f.cells.isContinuous()) {
      return Status::Error(at + ": cells must be a continuous 3-D CV_32F matrix {rows, cols, dims}");
    }
    if (f.dims() != p.feature_dims) {
      return Status::Error(at + ": " + std::to_string(f.dims()) + " values per cell, the pyramid declares " +
                           std::to_string(p.feature_dims));
    }
    if (f.rows() <= 0 || f.cols() <= 0) return Status::Error(at + ": empty");
    if (!(f.scale > 0) || !std::isfinite(f.scale)) return Status::Error(at + ": scale must be positive");
    if (!f.eval.empty() && f.eval.size() != static_cast<size_t>(f.rows()) * f.cols()) {
      return Status::Error(at + ": the eval mask is not rows x cols");
    }
  }
  return Status::Ok();
}

}  // namespace orpose
