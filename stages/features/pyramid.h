// The feature pyramid's levels (FMP featpyramid.m, §5.3.2) and the
// depth-guided choice of which cells of which level to compute.
//
// Levels: scale_i = 2^(-i / levels_per_octave), i = 0, 1, ... while the
// shorter image side times scale_i still holds filter_cells cells (FMP:
// max_scale = 1 + floor(log(min(imsize) / (5 sbin)) / log(2^(1/interval)))).
// Level images of the first octave are area-resampled from the original
// (round(size * scale_i)); every later level halves the level one octave
// finer (round(size / 2)), as FMP does, so each octave costs a quarter of
// the one before. No level is upsampled. Padding: filter_cells - 1 cells per
// side (FMP: max(maxsize - 2, 0) + 1 for 5x5-cell filters), the truncation
// feature 1 there.
//
// Depth-guided pyramid: a person of metric height H at depth Z is
// fy H / Z pixels tall; the part models match a person who is
// model_height_px tall in the level they are applied to, so that person
// needs the level of scale s = model_height_px Z / (fy H), i.e. level
// l = L log2(fy H / (model_height_px Z)) (L = levels per octave). Over the
// person heights [H_min, H_max] and the depth range [Z_min, Z_max] of a
// cell-sized block of the original image, the block needs levels
// [floor(L log2(fy H_min / (m Z_max))), ceil(L log2(fy H_max / (m Z_min)))]
// clamped to the pyramid (people too far for level 0 use level 0), widened
// by margin_levels either side. A level cell is an evaluation cell ("eval")
// when a block it overlaps needs that level; features are computed on the
// eval cells dilated by filter_cells - 1 (the support of any filter placed
// on an eval cell), so every filter evaluated on an eval cell reads exactly
// the features of the full pyramid. Blocks without valid depth need no level
// (3DPS states are pixels with depth, Alg. 5.1) unless holes_all_levels.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "stages/features/cell_grid.h"

namespace orpose::features {

// The geometry of every level of a width x height image.
std::vector<LevelGeometry> PyramidGeometry(int width, int height, int cell, int levels_per_octave,
                                           int filter_cells);

// A CV_32FC(channels) view of `size` over `storage`, grown only when too
// small: the per-level images of a frame, and of every later frame, reuse
// the same memory (a 640x480 pyramid reallocated per level spends more time
// in page faults than in resampling).
cv::Mat ScratchImage(std::vector<float>* storage, cv::Size size, int channels = 1);

// One level's images, packed for resampling (resample.h): `color` holds
// R, G, B and a spare channel per pixel (CV_32FC4; 0..255) or the grey
// level (CV_32FC1); `depth` the pair (depth x validity, validity) per pixel
// (CV_32FC2, metres). Averaging the pair and dividing gives the mean depth
// over the valid part of each footprint, exactly also when chained level
// to level. Either may be empty. Every value is finite and >= 0, which
// lets the resampler skip zero weights (resample.h, finite_nonnegative).
struct LevelImages {
  cv::Mat color;
  cv::Mat depth;
};

// The planes a level's descriptors read: colour planes and depth in metres
// (NaN where less than kMinValidWeight of the footprint was valid).
struct LevelPlanes {
  std::vector<cv::Mat> color;
  cv::Mat depth_m;
};

inline constexpr float kMinValidWeight = 0.5f;

// Packs a frame: BGR 8-bit (colour as R, G, B, or grey when `gray`;
// `color` false: none) and depth in metres (NaN or <= 0 invalid; empty:
// none), into storage[0] and storage[1].
void PackFrame(const cv::Mat& bgr, bool color, bool gray, const cv::Mat& depth_m, std::vector<float> storage[2],
               LevelImages* out);

// Resamples `from` to `size` into storage[0], storage[1] (not from's); with
// `planes`, also unpacks it (UnpackLevel's planes) row by row as each row is
// resampled, while it is in cache.
void ResampleLevel(const LevelImages& from, cv::Size size, std::vector<float> storage[2], LevelImages* to,
                   LevelPlanes* planes = nullptr);

// Unpacks into this thread's scratch planes (valid until this thread's next
// call of UnpackLevel, ResampleLevel or ResampleFrame with planes, or FramePlanes).
void UnpackLevel(const LevelImages& images, LevelPlanes* planes);

// The frame a pyramid is built from, as PackFrame takes it (bgr empty: no
// colour; depth_m empty: no depth).
struct FrameSource {
  cv::Mat bgr;
  bool gray = false;
  cv::Mat depth_m;
  cv::Size size() const;
};

// The first level of a chain straight from the frame: the same values as
// PackFrame then ResampleLevel (then UnpackLevel), but the frame is packed
// row by row on demand and never stored, so each level reads the 8-bit
// colour and the depth (an eighth and a half of the packed bytes) instead
// of streaming the packed frame again.
void ResampleFrame(const FrameSource& frame, cv::Size size, std::vector<float> storage[2], LevelImages* to,
                   LevelPlanes* planes = nullptr);

// Level 0's planes straight from the frame (PackFrame then UnpackLevel).
void FramePlanes(const FrameSource& frame, LevelPlanes* planes);

struct GuideOptions {
  double person_min_m = 1.4;      // shortest person height to find (metres)
  double person_max_m = 2.0;      // tallest
  double model_height_px = 200;   // person height the part models match, in level pixels
  int margin_levels = 2;          // extra levels either side of the computed range
  bool holes_all_levels = false;  // blocks without valid depth: all levels (true) or none
};

// Per cell-sized block of the original image, the levels its depth calls for.
struct DepthGuide {
  int block = 6;
  int bw = 0, bh = 0;
  std::vector<int16_t> lo, hi;  // per block; lo > hi = no level
};

DepthGuide MakeDepthGuide(const cv::Mat& depth_m, double fy, int levels_per_octave, int num_levels,
                          const GuideOptions& options, int block);

// The eval mask of one level (rows x cols of its padded grid, 1 = eval; only
// interior cells can be 1) and the spans to compute. False when the level
// needs nothing.
bool GuideLevel(const LevelGeometry& g, const DepthGuide& guide, int filter_cells, std::vector<uint8_t>* eval,
                CellSpans* spans);

}  // namespace orpose::features
