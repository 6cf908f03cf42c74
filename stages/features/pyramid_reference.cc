// ComputeFeaturePyramidReference: the feature pyramid as it was computed
// before issue #4, kept so that the tests and the benchmark hold the
// optimised level images (pyramid.cc, resample.cc) and HDD (hdd.cc) to it:
// the resampler, packing and unpacking below are the old ones verbatim,
// HDD is ComputeHddReference, HOG is ComputeHogReference (hog_pre4.cc) and
// HONV is the live one (unchanged by #4). Full pyramid, one thread.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "io/status.h"
#include "stages/features/feature_set.h"
#include "stages/features/hdd.h"
#include "stages/features/hog.h"
#include "stages/features/honv.h"
#include "stages/features/hot_loop.h"

namespace orpose::features {
namespace {

// The old level image and plane structs and scratch helper (pyramid.h
// before #4), local so that the live ones can change.
struct RefImages {
  cv::Mat color;  // CV_32FC4 R, G, B, spare or CV_32FC1 grey
  cv::Mat depth;  // CV_32FC2 (depth x validity, validity)
};
struct RefPlanes {
  std::vector<cv::Mat> color;
  cv::Mat depth_m;
};
constexpr float kRefMinValidWeight = 0.5f;

cv::Mat RefScratch(std::vector<float>* storage, cv::Size size, int channels = 1) {
  return cv::Mat(size, CV_32FC(channels), GrowTo(storage, static_cast<size_t>(size.area()) * channels));
}

// Per output index: the first input index and `taps` weights (zero-padded),
// normalised to sum to one over the part of the footprint inside the input.
struct AxisWeights {
  int taps = 0;
  std::vector<int> first;
  std::vector<float> w;  // out * taps
};

AxisWeights MakeAxis(int in, int out) {
  AxisWeights a;
  const double step = static_cast<double>(in) / out;
  a.taps = static_cast<int>(std::ceil(step)) + 1;
  a.taps = std::min(a.taps, in);
  a.first.resize(out);
  a.w.assign(static_cast<size_t>(out) * a.taps, 0.0f);
  for (int j = 0; j < out; ++j) {
    const double lo = j * step, hi = std::min((j + 1) * step, static_cast<double>(in));
    const int k0 = std::min(static_cast<int>(std::floor(lo)), in - 1);
    const int first = std::min(k0, in - a.taps);
    a.first[j] = first;
    double total = 0;
    double w[64];
    for (int t = 0; t < a.taps; ++t) {
      const int k = first + t;
      w[t] = std::max(0.0, std::min(hi, k + 1.0) - std::max(lo, static_cast<double>(k)));
      total += w[t];
    }
    for (int t = 0; t < a.taps; ++t) a.w[static_cast<size_t>(j) * a.taps + t] = static_cast<float>(w[t] / total);
  }
  return a;
}

// t = w0 r0 + w1 r1 + w2 r2 in one pass (the order of WeightedRow's three
// passes, so the same result with a third of the memory traffic).
ORPOSE_HOT_LOOP void WeightedRow3(const float* __restrict r0, const float* __restrict r1,
                                  const float* __restrict r2, float w0, float w1, float w2, int n,
                                  float* __restrict t) {
  for (int x = 0; x < n; ++x) t[x] = w0 * r0[x] + w1 * r1[x] + w2 * r2[x];
}

ORPOSE_HOT_LOOP void WeightedRow2(const float* __restrict r0, const float* __restrict r1, float w0, float w1, int n,
                                  float* __restrict t) {
  for (int x = 0; x < n; ++x) t[x] = w0 * r0[x] + w1 * r1[x];
}

// t = w * r (first) or t += w * r, over n floats.
ORPOSE_HOT_LOOP void WeightedRow(const float* __restrict r, float w, int n, bool first, float* __restrict t) {
  if (first) {
    for (int x = 0; x < n; ++x) t[x] = w * r[x];
  } else {
    for (int x = 0; x < n; ++x) t[x] += w * r[x];
  }
}

// The horizontal taps of one row of C-float pixels: o[j] = sum over taps k
// of w[j][k] * t[first[j] + k], channel by channel in the same order for
// every C. C = 4 and 8 use GCC vector types (one SSE/AVX register per pixel;
// plain float arithmetic per lane, so results equal the scalar loop's).
typedef float V2 __attribute__((vector_size(8)));
typedef float V4 __attribute__((vector_size(16)));
typedef float V8 __attribute__((vector_size(32)));

template <class V, int C>
inline void VectorTaps(const float* __restrict t, const int* __restrict first, const float* __restrict w, int taps,
                       int n, float* __restrict o) {
  static_assert(sizeof(V) == C * sizeof(float), "one vector per pixel");
  for (int j = 0; j < n; ++j) {
    const float* s = t + static_cast<size_t>(first[j]) * C;
    const float* wj = w + static_cast<size_t>(j) * taps;
    V x, acc;
    std::memcpy(&x, s, sizeof x);
    acc = wj[0] * x;
    for (int k = 1; k < taps; ++k) {
      std::memcpy(&x, s + k * C, sizeof x);
      acc += wj[k] * x;
    }
    std::memcpy(o + static_cast<size_t>(j) * C, &acc, sizeof acc);
  }
}

ORPOSE_HOT_LOOP void Taps8(const float* t, const int* first, const float* w, int taps, int n, float* o) {
  VectorTaps<V8, 8>(t, first, w, taps, n, o);
}

ORPOSE_HOT_LOOP void Taps2(const float* t, const int* first, const float* w, int taps, int n, float* o) {
  VectorTaps<V2, 2>(t, first, w, taps, n, o);
}

ORPOSE_HOT_LOOP void Taps4(const float* t, const int* first, const float* w, int taps, int n, float* o) {
  VectorTaps<V4, 4>(t, first, w, taps, n, o);
}

void TapsScalar(const float* __restrict t, const int* __restrict first, const float* __restrict w, int taps, int C,
                int n, float* __restrict o) {
  for (int j = 0; j < n; ++j) {
    const float* s = t + static_cast<size_t>(first[j]) * C;
    const float* wj = w + static_cast<size_t>(j) * taps;
    for (int c = 0; c < C; ++c) {
      float acc = wj[0] * s[c];
      for (int k = 1; k < taps; ++k) acc += wj[k] * s[k * C + c];
      o[static_cast<size_t>(j) * C + c] = acc;
    }
  }
}

void AreaResizeRef(const cv::Mat& src, cv::Size size, cv::Mat* dst) {
  const int C = src.channels();
  ORPOSE_CHECK(src.depth() == CV_32F && (C == 1 || C == 2 || C == 4 || C == 8) && !src.empty() && dst != &src);
  ORPOSE_CHECK(size.width >= 1 && size.height >= 1 && size.width <= src.cols && size.height <= src.rows);
  dst->create(size, src.type());  // a no-op when the caller's buffer has the size already
  if (size == src.size()) {
    src.copyTo(*dst);
    return;
  }
  ORPOSE_CHECK(static_cast<double>(src.cols) / size.width < 63 && static_cast<double>(src.rows) / size.height < 63);
  const AxisWeights ax = MakeAxis(src.cols, size.width);
  const AxisWeights ay = MakeAxis(src.rows, size.height);
  thread_local std::vector<float> tmp;
  const int n = src.cols * C;
  float* t = GrowTo(&tmp, n);
  for (int i = 0; i < size.height; ++i) {
    const float* wy = &ay.w[static_cast<size_t>(i) * ay.taps];
    const int f = ay.first[i];
    if (ay.taps == 3 && wy[1] != 0.0f && wy[2] != 0.0f) {
      WeightedRow3(src.ptr<float>(f), src.ptr<float>(f + 1), src.ptr<float>(f + 2), wy[0], wy[1], wy[2], n, t);
    } else if (wy[1] != 0.0f && (ay.taps == 2 || (ay.taps == 3 && wy[2] == 0.0f))) {
      WeightedRow2(src.ptr<float>(f), src.ptr<float>(f + 1), wy[0], wy[1], n, t);
    } else {
      WeightedRow(src.ptr<float>(f), wy[0], n, true, t);
      for (int k = 1; k < ay.taps; ++k) {
        if (wy[k] != 0.0f) WeightedRow(src.ptr<float>(f + k), wy[k], n, false, t);
      }
    }
    float* o = dst->ptr<float>(i);
    if (C == 8) {
      Taps8(t, ax.first.data(), ax.w.data(), ax.taps, size.width, o);
    } else if (C == 4) {
      Taps4(t, ax.first.data(), ax.w.data(), ax.taps, size.width, o);
    } else if (C == 2) {
      Taps2(t, ax.first.data(), ax.w.data(), ax.taps, size.width, o);
    } else {
      TapsScalar(t, ax.first.data(), ax.w.data(), ax.taps, C, size.width, o);
    }
  }
}

void PackFrameRef(const cv::Mat& bgr, bool color, bool gray, const cv::Mat& depth_m, std::vector<float> storage[2],
               RefImages* out) {
  ORPOSE_CHECK(color || !depth_m.empty());
  ORPOSE_CHECK(!color || bgr.type() == CV_8UC3);
  ORPOSE_CHECK(depth_m.empty() || depth_m.type() == CV_32FC1);
  out->color = color ? RefScratch(&storage[0], bgr.size(), gray ? 1 : 4) : cv::Mat();
  out->depth = depth_m.empty() ? cv::Mat() : RefScratch(&storage[1], depth_m.size(), 2);
  for (int y = 0; color && y < bgr.rows; ++y) {
    const uint8_t* c = bgr.ptr<uint8_t>(y);
    float* p = out->color.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (gray) {  // ITU-R BT.601 luma, as cv::COLOR_BGR2GRAY
        p[x] = 0.299f * c[3 * x + 2] + 0.587f * c[3 * x + 1] + 0.114f * c[3 * x];
      } else {  // R, G, B: FMP's channel order
        p[4 * x] = c[3 * x + 2];
        p[4 * x + 1] = c[3 * x + 1];
        p[4 * x + 2] = c[3 * x];
        p[4 * x + 3] = 0.0f;
      }
    }
  }
  const float inf = std::numeric_limits<float>::infinity();
  for (int y = 0; !depth_m.empty() && y < depth_m.rows; ++y) {
    const float* z = depth_m.ptr<float>(y);
    float* p = out->depth.ptr<float>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      const bool ok = z[x] > 0 && z[x] < inf;  // false for NaN
      p[2 * x] = ok ? z[x] : 0.0f;
      p[2 * x + 1] = ok ? 1.0f : 0.0f;
    }
  }
}

