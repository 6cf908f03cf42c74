#include "stages/train/dual_qp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "io/status.h"

namespace orpose::train {

DualQp::DualQp(std::vector<double> upper)
    : upper_(std::move(upper)), u_(upper_.size(), 0.0), v_(upper_.size(), 0.0) {
  for (size_t d = 0; d < upper_.size(); ++d) v_[d] = std::min(0.0, upper_[d]);
}

int DualQp::AddGroup(double C) {
  group_c_.push_back(C);
  group_sum_.push_back(0);
  members_.emplace_back();
  return static_cast<int>(group_c_.size()) - 1;
}

int DualQp::Add(int group, SparseVector z) {
  ORPOSE_CHECK(group >= 0 && group < num_groups());
  norm2_.push_back(z.SquaredNorm());
  z_.push_back(std::move(z));
  alpha_.push_back(0);
  group_.push_back(group);
  members_[group].push_back(static_cast<int>(z_.size()) - 1);
  return static_cast<int>(z_.size()) - 1;
}

void DualQp::Refresh(const SparseVector& z) {
  for (const SparseVector::Segment& g : z.segments) {
    for (int i = g.offset; i < g.offset + g.length; ++i) v_[i] = std::min(u_[i], upper_[i]);
  }
}

void DualQp::RemoveGroups(const std::function<bool(int)>& drop) {
  size_t w = 0;
  for (size_t j = 0; j < z_.size(); ++j) {
    if (drop(group_[j])) {
      if (alpha_[j] != 0) {
        z_[j].AddTo(-alpha_[j], &u_);
        Refresh(z_[j]);
        group_sum_[group_[j]] -= alpha_[j];
      }
      continue;
    }
    if (w != j) {
      z_[w] = std::move(z_[j]);
      norm2_[w] = norm2_[j];
      alpha_[w] = alpha_[j];
      group_[w] = group_[j];
    }
    ++w;
  }
  z_.resize(w);
  norm2_.resize(w);
  alpha_.resize(w);
  group_.resize(w);
  for (size_t g = 0; g < group_sum_.size(); ++g) {
    if (drop(static_cast<int>(g))) group_sum_[g] = 0;
    members_[g].clear();
  }
  for (size_t j = 0; j < z_.size(); ++j) members_[group_[j]].push_back(static_cast<int>(j));
}

int DualQp::PruneEasy(double margin, const std::function<bool(int)>& may_drop) {
  std::vector<char> easy(group_c_.size(), 1);  // every constraint of the group easy and alpha 0
  std::vector<char> seen(group_c_.size(), 0);
  for (size_t j = 0; j < z_.size(); ++j) {
    const int g = group_[j];
    seen[g] = 1;
    if (alpha_[j] != 0 || z_[j].Dot(v_) <= margin || !may_drop(g)) easy[g] = 0;
  }
  int dropped = 0;
  for (size_t g = 0; g < easy.size(); ++g) dropped += seen[g] && easy[g];
  RemoveGroups([&](int g) { return seen[g] && easy[g]; });
  return dropped;
}

void DualQp::Step(int j) {
  if (norm2_[j] <= 0) return;
  const double grad = 1.0 - z_[j].Dot(v_);
  const double a = alpha_[j];
  if (a == 0 && grad <= 0) return;
  const int g = group_[j];
  const double hi = std::max(0.0, group_c_[g] - (group_sum_[g] - a));
  const double target = a + grad / norm2_[j];
  const double next = std::clamp(target, 0.0, hi);
  const double delta = next - a;
  if (delta != 0) {
    alpha_[j] = next;
    group_sum_[g] += delta;
    z_[j].AddTo(delta, &u_);
    Refresh(z_[j]);
  }
  if (target <= hi || members_[g].size() < 2) return;
  // The budget is spent: move mass from the group's least violated member.
  const double gj = 1.0 - z_[j].Dot(v_);
  int i = -1;
  double gi = 0;
  for (int m : members_[g]) {
    if (m == j || alpha_[m] <= 0) continue;
    const double gm = 1.0 - z_[m].Dot(v_);
    if (i < 0 || gm < gi) {
      i = m;
      gi = gm;
    }
  }
  if (i < 0 || gj - gi <= 1e-12) return;
  const double curvature = norm2_[j] + norm2_[i] - 2 * z_[j].Dot(z_[i]);
  if (curvature <= 0) return;
  const double t = std::min(alpha_[i], (gj - gi) / curvature);
  alpha_[j] += t;
  alpha_[i] -= t;
  z_[j].AddTo(t, &u_);
  z_[i].AddTo(-t, &u_);
  Refresh(z_[j]);
  Refresh(z_[i]);
}

double DualQp::Primal() const {
  std::vector<double> worst(group_c_.size(), 0.0);
  for (size_t j = 0; j < z_.size(); ++j) {
    worst[group_[j]] = std::max(worst[group_[j]], 1.0 - z_[j].Dot(v_));
  }
  double loss = 0;
  for (size_t g = 0; g < worst.size(); ++g) loss += group_c_[g] * worst[g];
  double reg = 0;
  for (double x : v_) reg += x * x;
  return 0.5 * reg + loss;
}

double DualQp::Dual() const {
  double sum_alpha = 0;
  for (double a : alpha_) sum_alpha += a;
  double reg = 0, bound = 0;
  for (size_t d = 0; d < v_.size(); ++d) {
    reg += v_[d] * v_[d];
    if (std::isfinite(upper_[d])) bound += std::max(0.0, u_[d] - upper_[d]) * upper_[d];
  }
  return sum_alpha - 0.5 * reg - bound;
}

QpReport DualQp::Solve(const QpOptions& options, const std::function<void(const QpPass&)>& on_pass) {
  QpReport report;
  std::vector<int> order(z_.size());
  std::iota(order.begin(), order.end(), 0);
  for (int pass = 1; pass <= options.max_passes; ++pass) {
    std::mt19937_64 rng(options.seed * 1000003ULL + static_cast<uint64_t>(pass));
    std::shuffle(order.begin(), order.end(), rng);
    for (int j : order) Step(j);
    QpPass p;
    p.pass = pass;
    p.primal = Primal();
    p.dual = Dual();
    p.gap = std::max(0.0, p.primal - p.dual);
    for (double a : alpha_) p.support_vectors += a > 0;
    report.passes.push_back(p);
    if (on_pass) on_pass(p);
    if (p.gap <= options.gap_tolerance * std::max(p.primal, 1e-12)) {
      report.converged = true;
      break;
    }
  }
  return report;
}

int64_t DualQp::bytes() const {
  int64_t b = 0;
  for (const SparseVector& z : z_) {
    b += static_cast<int64_t>(z.values.size() * sizeof(float) + z.segments.size() * sizeof(SparseVector::Segment));
  }
  return b;
}

}  // namespace orpose::train
