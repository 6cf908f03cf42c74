// ComputeHddReference: ComputeHdd as it was before issue #4 (64-bit packed
// vote counters, one kernel per pass), kept verbatim so that the tests and
// the benchmark hold the optimised ComputeHdd to it: same ops per value, so
// the two agree bit for bit.
#include "stages/features/hdd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "io/status.h"
#include "stages/features/hot_loop.h"

namespace orpose::features {
namespace {

constexpr int kMaxEdges = 9;  // 10 levels x 6 bits fit one uint64 per pixel
constexpr int kDir[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};  // (dx, dy) of the + tap, Fig. 5.3

// Per pixel of one row of a scale image: the response of one kernel, its
// level (edges padded with +inf to kMaxEdges) and a vote of `weight` added
// to the pixel's 6-bit counter for that level (nothing when the response is
// invalid). Counters hold 10 six-bit fields: at most 63 between flushes.
ORPOSE_HOT_LOOP void VoteRow(const float* __restrict plus, const float* __restrict minus,
                             const float* __restrict inv_centre, int n, const float* __restrict edges,
                             uint64_t weight, bool first, uint64_t* __restrict acc) {
  for (int x = 0; x < n; ++x) {
    const float r = (plus[x] - minus[x]) * inv_centre[x];
    int l = 0;
    for (int i = 0; i < kMaxEdges; ++i) l += r >= edges[i];
    const uint64_t valid = r == r;  // branch-free, so the loop vectorises
    const uint64_t vote = (weight << (6 * l)) * valid;
    acc[x] = first ? vote : acc[x] + vote;
  }
}

struct Buffers {
  std::vector<float> zs, ns, bz, bn;
  std::vector<uint64_t> acc;
};

// Column sums of `rows` rows of depth (value where it is a depth, i.e.
// finite and > 0) and of validity.
ORPOSE_HOT_LOOP void ColumnSums(const float* z, size_t stride, int rows, int n, float* __restrict zs,
                                float* __restrict ns) {
  const float inf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < rows; ++r) {
    const float* row = z + r * stride;
    for (int x = 0; x < n; ++x) {
      const bool ok = (row[x] > 0.0f) & (row[x] < inf);  // false for NaN
      const float zv = ok ? row[x] : 0.0f, nv = ok ? 1.0f : 0.0f;
      zs[x] = r == 0 ? zv : zs[x] + zv;
      ns[x] = r == 0 ? nv : ns[x] + nv;
    }
  }
}

// Block means and their inverses where at least `half` of a block is valid.
ORPOSE_HOT_LOOP void MeanInverseRow(const float* __restrict z, const float* __restrict n, int w, float half,
                                    float* __restrict mean, float* __restrict inv) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int x = 0; x < w; ++x) {
    const bool ok = n[x] >= half;
    const float m = z[x] / n[x], i = n[x] / z[x];
    mean[x] = ok ? m : nan;
    inv[x] = ok ? i : nan;
  }
}

// Scale 1: the depth itself where valid, and 1 / depth (one division).
ORPOSE_HOT_LOOP void DepthInverseRow(const float* __restrict z, int w, float* __restrict mean,
                                     float* __restrict inv) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int x = 0; x < w; ++x) {
    const bool ok = (z[x] > 0.0f) & (z[x] < inf);
    const float i = 1.0f / z[x];
    mean[x] = ok ? z[x] : nan;
    inv[x] = ok ? i : nan;
  }
}

// The level counters of one cell row for one kernel and scale: each cell
// sums `cs` columns of packed counters and unpacks its 6-bit fields (the
// default ten levels four at a time, with GCC vector types).
typedef uint64_t U64x4 __attribute__((vector_size(32)));
typedef int32_t I32x4 __attribute__((vector_size(16)));
typedef float F32x4 __attribute__((vector_size(16)));

