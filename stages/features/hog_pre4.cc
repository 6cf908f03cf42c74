// ComputeHogReference: ComputeHog as it was before issue #4's second
// round (f017a00), verbatim but for its name, kept so that the tests and
// the benchmark's pre-#4 row (pyramid_reference.cc) hold the optimised
// ComputeHog (hog.cc) to it bit for bit.
#include "stages/features/hog.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "io/status.h"
#include "stages/features/hot_loop.h"

namespace orpose::features {
namespace {

// FMP's unit vectors u_o = (cos, sin)(o * 20 deg), to 4 decimals as in features.cc.
constexpr float kUu[9] = {1.0000f, 0.9397f, 0.7660f, 0.500f, 0.1736f, -0.1736f, -0.5000f, -0.7660f, -0.9397f};
constexpr float kVv[9] = {0.0000f, 0.3420f, 0.6428f, 0.8660f, 0.9848f, 0.9848f, 0.8660f, 0.6428f, 0.3420f};
constexpr float kEps = 0.0001f;
constexpr float kTrunc = 0.2f;

// The strongest plane's gradient along one row: dx, dy, squared magnitude
// (0 where a neighbour is invalid). u*, m*, d*: the plane rows above, at and
// below the pixel row; x in [x0, x1) with 1 <= x0 and x1 <= width - 1.
ORPOSE_HOT_LOOP void GradientRow3(const float* __restrict u0, const float* __restrict m0,
                                  const float* __restrict d0, const float* __restrict u1,
                                  const float* __restrict m1, const float* __restrict d1,
                                  const float* __restrict u2, const float* __restrict m2,
                                  const float* __restrict d2, int x0, int x1, float* __restrict gdx,
                                  float* __restrict gdy, float* __restrict gv) {
  for (int x = x0; x < x1; ++x) {
    float dx = m0[x + 1] - m0[x - 1], dy = d0[x] - u0[x];
    float v = dx * dx + dy * dy;
    const float dx2 = m1[x + 1] - m1[x - 1], dy2 = d1[x] - u1[x];
    const float v2 = dx2 * dx2 + dy2 * dy2;
    const bool p2 = v2 > v;
    v = p2 ? v2 : v;
    dx = p2 ? dx2 : dx;
    dy = p2 ? dy2 : dy;
    const float dx3 = m2[x + 1] - m2[x - 1], dy3 = d2[x] - u2[x];
    const float v3 = dx3 * dx3 + dy3 * dy3;
    const bool p3 = v3 > v;
    v = p3 ? v3 : v;
    dx = p3 ? dx3 : dx;
    dy = p3 ? dy3 : dy;
    const bool ok = v >= 0.0f;  // false for NaN
    gdx[x] = ok ? dx : 0.0f;
    gdy[x] = ok ? dy : 0.0f;
    gv[x] = ok ? v : 0.0f;
  }
}

ORPOSE_HOT_LOOP void GradientRow1(const float* __restrict up, const float* __restrict mid,
                                  const float* __restrict down, int x0, int x1, float* __restrict gdx,
                                  float* __restrict gdy, float* __restrict gv) {
  for (int x = x0; x < x1; ++x) {
    const float dx = mid[x + 1] - mid[x - 1], dy = down[x] - up[x];
    const float v = dx * dx + dy * dy;
    const bool ok = v >= 0.0f;
    gdx[x] = ok ? dx : 0.0f;
    gdy[x] = ok ? dy : 0.0f;
    gv[x] = ok ? v : 0.0f;
  }
}

// Orientation bin and magnitude; the same arithmetic as SnapOrientation.
ORPOSE_HOT_LOOP void SnapRow(const float* __restrict gdx, const float* __restrict gdy, const float* __restrict gv,
                             int x0, int x1, int32_t* __restrict bin, float* __restrict mag) {
  for (int x = x0; x < x1; ++x) {
    const float dx = gdx[x], dy = gdy[x];
    float best = 0.0f;
    int32_t bo = 0;
#pragma GCC unroll 9
    for (int o = 0; o < 9; ++o) {
      // FMP's "if (dot > best) ... else if (-dot > best)", branch-free: after
      // a positive win best = dot > 0 > -dot, so the second test fails.
      const float dot = kUu[o] * dx + kVv[o] * dy, neg = -dot;
      const bool p = dot > best;
      best = p ? dot : best;
      bo = p ? o : bo;
      const bool q = neg > best;
      best = q ? neg : best;
      bo = q ? o + 9 : bo;
    }
    bin[x] = bo;
    mag[x] = std::sqrt(gv[x]);
  }
}

// h0 += w0 * row, h1 += w1 * row, row = 0.
ORPOSE_HOT_LOOP void SpreadRow(float* __restrict row, int n, float w0, float w1, float* __restrict h0,
                               float* __restrict h1) {
  for (int i = 0; i < n; ++i) {
    h0[i] += w0 * row[i];
    h1[i] += w1 * row[i];
    row[i] = 0.0f;
  }
}

// FMP's 27 orientation features of one cell from its histogram and the 4
// block normalisers: element-wise over orientations, so it vectorises.
// Also the 4 texture features (FMP's sums over o in order, so scalar).
ORPOSE_HOT_LOOP void CellFeatures(const float* __restrict h, float n1, float n2, float n3, float n4,
                                  float* __restrict dst) {
  float t[4][18];
  for (int o = 0; o < 18; ++o) {
    const float h1 = std::min(h[o] * n1, kTrunc), h2 = std::min(h[o] * n2, kTrunc);
    const float h3 = std::min(h[o] * n3, kTrunc), h4 = std::min(h[o] * n4, kTrunc);
    dst[o] = 0.5f * (h1 + h2 + h3 + h4);
    t[0][o] = h1, t[1][o] = h2, t[2][o] = h3, t[3][o] = h4;
  }
  for (int k = 0; k < 4; ++k) {
    float sum = 0;
    for (int o = 0; o < 18; ++o) sum += t[k][o];
    dst[27 + k] = 0.2357f * sum;
  }
  for (int o = 0; o < 9; ++o) {
    const float s = h[o] + h[o + 9];
    const float h1 = std::min(s * n1, kTrunc), h2 = std::min(s * n2, kTrunc);
    const float h3 = std::min(s * n3, kTrunc), h4 = std::min(s * n4, kTrunc);
    dst[18 + o] = 0.5f * (h1 + h2 + h3 + h4);
  }
}

struct Buffers {
  std::vector<float> hist, norm, gdx, gdy, gv, mag, wx0, wx1, row;
  std::vector<int32_t> bin, ixp1;
};

}  // namespace

void ComputeHogReference(const std::vector<cv::Mat>& planes, const LevelGeometry& g, const CellSpans& spans,
                const FeatureTarget& out) {
  ORPOSE_CHECK(planes.size() == 1 || planes.size() == 3);
  ORPOSE_CHECK(static_cast<int>(spans.size()) == g.out_y);
  if (g.out_x == 0 || g.out_y == 0) return;
  for (const cv::Mat& p : planes) ORPOSE_CHECK(p.type() == CV_32FC1 && p.cols == g.width && p.rows == g.height);
  const int W = g.width, H = g.height, cell = g.cell;
  const int bx = g.blocks_x, by = g.blocks_y;
  const int vis_x = bx * cell, vis_y = by * cell;
  ORPOSE_CHECK(W >= 3 && H >= 3);

  // Histogram cells each interior row needs (its own and the 2x2 blocks'
  // neighbours): hist column interval per hist row.
  std::vector<CellSpan> hspan(by, CellSpan{bx, 0});
  for (int oy = 0; oy < g.out_y; ++oy) {
    if (spans[oy].empty()) continue;
    for (int hy = oy; hy <= oy + 2; ++hy) {
      hspan[hy].begin = std::min(hspan[hy].begin, spans[oy].begin);
      hspan[hy].end = std::max(hspan[hy].end, spans[oy].end + 2);
    }
  }

  thread_local Buffers b;
  const int hx = bx + 2;  // histogram padded by one cell per side: no bounds checks
  b.hist.assign(static_cast<size_t>(by + 2) * hx * 18, 0.0f);
  b.row.assign(static_cast<size_t>(hx) * 18, 0.0f);
  for (auto* v : {&b.gdx, &b.gdy, &b.gv, &b.mag, &b.wx0, &b.wx1}) GrowTo(v, vis_x);
  GrowTo(&b.bin, vis_x);
  GrowTo(&b.ixp1, vis_x);
  for (int x = 0; x < vis_x; ++x) {
    const double xp = (x + 0.5) / cell - 0.5;
    const int ixp = static_cast<int>(std::floor(xp));
    b.ixp1[x] = ixp + 1;
    b.wx0[x] = static_cast<float>(xp - ixp);
    b.wx1[x] = static_cast<float>(1.0 - (xp - ixp));
  }

  for (int y = 1; y < vis_y - 1; ++y) {
    const double yp = (y + 0.5) / cell - 0.5;
    const int iyp = static_cast<int>(std::floor(yp));
    CellSpan need{bx, 0};
    for (int hy : {iyp, iyp + 1}) {
      if (hy < 0 || hy >= by || hspan[hy].empty()) continue;
      need.begin = std::min(need.begin, hspan[hy].begin);
      need.end = std::max(need.end, hspan[hy].end);
    }
    if (need.empty()) continue;
    // Pixels voting into hist columns [need.begin, need.end): ixp in [begin - 1, end - 1].
    const int xa = std::max<int>(1, std::lower_bound(b.ixp1.begin(), b.ixp1.begin() + vis_x, need.begin) - b.ixp1.begin());
    const int xb = std::min<int>(vis_x - 1, std::lower_bound(b.ixp1.begin(), b.ixp1.begin() + vis_x, need.end + 1) - b.ixp1.begin());
    if (xa >= xb) continue;
    const int ys = std::min(y, H - 2);
    const int xi = std::min(xb, W - 1);  // [xa, xi): x itself; [xi, xb): clamped to W - 2
    const int xc = std::min(xa, W - 2);  // also compute W - 2 when the tail needs it
    if (planes.size() == 3) {
      GradientRow3(planes[0].ptr<float>(ys - 1), planes[0].ptr<float>(ys), planes[0].ptr<float>(ys + 1),
                   planes[1].ptr<float>(ys - 1), planes[1].ptr<float>(ys), planes[1].ptr<float>(ys + 1),
                   planes[2].ptr<float>(ys - 1), planes[2].ptr<float>(ys), planes[2].ptr<float>(ys + 1), xc,
                   std::max(xi, xc + 1), b.gdx.data(), b.gdy.data(), b.gv.data());
    } else {
      GradientRow1(planes[0].ptr<float>(ys - 1), planes[0].ptr<float>(ys), planes[0].ptr<float>(ys + 1), xc,
                   std::max(xi, xc + 1), b.gdx.data(), b.gdy.data(), b.gv.data());
    }
    for (int x = std::max(xi, xa); x < xb; ++x) {
      b.gdx[x] = b.gdx[W - 2];
      b.gdy[x] = b.gdy[W - 2];
      b.gv[x] = b.gv[W - 2];
    }
    SnapRow(b.gdx.data(), b.gdy.data(), b.gv.data(), xa, xb, b.bin.data(), b.mag.data());

    // The bilinear vote is separable: the row's votes with their horizontal
    // weights into one row histogram (2 scattered adds per pixel, not 4),
    // which then goes to the two histogram rows with the vertical weights.
    float* row = b.row.data();
    for (int x = xa; x < xb; ++x) {
      const int c = b.ixp1[x] * 18 + b.bin[x];
      row[c] += b.wx1[x] * b.mag[x];
      row[c + 18] += b.wx0[x] * b.mag[x];
    }
    const int r0 = b.ixp1[xa] * 18, r1 = (b.ixp1[xb - 1] + 2) * 18;
    float* h0 = b.hist.data() + static_cast<size_t>(iyp + 1) * hx * 18;
    SpreadRow(row + r0, r1 - r0, static_cast<float>(1.0 - (yp - iyp)), static_cast<float>(yp - iyp), h0 + r0,
              h0 + static_cast<size_t>(hx) * 18 + r0);
  }

  // Block energy per histogram cell (padded coordinates).
  b.norm.assign(static_cast<size_t>(by + 2) * hx, 0.0f);
  for (int hy = 0; hy < by; ++hy) {
    if (hspan[hy].empty()) continue;
    for (int c = hspan[hy].begin; c < std::min(hspan[hy].end, bx); ++c) {
      const float* h = b.hist.data() + (static_cast<size_t>(hy + 1) * hx + c + 1) * 18;
      float e = 0;
      for (int o = 0; o < 9; ++o) e += (h[o] + h[o + 9]) * (h[o] + h[o + 9]);
      b.norm[static_cast<size_t>(hy + 1) * hx + c + 1] = e;
    }
  }

  for (int oy = 0; oy < g.out_y; ++oy) {
    for (int ox = spans[oy].begin; ox < spans[oy].end; ++ox) {
      // Histogram cell (oy + 1, ox + 1), padded (oy + 2, ox + 2).
      const size_t p = static_cast<size_t>(oy + 2) * hx + ox + 2;
      const float* nm = b.norm.data();
      auto block = [&](size_t q) { return 1.0f / std::sqrt(nm[q] + nm[q + 1] + nm[q + hx] + nm[q + hx + 1] + kEps); };
      const float n1 = block(p), n2 = block(p - hx), n3 = block(p - 1), n4 = block(p - hx - 1);
      const float* src = b.hist.data() + p * 18;
      float* dst = out.Cell(oy, ox);
      CellFeatures(src, n1, n2, n3, n4, dst);
    }
  }
}

}  // namespace orpose::features
