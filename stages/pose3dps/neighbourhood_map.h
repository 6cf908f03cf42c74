// The state space's neighbourhood map, Alg. 5.1 of the thesis (§5.2.5).
//
// For every valid state i, the valid states n with ||X_n - X_i|| < maxDist3D
// (0.9 m, the longest allowed part: strictly less, Alg. 5.1 line 8),
// found without comparing all pairs: only the cells in a 2D search window
// around i are candidates (getCandidates), and each is checked in 3D. The map
// is built once per image (per pyramid level) and shared by every edge of the
// tree; messages for 3D pairwise terms maximise over it (eq. 5.9).
//
// The search window. Eq. 5.10, maxDist2D = maxDist3D / (res * depth(l_i)),
// is the radius of the ball's image on the optical axis; off the axis a
// neighbour nearer to the camera projects farther (a point 1 m off-axis at
// 2 m has a neighbour 0.8 m nearer that lands 1.5x the eq. 5.10 radius away),
// so the thesis's window can miss states and the maximisation is then not
// over the whole 0.9 m ball. SearchWindow::kExact uses the exact bound: the
// ball of radius R around X_i = (x, y, z) projects, along image x, inside
// the tangent cone from the camera centre, x/z in
// [tan(t - a), tan(t + a)] with t = atan2(x, z), a = asin(R / hypot(x, z))
// (likewise for y), unbounded when the ball reaches the camera plane; mapped
// through K to pixels and to cells. The tangents are evaluated in closed
// form, tan(t -+ a) = (x m -+ R z) / (z m +- x R) with m = sqrt(x^2 + z^2 -
// R^2), one square root instead of atan2, asin and two tan: the window is
// computed per state and per edge length by the messages (window_messages.h),
// where the trigonometric form cost as much as a short edge's scan. kThesis is eq. 5.10 as written (radius
// R*fx/z by R*fy/z pixels), kept for comparison (the tests count its misses).
//
// Neighbours are stored in increasing state index (row-major), not sorted by
// distance as Alg. 5.1 line 4 does: max-sum over all neighbours needs no
// order, and index order makes the first maximiser the same as a brute-force
// scan's. A state is its own neighbour (distance 0).
//
// The map serves the reference message path (MessageNeighbourhood) and the
// tests; inference uses the window scan (window_messages.h), which evaluates
// getCandidates (SearchBox) per state and per edge length instead of storing
// the pairs, with the same candidates and results.
#pragma once

#include <cstdint>
#include <vector>

#include "stages/pose3dps/state_space.h"

namespace orpose {

enum class SearchWindow { kExact, kThesis };

struct NeighbourhoodMap {
  std::vector<int64_t> offsets;    // size states + 1; neighbours of s in [offsets[s], offsets[s+1])
  std::vector<int32_t> neighbours;  // state indices

  int64_t size() const { return static_cast<int64_t>(neighbours.size()); }
  int64_t count(int s) const { return offsets[s + 1] - offsets[s]; }
};

// Euclidean distance of two states; the one formula every 3D cut-off uses.
inline double StateDistance(const StateSpace& ss, int a, int b) {
  const double dx = ss.x[b] - ss.x[a], dy = ss.y[b] - ss.y[a], dz = ss.z[b] - ss.z[a];
  return __builtin_sqrt(dx * dx + dy * dy + dz * dz);
}

NeighbourhoodMap BuildNeighbourhoodMap(const StateSpace& ss, const PinholeCamera& cam, double max_dist_3d_m,
                                       SearchWindow window = SearchWindow::kExact, int threads = 1);

// getCandidates of Alg. 5.1 for one valid state s: the rows [*r0, *r1] and
// columns [*c0, *c1] of the cells that may hold a state within `radius` of
// s (kExact: every one does, with a margin cell; kThesis: eq. 5.10's box).
// The map above and the window-scan messages (window_messages.h) use it.
void SearchBox(const StateSpace& ss, const PinholeCamera& cam, double radius, SearchWindow window, int s, int* r0,
               int* r1, int* c0, int* c1);

// All pairs (O(L^2)), for the tests.
NeighbourhoodMap BuildNeighbourhoodMapBrute(const StateSpace& ss, double max_dist_3d_m);

}  // namespace orpose
