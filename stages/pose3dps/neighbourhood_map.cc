#include "stages/pose3dps/neighbourhood_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stages/pose3dps/parallel.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Range of a/z over a ball of radius R centred at (a0, z0), z0 > 0, in the
// (a, z) plane: the tangent cone from the origin (header comment), in closed
// form. t -+ half reaches -+pi/2 exactly when cos(t -+ half) = (z0 m +- a0 R)
// / d^2 reaches 0: the side is then unbounded.
void ConeRange(double a0, double z0, double R, double* lo, double* hi) {
  const double d2 = a0 * a0 + z0 * z0;
  if (!(d2 > R * R)) {
    *lo = -kInf;
    *hi = kInf;
    return;
  }
  const double m = std::sqrt(d2 - R * R);
  const double den_lo = z0 * m + a0 * R, den_hi = z0 * m - a0 * R;
  *lo = den_lo > 0 ? (a0 * m - R * z0) / den_lo : -kInf;
  *hi = den_hi > 0 ? (a0 * m + R * z0) / den_hi : kInf;
}

// Cells whose centre pixel lies in [p_lo, p_hi], one cell of margin for
// rounding (the 3D test is exact), clamped to [0, n).
void CellRange(double p_lo, double p_hi, double stride, int n, int* lo, int* hi) {
  const double a = (p_lo + 0.5) / stride - 0.5, b = (p_hi + 0.5) / stride - 0.5;
  *lo = a <= -1 ? 0 : std::max(0, static_cast<int>(std::ceil(a)) - 1);
  *hi = b >= n ? n - 1 : std::min(n - 1, static_cast<int>(std::floor(b)) + 1);
}

}  // namespace

void SearchBox(const StateSpace& ss, const PinholeCamera& cam, double R, SearchWindow mode, int s, int* r0, int* r1,
               int* c0, int* c1) {
  if (mode == SearchWindow::kThesis) {  // eq. 5.10
    const int r = s / ss.cols, c = s % ss.cols;
    const double rad_u = R * cam.fx / ss.z[s], rad_v = R * cam.fy / ss.z[s];
    CellRange(ss.u(c) - rad_u, ss.u(c) + rad_u, ss.stride_px, ss.cols, c0, c1);
    CellRange(ss.v(r) - rad_v, ss.v(r) + rad_v, ss.stride_px, ss.rows, r0, r1);
    // eq. 5.10 as a radius: no margin cell beyond it.
    *c0 = std::max(*c0, c - static_cast<int>(std::floor(rad_u / ss.stride_px)));
    *c1 = std::min(*c1, c + static_cast<int>(std::floor(rad_u / ss.stride_px)));
    *r0 = std::max(*r0, r - static_cast<int>(std::floor(rad_v / ss.stride_px)));
    *r1 = std::min(*r1, r + static_cast<int>(std::floor(rad_v / ss.stride_px)));
    return;
  }
  double xlo, xhi, ylo, yhi;
  ConeRange(ss.x[s], ss.z[s], R, &xlo, &xhi);
  ConeRange(ss.y[s], ss.z[s], R, &ylo, &yhi);
  // v = cy + fy*yn; u = cx + fx*xn + skew*yn over the (xn, yn) box.
  const double v_lo = cam.cy + cam.fy * ylo, v_hi = cam.cy + cam.fy * yhi;
  const double sk_lo = std::isinf(ylo) || std::isinf(yhi) ? (cam.skew == 0 ? 0 : -kInf)
                                                           : std::min(cam.skew * ylo, cam.skew * yhi);
  const double sk_hi = std::isinf(ylo) || std::isinf(yhi) ? (cam.skew == 0 ? 0 : kInf)
                                                           : std::max(cam.skew * ylo, cam.skew * yhi);
  const double u_lo = cam.cx + cam.fx * xlo + sk_lo, u_hi = cam.cx + cam.fx * xhi + sk_hi;
  CellRange(std::isnan(u_lo) ? -kInf : u_lo, std::isnan(u_hi) ? kInf : u_hi, ss.stride_px, ss.cols, c0, c1);
  CellRange(v_lo, v_hi, ss.stride_px, ss.rows, r0, r1);
}

NeighbourhoodMap BuildNeighbourhoodMap(const StateSpace& ss, const PinholeCamera& cam, double R,
                                       SearchWindow mode, int threads) {
  const int L = ss.size();
  // Per-thread blocks of states, concatenated in state order (deterministic).
  const int blocks = std::max(1, threads) * 4;
  std::vector<std::vector<int32_t>> nb(blocks);
  std::vector<std::vector<int64_t>> counts(blocks);
  std::vector<int> block_begin(blocks + 1);
  for (int b = 0; b <= blocks; ++b) block_begin[b] = static_cast<int>(int64_t(L) * b / blocks);
  ParallelFor(blocks, threads, [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      for (int s = block_begin[b]; s < block_begin[b + 1]; ++s) {
        const size_t before = nb[b].size();
        if (ss.valid(s)) {
          int r0, r1, c0, c1;
          SearchBox(ss, cam, R, mode, s, &r0, &r1, &c0, &c1);  // getCandidates
          for (int r = r0; r <= r1; ++r) {
            for (int c = c0; c <= c1; ++c) {
              const int n = r * ss.cols + c;
              if (ss.valid(n) && StateDistance(ss, s, n) < R) nb[b].push_back(n);  // Alg. 5.1 lines 7-9
            }
          }
        }
        counts[b].push_back(static_cast<int64_t>(nb[b].size() - before));
      }
    }
  });
  NeighbourhoodMap map;
  map.offsets.reserve(L + 1);
  map.offsets.push_back(0);
  size_t total = 0;
  for (const auto& v : nb) total += v.size();
  map.neighbours.reserve(total);
  for (int b = 0; b < blocks; ++b) {
    for (int64_t c : counts[b]) map.offsets.push_back(map.offsets.back() + c);
    map.neighbours.insert(map.neighbours.end(), nb[b].begin(), nb[b].end());
  }
  return map;
}

NeighbourhoodMap BuildNeighbourhoodMapBrute(const StateSpace& ss, double R) {
  NeighbourhoodMap map;
  map.offsets.push_back(0);
  for (int s = 0; s < ss.size(); ++s) {
    if (ss.valid(s)) {
      for (int n = 0; n < ss.size(); ++n) {
        if (ss.valid(n) && StateDistance(ss, s, n) < R) map.neighbours.push_back(n);
      }
    }
    map.offsets.push_back(static_cast<int64_t>(map.neighbours.size()));
  }
  return map;
}

}  // namespace orpose
