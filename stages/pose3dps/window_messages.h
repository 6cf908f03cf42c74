// The fast exact path for the psi3d_* messages of eq. 5.9:
//
//   M_k(p) = max_q B_k(q) + w_ij^k . psi(q, p),  q valid, ||X_q - X_p|| < R_e
//
// over the same candidates as the neighbourhood map of Alg. 5.1 (every state
// within R_e = Pose3dpsModel::EdgeMaxLength of the edge; kThesis: those in
// eq. 5.10's box of maxDist3D), with the same result bit for bit as
// MessageNeighbourhood / MessageBrute3D (edge_messages.h): same arithmetic
// (pairwise.h DeformationTerms, no FMA contraction), same maximiser (the
// smallest state index among equal values). What differs is how the
// candidates are visited:
//
//  1. No stored map. getCandidates (SearchBox, Alg. 5.1 line 5) is
//     evaluated per parent state and per edge length, and the box is
//     scanned with the 3D cut of line 8 as a SIMD lane mask (AVX-512, AVX2
//     or SSE2 chosen at run time; a generic GCC-vector version elsewhere).
//     The map held 21.6 M pairs (86 MB) for a 640x480 pyramid, was read 9
//     times per frame and made a 0.35 m forearm scan the neighbours of
//     0.9 m; storing it sorted by distance with the distances (Alg. 5.1
//     line 4), so that a shorter edge reads a prefix, would triple that
//     memory and still gather every neighbour's belief from a random place.
//     Scanning box rows reads positions and beliefs contiguously.
//  2. Shared per-pair work: the distance (and the displacement) is
//     computed once per pair and used by the K child mixtures.
//  3. Exact pruning (branch and bound), `prune`: before a row of a box is
//     scanned for mixture k, an upper bound of B_k + w . psi over the row
//     is compared with the best value already found (a lower bound of
//     M_k(p)); a row, or a column range, whose bound is lower by more than a
//     rounding slack of 1e-6 (1 + |best|) can hold neither the maximiser
//     nor a tie, and is skipped. The bounds:
//       - psi3d_1..3: the row's largest belief plus the sup of w . psi over
//         the ball of radius R_e (per axis or |w| R_e);
//       - psi3d_4 (eq. 5.7): w . psi = Column(dc) + Row(dr) + w0 |d3D - a|,
//         so a row's bound is the 1D generalised distance transform of its
//         beliefs under the column term (distance_transform.h, once per edge
//         and row) plus Row(dr) plus the sup of the |d3D| term; within a row
//         only the columns where the row's largest belief plus Column(dc)
//         can still reach the best are scanned, and only the rows where the
//         largest such bound of the parent's column plus Row(dr) can (the
//         solutions of a concave quadratic, one cell of margin for rounding).
//     The first lower bounds come from candidates evaluated directly (the
//     parent's own cell; the mean displacement's cell or the previous
//     parent's maximiser shifted by one cell). Pruning never changes a
//     result, only the work; the tests compare pruned, unpruned and the
//     reference paths bit for bit, for every kernel the CPU has.
//  4. psi3d_4, the pipeline's model, runs W consecutive parents of a row in
//     the lanes (W = 8 with AVX-512) and loops over child offsets (dr, dc),
//     box rows centre-out from the mixtures' mean row offset (the maximiser
//     is usually near it, so the thresholds that prune the later rows are
//     found first), columns left to right: consecutive parents have
//     consecutive children, so loads are contiguous, an update keeps the
//     smaller state index among equal values explicitly (the reference's
//     tie rule), and the per-offset distance is shared by W parents and K
//     mixtures. psi3d_1..3 put the
//     cells of one box row in the lanes instead (their bounds prune less, so
//     most of a box is scanned and long contiguous rows pay).
//  5. Parents whose belief is -inf for every mixture (no depth, gated, or a
//     child message -inf there) are skipped: their message cannot matter
//     (-inf + anything stays -inf). Their value is -inf and arg -1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stages/pose3dps/edge_messages.h"
#include "stages/pose3dps/neighbourhood_map.h"

namespace orpose {

// Per level, shared by every edge: the state space, the camera for the
// search box, and the positions padded with NaN on both sides for vector
// reads (state s at x[kPad + s]; kPad more NaN after the last state).
struct WindowLevel {
  static constexpr int kPad = 32;
  const StateSpace* states = nullptr;
  PinholeCamera camera;
  SearchWindow window = SearchWindow::kExact;
  double max_dist_3d_m = 0.9;  // kThesis boxes use it, as the map of Alg. 5.1 does
  std::vector<double> x, y, z;

  // Reuses this object's memory.
  void Reset(const StateSpace& ss, const PinholeCamera& cam, SearchWindow window, double max_dist_3d_m);
  static WindowLevel Make(const StateSpace& ss, const PinholeCamera& cam, SearchWindow window,
                          double max_dist_3d_m) {
    WindowLevel w;
    w.Reset(ss, cam, window, max_dist_3d_m);
    return w;
  }
};

struct WindowScanOptions {
  bool prune = true;  // exact bounds (header, 3); false scans every box cell
  std::string isa;    // "" = the best this CPU has; else one of WindowKernelIsas() (tests)
};

struct WindowScanStats {
  int64_t parents = 0;    // parent states scanned (valid, finite belief)
  int64_t box_cells = 0;  // (box cell, child mixture) pairs a full scan evaluates
  int64_t cells = 0;      // (cell, child mixture) pairs evaluated (vector lanes)
  int64_t rows = 0;       // (parent, box row) pairs whose bounds were computed
  int64_t row_scans = 0;  // (parent, row, child mixture) triples scanned
  void Add(const WindowScanStats& o) {
    parents += o.parents;
    box_cells += o.box_cells;
    cells += o.cells;
    rows += o.rows;
    row_scans += o.row_scans;
  }
};

// Per-edge tables, reused from edge to edge.
struct WindowScratch {
  std::vector<double> column, row, row_max, gdt, gdt_col, params, bpad, line, z;
  std::vector<int> v;
  std::vector<double> key;
};

// `belief`: K blocks of L (the child's B_k). `parent_alive` (L entries,
// may be null = all): whether the parent's belief is finite for some
// mixture.
void MessageWindow3D(const Pose3dpsModel& model, int child, const WindowLevel& level, const double* belief,
                     const uint8_t* parent_alive, const WindowScanOptions& options, int threads, EdgeMessages* out,
                     WindowScanStats* stats = nullptr, WindowScratch* scratch = nullptr);

// The instruction set the kernel runs with here: "avx512", "avx2", "sse2"
// or "generic" (GCC vector code without intrinsics, for other CPUs).
const char* WindowKernelIsa();
// Every kernel this CPU can run (all give the same bits; the tests run each).
std::vector<std::string> WindowKernelIsas();

}  // namespace orpose
