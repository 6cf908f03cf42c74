#include "stages/features/pyramid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>

#include "io/status.h"
#include "stages/features/hot_loop.h"
#include "stages/features/resample.h"

namespace orpose::features {

std::vector<LevelGeometry> PyramidGeometry(int width, int height, int cell, int levels_per_octave,
                                           int filter_cells) {
  ORPOSE_CHECK(width > 0 && height > 0 && cell > 0 && levels_per_octave > 0 && filter_cells > 0);
  const double sc = std::pow(2.0, 1.0 / levels_per_octave);
  const double ratio = std::min(width, height) / static_cast<double>(filter_cells * cell);
  // The epsilon keeps exact powers of two (480 / 30 = 16 = sc^40) from
  // losing their last level to rounding in log().
  const int num = ratio >= 1 ? 1 + static_cast<int>(std::floor(std::log(ratio) / std::log(sc) + 1e-9)) : 1;
  std::vector<LevelGeometry> levels(num);
  for (int i = 0; i < num; ++i) {
    LevelGeometry& g = levels[i];
    g.index = i;
    if (i < levels_per_octave) {
      g.scale = 1.0 / std::pow(sc, i);
      g.width = std::max(1, static_cast<int>(std::lround(width * g.scale)));
      g.height = std::max(1, static_cast<int>(std::lround(height * g.scale)));
    } else {
      const LevelGeometry& up = levels[i - levels_per_octave];
      g.scale = 0.5 * up.scale;
      g.width = std::max(1, (up.width + 1) / 2);
      g.height = std::max(1, (up.height + 1) / 2);
    }
    g.scale_x = static_cast<double>(g.width) / width;
    g.scale_y = static_cast<double>(g.height) / height;
    g.cell = cell;
    g.blocks_x = static_cast<int>(std::lround(static_cast<double>(g.width) / cell));
    g.blocks_y = static_cast<int>(std::lround(static_cast<double>(g.height) / cell));
    g.out_x = std::max(g.blocks_x - 2, 0);
    g.out_y = std::max(g.blocks_y - 2, 0);
    g.pad = filter_cells - 1;
  }
  return levels;
}

cv::Mat ScratchImage(std::vector<float>* storage, cv::Size size, int channels) {
  return cv::Mat(size, CV_32FC(channels), GrowTo(storage, static_cast<size_t>(size.area()) * channels));
}

namespace {

typedef uint8_t U8x16 __attribute__((vector_size(16)));
typedef int32_t I32x4 __attribute__((vector_size(16)));
typedef float F32x4 __attribute__((vector_size(16)));
typedef float F32x8 __attribute__((vector_size(32)));
typedef int32_t I32x8 __attribute__((vector_size(32)));

// One row of PackFrame's images: colour as R, G, B, 0 (or the grey level)
// and depth as (depth x validity, validity). Every path to a level's values
// goes through these two, so the packed and the on-demand frames agree.
// Each first-octave level packs the frame's rows again, so RGB is
// vectorised by hand (GCC leaves the stride-3 gather scalar): per pixel one
// byte shuffle puts B, G, R into the low bytes of 32-bit lanes and the
// float is (2^23 + byte) - 2^23, exact, as the bits 0x4B000000 | byte are
// the float 2^23 + byte.
ORPOSE_HOT_LOOP void PackColorRow(const uint8_t* __restrict c, int width, bool gray, float* __restrict p) {
  if (gray) {
    for (int x = 0; x < width; ++x)  // ITU-R BT.601 luma, as cv::COLOR_BGR2GRAY
      p[x] = 0.299f * c[3 * x + 2] + 0.587f * c[3 * x + 1] + 0.114f * c[3 * x];
    return;
  }
  constexpr uint8_t Z = 16;  // a byte of the zero vector
  const U8x16 zero = {};
  const U8x16 order[4] = {{2, Z, Z, Z, 1, Z, Z, Z, 0, Z, Z, Z, Z, Z, Z, Z},
                          {5, Z, Z, Z, 4, Z, Z, Z, 3, Z, Z, Z, Z, Z, Z, Z},
                          {8, Z, Z, Z, 7, Z, Z, Z, 6, Z, Z, Z, Z, Z, Z, Z},
                          {11, Z, Z, Z, 10, Z, Z, Z, 9, Z, Z, Z, Z, Z, Z, Z}};
  const I32x4 magic = I32x4{} + 0x4B000000;
  const F32x4 two23 = F32x4{} + 8388608.0f;
  int x = 0;
  for (; x + 6 <= width; x += 4) {  // the 16-byte load stays inside the row
    U8x16 v;
    std::memcpy(&v, c + 3 * x, sizeof v);
    for (int k = 0; k < 4; ++k) {
      const I32x4 bits = reinterpret_cast<I32x4>(__builtin_shuffle(v, zero, order[k])) | magic;
      const F32x4 f = reinterpret_cast<F32x4>(bits) - two23;
      std::memcpy(p + 4 * (x + k), &f, sizeof f);
    }
  }
  for (; x < width; ++x) {  // R, G, B: FMP's channel order
    p[4 * x] = c[3 * x + 2];
    p[4 * x + 1] = c[3 * x + 1];
    p[4 * x + 2] = c[3 * x];
    p[4 * x + 3] = 0.0f;
  }
}

ORPOSE_HOT_LOOP void PackDepthRow(const float* __restrict z, int width, float* __restrict p) {
  const float inf = std::numeric_limits<float>::infinity();
  for (int x = 0; x < width; ++x) {
    const bool ok = z[x] > 0 && z[x] < inf;  // false for NaN
    p[2 * x] = ok ? z[x] : 0.0f;
    p[2 * x + 1] = ok ? 1.0f : 0.0f;
  }
}

ORPOSE_HOT_LOOP void UnpackRgb(const float* __restrict p, int width, float* __restrict r, float* __restrict g,
                               float* __restrict b) {
  for (int x = 0; x < width; ++x) {
    r[x] = p[4 * x];
    g[x] = p[4 * x + 1];
    b[x] = p[4 * x + 2];
  }
}

// depth = sum / weight where the weight reaches kMinValidWeight, NaN
// elsewhere. Eight pixels at a time with the division done for every pixel
// (GCC would branch around it, the division might trap, and go scalar).
ORPOSE_HOT_LOOP void UnpackDepth(const float* __restrict p, int width, float* __restrict z) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const I32x8 even = {0, 2, 4, 6, 8, 10, 12, 14}, odd = even + 1;
  const F32x8 min_w = F32x8{} + kMinValidWeight, nans = F32x8{} + nan;
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    F32x8 a, b;
    std::memcpy(&a, p + 2 * x, sizeof a);
    std::memcpy(&b, p + 2 * x + 8, sizeof b);
    const F32x8 sum = __builtin_shuffle(a, b, even), w = __builtin_shuffle(a, b, odd);
    const F32x8 d = sum / w;
    const F32x8 out = w >= min_w ? d : nans;
    std::memcpy(z + x, &out, sizeof out);
  }
  for (; x < width; ++x) {
    const float d = p[2 * x] / p[2 * x + 1];
    z[x] = p[2 * x + 1] >= kMinValidWeight ? d : nan;
  }
}

