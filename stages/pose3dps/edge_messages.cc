#include "stages/pose3dps/edge_messages.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stages/pose3dps/distance_transform.h"
#include "stages/pose3dps/parallel.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxMixtures = 64;

// Per-state data packed for the inner loop: position and grid coordinates.
struct Node {
  double x, y, z;
  int c, r;
};

// The inner loop shared by the map and the brute-force scan: `Cands(p, fn)`
// calls fn(q) for each candidate child state q of parent p, in increasing q.
// The child's belief is transposed state-major and the mixtures' terms
// copied into a flat array so the loop reads contiguous memory. Every pair
// is tested against the edge's own max length (at most maxDist3D, which the
// map was built with).
template <PairwiseType T, class Cands>
void Message3D(const Pose3dpsModel& model, int child, const StateSpace& ss, const std::vector<double>& belief,
               int threads, Cands cands, EdgeMessages* out) {
  const PartModel& part = model.parts[child];
  const int K = part.num_mixtures(), L = ss.size(), cols = ss.cols;
  const double R = model.EdgeMaxLength(child);
  ORPOSE_CHECK(K <= kMaxMixtures);
  std::vector<Node> nodes(L);
  for (int s = 0; s < L; ++s) nodes[s] = {ss.x[s], ss.y[s], ss.z[s], s % cols, s / cols};
  std::vector<double> bt(static_cast<size_t>(L) * K);
  for (int k = 0; k < K; ++k) {
    for (int s = 0; s < L; ++s) bt[static_cast<size_t>(s) * K + k] = belief[static_cast<size_t>(k) * L + s];
  }
  std::vector<DeformationTerms> terms(K);
  for (int k = 0; k < K; ++k) {
    terms[k] = DeformationTerms::Make(T, part.mixtures[k].deformation.data(), part.mixtures[k].mean);
  }
  out->value.assign(static_cast<size_t>(K) * L, -kInf);
  out->arg.assign(static_cast<size_t>(K) * L, -1);
  ParallelFor(L, threads, [&](int p0, int p1) {
    double best[kMaxMixtures];
    int arg[kMaxMixtures];
    const DeformationTerms* D = terms.data();
    for (int p = p0; p < p1; ++p) {
      if (!ss.valid(p)) continue;
      for (int k = 0; k < K; ++k) best[k] = -kInf, arg[k] = -1;
      const Node np = nodes[p];
      cands(p, [&](int q) {
        const Node& nq = nodes[q];
        const double dx = nq.x - np.x, dy = nq.y - np.y, dz = nq.z - np.z;
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);  // StateDistance
        if (!(dist < R)) return;  // the cut-off of Alg. 5.1 at this edge's length, per pair
        const int dc = nq.c - np.c, dr = nq.r - np.r;
        const double* b = bt.data() + static_cast<size_t>(q) * K;
        for (int k = 0; k < K; ++k) {
          const double col_row = T == PairwiseType::kPsi3D4 ? D[k].Column(dc) + D[k].Row(dr) : 0.0;
          const double v = b[k] + PairDeformation<PairwiseIndex(T)>(D[k], dx, dy, dz, dist, col_row);
          if (v > best[k]) best[k] = v, arg[k] = q;
        }
      });
      for (int k = 0; k < K; ++k) {
        out->value[static_cast<size_t>(k) * L + p] = best[k];
        out->arg[static_cast<size_t>(k) * L + p] = arg[k];
      }
    }
  });
}

template <class Cands>
void Dispatch(const Pose3dpsModel& model, int child, const StateSpace& ss, const std::vector<double>& belief,
              int threads, Cands cands, EdgeMessages* out) {
  switch (model.pairwise) {
    case PairwiseType::kPsi3D1:
      return Message3D<PairwiseType::kPsi3D1>(model, child, ss, belief, threads, cands, out);
    case PairwiseType::kPsi3D2:
      return Message3D<PairwiseType::kPsi3D2>(model, child, ss, belief, threads, cands, out);
    case PairwiseType::kPsi3D3:
      return Message3D<PairwiseType::kPsi3D3>(model, child, ss, belief, threads, cands, out);
    case PairwiseType::kPsi3D4:
      return Message3D<PairwiseType::kPsi3D4>(model, child, ss, belief, threads, cands, out);
    case PairwiseType::kPsi2D: break;
  }
  ORPOSE_CHECK(!"3D message requested for a psi2d model");
}

}  // namespace

void MessageGdt(const Pose3dpsModel& model, int child, int rows, int cols, const std::vector<double>& belief,
                EdgeMessages* out, Gdt2DScratch* scratch) {
  Gdt2DScratch local;
  Gdt2DScratch* sc = scratch ? scratch : &local;
  ORPOSE_CHECK(model.pairwise == PairwiseType::kPsi2D);
  const PartModel& part = model.parts[child];
  const int K = part.num_mixtures(), L = rows * cols;
  out->value.resize(static_cast<size_t>(K) * L);
  out->arg.resize(static_cast<size_t>(K) * L);
  for (int k = 0; k < K; ++k) {
    const MixtureModel& m = part.mixtures[k];
    Gdt2DParams g;
    g.wc1 = m.deformation[0];
    g.wc2 = m.deformation[1];
    g.wr1 = m.deformation[2];
    g.wr2 = m.deformation[3];
    g.ac = m.mean.ac;
    g.ar = m.mean.ar;
    Gdt2D(belief.data() + static_cast<size_t>(k) * L, rows, cols, g, out->value.data() + static_cast<size_t>(k) * L,
          out->arg.data() + static_cast<size_t>(k) * L, sc);
  }
}

void MessageNeighbourhood(const Pose3dpsModel& model, int child, const StateSpace& ss, const NeighbourhoodMap& map,
                          const std::vector<double>& belief, int threads, EdgeMessages* out) {
  ORPOSE_CHECK(static_cast<int>(map.offsets.size()) == ss.size() + 1);
  auto cands = [&map](int p, auto&& fn) {
    const int32_t* nb = map.neighbours.data();
    for (int64_t i = map.offsets[p]; i < map.offsets[p + 1]; ++i) fn(nb[i]);
  };
  Dispatch(model, child, ss, belief, threads, cands, out);
}

void MessageBrute3D(const Pose3dpsModel& model, int child, const StateSpace& ss, const std::vector<double>& belief,
                    int threads, EdgeMessages* out) {
  const int L = ss.size();
  auto cands = [&ss, L](int p, auto&& fn) {
    for (int q = 0; q < L; ++q) {
      if (ss.valid(q)) fn(q);
    }
  };
  Dispatch(model, child, ss, belief, threads, cands, out);
}

}  // namespace orpose
