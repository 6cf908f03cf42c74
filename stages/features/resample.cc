#include "stages/features/resample.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <vector>

#include "io/status.h"
#include "stages/features/hot_loop.h"

namespace orpose::features {
namespace {

// Per output index: the first input index and `taps` weights (zero-padded),
// normalised to sum to one over the part of the footprint inside the input.
struct AxisWeights {
  int taps = 0;
  std::vector<int> first;
  std::vector<float> w;  // out * taps
  // taps == 3: the outputs whose third weight is not 0 (a footprint over 3
  // input pixels; most span 2 when the step is below ~1.5, and exact
  // halving always ends on a zero).
  std::vector<int> third;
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
    if (a.taps == 3 && a.w[static_cast<size_t>(j) * 3 + 2] != 0.0f) a.third.push_back(j);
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
inline void VectorTaps(const float* __restrict t, const int* __restrict first, const float* __restrict w, int stride,
                       int taps, int n, float* __restrict o) {
  static_assert(sizeof(V) == C * sizeof(float), "one vector per pixel");
  for (int j = 0; j < n; ++j) {
    const float* s = t + static_cast<size_t>(first[j]) * C;
    const float* wj = w + static_cast<size_t>(j) * stride;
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

ORPOSE_HOT_LOOP void Taps8(const float* t, const int* first, const float* w, int stride, int taps, int n, float* o) {
  VectorTaps<V8, 8>(t, first, w, stride, taps, n, o);
}

// C = 2: 4 output pixels per 8-float register (a 2-float vector per pixel
// leaves three quarters of an AVX register idle), their taps'
// pixels and weights gathered lane by lane; each lane still computes
// w[0] x[0] + w[1] x[1] + ... in order, so results equal VectorTaps'.
template <class V, int C>
inline void WideTaps(const float* __restrict t, const int* __restrict first, const float* __restrict w, int stride,
                     int taps, int n, float* __restrict o) {
  constexpr int P = 8 / C;
  int j = 0;
  for (; j + P <= n; j += P) {
    V8 acc = {};
    for (int k = 0; k < taps; ++k) {
      float xs[8], ws[8];
      for (int p = 0; p < P; ++p) {
        std::memcpy(xs + p * C, t + static_cast<size_t>(first[j + p] + k) * C, C * sizeof(float));
        for (int c = 0; c < C; ++c) ws[p * C + c] = w[static_cast<size_t>(j + p) * stride + k];
      }
      V8 x, wv;
      std::memcpy(&x, xs, sizeof x);
      std::memcpy(&wv, ws, sizeof wv);
      acc = k == 0 ? wv * x : acc + wv * x;
    }
    std::memcpy(o + static_cast<size_t>(j) * C, &acc, sizeof acc);
  }
  VectorTaps<V, C>(t, first + j, w + static_cast<size_t>(j) * stride, stride, taps, n - j,
                   o + static_cast<size_t>(j) * C);
}

ORPOSE_HOT_LOOP void Taps2(const float* t, const int* first, const float* w, int stride, int taps, int n, float* o) {
  WideTaps<V2, 2>(t, first, w, stride, taps, n, o);
}

// (The wide form measured slower for C = 4: GCC assembles the two pixels
// through the stack.)
ORPOSE_HOT_LOOP void Taps4(const float* t, const int* first, const float* w, int stride, int taps, int n, float* o) {
  VectorTaps<V4, 4>(t, first, w, stride, taps, n, o);
}

// The third tap of the listed outputs, after a 2-tap pass: o += w2 * x2,
// the last step of the 3-tap sum, so the result is the same float.
template <class V, int C>
void ThirdTap(const float* __restrict t, const int* __restrict first, const float* __restrict w,
              const int* __restrict list, int m, float* __restrict o) {
  for (int i = 0; i < m; ++i) {
    const int j = list[i];
    V x, acc;
    std::memcpy(&x, t + static_cast<size_t>(first[j] + 2) * C, sizeof x);
    std::memcpy(&acc, o + static_cast<size_t>(j) * C, sizeof acc);
    acc += w[static_cast<size_t>(j) * 3 + 2] * x;
    std::memcpy(o + static_cast<size_t>(j) * C, &acc, sizeof acc);
  }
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

}  // namespace

void AreaResize(const cv::Mat& src, cv::Size size, cv::Mat* dst, bool finite_nonnegative) {
  ORPOSE_CHECK(src.depth() == CV_32F && !src.empty() && dst != &src);
  if (size == src.size()) {
    dst->create(size, src.type());
    src.copyTo(*dst);
    return;
  }
  AreaResize([&](int y) { return src.ptr<float>(y); }, src.size(), src.channels(), size, dst, nullptr,
             finite_nonnegative);
}

void AreaResize(const RowSource& row, cv::Size src_size, int C, cv::Size size, cv::Mat* dst, const RowSink& sink,
                bool finite_nonnegative) {
  ORPOSE_CHECK((C == 1 || C == 2 || C == 4 || C == 8) && src_size.width > 0 && src_size.height > 0);
  ORPOSE_CHECK(size.width >= 1 && size.height >= 1 && size.width <= src_size.width && size.height <= src_size.height);
  ORPOSE_CHECK(size != src_size);
  dst->create(size, CV_32FC(C));  // a no-op when the caller's buffer has the size already
  ORPOSE_CHECK(static_cast<double>(src_size.width) / size.width < 63 &&
               static_cast<double>(src_size.height) / size.height < 63);
  const AxisWeights ax = MakeAxis(src_size.width, size.width);
  const AxisWeights ay = MakeAxis(src_size.height, size.height);
  // A zero third weight adds w * x = +0 to a sum that is not -0 when the
  // values are finite and >= 0: skipping it leaves the sum unchanged.
  // Worth it (a second pass over the rest) when at most half need it.
  const bool two_taps = finite_nonnegative && ax.taps == 3 && (C == 2 || C == 4 || C == 8) &&
                        2 * ax.third.size() <= static_cast<size_t>(size.width);
  const int taps = two_taps ? 2 : ax.taps, m = static_cast<int>(ax.third.size());
  thread_local std::vector<float> tmp;
  const int n = src_size.width * C;
  float* t = GrowTo(&tmp, n);
  for (int i = 0; i < size.height; ++i) {
    const float* wy = &ay.w[static_cast<size_t>(i) * ay.taps];
    const int f = ay.first[i];
    // At most three consecutive rows are held at once (RowSource's contract).
    if (ay.taps == 3 && wy[1] != 0.0f && wy[2] != 0.0f) {
      const float* r0 = row(f);
      const float* r1 = row(f + 1);
      const float* r2 = row(f + 2);
      WeightedRow3(r0, r1, r2, wy[0], wy[1], wy[2], n, t);
    } else if (wy[1] != 0.0f && (ay.taps == 2 || (ay.taps == 3 && wy[2] == 0.0f))) {
      const float* r0 = row(f);
      const float* r1 = row(f + 1);
      WeightedRow2(r0, r1, wy[0], wy[1], n, t);
    } else {
      WeightedRow(row(f), wy[0], n, true, t);
      for (int k = 1; k < ay.taps; ++k) {
        if (wy[k] != 0.0f) WeightedRow(row(f + k), wy[k], n, false, t);
      }
    }
    float* o = dst->ptr<float>(i);
    if (C == 8) {
      Taps8(t, ax.first.data(), ax.w.data(), ax.taps, taps, size.width, o);
      if (two_taps) ThirdTap<V8, 8>(t, ax.first.data(), ax.w.data(), ax.third.data(), m, o);
    } else if (C == 4) {
      Taps4(t, ax.first.data(), ax.w.data(), ax.taps, taps, size.width, o);
      if (two_taps) ThirdTap<V4, 4>(t, ax.first.data(), ax.w.data(), ax.third.data(), m, o);
    } else if (C == 2) {
      Taps2(t, ax.first.data(), ax.w.data(), ax.taps, taps, size.width, o);
      if (two_taps) ThirdTap<V2, 2>(t, ax.first.data(), ax.w.data(), ax.third.data(), m, o);
    } else {
      TapsScalar(t, ax.first.data(), ax.w.data(), ax.taps, C, size.width, o);
    }
    if (sink) sink(i, o);
  }
}

}  // namespace orpose::features
