// The structured SVM's quadratic programme, solved in the dual by
// coordinate descent over a cache of sparse constraint vectors, as FMP's
// qp_one does (Yang & Ramanan 2013, §5; Felzenszwalb et al. 2010 §4.5):
//
//   min_v  1/2 |v|^2 + sum_g C_g xi_g
//   s.t.   v . z_j >= 1 - xi_g   for every constraint j of group g
//          v_d <= ub_d           for the bounded entries (weight_layout.h)
//
// where z_j = y_j Phi'_j (+1 positive, -1 negative). Constraints of one group
// share a slack (one hinge per group: a positive example, or one negative
// configuration). Dual: u = sum_j alpha_j z_j, v = min(u, ub) (the bound's
// multiplier mu = max(0, u - ub) is maximised in closed form), 0 <= alpha_j,
// sum_{j in g} alpha_j <= C_g, and
//   D(alpha) = sum_j alpha_j - 1/2 |v|^2 - mu . ub.
// One coordinate step on alpha_j moves along the dual's gradient
// g_j = 1 - v . z_j by g_j / |z_j|^2, clipped to the box; |z_j|^2 bounds
// the curvature (bounded entries only lower it), so every step increases D:
// the dual objective is monotone. When the group's slack budget C_g is
// spent, a single coordinate cannot move (FMP's qp_one can stall there), so
// the step moves mass from the group's constraint with the smallest
// gradient to j instead (an SMO pair step along z_j - z_i, curvature bounded
// by |z_j - z_i|^2): also an ascent step. The primal P(v) = 1/2 |v|^2 +
// sum_g C_g max(0, max_j 1 - v . z_j) is evaluated after each pass; the
// duality gap P - D >= 0 bounds the distance to the optimum, and the solver
// stops when it is below `gap_tolerance` times P (FMP stops on the same
// relative gap, qp_opt: "(ub - lb) / ub < tol").
//
// Deterministic: passes visit constraints in a permutation drawn from
// `seed` and the pass number.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "stages/train/weight_layout.h"

namespace orpose::train {

struct QpOptions {
  double gap_tolerance = 1e-3;  // relative: stop when (P - D) <= tol * P
  int max_passes = 200;
  uint64_t seed = 1;
};

struct QpPass {
  int pass = 0;
  double primal = 0, dual = 0, gap = 0;
  int support_vectors = 0;  // constraints with alpha > 0
};

struct QpReport {
  std::vector<QpPass> passes;
  bool converged = false;
  double primal() const { return passes.empty() ? 0 : passes.back().primal; }
  double dual() const { return passes.empty() ? 0 : passes.back().dual; }
  double gap() const { return passes.empty() ? 0 : passes.back().gap; }
};

class DualQp {
 public:
  // upper: per-entry upper bound of v (+inf = none), size = dimension.
  explicit DualQp(std::vector<double> upper);

  int AddGroup(double C);
  // Adds z (already multiplied by the label) to `group`, alpha = 0.
  // Returns its index (stable until Compact).
  int Add(int group, SparseVector z);
  // Removes every constraint of the groups for which `drop(group)` is
  // true, taking its alpha back out of u. Group ids stay valid (emptied).
  void RemoveGroups(const std::function<bool(int)>& drop);
  // Drops the groups (for which may_drop is true) whose constraints all
  // have alpha 0 and margin v . z above `margin` (FMP's cache shrinking:
  // easy negatives). Returns how many groups were dropped.
  int PruneEasy(double margin, const std::function<bool(int)>& may_drop);

  QpReport Solve(const QpOptions& options, const std::function<void(const QpPass&)>& on_pass = nullptr);

  const std::vector<double>& v() const { return v_; }
  int dims() const { return static_cast<int>(v_.size()); }
  int num_constraints() const { return static_cast<int>(z_.size()); }
  int num_groups() const { return static_cast<int>(group_c_.size()); }
  int64_t bytes() const;
  double alpha(int j) const { return alpha_[j]; }
  int group_of(int j) const { return group_[j]; }
  // The objectives at the current point.
  double Primal() const;
  double Dual() const;

 private:
  void Step(int j);
  void Refresh(const SparseVector& z);  // v = min(u, ub) on z's entries

  std::vector<double> upper_, u_, v_;
  std::vector<SparseVector> z_;
  std::vector<double> norm2_, alpha_;
  std::vector<int> group_;
  std::vector<std::vector<int>> members_;  // per group, its constraints
  std::vector<double> group_c_, group_sum_;
};

}  // namespace orpose::train