void ResampleLevelRef(const RefImages& from, cv::Size size, std::vector<float> storage[2], RefImages* to) {
  to->color = from.color.empty() ? cv::Mat() : RefScratch(&storage[0], size, from.color.channels());
  to->depth = from.depth.empty() ? cv::Mat() : RefScratch(&storage[1], size, 2);
  if (!from.color.empty()) AreaResizeRef(from.color, size, &to->color);
  if (!from.depth.empty()) AreaResizeRef(from.depth, size, &to->depth);
}


ORPOSE_HOT_LOOP void UnpackRgb(const float* __restrict p, int width, float* __restrict r, float* __restrict g,
                               float* __restrict b) {
  for (int x = 0; x < width; ++x) {
    r[x] = p[4 * x];
    g[x] = p[4 * x + 1];
    b[x] = p[4 * x + 2];
  }
}

// depth = sum / weight where the weight reaches kRefMinValidWeight, NaN elsewhere.
ORPOSE_HOT_LOOP void UnpackDepth(const float* __restrict p, int width, float* __restrict z) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int x = 0; x < width; ++x) {
    const float d = p[2 * x] / p[2 * x + 1];
    z[x] = p[2 * x + 1] >= kRefMinValidWeight ? d : nan;
  }
}

void UnpackLevelRef(const RefImages& img, RefPlanes* planes) {
  thread_local std::vector<float> store[4];
  planes->color.clear();
  planes->depth_m = cv::Mat();
  if (img.color.channels() == 1) {
    planes->color = {img.color};  // grey: already a plane
  } else if (!img.color.empty()) {
    for (int c = 0; c < 3; ++c) planes->color.push_back(RefScratch(&store[c], img.color.size()));
    for (int y = 0; y < img.color.rows; ++y)
      UnpackRgb(img.color.ptr<float>(y), img.color.cols, planes->color[0].ptr<float>(y),
                planes->color[1].ptr<float>(y), planes->color[2].ptr<float>(y));
  }
  if (!img.depth.empty()) {
    planes->depth_m = RefScratch(&store[3], img.depth.size());
    for (int y = 0; y < img.depth.rows; ++y)
      UnpackDepth(img.depth.ptr<float>(y), img.depth.cols, planes->depth_m.ptr<float>(y));
  }
}

}  // namespace

