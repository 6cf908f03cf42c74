#include "stages/part_scoring/bin_product.h"

#include <Eigen/Core>
#include <algorithm>
#include <atomic>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define ORPOSE_BIN_X86 1
#endif

namespace orpose {
namespace {

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMap = Eigen::Map<RowMat, 0, Eigen::OuterStride<>>;
using ConstRowMap = Eigen::Map<const RowMat, 0, Eigen::OuterStride<>>;

void BinProductEigen(const float* F, const float* W, float* S, int P, int K, int N) {
  ConstRowMap f(F, P, K, Eigen::OuterStride<>(K));
  ConstRowMap w(W, K, N, Eigen::OuterStride<>(N));
  RowMap s(S, P, N, Eigen::OuterStride<>(N));
  s.noalias() = f * w;
}

#if ORPOSE_BIN_X86
// R rows x C vectors of 8 columns: R x C accumulators, C loads of W's row k
// and R broadcasts of F per k (R = 4, C = 3: 12 + 3 + 1 of the 16 ymm).
template <int R, int C>
__attribute__((target("avx2,fma"), always_inline)) inline void Block(const float* F, const float* W, float* S, int K,
                                                                     int N) {
  __m256 acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = _mm256_setzero_ps();
  for (int k = 0; k < K; ++k) {
    __m256 w[C];
    for (int c = 0; c < C; ++c) w[c] = _mm256_loadu_ps(W + static_cast<size_t>(k) * N + 8 * c);
    for (int r = 0; r < R; ++r) {
      const __m256 f = _mm256_broadcast_ss(F + static_cast<size_t>(r) * K + k);
      for (int c = 0; c < C; ++c) acc[r][c] = _mm256_fmadd_ps(f, w[c], acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) _mm256_storeu_ps(S + static_cast<size_t>(r) * N + 8 * c, acc[r][c]);
}

// The rows of one column panel of C vectors, 4 at a time, then the rest.
template <int C>
__attribute__((target("avx2,fma"), always_inline)) inline void Panel(const float* F, const float* W, float* S, int P,
                                                                     int K, int N) {
  int p = 0;
  for (; p + 4 <= P; p += 4) Block<4, C>(F + static_cast<size_t>(p) * K, W, S + static_cast<size_t>(p) * N, K, N);
  for (; p < P; ++p) Block<1, C>(F + static_cast<size_t>(p) * K, W, S + static_cast<size_t>(p) * N, K, N);
}

__attribute__((target("avx2,fma"))) void BinProductAvx2(const float* F, const float* W, float* S, int P, int K,
                                                        int N) {
  int j = 0;
  for (; j + 24 <= N; j += 24) Panel<3>(F, W + j, S + j, P, K, N);
  for (; j + 8 <= N; j += 8) Panel<1>(F, W + j, S + j, P, K, N);
  // Columns left over (N not a multiple of 8): one FMA chain per value, in k order.
  for (; j < N; ++j) {
    for (int p = 0; p < P; ++p) {
      float a = 0;
      for (int k = 0; k < K; ++k) a = __builtin_fmaf(F[static_cast<size_t>(p) * K + k], W[static_cast<size_t>(k) * N + j], a);
      S[static_cast<size_t>(p) * N + j] = a;
    }
  }
}

// AVX-512: R rows x C vectors of 16 columns, the last vector masked to the
// columns left (so any N runs without a scalar tail); R = 8, C = 3: 24
// accumulators + 3 loads + 1 broadcast of the 32 zmm. The same FMA chain
// per value as the AVX2 kernel (zero, then k in increasing order): its
// results equal the AVX2 kernel's bit for bit.
template <int R, int C>
__attribute__((target("avx512f"), always_inline)) inline void Block512(const float* F, const float* W, float* S, int K,
                                                                        int N, __mmask16 last) {
  __m512 acc[R][C];
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) acc[r][c] = _mm512_setzero_ps();
  for (int k = 0; k < K; ++k) {
    const float* w_row = W + static_cast<size_t>(k) * N;
    __m512 w[C];
    for (int c = 0; c + 1 < C; ++c) w[c] = _mm512_loadu_ps(w_row + 16 * c);
    w[C - 1] = _mm512_maskz_loadu_ps(last, w_row + 16 * (C - 1));
    for (int r = 0; r < R; ++r) {
      const __m512 f = _mm512_set1_ps(F[static_cast<size_t>(r) * K + k]);
      for (int c = 0; c < C; ++c) acc[r][c] = _mm512_fmadd_ps(f, w[c], acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r) {
    float* s_row = S + static_cast<size_t>(r) * N;
    for (int c = 0; c + 1 < C; ++c) _mm512_storeu_ps(s_row + 16 * c, acc[r][c]);
    _mm512_mask_storeu_ps(s_row + 16 * (C - 1), last, acc[r][C - 1]);
  }
}

template <int C>
__attribute__((target("avx512f"), always_inline)) inline void Panel512(const float* F, const float* W, float* S, int P,
                                                                        int K, int N, __mmask16 last) {
  int p = 0;
  for (; p + 8 <= P; p += 8) Block512<8, C>(F + static_cast<size_t>(p) * K, W, S + static_cast<size_t>(p) * N, K, N, last);
  for (; p + 4 <= P; p += 4) Block512<4, C>(F + static_cast<size_t>(p) * K, W, S + static_cast<size_t>(p) * N, K, N, last);
  for (; p < P; ++p) Block512<1, C>(F + static_cast<size_t>(p) * K, W, S + static_cast<size_t>(p) * N, K, N, last);
}

__attribute__((target("avx512f"))) void BinProductAvx512(const float* F, const float* W, float* S, int P, int K,
                                                          int N) {
  for (int j = 0; j < N; j += 48) {
    const int left = std::min(N - j, 48), vectors = (left + 15) / 16;
    const __mmask16 last = static_cast<__mmask16>((1u << (left - 16 * (vectors - 1))) - 1u);
    if (vectors == 3) Panel512<3>(F, W + j, S + j, P, K, N, last);
    else if (vectors == 2) Panel512<2>(F, W + j, S + j, P, K, N, last);
    else Panel512<1>(F, W + j, S + j, P, K, N, last);
  }
}

bool HasAvx2Fma() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

bool HasAvx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f");
}
#endif

enum class Kernel { kEigen, kAvx2, kAvx512 };

const char* Name(Kernel k) {
  switch (k) {
    case Kernel::kAvx512: return "avx512";
    case Kernel::kAvx2: return "avx2";
    case Kernel::kEigen: break;
  }
  return "eigen";
}

bool Supported(Kernel k) {
  switch (k) {
    case Kernel::kEigen: return true;
#if ORPOSE_BIN_X86
    case Kernel::kAvx2: {
      static const bool avx2 = HasAvx2Fma();
      return avx2;
    }
    case Kernel::kAvx512: {
      static const bool avx512 = HasAvx512();
      return avx512;
    }
#endif
    default: return false;
  }
}

Kernel Best() {
  for (Kernel k : {Kernel::kAvx512, Kernel::kAvx2}) {
    if (Supported(k)) return k;
  }
  return Kernel::kEigen;
}

std::atomic<int>& Forced() {  // -1: the best
  static std::atomic<int> k{-1};
  return k;
}

Kernel Current() {
  const int f = Forced().load(std::memory_order_relaxed);
  return f < 0 ? Best() : static_cast<Kernel>(f);
}

}  // namespace

void BinProduct(const float* F, const float* W, float* S, int P, int K, int N) {
  switch (Current()) {
#if ORPOSE_BIN_X86
    case Kernel::kAvx512: return BinProductAvx512(F, W, S, P, K, N);
    case Kernel::kAvx2: return BinProductAvx2(F, W, S, P, K, N);
#endif
    default: return BinProductEigen(F, W, S, P, K, N);
  }
}

const char* BinProductIsa() { return Name(Current()); }

std::vector<std::string> BinProductIsas() {
  std::vector<std::string> out;
  for (Kernel k : {Kernel::kAvx512, Kernel::kAvx2, Kernel::kEigen}) {
    if (Supported(k)) out.push_back(Name(k));
  }
  return out;
}

bool SetBinProductIsa(const std::string& isa) {
  if (isa.empty()) {
    Forced() = -1;
    return true;
  }
  for (Kernel k : {Kernel::kAvx512, Kernel::kAvx2, Kernel::kEigen}) {
    if (isa == Name(k) && Supported(k)) {
      Forced() = static_cast<int>(k);
      return true;
    }
  }
  return false;
}

}  // namespace orpose
