#include "stages/features/hdd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "io/status.h"
#include "stages/features/hot_loop.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace orpose::features {
namespace {

constexpr int kMaxEdges = 9;  // 10 levels x 6 bits fit two uint32 counters per pixel
constexpr int kDir[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};  // (dx, dy) of the + tap, Fig. 5.3

// Per pixel of one row of a scale image: the response of one kernel, its
// level (edges padded with +inf to kMaxEdges) and a vote of `weight` added
// to the pixel's 6-bit counter for that level (nothing when the response is
// invalid). Counters hold 5 six-bit fields per uint32, levels 0-4 in `lo`
// and 5-9 in `hi`: 32-bit lanes (8 per AVX2 register, where one uint64
// counter per pixel took 4, and a 64-bit multiply that AVX2 emulates in
// five instructions), at most 63 per field between flushes.
template <bool kFirst>
inline void VoteRowT(const float* __restrict plus, const float* __restrict minus,
                     const float* __restrict inv_centre, int n, const float* __restrict edges, uint32_t weight,
                     uint32_t* __restrict lo, uint32_t* __restrict hi) {
  for (int x = 0; x < n; ++x) {
    const float r = (plus[x] - minus[x]) * inv_centre[x];
    int32_t l = 0;
    for (int i = 0; i < kMaxEdges; ++i) l += r >= edges[i];
    const bool valid = r == r, upper = l >= 5;  // branch-free, so the loop vectorises
    const uint32_t vote = weight << (6 * (upper ? l - 5 : l));
    const uint32_t vl = valid && !upper ? vote : 0u, vh = valid && upper ? vote : 0u;
    lo[x] = kFirst ? vl : lo[x] + vl;
    hi[x] = kFirst ? vh : hi[x] + vh;
  }
}

ORPOSE_HOT_LOOP void VoteRow(const float* plus, const float* minus, const float* inv_centre, int n,
                             const float* edges, uint32_t weight, bool first, uint32_t* lo, uint32_t* hi) {
  if (first) {
    VoteRowT<true>(plus, minus, inv_centre, n, edges, weight, lo, hi);
  } else {
    VoteRowT<false>(plus, minus, inv_centre, n, edges, weight, lo, hi);
  }
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ORPOSE_HDD_AVX2 1
// VoteRow in AVX2 intrinsics, for the same counters. The level by one
// compare with the middle edge e4 and then four with e0..e3 or e5..e8,
// chosen per lane: the edges do not decrease (Check; the +inf padding
// last), so r >= e4 implies r >= e0..e3 and r < e4 implies r < e5..e8, and
// l = 5 [r >= e4] + #{edges of the chosen four <= r} is VoteRowT's count.
// The vote weight << 6 (l mod 5) (vpsllvd, a shift per lane) then goes to
// hi or lo by that first compare. Integer counts and the same float
// compares (>=, false for NaN), so it equals VoteRowT exactly (tested
// against it, features_reference_test.cc).
__attribute__((target("avx2"))) void VoteRowAvx2(const float* __restrict plus, const float* __restrict minus,
                                                 const float* __restrict inv_centre, int n,
                                                 const float* __restrict edges, uint32_t weight, bool first,
                                                 uint32_t* __restrict lo, uint32_t* __restrict hi) {
  static_assert(kMaxEdges == 9, "the split assumes 4 + 1 + 4 edges");
  __m256 e[kMaxEdges];
  for (int i = 0; i < kMaxEdges; ++i) e[i] = _mm256_set1_ps(edges[i]);
  const __m256i w = _mm256_set1_epi32(static_cast<int>(weight)), zero = _mm256_setzero_si256();
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(plus + x), _mm256_loadu_ps(minus + x));
    const __m256 r = _mm256_mul_ps(d, _mm256_loadu_ps(inv_centre + x));
    const __m256 upper = _mm256_cmp_ps(r, e[4], _CMP_GE_OQ);
    __m256i neg = zero;  // -1 per edge <= r among the chosen four
    for (int i = 0; i < 4; ++i) {
      const __m256 edge = _mm256_blendv_ps(e[i], e[5 + i], upper);
      neg = _mm256_add_epi32(neg, _mm256_castps_si256(_mm256_cmp_ps(r, edge, _CMP_GE_OQ)));
    }
    const __m256i wv = _mm256_and_si256(_mm256_castps_si256(_mm256_cmp_ps(r, r, _CMP_EQ_OQ)), w);  // 0 for NaN
    const __m256i n2 = _mm256_add_epi32(neg, neg), n4 = _mm256_add_epi32(n2, n2);
    const __m256i sh = _mm256_sub_epi32(_mm256_sub_epi32(zero, n4), n2);  // 6 (l mod 5)
    const __m256i v = _mm256_sllv_epi32(wv, sh), up = _mm256_castps_si256(upper);
    __m256i vl = _mm256_andnot_si256(up, v), vh = _mm256_and_si256(up, v);
    if (!first) {
      vl = _mm256_add_epi32(vl, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lo + x)));
      vh = _mm256_add_epi32(vh, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(hi + x)));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(lo + x), vl);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(hi + x), vh);
  }
  if (x < n) {
    if (first) {
      VoteRowT<true>(plus + x, minus + x, inv_centre + x, n - x, edges, weight, lo + x, hi + x);
    } else {
      VoteRowT<false>(plus + x, minus + x, inv_centre + x, n - x, edges, weight, lo + x, hi + x);
    }
  }
}