Status ComputeFeaturePyramidReference(const FeatureInput& in, const FeatureOptions& o, FeaturePyramid* out) {
  std::string why;
  if (!o.Check(&why)) return Status::Error("feature options: " + why);
  if (o.pyramid != "full") return Status::Error("the reference computes the full pyramid only");
  const bool color = o.UsesColor();
  bool depth_descriptor = false;
  for (const auto& d : o.descriptors) depth_descriptor |= d != "ihog";
  const cv::Size size = color ? in.bgr.size() : in.depth_m.size();
  out->layout = MakeLayout(o);
  out->image_width = size.width;
  out->image_height = size.height;
  out->cell_size = o.cell_size;
  out->levels_per_octave = o.levels_per_octave;
  out->pad = o.filter_cells - 1;
  out->mode = o.pyramid;
  const std::vector<LevelGeometry> geo =
      PyramidGeometry(size.width, size.height, o.cell_size, o.levels_per_octave, o.filter_cells);
  const int n = static_cast<int>(geo.size()), L = o.levels_per_octave;
  out->levels.resize(n);
  thread_local std::vector<float> base_store[2], store[2][2], mm_store;
  RefImages base;
  PackFrameRef(in.bgr, color, o.ihog_channels == "gray", depth_descriptor ? in.depth_m : cv::Mat(), base_store,
               &base);
  for (int c = 0; c < std::min(L, n); ++c) {
    RefImages prev, cur;
    int slot = 0;
    for (int i = c; i < n; i += L, slot ^= 1) {
      const LevelGeometry& g = geo[i];
      if (cv::Size(g.width, g.height) == size) {
        cur = base;
      } else {
        ResampleLevelRef(i == c ? base : prev, cv::Size(g.width, g.height), store[slot], &cur);
      }
      FeatureLevel& lv = out->levels[i];
      lv.geometry = g;
      lv.dims = out->layout.dims;
      lv.eval.clear();
      lv.computed = g.out_x > 0 && g.out_y > 0;
      lv.computed_cells = lv.computed ? static_cast<int64_t>(g.out_x) * g.out_y : 0;
      lv.data.assign(static_cast<size_t>(g.rows()) * g.cols() * lv.dims, 0.0f);
      if (lv.computed) {
        RefPlanes planes;
        UnpackLevelRef(cur, &planes);
        const CellSpans spans = FullSpans(g);
        for (const DescriptorBlock& b : out->layout.blocks) {
          const FeatureTarget target{lv.data.data(), g.cols(), lv.dims, b.offset, g.pad};
          if (b.name == "ihog") {
            ComputeHogReference(planes.color, g, spans, target);
          } else if (b.name == "dhog") {
            cv::Mat mm(planes.depth_m.size(), CV_32FC1, GrowTo(&mm_store, planes.depth_m.total()));
            for (int y = 0; y < mm.rows; ++y)
              for (int x = 0; x < mm.cols; ++x) mm.at<float>(y, x) = 1000.0f * planes.depth_m.at<float>(y, x);
            ComputeHogReference({mm}, g, spans, target);
          } else if (b.name == "honv") {
            ComputeHonv(planes.depth_m, g, ScaleIntrinsics(in.K, g.scale_x, g.scale_y),
                        {o.honv_azimuth_bins, o.honv_zenith_bins, o.l2hys_clip}, spans, target);
          } else if (b.name == "hdd") {
            ComputeHddReference(planes.depth_m, g, {o.hdd_steps, o.hdd_edges, o.l2hys_clip}, spans, target);
          }
        }
      }
      std::swap(prev, cur);
    }
  }
  const int trunc = out->layout.Find("trunc")->offset;
  for (FeatureLevel& lv : out->levels) {
    const LevelGeometry& g = lv.geometry;
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c) {
        const bool padding = r < g.pad || r >= g.rows() - g.pad || c < g.pad || c >= g.cols() - g.pad;
        lv.data[(static_cast<size_t>(r) * g.cols() + c) * lv.dims + trunc] = padding ? 1.0f : 0.0f;
      }
  }
  return Status::Ok();
}

}  // namespace orpose::features
