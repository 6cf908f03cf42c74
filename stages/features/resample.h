// Area resampling for the image pyramid (FMP's resize.cc, OpenCV's
// INTER_AREA): each output pixel is the mean of the input over its footprint,
// every input pixel weighted by the fraction of it that the footprint covers.
// It is the anti-aliasing resampler FMP builds its pyramids with, separable
// (a vertical then a horizontal pass), and written here rather than taken
// from cv::resize so that it runs on the caller's thread only (cv::resize
// fans out to OpenCV's global thread pool, which the stage's thread count
// would not control) and on interleaved pixels: the pyramid resamples its
// colour and depth channels together, 1, 2, 4 or 8 floats per pixel, so the
// horizontal pass (whose taps start at irregular positions) moves a whole
// pixel per load instead of one value per plane.
#pragma once

#include <functional>

#include <opencv2/core.hpp>

namespace orpose::features {

// `src` CV_32FC(n), n in {1, 2, 4, 8}, to `size` (each side no larger than
// src's): output pixel (i, j) averages src over [j Sx, (j + 1) Sx) x
// [i Sy, (i + 1) Sy) with Sx = src.cols / size.width, Sy = src.rows /
// size.height, channel by channel. Equal sizes copy. `dst` (not `src`) is
// written in place when it has the size and type already. NaN spreads to
// every output pixel it touches: carry invalid values as (value x validity,
// validity) channel pairs instead (pyramid.h).
// finite_nonnegative: the caller promises finite values >= 0 and no -0 (the
// pyramid's packed images), which lets taps of weight 0 be skipped; the
// result is the same bit for bit (a NaN or inf would no longer spread
// through a zero weight).
void AreaResize(const cv::Mat& src, cv::Size size, cv::Mat* dst, bool finite_nonnegative = false);

// Row y of a source image (src_size, `channels` floats per pixel). The
// resampler holds at most three consecutive rows at once, so a source may
// produce rows on demand into a ring of four (pyramid.cc packs the frame's
// rows so, never materialising the packed frame, whose nine first-octave
// reads would otherwise stream it from memory nine times).
using RowSource = std::function<const float*(int y)>;
// Called with each output row as soon as it is written (still in cache).
using RowSink = std::function<void(int y, const float* row)>;

// AreaResize from a row source to a strictly smaller `size`, the same
// arithmetic in the same order (results equal AreaResize's bit for bit).
void AreaResize(const RowSource& src, cv::Size src_size, int channels, cv::Size size, cv::Mat* dst,
                const RowSink& sink = nullptr, bool finite_nonnegative = false);

}  // namespace orpose::features
