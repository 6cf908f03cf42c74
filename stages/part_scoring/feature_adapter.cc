#include "stages/part_scoring/feature_adapter.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "stages/features/feature_io.h"
#include "stages/features/features_stage.h"

namespace orpose {

Status ScoringPyramidFromFeatures(const features::FeaturePyramid& in, FeaturePyramid* out) {
  out->descriptors.clear();
  for (const features::DescriptorBlock& b : in.layout.blocks) {
    if (b.name != "trunc") out->descriptors.push_back(b.name);
  }
  out->feature_dims = in.layout.dims;
  out->cell_size = in.cell_size;
  out->levels.clear();
  const int skip = in.pad - 1;  // padded cells before histogram cell 0
  if (skip < 0) return Status::Error("feature pyramid without padding (pad = 0): FMP pads at least one cell");
  const int dims = in.layout.dims;
  for (const features::FeatureLevel& level : in.levels) {
    if (!level.computed) continue;
    const features::LevelGeometry& g = level.geometry;
    // Histogram cells 0 .. blocks - 1: the cells whose pixels are in the image.
    const int rows = g.out_y + 2, cols = g.out_x + 2;
    if (rows <= 0 || cols <= 0) continue;
    FeatureLevel f = MakeFeatureLevel(rows, cols, dims, g.scale_x);
    float* dst = reinterpret_cast<float*>(f.cells.data);
    for (int r = 0; r < rows; ++r) {
      std::memcpy(dst + static_cast<size_t>(r) * cols * dims, level.Cell(r + skip, skip),
                  sizeof(float) * static_cast<size_t>(cols) * dims);
    }
    // The eval mask, border-ring cells taking the flag of the nearest interior cell.
    if (!level.eval.empty()) {
      f.eval.assign(static_cast<size_t>(rows) * cols, 0);
      for (int r = 0; r < rows && g.out_x > 0 && g.out_y > 0; ++r) {
        const uint8_t* e = level.eval.data() + static_cast<size_t>(g.pad + std::clamp(r - 1, 0, g.out_y - 1)) * g.cols();
        for (int c = 0; c < cols; ++c) f.eval[static_cast<size_t>(r) * cols + c] = e[g.pad + std::clamp(c - 1, 0, g.out_x - 1)];
      }
    }
    out->levels.push_back(std::move(f));
  }
  if (out->levels.empty()) return Status::Error("the feature pyramid has no computed level");
  return Status::Ok();
}

Status FeaturesExrSource::Load(const std::vector<std::string>& input_dirs, int /*view*/, int group,
                               FeaturePyramid* out) {
  const std::string name = FeaturesFileName(group);
  for (const std::string& dir : input_dirs) {
    const std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    features::FeaturePyramid pyramid;
    ORPOSE_RETURN_IF_ERROR(features::ReadFeaturePyramid(path, &pyramid));
    Status st = ScoringPyramidFromFeatures(pyramid, out);
    if (!st.ok()) return Status::Error(path + ": " + st.message());
    return Status::Ok();
  }
  return Status::Error("no features (the features stage wrote no " + name + ")");
}

}  // namespace orpose