// This thread's unpacked planes (R, G, B, depth), shared by UnpackLevel and
// the resamplers that unpack as they go: valid until the thread's next call.
std::vector<float>* PlaneStore() {
  thread_local std::vector<float> store[4];
  return store;
}

// Scratch planes of `size` for the colour (3 planes when RGB; grey is its
// own plane, set by the caller) and depth.
void MakePlanes(cv::Size size, bool rgb, bool depth, LevelPlanes* planes) {
  std::vector<float>* store = PlaneStore();
  planes->color.clear();
  planes->depth_m = cv::Mat();
  for (int c = 0; rgb && c < 3; ++c) planes->color.push_back(ScratchImage(&store[c], size));
  if (depth) planes->depth_m = ScratchImage(&store[3], size);
}

// The sinks that unpack each resampled row into the planes while it is in cache.
RowSink ColorSink(LevelPlanes* planes, int width) {
  if (planes->color.size() != 3) return nullptr;
  return [planes, width](int y, const float* o) {
    UnpackRgb(o, width, planes->color[0].ptr<float>(y), planes->color[1].ptr<float>(y),
              planes->color[2].ptr<float>(y));
  };
}

RowSink DepthSink(LevelPlanes* planes, int width) {
  return [planes, width](int y, const float* o) { UnpackDepth(o, width, planes->depth_m.ptr<float>(y)); };
}

