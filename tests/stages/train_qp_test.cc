// The structured SVM's dual coordinate-descent QP (stages/train/dual_qp.h):
// optimum of problems with a closed form, of a small problem against a
// brute-force grid over the primal, the upper bounds, shared slacks, the
// monotone dual and a gap that ends below the tolerance.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "stages/train/dual_qp.h"

namespace orpose::train {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SparseVector Vec(std::initializer_list<float> v) {
  SparseVector s;
  s.Add(0, std::data(v), static_cast<int>(v.size()));
  return s;
}

TEST(DualQp, OneExampleMatchesTheClosedForm) {
  // min 1/2 v^2 + C max(0, 1 - a v): v* = min(1/a, C a).
  for (double a : {0.5, 1.0, 3.0}) {
    for (double C : {0.01, 0.2, 10.0}) {
      DualQp qp({kInf});
      qp.Add(qp.AddGroup(C), Vec({static_cast<float>(a)}));
      QpOptions o;
      o.gap_tolerance = 1e-9;
      const QpReport r = qp.Solve(o);
      EXPECT_TRUE(r.converged);
      EXPECT_NEAR(qp.v()[0], std::min(1 / a, C * a), 1e-9) << "a " << a << " C " << C;
      EXPECT_NEAR(r.primal(), r.dual(), 1e-9);
    }
  }
}

double Primal(const std::vector<std::vector<float>>& z, const std::vector<int>& group, const std::vector<double>& C,
              double v0, double v1) {
  std::vector<double> worst(C.size(), 0);
  for (size_t j = 0; j < z.size(); ++j) {
    worst[group[j]] = std::max(worst[group[j]], 1 - (v0 * z[j][0] + v1 * z[j][1]));
  }
  double p = 0.5 * (v0 * v0 + v1 * v1);
  for (size_t g = 0; g < C.size(); ++g) p += C[g] * worst[g];
  return p;
}

TEST(DualQp, SmallProblemWithSharedSlacksAndABoundReachesTheBruteForceOptimum) {
  std::mt19937 rng(11);
  std::normal_distribution<float> n01(0, 1);
  for (int trial = 0; trial < 4; ++trial) {
    const double bound = trial % 2 ? -0.3 : kInf;  // v1 <= -0.3 in odd trials
    DualQp qp({kInf, bound});
    std::vector<std::vector<float>> z;
    std::vector<int> group;
    std::vector<double> C;
    for (int g = 0; g < 5; ++g) {
      C.push_back(0.5 + 0.25 * g);
      const int id = qp.AddGroup(C.back());
      for (int k = 0; k < 1 + g % 3; ++k) {  // groups of 1-3 constraints share a slack
        const float y = g < 2 ? 1.0f : -1.0f;
        z.push_back({y * (n01(rng) + (g < 2 ? 1.5f : -1.5f)), y * n01(rng)});
        group.push_back(id);
        qp.Add(id, Vec({z.back()[0], z.back()[1]}));
      }
    }
    QpOptions o;
    o.gap_tolerance = 1e-7;
    o.max_passes = 20000;
    double last_dual = -kInf;
    const QpReport r = qp.Solve(o, [&](const QpPass& p) {
      EXPECT_GE(p.dual, last_dual - 1e-12) << "the dual never decreases";
      EXPECT_GE(p.gap, 0);
      last_dual = p.dual;
    });
    ASSERT_TRUE(r.converged) << "trial " << trial << " gap " << r.gap();
    if (std::isfinite(bound)) {
      EXPECT_LE(qp.v()[1], bound + 1e-12);
    }
    // Brute force: the primal's minimum on a fine grid, then refined.
    double best = kInf, b0 = 0, b1 = 0;
    for (double step : {0.01, 0.0005}) {
      const double c0 = b0, c1 = b1, span = step == 0.01 ? 3.0 : 0.02;
      for (double v0 = c0 - span; v0 <= c0 + span; v0 += step) {
        for (double v1 = c1 - span; v1 <= c1 + span; v1 += step) {
          if (v1 > bound) continue;
          const double p = Primal(z, group, C, v0, v1);
          if (p < best) {
            best = p;
            b0 = v0;
            b1 = v1;
          }
        }
      }
    }
    // The primal is 1-strongly convex, so P(v) <= P* + 1e-6 also puts v
    // within sqrt(2e-6) of the optimum.
    EXPECT_LE(r.primal(), best + 1e-6) << "trial " << trial;
    EXPECT_NEAR(r.primal(), Primal(z, group, C, qp.v()[0], qp.v()[1]), 1e-9);
  }
}

TEST(DualQp, RemovingAndPruningGroupsKeepsTheSolutionConsistent) {
  DualQp qp({kInf, kInf});
  const int pos = qp.AddGroup(1.0);
  qp.Add(pos, Vec({1.0f, 0.0f}));
  const int easy = qp.AddGroup(1.0);
  qp.Add(easy, Vec({5.0f, 0.0f}));  // v . z = 5 v0 far above 1 at the optimum
  const int other = qp.AddGroup(1.0);
  qp.Add(other, Vec({0.0f, 1.0f}));
  QpOptions o;
  o.gap_tolerance = 1e-9;
  qp.Solve(o);
  EXPECT_NEAR(qp.v()[0], 1.0, 1e-9);
  EXPECT_NEAR(qp.v()[1], 1.0, 1e-9);
  EXPECT_EQ(qp.PruneEasy(1.0, [&](int g) { return g == easy; }), 1);
  EXPECT_EQ(qp.num_constraints(), 2);
  qp.RemoveGroups([&](int g) { return g == other; });
  EXPECT_NEAR(qp.v()[1], 0.0, 1e-12) << "its alpha is taken back out of w";
  const QpReport r = qp.Solve(o);
  EXPECT_NEAR(r.primal(), 0.5, 1e-9);
  EXPECT_NEAR(r.primal(), r.dual(), 1e-9);
}

}  // namespace
}  // namespace orpose::train
