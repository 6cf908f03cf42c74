// The per-frequency-bin matrix product of the FFT scorer (fft_scorer.h):
//   S (P x N) = F (P x K) * W (K x N), single precision, row-major with
//   leading dimensions K (F), N (W) and N (S),
// P <= 32 planes of a batch, K = 2 x feature dims (interleaved complex, 304
// for I-HOG + HDD), N = 2 x templates (120). Eigen, compiled for the
// portable x86-64 baseline (SSE2, no FMA: the project is built once for
// any x86-64), runs it 4 floats wide and packs F anew for every bin — 60 %
// of the scorer's time on the bench. Here, when the CPU has AVX2 and FMA
// (chosen at run time), a register-blocked kernel computes 4 rows x 24
// columns per pass over K, 8 floats wide with fused multiply-adds and no
// packing (F's rows and W's column panel are read in place; the panel,
// 24 x K floats, stays in L1 across the row blocks). With AVX-512 (a full
// 512-bit datapath since AMD Zen 5 and Intel's server cores), 8 rows x 48
// columns, 16 floats wide, the last vector of a panel masked. Elsewhere,
// Eigen.
//
// With AVX2 and AVX-512 every S value is one FMA chain over k in increasing
// order, so the two give the same bits, and a row does not depend on P or
// on the rows beside it; Eigen's order depends on P. The scorer splits bins
// (whole products) over threads, so its results never depend on the thread
// count with any kernel.
#pragma once

#include <string>
#include <vector>

namespace orpose {

void BinProduct(const float* F, const float* W, float* S, int P, int K, int N);

// "avx512", "avx2" or "eigen": the kernel BinProduct runs with on this CPU.
const char* BinProductIsa();
// The kernels this CPU runs, fastest first.
std::vector<std::string> BinProductIsas();
// Forces a kernel for tests and the bench (one of BinProductIsas(); "" =
// the best). Returns false for an unknown or unsupported name.
bool SetBinProductIsa(const std::string& isa);

}  // namespace orpose
