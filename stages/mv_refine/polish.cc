// The continuous polish of refine.h: Ceres's GradientProblemSolver (L-BFGS)
// on the ε-smoothed eq. 6.2 with the analytic gradients of energy.h.
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include "stages/mv_refine/refine.h"

namespace orpose::mvrefine {
namespace {

class SkeletonEnergyFunction : public ceres::FirstOrderFunction {
 public:
  SkeletonEnergyFunction(const MultiViewEnergy& energy, const fusion::Joints3& base,
                         const std::array<bool, kNumJoints>& free_joints, double soft_abs)
      : energy_(energy), base_(base), soft_(soft_abs) {
    for (int j = 0; j < kNumJoints; ++j) {
      index_[j] = free_joints[j] ? n_++ : -1;
      if (free_joints[j]) vars_.push_back(j);
    }
  }
  int NumParameters() const override { return 3 * n_; }
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    fusion::Joints3 P = base_;
    for (int k = 0; k < n_; ++k) P[vars_[k]] = Eigen::Vector3d(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
    double e = 0;
    std::vector<Eigen::Vector3d> g(n_, Eigen::Vector3d::Zero());
    for (int j = 0; j < kNumJoints; ++j) {
      if (!fusion::Has(P, j)) continue;
      const int ij = index_[j];
      if (ij >= 0) {
        Eigen::Vector3d gu;
        e += energy_.Unary(j, P[j], soft_, nullptr, &gu);
        g[ij] += gu;
      }
      const int q = kTreeParent[j];
      if (q < 0 || !fusion::Has(P, q)) continue;
      const int iq = index_[q];
      if (ij < 0 && iq < 0) continue;
      Eigen::Vector3d gc, gp;
      e += energy_.Pairwise(j, P[j], P[q], soft_, &gc, &gp);
      if (ij >= 0) g[ij] += gc;
      if (iq >= 0) g[iq] += gp;
    }
    *cost = e;
    if (gradient) {
      for (int k = 0; k < n_; ++k)
        for (int a = 0; a < 3; ++a) gradient[3 * k + a] = g[k][a];
    }
    return true;
  }
  const std::vector<int>& vars() const { return vars_; }

 private:
  const MultiViewEnergy& energy_;
  fusion::Joints3 base_;
  double soft_;
  std::array<int, kNumJoints> index_{};
  std::vector<int> vars_;
  int n_ = 0;
};

}  // namespace

int PolishSkeleton(const MultiViewEnergy& energy, const std::array<bool, kNumJoints>& free_joints, double soft_abs,
                   int max_iterations, fusion::Joints3* joints) {
  auto* f = new SkeletonEnergyFunction(energy, *joints, free_joints, soft_abs);
  const std::vector<int> vars = f->vars();
  if (vars.empty()) {
    delete f;
    return 0;
  }
  std::vector<double> x;
  for (int j : vars)
    for (int a = 0; a < 3; ++a) x.push_back((*joints)[j][a]);
  ceres::GradientProblem problem(f);  // takes ownership
  ceres::GradientProblemSolver::Options o;
  o.line_search_direction_type = ceres::LBFGS;
  o.max_num_iterations = max_iterations;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary s;
  ceres::Solve(o, problem, x.data(), &s);
  for (size_t k = 0; k < vars.size(); ++k) (*joints)[vars[k]] = Eigen::Vector3d(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
  return static_cast<int>(s.iterations.size());
}

}  // namespace orpose::mvrefine