// The frame's packed rows on demand, in a ring of four (resample.h's RowSource contract).
class PackedRows {
 public:
  PackedRows(const cv::Mat& image, bool depth, bool gray, std::vector<float>* ring)
      : image_(image), depth_(depth), gray_(gray) {
    stride_ = static_cast<size_t>(image.cols) * (depth ? 2 : gray ? 1 : 4);
    ring_ = GrowTo(ring, 4 * stride_);
  }
  const float* operator()(int y) {
    float* p = ring_ + (y & 3) * stride_;
    if (held_[y & 3] != y) {
      if (depth_) {
        PackDepthRow(image_.ptr<float>(y), image_.cols, p);
      } else {
        PackColorRow(image_.ptr<uint8_t>(y), image_.cols, gray_, p);
      }
      held_[y & 3] = y;
    }
    return p;
  }

 private:
  const cv::Mat& image_;
  bool depth_, gray_;
  size_t stride_ = 0;
  float* ring_ = nullptr;
  int held_[4] = {-1, -1, -1, -1};
};

}  // namespace

void PackFrame(const cv::Mat& bgr, bool color, bool gray, const cv::Mat& depth_m, std::vector<float> storage[2],
               LevelImages* out) {
  ORPOSE_CHECK(color || !depth_m.empty());
  ORPOSE_CHECK(!color || bgr.type() == CV_8UC3);
  ORPOSE_CHECK(depth_m.empty() || depth_m.type() == CV_32FC1);
  out->color = color ? ScratchImage(&storage[0], bgr.size(), gray ? 1 : 4) : cv::Mat();
  out->depth = depth_m.empty() ? cv::Mat() : ScratchImage(&storage[1], depth_m.size(), 2);
  for (int y = 0; color && y < bgr.rows; ++y) PackColorRow(bgr.ptr<uint8_t>(y), bgr.cols, gray, out->color.ptr<float>(y));
  for (int y = 0; !depth_m.empty() && y < depth_m.rows; ++y)
    PackDepthRow(depth_m.ptr<float>(y), depth_m.cols, out->depth.ptr<float>(y));
}

cv::Size FrameSource::size() const { return bgr.empty() ? depth_m.size() : bgr.size(); }

void FramePlanes(const FrameSource& f, LevelPlanes* planes) {
  ORPOSE_CHECK(!f.bgr.empty() || !f.depth_m.empty());
  const cv::Size size = f.size();
  MakePlanes(size, !f.bgr.empty() && !f.gray, !f.depth_m.empty(), planes);
  thread_local std::vector<float> row;
  float* p = GrowTo(&row, static_cast<size_t>(size.width) * 4);
  if (!f.bgr.empty() && f.gray) planes->color = {ScratchImage(&PlaneStore()[0], size)};
  for (int y = 0; !f.bgr.empty() && y < size.height; ++y) {
    if (f.gray) {
      PackColorRow(f.bgr.ptr<uint8_t>(y), size.width, true, planes->color[0].ptr<float>(y));
    } else {
      PackColorRow(f.bgr.ptr<uint8_t>(y), size.width, false, p);
      UnpackRgb(p, size.width, planes->color[0].ptr<float>(y), planes->color[1].ptr<float>(y),
                planes->color[2].ptr<float>(y));
    }
  }
  for (int y = 0; !f.depth_m.empty() && y < size.height; ++y) {
    PackDepthRow(f.depth_m.ptr<float>(y), size.width, p);
    UnpackDepth(p, size.width, planes->depth_m.ptr<float>(y));
  }
}

