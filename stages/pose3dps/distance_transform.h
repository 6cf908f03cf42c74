// The generalised distance transform (Felzenszwalb & Huttenlocher 2004,
// "Distance transforms of sampled functions"; §3.3.1.1 of the thesis) in the
// max-sum form FMP uses for psi_2D messages (§5.2.1):
//
//   out[p] = max_q  f[q] + lin * u + quad * u^2,   u = q - p - shift,
//
// over q in [0, n), with quad < 0 (a concave deformation). With c = -quad and
// h(q) = -f(q) - lin*q this is -(min_q h(q) + c (q - s)^2 + lin*s) at
// s = p + shift: the lower envelope of parabolas, linear time. The shift is
// the mean displacement (ac_ij or ar_ij, any real number). Entries of f that
// are -inf are states that are not allowed; out is -inf with arg -1 when all
// are. The value is recomputed at the argmax with the direct formula, so it
// is the same expression a brute-force maximisation evaluates.
#pragma once

#include <vector>

namespace orpose {

// 1D: f, out, arg have n entries (f and out may not alias). `arg` may be null.
// `v` and `z` are scratch of n and n + 1 entries.
void Gdt1D(const double* f, int n, double lin, double quad, double shift, double* out, int* arg,
           int* v, double* z);
// The same with `key` (n entries) scratch for the parabolas' heights: each
// height is computed once instead of at every envelope comparison (the
// values compared, and so every decision, are the same).
void Gdt1D(const double* f, int n, double lin, double quad, double shift, double* out, int* arg,
           int* v, double* z, double* key);

// 2D on a rows x cols grid (row-major): the psi_2D message
//   out[p] = max_q f[q] + wc1*uc + wc2*uc^2 + wr1*ur + wr2*ur^2,
//   uc = (col_q - col_p) - ac, ur = (row_q - row_p) - ar,
// separably (columns first, then rows). `arg` (rows*cols, may be null) gets
// the flat index of the maximising q.
struct Gdt2DParams {
  double wc1 = 0, wc2 = -1;  // weights of dc, dc^2 (psi_2D entries 0, 1)
  double wr1 = 0, wr2 = -1;  // weights of dr, dr^2 (entries 2, 3)
  double ac = 0, ar = 0;     // mean displacement (cells)
};
void Gdt2D(const double* f, int rows, int cols, const Gdt2DParams& params, double* out, int* arg);

// Scratch for Gdt2D, grown as needed and reused: a psi_2D message is 9 edges
// x K mixtures of Gdt2D per level, and allocating (and page-faulting) the
// temporaries per call cost more than the transform itself (profiled: 60 %
// of the psi2d time was malloc and page faults).
struct Gdt2DScratch {
  std::vector<int> v, col_arg, line_arg;
  std::vector<double> z, key, tmp, line, line_out;
};
void Gdt2D(const double* f, int rows, int cols, const Gdt2DParams& params, double* out, int* arg,
           Gdt2DScratch* scratch);

// Brute-force references (O(n^2), O((rows*cols)^2)) for the tests; first
// maximiser wins.
void Gdt1DBrute(const double* f, int n, double lin, double quad, double shift, double* out, int* arg);
void Gdt2DBrute(const double* f, int rows, int cols, const Gdt2DParams& params, double* out, int* arg);

}  // namespace orpose
