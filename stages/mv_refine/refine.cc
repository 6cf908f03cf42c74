#include "stages/mv_refine/refine.h"

#include <chrono>

#include "io/status.h"

namespace orpose::mvrefine {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::array<bool, kNumJoints> FreeJoints(const fusion::Joints3& j, const std::array<bool, kNumJoints>& fixed) {
  std::array<bool, kNumJoints> f{};
  for (int k = 0; k < kNumJoints; ++k) f[k] = fusion::Has(j, k) && !fixed[k];
  return f;
}

}  // namespace

std::vector<Eigen::Vector3d> CubeLabels(int n, double step) {
  ORPOSE_CHECK(n >= 1 && n % 2 == 1);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(n) * n * n);
  const double h = (n - 1) / 2.0;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) out.emplace_back(step * (x - h), step * (y - h), step * (z - h));
  return out;
}

TreeMinSumProblem BuildRoundProblem(const fusion::Joints3& cur, const std::array<bool, kNumJoints>& fixed,
                                    const MultiViewEnergy& energy, int n, double step) {
  const std::vector<Eigen::Vector3d> labels = CubeLabels(n, step);
  const int L = static_cast<int>(labels.size());
  const std::array<bool, kNumJoints> active = FreeJoints(cur, fixed);
  TreeMinSumProblem p;
  p.active = active;
  for (int j = 0; j < kNumJoints; ++j) {
    p.parent[j] = -1;
    if (!active[j]) continue;
    p.num_labels[j] = L;
    p.unary[j].resize(L);
    for (int l = 0; l < L; ++l) p.unary[j][l] = energy.Unary(j, cur[j] + labels[l]);
  }
  const int m = 2 * n - 1;
  std::vector<double> table(static_cast<size_t>(m) * m * m);
  std::vector<int> K(L), Q(L);
  for (int l = 0; l < L; ++l) {
    const int x = l / (n * n), y = (l / n) % n, z = l % n;
    K[l] = ((x + n - 1) * m + (y + n - 1)) * m + (z + n - 1);
    Q[l] = (x * m + y) * m + z;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const int q = kTreeParent[j];
    if (q < 0 || !fusion::Has(cur, j) || !fusion::Has(cur, q)) continue;
    if (active[j] && active[q]) {
      p.parent[j] = q;
      // Ψ on the grid of label differences i_c - i_p in [-(n-1), n-1]^3.
      const Eigen::Vector3d base = cur[j] - cur[q];
      for (int x = 0; x < m; ++x)
        for (int y = 0; y < m; ++y)
          for (int z = 0; z < m; ++z) {
            const Eigen::Vector3d d = base + step * Eigen::Vector3d(x - (n - 1), y - (n - 1), z - (n - 1));
            table[(static_cast<size_t>(x) * m + y) * m + z] =
                energy.Pairwise(j, d, Eigen::Vector3d::Zero());
          }
      // Table index of (i_c - i_p + n - 1) per axis = K(l_c) - Q(l_p): a gather per row.
      p.edge[j].resize(static_cast<size_t>(L) * L);
      double* e = p.edge[j].data();
      for (int lc = 0; lc < L; ++lc) {
        const double* row = table.data() + K[lc];
        for (int lp = 0; lp < L; ++lp) *e++ = row[-Q[lp]];
      }
    } else if (active[j]) {  // parent fixed: a unary of the child
      for (int l = 0; l < L; ++l) p.unary[j][l] += energy.Pairwise(j, cur[j] + labels[l], cur[q]);
    } else if (active[q]) {  // child fixed: a unary of the parent
      for (int l = 0; l < L; ++l) p.unary[q][l] += energy.Pairwise(j, cur[j], cur[q] + labels[l]);
    }
  }
  return p;
}

RefineResult RefineSkeleton(const fusion::Joints3& initial, const MultiViewEnergy& given,
                            const RefineOptions& options) {
  ORPOSE_CHECK(options.label_counts.size() == options.label_steps_m.size());
  MultiViewEnergy energy = given;  // views share their maps: a cheap copy
  if (options.views_from_initial) energy.UseViewsSeeing(initial);
  RefineResult r;
  fusion::Joints3 cur = initial;
  r.energy_before = energy.Total(cur);
  for (size_t k = 0; k < options.label_counts.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const int n = options.label_counts[k];
    const double s = options.label_steps_m[k];
    const TreeMinSumProblem p = BuildRoundProblem(cur, options.fixed, energy, n, s);
    std::array<int, kNumJoints> labels;
    SolveTreeMinSum(p, &labels);
    const std::vector<Eigen::Vector3d> offsets = CubeLabels(n, s);
    for (int j = 0; j < kNumJoints; ++j)
      if (p.active[j]) cur[j] += offsets[labels[j]];
    r.round_seconds.push_back(Since(t0));
    r.round_energy.push_back(energy.Total(cur));
  }
  r.energy_after = r.round_energy.empty() ? r.energy_before : r.round_energy.back();
  if (options.polish) {
    const auto t0 = std::chrono::steady_clock::now();
    fusion::Joints3 pol = cur;
    r.polish_iterations =
        PolishSkeleton(energy, FreeJoints(cur, options.fixed), options.polish_soft_abs_m, options.polish_iterations, &pol);
    r.polished = true;
    r.energy_polished = energy.Total(pol);
    if (r.energy_polished < r.energy_after) {
      r.polish_accepted = true;
      cur = pol;
      r.energy_after = r.energy_polished;
    }
    r.polish_seconds = Since(t0);
  }
  r.joints = cur;
  for (int j = 0; j < kNumJoints; ++j) {
    JointEnergy& je = r.per_joint[j];
    je.present = fusion::Has(cur, j);
    je.fixed = options.fixed[j];
    if (!je.present) continue;
    energy.Unary(j, cur[j], 0, &je.unary);
    const int q = kTreeParent[j];
    if (q >= 0 && fusion::Has(cur, q)) je.length = energy.Pairwise(j, cur[j], cur[q]);
    je.moved_m = (cur[j] - initial[j]).norm();
  }
  return r;
}

}  // namespace orpose::mvrefine
