// The vector lanes below live inside their per-ISA functions: no vector
// crosses a call, the ABI note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "stages/pose3dps/tree_dp.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "stages/pose3dps/edge_messages.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// mu_t(p) = max_k M_k(p) + b_ij^{k,t}; B_j,t(p) += mu_t(p), with the first
// maximising k. Loops over p innermost (contiguous, vectorisable: the K x K
// co-occurrence max was 10 % of a psi2d level with p outermost), the
// running argmax kept as a double beside the running max so that both
// selects are vector blends (scalar, this loop was 16 % of 3DPS on a
// guided frame; GCC turned the scalar selects into branches and stores
// under a condition, which it cannot vectorise). W states a step in a GCC
// vector of W doubles, one register of the instruction set the caller is
// compiled for (wider generic vectors GCC splits through memory: 10 % slower
// 3DPS); the operations are lane-wise adds, compares and selects, so every
// width gives the same bits.
template <int W>
__attribute__((always_inline)) inline void AddChildMessageLanes(const PartModel& part, int Kp, int L,
                                                                const EdgeMessages& msg, std::vector<double>* best,
                                                                std::vector<double>* best_k, double* parent_belief,
                                                                int* child_mixture) {
  typedef double V __attribute__((vector_size(8 * W)));
  typedef int64_t M __attribute__((vector_size(8 * W)));  // a lane mask (explicit: GCC 12 deduces bool in a template)
  const int Kc = part.num_mixtures();
  best->resize(L);
  best_k->resize(L);
  double* b = best->data();
  double* bk = best_k->data();
  for (int t = 0; t < Kp; ++t) {
    const double c0 = part.cooccurrence[0][t];
    const double* m0 = msg.value.data();
    for (int p = 0; p < L; ++p) {
      b[p] = m0[p] + c0;
      bk[p] = 0;
    }
    for (int k = 1; k < Kc; ++k) {
      const double ck = part.cooccurrence[k][t], kd = k;
      const double* mk = msg.value.data() + static_cast<size_t>(k) * L;
      const V vck = V{} + ck, vkd = V{} + kd;
      int p = 0;
      for (; p + W <= L; p += W) {
        V m, bb, kk;
        std::memcpy(&m, mk + p, sizeof m);
        std::memcpy(&bb, b + p, sizeof bb);
        std::memcpy(&kk, bk + p, sizeof kk);
        const V v = m + vck;
        const M up = v > bb;
        bb = up ? v : bb;
        kk = up ? vkd : kk;
        std::memcpy(b + p, &bb, sizeof bb);
        std::memcpy(bk + p, &kk, sizeof kk);
      }
      for (; p < L; ++p) {
        const double v = mk[p] + ck;
        const bool up = v > b[p];
        b[p] = up ? v : b[p];
        bk[p] = up ? kd : bk[p];
      }
    }
    double* pb = parent_belief + static_cast<size_t>(t) * L;
    int* cm = child_mixture + static_cast<size_t>(t) * L;
    for (int p = 0; p < L; ++p) {
      pb[p] += b[p];  // -inf stays -inf
      cm[p] = b[p] == -kInf ? -1 : static_cast<int>(bk[p]);
    }
  }
}

using AddChildMessageFn = void (*)(const PartModel&, int, int, const EdgeMessages&, std::vector<double>*,
                                   std::vector<double>*, double*, int*);

#if defined(__GNUC__) && defined(__x86_64__)
__attribute__((target("avx512f"))) void AddChildMessageAvx512(const PartModel& part, int Kp, int L,
                                                                const EdgeMessages& msg, std::vector<double>* best,
                                                                std::vector<double>* best_k, double* parent_belief,
                                                                int* child_mixture) {
  AddChildMessageLanes<8>(part, Kp, L, msg, best, best_k, parent_belief, child_mixture);
}
__attribute__((target("avx2"))) void AddChildMessageAvx2(const PartModel& part, int Kp, int L,
                                                           const EdgeMessages& msg, std::vector<double>* best,
                                                           std::vector<double>* best_k, double* parent_belief,
                                                           int* child_mixture) {
  AddChildMessageLanes<4>(part, Kp, L, msg, best, best_k, parent_belief, child_mixture);
}
#endif
void AddChildMessageSse2(const PartModel& part, int Kp, int L, const EdgeMessages& msg, std::vector<double>* best,
                         std::vector<double>* best_k, double* parent_belief, int* child_mixture) {
  AddChildMessageLanes<2>(part, Kp, L, msg, best, best_k, parent_belief, child_mixture);
}

