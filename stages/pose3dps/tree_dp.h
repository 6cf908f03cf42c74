// Exact max-sum over the tree with mixtures (eq. 5.8-5.9, Alg. 5.1), one
// pyramid level at a time, and back-tracking.
//
// For every part i in post-order (leaves first) and its parent j:
//   M_k(p)   = max_q B_i,k(q) + w_ij^k . psi(q, p)                (edge_messages.h)
//   mu_t(p)  = max_k M_k(p) + b_ij^{k,t}                          (co-occurrence)
//   B_j,t(p) += mu_t(p)
// with B_i,k initialised to the unary f_i(z_i) = w_i^k . phi(l_i) + b_i^k
// (eq. 5.8). The root score of state p is max_t B_root,t(p): the best full
// configuration whose root is at p (eq. 5.9, first line). For 3D pairwise
// types a state without depth (state_space.h) has f = -inf for every part,
// and a pair of states is allowed on edge (i, j) when they are nearer than
// the edge's max length (Pose3dpsModel::EdgeMaxLength, Alg. 5.1 line 8).
//
// The three message methods for 3D types give the same result bit for bit
// (edge_messages.h): kWindowScan is the fast one (window_messages.h: no
// stored map, SIMD, exact pruning, parents with a -inf belief skipped);
// kNeighbourhoodMap is the scalar scan of the stored map of Alg. 5.1 (the
// reference the thesis describes); kBruteForce scans all pairs.
#pragma once

#include <vector>

#include "stages/pose3dps/edge_messages.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/neighbourhood_map.h"
#include "stages/pose3dps/state_space.h"
#include "stages/pose3dps/window_messages.h"

namespace orpose {

struct LevelProblem {
  int rows = 0, cols = 0;
  // f_i: unary[part][k * L + s], L = rows*cols (appearance + mixture bias).
  std::vector<std::vector<double>> unary;
  const StateSpace* states = nullptr;      // 3D types: required
  const NeighbourhoodMap* map = nullptr;   // 3D types with kNeighbourhoodMap: required
  const PinholeCamera* camera = nullptr;   // 3D types with kWindowScan: required (the search box)
  SearchWindow window = SearchWindow::kExact;  // kWindowScan: the box, as the map's (neighbourhood_map.h)
};

enum class Message3DMethod { kNeighbourhoodMap, kBruteForce, kWindowScan };

struct DpWorkspace;

struct DpOptions {
  Message3DMethod method = Message3DMethod::kNeighbourhoodMap;
  int threads = 1;                   // results do not depend on it
  bool prune = true;                 // kWindowScan: exact bounds (window_messages.h); no effect on results
  WindowScanStats* stats = nullptr;  // kWindowScan: work counters are added here (may be null)
  DpWorkspace* workspace = nullptr;  // memory reused between calls (may be null); no effect on results
  std::string window_isa;            // kWindowScan: WindowScanOptions::isa ("" = the best); no effect on results
};

struct EdgeBacktrack {
  std::vector<int> child_state;    // [k_child * L + s_parent]
  std::vector<int> child_mixture;  // [t_parent * L + s_parent]
};

struct LevelSolution {
  int rows = 0, cols = 0;
  std::vector<double> root_score;   // per state; -inf when no configuration is allowed
  std::vector<int> root_mixture;    // per state
  std::vector<EdgeBacktrack> edges; // per part (the root's is empty)
};

struct PartConfiguration {
  std::vector<int> state;    // per part: flat cell index
  std::vector<int> mixture;  // per part
};

// Memory SolveTree reuses from call to call (pyramid levels, frames): a
// 640x480 level holds ~10 MB of beliefs, messages, back-tracking arrays and
// bound tables, and getting fresh pages for them every level cost as much
// as a fifth of the fast path (profiled: page faults). Hand a solution back
// with Recycle once done with it, so that its arrays are reused as well.
struct DpWorkspace {
  std::vector<std::vector<double>> belief;
  EdgeMessages msg;
  Gdt2DScratch gdt;
  WindowScratch window;
  WindowLevel level;
  std::vector<uint8_t> alive;
  std::vector<double> best;
  std::vector<double> best_k;  // mixture indices as doubles: the selects vectorise with the values'
  std::vector<std::vector<int>> spare;  // recycled int arrays

  void Recycle(LevelSolution&& solution);
  std::vector<int> TakeInts();
};

LevelSolution SolveTree(const Pose3dpsModel& model, const LevelProblem& problem, const DpOptions& options = {});

// The configuration behind solution.root_score[root_state].
PartConfiguration Backtrack(const Pose3dpsModel& model, const LevelSolution& solution, int root_state);

// S(I, D, l, t) of eq. 5.2 evaluated directly (pairwise.h's EvalPsi): the
// reference the exactness tests compare against. -inf when a 3D pair is not
// nearer than its edge's max length (EdgeMaxLength: maxDist3D unless the
// part sets a shorter one) or a state has no depth.
double ScoreConfiguration(const Pose3dpsModel& model, const LevelProblem& problem, const PartConfiguration& config);

}  // namespace orpose
