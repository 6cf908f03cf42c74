#include "stages/mv_refine/tree_dp.h"

#include <limits>

#include "io/status.h"

namespace orpose::mvrefine {
namespace {

void CheckProblem(const TreeMinSumProblem& p) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (!p.active[j]) continue;
    ORPOSE_CHECK(p.num_labels[j] >= 1 && static_cast<int>(p.unary[j].size()) == p.num_labels[j]);
    const int q = p.parent[j];
    if (q < 0) continue;
    ORPOSE_CHECK(q < j && p.active[q]);
    ORPOSE_CHECK(p.edge[j].size() == static_cast<size_t>(p.num_labels[j]) * p.num_labels[q]);
  }
}

}  // namespace

double SolveTreeMinSum(const TreeMinSumProblem& p, std::array<int, kNumJoints>* labels) {
  CheckProblem(p);
  // belief[j][l] = U_j(l) + Σ children's messages; arg[j][l_parent] = best l_j.
  std::array<std::vector<double>, kNumJoints> belief;
  std::array<std::vector<int>, kNumJoints> arg;
  for (int j = 0; j < kNumJoints; ++j)
    if (p.active[j]) belief[j] = p.unary[j];
  // Parents have lower indices: children first.
  for (int j = kNumJoints - 1; j >= 0; --j) {
    const int q = p.parent[j];
    if (!p.active[j] || q < 0) continue;
    const int Lj = p.num_labels[j], Lq = p.num_labels[q];
    std::vector<double> msg(Lq, std::numeric_limits<double>::infinity());
    arg[j].assign(Lq, 0);
    const std::vector<double>& b = belief[j];
    const double* e = p.edge[j].data();
    for (int lj = 0; lj < Lj; ++lj) {
      const double bj = b[lj];
      const double* row = e + static_cast<size_t>(lj) * Lq;
      for (int lq = 0; lq < Lq; ++lq) {
        const double v = bj + row[lq];
        if (v < msg[lq]) {
          msg[lq] = v;
          arg[j][lq] = lj;
        }
      }
    }
    for (int lq = 0; lq < Lq; ++lq) belief[q][lq] += msg[lq];
  }
  std::array<int, kNumJoints> best;
  best.fill(-1);
  double total = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!p.active[j]) continue;
    const int q = p.parent[j];
    if (q < 0) {
      int l = 0;
      for (int k = 1; k < p.num_labels[j]; ++k)
        if (belief[j][k] < belief[j][l]) l = k;
      best[j] = l;
      total += belief[j][l];
    } else {
      best[j] = arg[j][best[q]];  // q < j: already set
    }
  }
  if (labels) *labels = best;
  return total;
}

double EvaluateLabels(const TreeMinSumProblem& p, const std::array<int, kNumJoints>& l) {
  double e = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!p.active[j]) continue;
    e += p.unary[j][l[j]];
    const int q = p.parent[j];
    if (q >= 0) e += p.edge[j][static_cast<size_t>(l[j]) * p.num_labels[q] + l[q]];
  }
  return e;
}

double BruteForceMinSum(const TreeMinSumProblem& p, std::array<int, kNumJoints>* labels) {
  CheckProblem(p);
  std::array<int, kNumJoints> cur;
  cur.fill(-1);
  std::vector<int> vars;
  for (int j = 0; j < kNumJoints; ++j)
    if (p.active[j]) {
      vars.push_back(j);
      cur[j] = 0;
    }
  std::array<int, kNumJoints> best = cur;
  double best_e = EvaluateLabels(p, cur);
  for (;;) {
    // Odometer, last variable fastest: lexicographic order.
    int k = static_cast<int>(vars.size()) - 1;
    while (k >= 0 && ++cur[vars[k]] == p.num_labels[vars[k]]) cur[vars[k--]] = 0;
    if (k < 0) break;
    const double e = EvaluateLabels(p, cur);
    if (e < best_e) {
      best_e = e;
      best = cur;
    }
  }
  if (labels) *labels = best;
  return best_e;
}

}  // namespace orpose::mvrefine