bool& UseAvx2() {
  static bool use = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return use;
}
#endif

void Vote(const float* plus, const float* minus, const float* inv_centre, int n, const float* edges,
          uint32_t weight, bool first, uint32_t* lo, uint32_t* hi) {
#ifdef ORPOSE_HDD_AVX2
  if (UseAvx2()) return VoteRowAvx2(plus, minus, inv_centre, n, edges, weight, first, lo, hi);
#endif
  VoteRow(plus, minus, inv_centre, n, edges, weight, first, lo, hi);
}

struct Buffers {
  std::vector<float> zs, ns, bz, bn;
  std::vector<uint32_t> lo, hi;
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

// Sums of s consecutive column sums, left to right: a compile-time s (the
// default steps' 2 and 3) lets the loop vectorise.
template <int S>
inline void BlockSumsT(const float* __restrict zs, const float* __restrict ns, int w, float* __restrict bz,
                       float* __restrict bn) {
  for (int x = 0; x < w; ++x) {
    float z = zs[x * S], n = ns[x * S];
    for (int j = 1; j < S; ++j) z += zs[x * S + j], n += ns[x * S + j];
    bz[x] = z;
    bn[x] = n;
  }
}

template <int S>
ORPOSE_HOT_LOOP void BlockSums(const float* zs, const float* ns, int w, float* bz, float* bn) {
  BlockSumsT<S>(zs, ns, w, bz, bn);
}

void BlockSumsN(const float* __restrict zs, const float* __restrict ns, int w, int s, float* __restrict bz,
                float* __restrict bn) {
  for (int x = 0; x < w; ++x) {
    float z = zs[x * s], n = ns[x * s];
    for (int j = 1; j < s; ++j) z += zs[x * s + j], n += ns[x * s + j];
    bz[x] = z;
    bn[x] = n;
  }
}

typedef float F32x8 __attribute__((vector_size(32)));
typedef int32_t I32x8 __attribute__((vector_size(32)));

// Block means and their inverses where at least `half` of a block is valid.
// Eight at a time with both divisions done for every block, valid or not:
// GCC would branch around a division that might trap and stay scalar.
ORPOSE_HOT_LOOP void MeanInverseRow(const float* __restrict z, const float* __restrict n, int w, float half,
                                    float* __restrict mean, float* __restrict inv) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const F32x8 nans = F32x8{} + nan, halves = F32x8{} + half;
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    F32x8 zv, nv;
    std::memcpy(&zv, z + x, sizeof zv);
    std::memcpy(&nv, n + x, sizeof nv);
    const I32x8 ok = nv >= halves;
    const F32x8 m = ok ? zv / nv : nans, i = ok ? nv / zv : nans;
    std::memcpy(mean + x, &m, sizeof m);
    std::memcpy(inv + x, &i, sizeof i);
  }
  for (; x < w; ++x) {
    const bool ok = n[x] >= half;
    const float m = z[x] / n[x], i = n[x] / z[x];
    mean[x] = ok ? m : nan;
    inv[x] = ok ? i : nan;
  }
}

// Scale 1: the depth itself where valid, and 1 / depth (one division),
// vectorised as MeanInverseRow.
ORPOSE_HOT_LOOP void DepthInverseRow(const float* __restrict z, int w, float* __restrict mean,
                                     float* __restrict inv) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const F32x8 nans = F32x8{} + nan, infs = F32x8{} + inf, zeros = {}, ones = F32x8{} + 1.0f;
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    F32x8 zv;
    std::memcpy(&zv, z + x, sizeof zv);
    const I32x8 ok = (zv > zeros) & (zv < infs);
    const F32x8 m = ok ? zv : nans, i = ok ? ones / zv : nans;
    std::memcpy(mean + x, &m, sizeof m);
    std::memcpy(inv + x, &i, sizeof i);
  }
  for (; x < w; ++x) {
    const bool ok = (z[x] > 0.0f) & (z[x] < inf);
    const float i = 1.0f / z[x];
    mean[x] = ok ? z[x] : nan;
    inv[x] = ok ? i : nan;
  }
}

