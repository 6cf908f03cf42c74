// The FFT scorer's per-bin product (bin_product.h): each kernel this CPU
// runs (Eigen, AVX2, AVX-512) against a double-precision product, over the
// shapes a frame gives (P up to a batch of 32 planes, K = 2 x dims, N = 2 x
// templates) and odd ones that leave row and column remainders; AVX2 and
// AVX-512 give the same bits, and with them a row does not depend on how
// many rows are computed with it.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stages/part_scoring/bin_product.h"

namespace orpose {
namespace {

struct Shape {
  int P, K, N;
};

std::vector<float> Random(size_t n, std::mt19937* rng) {
  std::normal_distribution<float> g(0, 1);
  std::vector<float> v(n);
  for (float& x : v) x = g(*rng);
  return v;
}

class BinProductTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!SetBinProductIsa(GetParam())) GTEST_SKIP() << GetParam() << " is not supported on this CPU";
  }
  void TearDown() override { SetBinProductIsa(""); }
};

TEST_P(BinProductTest, EqualsTheDoubleProductToRounding) {
  std::mt19937 rng(5);
  for (const Shape& s : {Shape{32, 304, 120}, Shape{1, 1, 8}, Shape{5, 7, 24}, Shape{7, 13, 13}, Shape{33, 9, 37},
                         Shape{3, 304, 120}, Shape{4, 2, 1}}) {
    const std::vector<float> F = Random(size_t(s.P) * s.K, &rng), W = Random(size_t(s.K) * s.N, &rng);
    std::vector<float> S(size_t(s.P) * s.N, NAN);
    BinProduct(F.data(), W.data(), S.data(), s.P, s.K, s.N);
    for (int p = 0; p < s.P; ++p) {
      for (int n = 0; n < s.N; ++n) {
        double want = 0, mag = 0;
        for (int k = 0; k < s.K; ++k) {
          const double t = double(F[size_t(p) * s.K + k]) * W[size_t(k) * s.N + n];
          want += t, mag += std::fabs(t);
        }
        ASSERT_NEAR(S[size_t(p) * s.N + n], want, 1e-6 * mag + 1e-30)
            << GetParam() << " " << s.P << "x" << s.K << "x" << s.N << " at " << p << "," << n;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, BinProductTest, ::testing::Values("eigen", "avx2", "avx512"));

// The FMA kernels' promise (Eigen's blocking depends on P; the scorer
// splits bins, not rows, over threads, so either is thread-independent).
// Rows in chunks of 1, 3, 6, 9 and the rest, as a split over threads could
// give, cover both kernels' row remainders.
class FmaBinProductTest : public BinProductTest {};

TEST_P(FmaBinProductTest, ARowDoesNotDependOnTheRowsBesideIt) {
  std::mt19937 rng(6);
  const int P = 32, K = 304, N = 120;
  const std::vector<float> F = Random(size_t(P) * K, &rng), W = Random(size_t(K) * N, &rng);
  std::vector<float> all(size_t(P) * N), part(size_t(P) * N);
  BinProduct(F.data(), W.data(), all.data(), P, K, N);
  int p = 0;
  for (int len : {1, 3, 6, 9, 13}) {
    BinProduct(F.data() + size_t(p) * K, W.data(), part.data() + size_t(p) * N, len, K, N);
    p += len;
  }
  ASSERT_EQ(p, P);
  EXPECT_EQ(0, std::memcmp(all.data(), part.data(), sizeof(float) * all.size()));
}

INSTANTIATE_TEST_SUITE_P(Kernels, FmaBinProductTest, ::testing::Values("avx2", "avx512"));

// One FMA chain per value in k order in both: the same bits, on every shape
// (AVX-512's masked last vector against AVX2's 8-column and scalar tails).
TEST(BinProduct, Avx512GivesTheAvx2KernelsBits) {
  if (!SetBinProductIsa("avx512")) GTEST_SKIP() << "this CPU has no AVX-512";
  std::mt19937 rng(7);
  for (const Shape& s : {Shape{32, 304, 120}, Shape{9, 5, 1}, Shape{13, 17, 47}, Shape{8, 304, 49}, Shape{3, 2, 64}}) {
    const std::vector<float> F = Random(size_t(s.P) * s.K, &rng), W = Random(size_t(s.K) * s.N, &rng);
    std::vector<float> a(size_t(s.P) * s.N), b(size_t(s.P) * s.N);
    ASSERT_TRUE(SetBinProductIsa("avx512"));
    BinProduct(F.data(), W.data(), a.data(), s.P, s.K, s.N);
    ASSERT_TRUE(SetBinProductIsa("avx2"));
    BinProduct(F.data(), W.data(), b.data(), s.P, s.K, s.N);
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(float) * a.size())) << s.P << "x" << s.K << "x" << s.N;
  }
  SetBinProductIsa("");
}

TEST(BinProduct, TheBestKernelIsTheDefault) {
  ASSERT_TRUE(SetBinProductIsa(""));
  const std::vector<std::string> isas = BinProductIsas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.back(), "eigen");
  const std::string best = BinProductIsa();
  EXPECT_EQ(best, isas.front());
  EXPECT_FALSE(SetBinProductIsa("avx512-nonexistent"));
  EXPECT_EQ(best, BinProductIsa());
}

}  // namespace
}  // namespace orpose