AddChildMessageFn PickAddChildMessage() {
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return AddChildMessageAvx512;
  if (__builtin_cpu_supports("avx2")) return AddChildMessageAvx2;
#endif
  return AddChildMessageSse2;
}

void AddChildMessage(const PartModel& part, int Kp, int L, const EdgeMessages& msg, std::vector<double>* best,
                     std::vector<double>* best_k, double* parent_belief, int* child_mixture) {
  static const AddChildMessageFn fn = PickAddChildMessage();
  fn(part, Kp, L, msg, best, best_k, parent_belief, child_mixture);
}

// alive[p]: some mixture's belief at p is finite (window_messages.h, 4).
// The max over mixtures first, then one compare per state; plain loops,
// vectorised by GCC once per instruction set (x86-64).
#if defined(__GNUC__) && defined(__x86_64__)
#define ORPOSE_PER_ISA_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ORPOSE_PER_ISA_CLONES
#endif
ORPOSE_PER_ISA_CLONES void AliveStates(const double* belief, int K, int L, std::vector<double>* scratch,
                                       std::vector<uint8_t>* alive) {
  scratch->assign(belief, belief + L);
  double* mx = scratch->data();
  for (int t = 1; t < K; ++t) {
    const double* b = belief + static_cast<size_t>(t) * L;
    for (int p = 0; p < L; ++p) mx[p] = b[p] > mx[p] ? b[p] : mx[p];
  }
  alive->resize(L);
  uint8_t* a = alive->data();
  for (int p = 0; p < L; ++p) a[p] = mx[p] > -kInf;
}

}  // namespace

void DpWorkspace::Recycle(LevelSolution&& sol) {
  for (EdgeBacktrack& e : sol.edges) {
    if (e.child_state.capacity()) spare.push_back(std::move(e.child_state));
    if (e.child_mixture.capacity()) spare.push_back(std::move(e.child_mixture));
  }
  sol.edges.clear();
}

std::vector<int> DpWorkspace::TakeInts() {
  if (spare.empty()) return {};
  std::vector<int> v = std::move(spare.back());
  spare.pop_back();
  return v;
}

