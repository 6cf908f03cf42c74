// A feature set: descriptors chosen by name and concatenated per cell
// (§5.2.2: "computed by concatenating the features extracted from the color
// and depth images"), on an image pyramid (pyramid.h).
//
//   FeatureOptions opts;                  // descriptors: [ihog, hdd], ...
//   FeaturePyramid pyr;                   // reuse across frames: no reallocation
//   Status st = ComputeFeaturePyramid({bgr, depth_m, K}, opts, threads, &pyr);
//   const float* f = pyr.levels[l].Cell(r, c);   // pyr.layout.dims floats
//
// Layout per cell, in the order of `descriptors`, then one channel:
//   ihog  31  FMP HOG on colour (hog.h)          ihog.00 .. ihog.30
//   dhog  31  FMP HOG on depth in mm (hog.h)     dhog.00 .. dhog.30
//   honv  Za  normals, zenith x azimuth (honv.h) honv.00 ..
//   hdd   4 S L  depth differences (hdd.h)       hdd.000 ..
//   trunc  1  FMP's truncation feature: 1 in padding cells, 0 inside
// The truncation feature is FMP's 32nd HOG feature, kept once per set so
// that every set (also one without HOG) lets a filter learn the cost of
// reaching beyond the image; [ihog] alone is exactly FMP's 32 features.
//
// Streaming vs caching: this library is what part scoring calls when
// features are streamed (a day-long run: features exist only in memory,
// level by level); the `features` stage (features_stage.h) calls it to
// cache them on disk (training). A pipeline streams by leaving the
// features stage out and giving part scoring these options.
//
// Determinism: the output does not depend on `threads` (levels are computed
// independently, each by one thread) nor on the CPU (hot_loop.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/options.h"
#include "io/status.h"
#include "stages/features/cell_grid.h"
#include "stages/features/pyramid.h"

namespace orpose::features {

struct FeatureOptions {
  std::vector<std::string> descriptors = {"ihog", "hdd"};  // concatenated in this order
  int cell_size = 6;                    // pixels per cell side (§5.3.2)
  int levels_per_octave = 10;           // pyramid levels per halving of scale (FMP at test time)
  int filter_cells = 5;                 // part filter side in cells: sets padding and the coarsest level
  std::string ihog_channels = "color";  // color: FMP's strongest of R, G, B; gray: intensity only
  std::vector<int> hdd_steps = {1, 2, 3};  // HDD scales: depth downsampled by these (§5.3.2: three)
  std::vector<double> hdd_edges = {-0.2, -0.08, -0.03, -0.01, 0, 0.01, 0.03, 0.08, 0.2};  // 10 levels
  int honv_azimuth_bins = 8;
  int honv_zenith_bins = 4;
  double l2hys_clip = 0.2;              // HDD and HONV L2-Hys clip (§5.3.2); HOG's 0.2 is FMP's, fixed
  std::string pyramid = "full";         // full | depth_guided (pyramid.h)
  std::vector<double> person_height_m = {1.4, 2.0};  // depth_guided: person heights to find, metres
  double model_height_px = 200;         // depth_guided: person height the part models match, pixels
  int margin_levels = 2;                // depth_guided: levels added either side
  bool holes_all_levels = false;        // depth_guided: blocks without depth get all levels

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
  bool UsesColor() const;
  bool UsesDepth() const;  // depth descriptors or the depth-guided pyramid
};

struct DescriptorBlock {
  std::string name;  // ihog, dhog, honv, hdd, trunc
  int offset = 0;
  int dims = 0;
};

struct FeatureLayout {
  std::vector<DescriptorBlock> blocks;
  int dims = 0;
  std::vector<std::string> ChannelNames() const;  // ihog.00, ..., trunc; in cell order
  std::string Describe() const;                   // "ihog:0+31 hdd:31+120 trunc:151+1"
  const DescriptorBlock* Find(const std::string& name) const;
};

FeatureLayout MakeLayout(const FeatureOptions& options);

struct FeatureLevel {
  LevelGeometry geometry;
  bool computed = false;       // false: depth-guided and no cell needed; data all zero but trunc
  int64_t computed_cells = 0;  // interior cells whose features were computed
  std::vector<float> data;     // rows x cols x dims, row-major
  std::vector<uint8_t> eval;   // depth_guided: rows x cols, 1 = evaluate filters here; empty = everywhere
  int dims = 0;
  const float* Cell(int r, int c) const { return data.data() + (static_cast<size_t>(r) * geometry.cols() + c) * dims; }
};

struct FeaturePyramid {
  FeatureLayout layout;
  int image_width = 0, image_height = 0;
  int cell_size = 0, levels_per_octave = 0, pad = 0;
  std::string mode;  // full | depth_guided
  std::vector<FeatureLevel> levels;
};

// CPU seconds per part, summed over threads.
struct FeatureTimings {
  std::map<std::string, double> seconds;  // "images", "guide", "ihog", "dhog", "honv", "hdd"
};

struct FeatureInput {
  cv::Mat bgr;        // CV_8UC3; needed when options.UsesColor()
  cv::Mat depth_m;    // CV_32FC1 metres, NaN = invalid; needed when options.UsesDepth()
  Intrinsics K;       // of the original image; needed for honv and depth_guided
};

// A user error (missing or mis-sized input, options that fail Check) is a
// Status; `out` is reused (its buffers keep their capacity).
Status ComputeFeaturePyramid(const FeatureInput& input, const FeatureOptions& options, int threads,
                             FeaturePyramid* out, FeatureTimings* timings = nullptr);

// The pyramid as computed before issue #4 (pyramid_reference.cc): full
// pyramid, one thread, the same inputs checked by the caller. The tests and
// the benchmark hold ComputeFeaturePyramid to it.
Status ComputeFeaturePyramidReference(const FeatureInput& input, const FeatureOptions& options,
                                      FeaturePyramid* out);

}  // namespace orpose::features