void ResampleFrame(const FrameSource& f, cv::Size size, std::vector<float> storage[2], LevelImages* to,
                   LevelPlanes* planes) {
  ORPOSE_CHECK(!f.bgr.empty() || !f.depth_m.empty());
  ORPOSE_CHECK(f.bgr.empty() || f.bgr.type() == CV_8UC3);
  ORPOSE_CHECK(f.depth_m.empty() || f.depth_m.type() == CV_32FC1);
  if (size == f.size()) {  // nothing to resample: the packed frame itself
    PackFrame(f.bgr, !f.bgr.empty(), f.gray, f.depth_m, storage, to);
    if (planes) UnpackLevel(*to, planes);
    return;
  }
  const int cc = f.gray ? 1 : 4;
  to->color = f.bgr.empty() ? cv::Mat() : ScratchImage(&storage[0], size, cc);
  to->depth = f.depth_m.empty() ? cv::Mat() : ScratchImage(&storage[1], size, 2);
  if (planes) {
    MakePlanes(size, !f.bgr.empty() && !f.gray, !f.depth_m.empty(), planes);
    if (!f.bgr.empty() && f.gray) planes->color = {to->color};  // grey: already a plane
  }
  thread_local std::vector<float> ring[2];
  if (!f.bgr.empty()) {
    PackedRows rows(f.bgr, false, f.gray, &ring[0]);
    AreaResize(std::ref(rows), f.bgr.size(), cc, size, &to->color,
               planes ? ColorSink(planes, size.width) : nullptr, true);
  }
  if (!f.depth_m.empty()) {
    PackedRows rows(f.depth_m, true, false, &ring[1]);
    AreaResize(std::ref(rows), f.depth_m.size(), 2, size, &to->depth,
               planes ? DepthSink(planes, size.width) : nullptr, true);
  }
}

void ResampleLevel(const LevelImages& from, cv::Size size, std::vector<float> storage[2], LevelImages* to,
                   LevelPlanes* planes) {
  to->color = from.color.empty() ? cv::Mat() : ScratchImage(&storage[0], size, from.color.channels());
  to->depth = from.depth.empty() ? cv::Mat() : ScratchImage(&storage[1], size, 2);
  const bool same = size == (from.color.empty() ? from.depth.size() : from.color.size());
  if (!planes || same) {
    if (!from.color.empty()) AreaResize(from.color, size, &to->color, true);
    if (!from.depth.empty()) AreaResize(from.depth, size, &to->depth, true);
    if (planes) UnpackLevel(*to, planes);
    return;
  }
  const bool rgb = from.color.channels() == 4;
  MakePlanes(size, !from.color.empty() && rgb, !from.depth.empty(), planes);
  if (!from.color.empty() && !rgb) planes->color = {to->color};  // grey: already a plane
  const cv::Mat &c = from.color, &d = from.depth;
  if (!c.empty())
    AreaResize([&](int y) { return c.ptr<float>(y); }, c.size(), c.channels(), size, &to->color,
               ColorSink(planes, size.width), true);
  if (!d.empty())
    AreaResize([&](int y) { return d.ptr<float>(y); }, d.size(), 2, size, &to->depth, DepthSink(planes, size.width),
               true);
}

void UnpackLevel(const LevelImages& img, LevelPlanes* planes) {
  const bool rgb = !img.color.empty() && img.color.channels() != 1;
  const cv::Size size = img.color.empty() ? img.depth.size() : img.color.size();
  MakePlanes(size, rgb, !img.depth.empty(), planes);
  if (!img.color.empty() && !rgb) planes->color = {img.color};  // grey: already a plane
  for (int y = 0; rgb && y < img.color.rows; ++y)
    UnpackRgb(img.color.ptr<float>(y), img.color.cols, planes->color[0].ptr<float>(y),
              planes->color[1].ptr<float>(y), planes->color[2].ptr<float>(y));
  for (int y = 0; !img.depth.empty() && y < img.depth.rows; ++y)
    UnpackDepth(img.depth.ptr<float>(y), img.depth.cols, planes->depth_m.ptr<float>(y));
}

