// The pairwise (deformation) features of 3D pictorial structures, §5.2.1 and
// §5.2.4 of the thesis, written exactly as the equations:
//
//   psi_2D    = [dc, dc^2, dr, dr^2]                           (§5.2.1)
//   psi_3D^1  = [dx, dx^2, dy, dy^2, dz, dz^2]                  eq. 5.4
//   psi_3D^2  = [|d3D|, dx, dx^2, dy, dy^2, dz, dz^2]           eq. 5.5
//   psi_3D^3  = [|d3D|, dx, dy, dz]                             eq. 5.6
//   psi_3D^4  = [|d3D|, dc, dc^2, dr, dr^2]                     eq. 5.7
//
// where every displacement is child minus parent minus its mean (the barred
// quantities of the thesis): dc = (c_i - c_j) - ac_ij in cells of the pyramid
// level (columns), dr likewise along rows, dx = (x_i - x_j) - ax_ij in metres
// in the camera frame (x right, y down, z forward), and
// d3D = ||X_i - X_j|| - a_ij (metres). The deformation score of an edge is
// the dot product w_ij^{t_i} . psi (eq. 5.1/5.2); the means and weights are
// those of the child's mixture t_i (FMP: deformation depends on the child type).
//
// EvalPsi is the reference used by the brute-force tests; the dynamic
// programme evaluates the same polynomial in the per-pair form of
// DeformationTerms below (every message path uses that one form, so they
// agree bit for bit; against EvalPsi they agree to rounding).
#pragma once

#include <array>
#include <cmath>
#include <string>

namespace orpose {

enum class PairwiseType { kPsi2D, kPsi3D1, kPsi3D2, kPsi3D3, kPsi3D4 };

// "psi2d", "psi3d_1" ... "psi3d_4" (the model file's `pairwise` field).
const char* PairwiseTypeName(PairwiseType type);
bool ParsePairwiseType(const std::string& name, PairwiseType* type);
// Number of entries of psi (and of the deformation weights): 4, 6, 7, 4, 5.
int PsiDims(PairwiseType type);
// Whether the term needs 3D positions (every type but psi2d). 3D types are
// evaluated on the irregular state space with the neighbourhood map (Alg. 5.1);
// psi2d on the regular grid with the generalised distance transform.
bool IsPsi3D(PairwiseType type);

// The raw (un-centred) displacement of a child state relative to a parent
// state, and the child mixture's means.
struct Displacement {
  double dc = 0, dr = 0;          // cells (columns, rows) of the level
  double dx = 0, dy = 0, dz = 0;  // metres, camera frame
};
struct DisplacementMean {
  double ac = 0, ar = 0;          // ac_ij, ar_ij (cells)
  double ax = 0, ay = 0, az = 0;  // ax_ij, ay_ij, az_ij (metres)
  double length = 0;              // a_ij (metres)
};

using PsiVector = std::array<double, 7>;  // first PsiDims(type) entries used

// psi(l_i, l_j) for the given type (eq. 5.4-5.7).
PsiVector EvalPsi(PairwiseType type, const Displacement& d, const DisplacementMean& m);
// w . psi.
double DeformationScore(PairwiseType type, const double* w, const Displacement& d,
                        const DisplacementMean& m);

// w . psi of one child mixture of a 3D type rearranged for the messages of
// eq. 5.9, which evaluate it for every (child state, parent state, child
// mixture): what depends on the pair only (the raw displacement, its
// squares, the 3D distance) is computed once per pair and shared by the K
// mixtures; what depends on the mixture only is folded into constants here.
// For a quadratic axis term w1 (d - a) + w2 (d - a)^2 = w2 d^2 + (w1 - 2 w2 a) d
// + (w2 a^2 - w1 a), so psi3d_1/2 become c + sum over axes of (l d + q d^2)
// (12 operations per mixture instead of 17). psi3d_4's column and row terms
// depend on the integer cell offsets only and are tabulated per level
// (Column/Row below). Mathematically the same polynomial as EvalPsi; the
// rounding differs from it by a few ulps.
struct DeformationTerms {
  double c = 0;                                     // constant (psi3d_1..3)
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0, z1 = 0, z2 = 0;  // linear and quadratic coefficients of dx, dy, dz
  double w_len = 0, len = 0;                        // w . |d3D - a| (psi3d_2..4)
  double wc1 = 0, wc2 = 0, ac = 0;                  // psi3d_4: column term
  double wr1 = 0, wr2 = 0, ar = 0;                  // psi3d_4: row term

  static DeformationTerms Make(PairwiseType type, const double* w, const DisplacementMean& m);
  // psi3d_4's tabulated terms of an integer offset (the same expression
  // wherever it is evaluated).
  double Column(int dc) const {
    const double u = dc - ac;
    return wc1 * u + wc2 * (u * u);
  }
  double Row(int dr) const {
    const double u = dr - ar;
    return wr1 * u + wr2 * (u * u);
  }
};

// |x| for a double or, lane by lane, a GCC vector of doubles (the SIMD
// kernels of window_messages.cc): one expression for both, so that both
// give the same bits (including the sign of a zero).
template <class V>
__attribute__((always_inline)) inline V AbsValue(V x) {
  return x < V{} ? -x : x;
}

// The deformation of one pair in DeformationTerms form. V is double or a
// SIMD vector of doubles (window_messages.cc): one template, so the scalar
// and vector paths evaluate the same expression in the same order. `dist`
// is ||X_i - X_j||; `col_row` is Column(dc) + Row(dr) (psi3d_4 only).
// Always inlined: the vector instances run inside the kernels' target
// (AVX2, AVX-512) code.
template <int kType, class V>
__attribute__((always_inline)) inline V PairDeformation(const DeformationTerms& t, V dx, V dy, V dz, V dist, V col_row) {
  if constexpr (kType == 1) {  // eq. 5.4
    return ((t.c + (t.x1 * dx + t.x2 * (dx * dx))) + (t.y1 * dy + t.y2 * (dy * dy))) + (t.z1 * dz + t.z2 * (dz * dz));
  } else if constexpr (kType == 2) {  // eq. 5.5
    return t.w_len * AbsValue(dist - t.len) +
           (((t.c + (t.x1 * dx + t.x2 * (dx * dx))) + (t.y1 * dy + t.y2 * (dy * dy))) +
            (t.z1 * dz + t.z2 * (dz * dz)));
  } else if constexpr (kType == 3) {  // eq. 5.6
    return t.w_len * AbsValue(dist - t.len) + (((t.c + t.x1 * dx) + t.y1 * dy) + t.z1 * dz);
  } else {  // psi3d_4, eq. 5.7
    return col_row + t.w_len * AbsValue(dist - t.len);
  }
}

constexpr int PairwiseIndex(PairwiseType type) { return static_cast<int>(type); }  // psi3d_k -> k

}  // namespace orpose