LevelSolution SolveTree(const Pose3dpsModel& model, const LevelProblem& pb, const DpOptions& options) {
  const int P = model.num_parts(), L = pb.rows * pb.cols;
  const bool is3d = IsPsi3D(model.pairwise);
  const bool window = is3d && options.method == Message3DMethod::kWindowScan;
  ORPOSE_CHECK(static_cast<int>(pb.unary.size()) == P);
  if (is3d) {
    ORPOSE_CHECK(pb.states && pb.states->size() == L);
    ORPOSE_CHECK(options.method != Message3DMethod::kNeighbourhoodMap || pb.map);
    ORPOSE_CHECK(!window || pb.camera);
  }
  DpWorkspace local;
  DpWorkspace& ws = options.workspace ? *options.workspace : local;
  std::vector<std::vector<double>>& belief = ws.belief;
  belief.resize(P);
  for (int i = 0; i < P; ++i) {
    const int K = model.parts[i].num_mixtures();
    ORPOSE_CHECK(static_cast<int>(pb.unary[i].size()) == K * L);
    belief[i].assign(pb.unary[i].begin(), pb.unary[i].end());
    if (!is3d) continue;
    for (int s = 0; s < L; ++s) {  // no depth: not a 3D state (state_space.h)
      if (pb.states->valid(s)) continue;
      for (int k = 0; k < K; ++k) belief[i][static_cast<size_t>(k) * L + s] = -kInf;
    }
  }
  LevelSolution sol;
  sol.rows = pb.rows;
  sol.cols = pb.cols;
  sol.edges.resize(P);
  EdgeMessages& msg = ws.msg;
  std::vector<uint8_t>& alive = ws.alive;
  if (window) ws.level.Reset(*pb.states, *pb.camera, pb.window, model.max_dist_3d_m);
  for (int i : model.PostOrder()) {
    const PartModel& part = model.parts[i];
    if (part.parent < 0) continue;
    const int Kp = model.parts[part.parent].num_mixtures();
    std::vector<double>& parent_belief = belief[part.parent];
    msg.arg = ws.TakeInts();  // moved into the solution below
    if (!is3d) {
      MessageGdt(model, i, pb.rows, pb.cols, belief[i], &msg, &ws.gdt);
    } else if (window) {
      // A parent state whose belief is already -inf for every mixture stays
      // so whatever this message is: skip it (window_messages.h, 4).
      AliveStates(parent_belief.data(), Kp, L, &ws.best, &alive);
      WindowScanOptions wo;
      wo.prune = options.prune;
      wo.isa = options.window_isa;
      MessageWindow3D(model, i, ws.level, belief[i].data(), alive.data(), wo, options.threads, &msg, options.stats,
                      &ws.window);
    } else if (options.method == Message3DMethod::kNeighbourhoodMap) {
      MessageNeighbourhood(model, i, *pb.states, *pb.map, belief[i], options.threads, &msg);
    } else {
      MessageBrute3D(model, i, *pb.states, belief[i], options.threads, &msg);
    }
    EdgeBacktrack& eb = sol.edges[i];
    eb.child_state = std::move(msg.arg);
    eb.child_mixture = ws.TakeInts();
    eb.child_mixture.resize(static_cast<size_t>(Kp) * L);
    AddChildMessage(part, Kp, L, msg, &ws.best, &ws.best_k, parent_belief.data(), eb.child_mixture.data());
    belief[i].clear();  // keeps its capacity (the workspace's)
  }
  const int r = model.root(), Kr = model.parts[r].num_mixtures();
  sol.root_score.assign(L, -kInf);
  sol.root_mixture.assign(L, -1);
  for (int t = 0; t < Kr; ++t) {
    for (int p = 0; p < L; ++p) {
      const double v = belief[r][static_cast<size_t>(t) * L + p];
      if (v > sol.root_score[p]) sol.root_score[p] = v, sol.root_mixture[p] = t;
    }
  }
  return sol;
}
PartConfiguration Backtrack(const Pose3dpsModel& model, const LevelSolution& sol, int root_state) {
  const int P = model.num_parts(), L = sol.rows * sol.cols, r = model.root();
  PartConfiguration c;
  c.state.assign(P, -1);
  c.mixture.assign(P, -1);
  c.state[r] = root_state;
  c.mixture[r] = sol.root_mixture[root_state];
  std::vector<int> order = model.PostOrder();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {  // parents before children
    const int i = *it;
    const int j = model.parts[i].parent;
    if (j < 0) continue;
    const int sp = c.state[j], tp = c.mixture[j];
    ORPOSE_CHECK(sp >= 0 && tp >= 0);
    const int k = sol.edges[i].child_mixture[static_cast<size_t>(tp) * L + sp];
    ORPOSE_CHECK(k >= 0);
    c.mixture[i] = k;
    c.state[i] = sol.edges[i].child_state[static_cast<size_t>(k) * L + sp];
    ORPOSE_CHECK(c.state[i] >= 0);
  }
  return c;
}

double ScoreConfiguration(const Pose3dpsModel& model, const LevelProblem& pb, const PartConfiguration& c) {
  const int L = pb.rows * pb.cols;
  const bool is3d = IsPsi3D(model.pairwise);
  double s = 0;
  for (int i = 0; i < model.num_parts(); ++i) {
    const int si = c.state[i], ki = c.mixture[i];
    if (is3d && !pb.states->valid(si)) return -kInf;
    s += pb.unary[i][static_cast<size_t>(ki) * L + si];  // f_i (eq. 5.8)
    const PartModel& part = model.parts[i];
    if (part.parent < 0) continue;
    const int sj = c.state[part.parent], kj = c.mixture[part.parent];
    Displacement d;
    d.dc = si % pb.cols - sj % pb.cols;
    d.dr = si / pb.cols - sj / pb.cols;
    if (is3d) {
      const StateSpace& ss = *pb.states;
      if (!ss.valid(sj)) return -kInf;
      d.dx = ss.x[si] - ss.x[sj];
      d.dy = ss.y[si] - ss.y[sj];
      d.dz = ss.z[si] - ss.z[sj];
      if (!(std::sqrt(d.dx * d.dx + d.dy * d.dy + d.dz * d.dz) < model.EdgeMaxLength(i))) return -kInf;
    }
    const MixtureModel& m = part.mixtures[ki];
    s += DeformationScore(model.pairwise, m.deformation.data(), d, m.mean) + part.cooccurrence[ki][kj];
  }
  return s;
}

}  // namespace orpose