ORPOSE_HOT_LOOP void UnpackCells(const uint64_t* __restrict acc, int cells, int cs, int levels, bool add,
                                 float* out, size_t cell_stride) {
  const U64x4 mask = {63, 63, 63, 63};
  const U64x4 s0 = {0, 6, 12, 18}, s1 = {24, 30, 36, 42}, s2 = {48, 54, 54, 54};
  for (int c = 0; c < cells; ++c, acc += cs, out += cell_stride) {
    uint64_t t = 0;
    for (int x = 0; x < cs; ++x) t += acc[x];
    if (levels == 10 && !add) {
      const U64x4 v = {t, t, t, t};
      const F32x4 a = __builtin_convertvector(__builtin_convertvector((v >> s0) & mask, I32x4), F32x4);
      const F32x4 b = __builtin_convertvector(__builtin_convertvector((v >> s1) & mask, I32x4), F32x4);
      const F32x4 d = __builtin_convertvector(__builtin_convertvector((v >> s2) & mask, I32x4), F32x4);
      std::memcpy(out, &a, sizeof a);
      std::memcpy(out + 4, &b, sizeof b);
      std::memcpy(out + 8, &d, 2 * sizeof(float));
      continue;
    }
    for (int l = 0; l < levels; ++l) {
      const float votes = static_cast<float>(static_cast<int>((t >> (6 * l)) & 63));
      out[l] = add ? out[l] + votes : votes;
    }
  }
}

// The depth image at scale s (§5.2.3: "the depth image ... for scale u"):
// block means over s x s pixels of the valid depths, invalid (NaN) when
// less than half of the block is valid, as the pyramid does. Stored with a
// one-pixel NaN border, so taps beyond the image are invalid; `inv` = 1 /
// mean (as count / sum), shared by the 4 kernels.
struct ScaleImage {
  int w = 0, h = 0, stride = 0;
  std::vector<float> mean, inv;
  const float* Row(const std::vector<float>& v, int y) const { return v.data() + static_cast<size_t>(y + 1) * stride + 1; }
};

void BuildScale(const cv::Mat& depth, int s, Buffers* b, ScaleImage* out) {
  out->w = depth.cols / s;
  out->h = depth.rows / s;
  out->stride = out->w + 2;
  // Every interior pixel is written below; only the border is set here.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const size_t total = static_cast<size_t>(out->stride) * (out->h + 2);
  for (std::vector<float>* v : {&out->mean, &out->inv}) {
    float* d = GrowTo(v, total);
    std::fill(d, d + out->stride, nan);
    std::fill(d + total - out->stride, d + total, nan);
    for (int y = 1; y <= out->h; ++y) d[static_cast<size_t>(y) * out->stride] = d[static_cast<size_t>(y) * out->stride + out->w + 1] = nan;
  }
  float* zs = GrowTo(&b->zs, depth.cols);
  float* ns = GrowTo(&b->ns, depth.cols);
  float* bz = GrowTo(&b->bz, out->w);
  float* bn = GrowTo(&b->bn, out->w);
  for (int y = 0; y < out->h; ++y) {
    const size_t at = static_cast<size_t>(y + 1) * out->stride + 1;
    if (s == 1) {
      DepthInverseRow(depth.ptr<float>(y), out->w, out->mean.data() + at, out->inv.data() + at);
      continue;
    }
    ColumnSums(depth.ptr<float>(y * s), depth.step1(), s, out->w * s, zs, ns);
    for (int x = 0; x < out->w; ++x) {
      float z = zs[x * s], n = ns[x * s];
      for (int j = 1; j < s; ++j) z += zs[x * s + j], n += ns[x * s + j];
      bz[x] = z;
      bn[x] = n;
    }
    MeanInverseRow(bz, bn, out->w, 0.5f * s * s, out->mean.data() + at, out->inv.data() + at);
  }
}