DepthGuide MakeDepthGuide(const cv::Mat& depth_m, double fy, int levels_per_octave, int num_levels,
                          const GuideOptions& o, int block) {
  ORPOSE_CHECK(depth_m.type() == CV_32FC1 && block > 0 && fy > 0 && num_levels > 0);
  DepthGuide guide;
  guide.block = block;
  guide.bw = (depth_m.cols + block - 1) / block;
  guide.bh = (depth_m.rows + block - 1) / block;
  guide.lo.assign(static_cast<size_t>(guide.bw) * guide.bh, 1);
  guide.hi.assign(guide.lo.size(), 0);
  const int last = num_levels - 1;
  auto level_of = [&](double h, double z) {
    return levels_per_octave * std::log2(fy * h / (o.model_height_px * z));
  };
  for (int by = 0; by < guide.bh; ++by) {
    for (int bx = 0; bx < guide.bw; ++bx) {
      float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
      for (int y = by * block; y < std::min(depth_m.rows, (by + 1) * block); ++y) {
        const float* z = depth_m.ptr<float>(y);
        for (int x = bx * block; x < std::min(depth_m.cols, (bx + 1) * block); ++x) {
          if (!(z[x] > 0) || !std::isfinite(z[x])) continue;
          zmin = std::min(zmin, z[x]);
          zmax = std::max(zmax, z[x]);
        }
      }
      const size_t b = static_cast<size_t>(by) * guide.bw + bx;
      if (!(zmin <= zmax)) {
        if (o.holes_all_levels) guide.lo[b] = 0, guide.hi[b] = static_cast<int16_t>(last);
        continue;
      }
      int lo = static_cast<int>(std::floor(level_of(o.person_min_m, zmax)));
      int hi = static_cast<int>(std::ceil(level_of(o.person_max_m, zmin)));
      lo = std::clamp(lo, 0, last);
      hi = std::clamp(hi, 0, last);
      guide.lo[b] = static_cast<int16_t>(std::max(0, lo - o.margin_levels));
      guide.hi[b] = static_cast<int16_t>(std::min(last, hi + o.margin_levels));
    }
  }
  return guide;
}

bool GuideLevel(const LevelGeometry& g, const DepthGuide& guide, int filter_cells, std::vector<uint8_t>* eval,
                CellSpans* spans) {
  eval->assign(static_cast<size_t>(g.rows()) * g.cols(), 0);
  spans->assign(g.out_y, CellSpan{});
  if (g.out_x == 0 || g.out_y == 0) return false;
  // Original-image block ranges covered by interior cell columns and rows.
  auto blocks = [&](int o, double scale, int nb, int* b0, int* b1) {
    const double p0 = (o + 1) * g.cell / scale, p1 = (o + 2) * g.cell / scale;
    *b0 = std::clamp(static_cast<int>(std::floor(p0 / guide.block)), 0, nb - 1);
    *b1 = std::clamp(static_cast<int>(std::ceil(p1 / guide.block)), *b0 + 1, nb);
  };
  std::vector<int> bx0(g.out_x), bx1(g.out_x);
  for (int ox = 0; ox < g.out_x; ++ox) blocks(ox, g.scale_x, guide.bw, &bx0[ox], &bx1[ox]);
  std::vector<CellSpan> rows_eval(g.out_y, CellSpan{g.out_x, 0});
  // Per block: does it need this level?
  std::vector<uint8_t> need(guide.lo.size());
  for (size_t b = 0; b < need.size(); ++b) need[b] = guide.lo[b] <= g.index && g.index <= guide.hi[b];
  bool any = false;
  for (int oy = 0; oy < g.out_y; ++oy) {
    int by0, by1;
    blocks(oy, g.scale_y, guide.bh, &by0, &by1);
    uint8_t* row = eval->data() + static_cast<size_t>(oy + g.pad) * g.cols() + g.pad;
    for (int ox = 0; ox < g.out_x; ++ox) {
      bool hit = false;
      for (int by = by0; by < by1 && !hit; ++by) {
        const uint8_t* n = need.data() + static_cast<size_t>(by) * guide.bw;
        for (int bx = bx0[ox]; bx < bx1[ox]; ++bx) {
          if (n[bx]) {
            hit = true;
            break;
          }
        }
      }
      if (!hit) continue;
      row[ox] = 1;
      any = true;
      rows_eval[oy].begin = std::min(rows_eval[oy].begin, ox);
      rows_eval[oy].end = std::max(rows_eval[oy].end, ox + 1);
    }
  }
  if (!any) return false;
  // Dilate by the filter support, as row bounding intervals (a superset).
  const int d = filter_cells - 1;
  for (int oy = 0; oy < g.out_y; ++oy) {
    CellSpan s{g.out_x, 0};
    for (int k = std::max(0, oy - d); k <= std::min(g.out_y - 1, oy + d); ++k) {
      if (rows_eval[k].empty()) continue;
      s.begin = std::min(s.begin, rows_eval[k].begin - d);
      s.end = std::max(s.end, rows_eval[k].end + d);
    }
    s.begin = std::max(s.begin, 0);
    s.end = std::min(s.end, g.out_x);
    (*spans)[oy] = s.empty() ? CellSpan{} : s;
  }
  return true;
}

}  // namespace orpose::features