// The level counters of one cell row for one kernel and scale: each cell
// sums `cs` columns of packed counters and unpacks its 6-bit fields (the
// default ten levels eight at a time, with GCC vector types).
// CS > 0: the cell width at compile time (the default steps' 6, 3 and 2
// scale pixels), so the column sums unroll; CS = 0: `cs` at run time.
template <int CS>
inline void UnpackCellsT(const uint32_t* __restrict lo, const uint32_t* __restrict hi, int cells, int cs,
                         int levels, bool add, float* out, size_t cell_stride) {
  if (CS > 0) cs = CS;
  const I32x8 shift = {0, 6, 12, 18, 24, 0, 6, 12};
  for (int c = 0; c < cells; ++c, lo += cs, hi += cs, out += cell_stride) {
    uint32_t tl = 0, th = 0;
    for (int x = 0; x < cs; ++x) tl += lo[x], th += hi[x];
    if (levels == 10 && !add) {
      const int32_t a = static_cast<int32_t>(tl), b = static_cast<int32_t>(th);  // 30 bits: positive
      const I32x8 v = {a, a, a, a, a, b, b, b};
      const F32x8 f = __builtin_convertvector((v >> shift) & 63, F32x8);
      std::memcpy(out, &f, sizeof f);
      out[8] = static_cast<float>((b >> 18) & 63);
      out[9] = static_cast<float>((b >> 24) & 63);
      continue;
    }
    for (int l = 0; l < levels; ++l) {
      const uint32_t t = l < 5 ? tl >> (6 * l) : th >> (6 * (l - 5));
      const float votes = static_cast<float>(static_cast<int>(t & 63));
      out[l] = add ? out[l] + votes : votes;
    }
  }
}

ORPOSE_HOT_LOOP void UnpackCells(const uint32_t* lo, const uint32_t* hi, int cells, int cs, int levels, bool add,
                                 float* out, size_t cell_stride) {
  switch (cs) {
    case 6: return UnpackCellsT<6>(lo, hi, cells, cs, levels, add, out, cell_stride);
    case 3: return UnpackCellsT<3>(lo, hi, cells, cs, levels, add, out, cell_stride);
    case 2: return UnpackCellsT<2>(lo, hi, cells, cs, levels, add, out, cell_stride);
    default: return UnpackCellsT<0>(lo, hi, cells, cs, levels, add, out, cell_stride);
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
    if (s == 2) {
      BlockSums<2>(zs, ns, out->w, bz, bn);
    } else if (s == 3) {
      BlockSums<3>(zs, ns, out->w, bz, bn);
    } else {
      BlockSumsN(zs, ns, out->w, s, bz, bn);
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

}  // namespace

bool SetHddAvx2(bool enable) {
#ifdef ORPOSE_HDD_AVX2
  const bool was = UseAvx2();
  UseAvx2() = enable && (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return was;
#else
  (void)enable;
  return false;
#endif
}

void L2Hys(float* v, int n, float clip) {
  const float s = SumSquares(v, n);
  if (!(s > 0)) return;
  ScaleClip(v, n, 1.0f / std::sqrt(s), clip);
  ScaleClip(v, n, 1.0f / std::sqrt(SumSquares(v, n)), std::numeric_limits<float>::infinity());
}

bool HddParams::Check(int cell, std::string* why) const {
  if (steps.empty() || edges.empty() || static_cast<int>(edges.size()) > kMaxEdges) {
    *why = "hdd needs at least one step and 1 to 9 edges";
    return false;
  }
  for (size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] < 1 || cell % steps[i] != 0 || (i > 0 && steps[i] <= steps[i - 1]) || cell * steps[i] > 63) {
      *why = "hdd_steps must increase and divide cell_size (" + std::to_string(cell) +
             ") so that scale pixels tile the cells, e.g. [1, 2, 3] for 6";
      return false;
    }
  }
  for (size_t i = 1; i < edges.size(); ++i) {
    if (!(edges[i - 1] < edges[i])) {
      *why = "hdd_edges must increase";
      return false;
    }
  }
  return true;
}

void ComputeHdd(const cv::Mat& depth_m, const LevelGeometry& g, const HddParams& p, const CellSpans& spans,
                const FeatureTarget& out) {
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
        const uint32_t weight = static_cast<uint32_t>(s * s);
        const int x0 = (sp.begin + 1) * cs, n = (sp.end - sp.begin) * cs, y0 = (oy + 1) * cs;
        const int dx = kDir[k][0], dy = kDir[k][1];
        const int rows_per_flush = std::min(cs, 63 / (cell * s));  // >= 1 by Check
        uint32_t* lo = GrowTo(&b.lo, n);
        uint32_t* hi = GrowTo(&b.hi, n);
        const int base = (k * S + u) * L;
        for (int r0 = 0; r0 < cs; r0 += rows_per_flush) {
          for (int r = r0; r < std::min(cs, r0 + rows_per_flush); ++r) {
            const int y = y0 + r;
            Vote(im.Row(im.mean, y + dy) + x0 + dx, im.Row(im.mean, y - dy) + x0 - dx, im.Row(im.inv, y) + x0, n,
                 edges, weight, r == r0, lo, hi);
          }
          // Counts go straight into the output cells, normalised below.
          UnpackCells(lo, hi, sp.end - sp.begin, cs, L, r0 > 0, out.Cell(oy, sp.begin) + base,
                      static_cast<size_t>(out.dims));
        }
      }
    }
    for (int ox = sp.begin; ox < sp.end; ++ox) L2Hys(out.Cell(oy, ox), dims, static_cast<float>(p.clip));
  }
}

}  // namespace orpose::features