// Sum of squares in 8 fixed lanes: vectorises, and stays deterministic.
ORPOSE_HOT_LOOP float SumSquares(const float* __restrict v, int n) {
  float lanes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) lanes[k] += v[i + k] * v[i + k];
  float s = 0;
  for (; i < n; ++i) s += v[i] * v[i];
  for (int k = 0; k < 8; ++k) s += lanes[k];
  return s;
}

ORPOSE_HOT_LOOP void ScaleClip(float* __restrict v, int n, float scale, float clip) {
  for (int i = 0; i < n; ++i) {
    const float x = v[i] * scale;
    v[i] = x < clip ? x : clip;
  }
}

void L2HysRef(float* v, int n, float clip) {
  const float s = SumSquares(v, n);
  if (!(s > 0)) return;
  ScaleClip(v, n, 1.0f / std::sqrt(s), clip);
  ScaleClip(v, n, 1.0f / std::sqrt(SumSquares(v, n)), std::numeric_limits<float>::infinity());
}

}  // namespace

void ComputeHddReference(const cv::Mat& depth_m, const LevelGeometry& g, const HddParams& p,
                         const CellSpans& spans, const FeatureTarget& out) {
  std::string why;
  ORPOSE_CHECK(p.Check(g.cell, &why));
  ORPOSE_CHECK(depth_m.type() == CV_32FC1 && depth_m.cols == g.width && depth_m.rows == g.height);
  ORPOSE_CHECK(static_cast<int>(spans.size()) == g.out_y);
  if (g.out_x == 0 || g.out_y == 0) return;
  const int cell = g.cell, S = static_cast<int>(p.steps.size()), L = p.levels(), dims = p.dims();
  float edges[kMaxEdges];
  for (int i = 0; i < kMaxEdges; ++i)
    edges[i] = i < static_cast<int>(p.edges.size()) ? static_cast<float>(p.edges[i])
                                                    : std::numeric_limits<float>::infinity();
  thread_local Buffers b;
  thread_local std::vector<ScaleImage> scales;
  scales.resize(S);
  for (int u = 0; u < S; ++u) BuildScale(depth_m, p.steps[u], &b, &scales[u]);

  for (int oy = 0; oy < g.out_y; ++oy) {
    const CellSpan sp = spans[oy];
    if (sp.empty()) continue;
    for (int k = 0; k < 4; ++k) {
      for (int u = 0; u < S; ++u) {
        const int s = p.steps[u], cs = cell / s;  // scale pixels per cell side
        const ScaleImage& im = scales[u];
        // Each scale pixel stands for s^2 pixels, so every scale puts the
        // same mass (cell^2 votes) into a cell; cs rows of cs * s^2 votes
        // per counter field fit 6 bits while cell * s <= 63 (Check).
        const uint64_t weight = static_cast<uint64_t>(s) * s;
        const int x0 = (sp.begin + 1) * cs, n = (sp.end - sp.begin) * cs, y0 = (oy + 1) * cs;
        const int dx = kDir[k][0], dy = kDir[k][1];
        const int rows_per_flush = std::min(cs, 63 / (cell * s));  // >= 1 by Check
        uint64_t* acc = GrowTo(&b.acc, n);
        const int base = (k * S + u) * L;
        for (int r0 = 0; r0 < cs; r0 += rows_per_flush) {
          for (int r = r0; r < std::min(cs, r0 + rows_per_flush); ++r) {
            const int y = y0 + r;
            VoteRow(im.Row(im.mean, y + dy) + x0 + dx, im.Row(im.mean, y - dy) + x0 - dx, im.Row(im.inv, y) + x0, n,
                    edges, weight, r == r0, acc);
          }
          // Counts go straight into the output cells, normalised below.
          UnpackCells(acc, sp.end - sp.begin, cs, L, r0 > 0, out.Cell(oy, sp.begin) + base,
                      static_cast<size_t>(out.dims));
        }
      }
    }
    for (int ox = sp.begin; ox < sp.end; ++ox) L2HysRef(out.Cell(oy, ox), dims, static_cast<float>(p.clip));
  }
}

}  // namespace orpose::features
