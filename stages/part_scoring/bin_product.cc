#include "stages/part_scoring/bin_product.h"

#include <Eigen/Core>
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

bool HasAvx2Fma() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#endif

enum class Kernel { kEigen, kAvx2 };

Kernel Best() {
#if ORPOSE_BIN_X86
  static const bool avx2 = HasAvx2Fma();
  if (avx2) return Kernel::kAvx2;
#endif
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
#if ORPOSE_BIN_X86
  if (Current() == Kernel::kAvx2) return BinProductAvx2(F, W, S, P, K, N);
#endif
  BinProductEigen(F, W, S, P, K, N);
}

const char* BinProductIsa() { return Current() == Kernel::kAvx2 ? "avx2" : "eigen"; }

bool SetBinProductIsa(const std::string& isa) {
  if (isa.empty()) Forced() = -1;
  else if (isa == "eigen") Forced() = static_cast<int>(Kernel::kEigen);
  else if (isa == "avx2" && Best() == Kernel::kAvx2) Forced() = static_cast<int>(Kernel::kAvx2);
  else return false;
  return true;
}

}  // namespace orpose
