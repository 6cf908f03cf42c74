// Platt scaling: a score s (here a part template's response, eq. 5.2's
// appearance term) becomes a calibrated probability
//
//   P(y = 1 | s) = 1 / (1 + exp(A s + B)),
//
// J. Platt, "Probabilistic outputs for support vector machines and
// comparisons to regularized likelihood methods", 1999, with the numerically
// robust fit of H.-T. Lin, C.-J. Lin, R. C. Weng, "A note on Platt's
// probabilistic outputs for support vector machines", Machine Learning 68,
// 2007 (their Algorithm 1): targets smoothed by the class priors
// (t+ = (N+ + 1)/(N+ + 2), t- = 1/(N- + 2)), Newton's method with a
// backtracking line search (Armijo, 1e-4) on the negative log-likelihood,
// the Hessian regularised by sigma, and log(1 + exp(.)) evaluated without
// overflow on either sign.
//
// Why here: Φconf of eq. 6.3 expects conf in [0, 1] (the thesis's part
// detector was a sigmoid network, §6.2.2); our part templates give unbounded
// scores. mv_refine maps them through (A, B) fitted on training data before
// the distance transform.
//
// The calibration file (written by `orpose train calibration`,
// train_calibration.h; read by mv_refine):
//   {"format": "orpose.platt", "version": 1, "A": -1.3, "B": 2.1,
//    "joints": {"left_wrist": {"A": ..., "B": ...}, ...},   // optional per-joint overrides
//    "source": "free text: what it was fitted on"}
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/joints.h"
#include "io/status.h"

namespace orpose::mvrefine {

struct PlattParams {
  double A = -1, B = 0;
  // Stable for large |A s + B|.
  double Probability(double score) const;
};

struct PlattFitOptions {
  int max_iterations = 100;   // Lin et al.: 100
  double min_step = 1e-10;    // line search gives up below this step
  double sigma = 1e-12;       // Hessian regulariser
  double epsilon = 1e-5;      // gradient stopping tolerance
};

struct PlattFitResult {
  PlattParams params;
  int iterations = 0;
  bool converged = false;     // the gradient fell below epsilon
  double neg_log_likelihood = 0;
};

// `labels` are 0/1; both classes must occur. Errors are user errors (empty
// set, one class only, mismatched sizes, non-finite scores).
Status FitPlatt(const std::vector<double>& scores, const std::vector<int>& labels, const PlattFitOptions& options,
                PlattFitResult* out);

// Per-joint parameters (the global pair where a joint has no override).
struct PlattCalibration {
  PlattParams global;
  std::array<PlattParams, kNumJoints> joints;
  std::array<bool, kNumJoints> has_joint{};
  std::string source;
  const PlattParams& For(int joint) const { return has_joint[joint] ? joints[joint] : global; }
};

Status ReadPlattFile(const std::string& path, PlattCalibration* out);
Status WritePlattFile(const std::string& path, const PlattCalibration& calibration);

}  // namespace orpose::mvrefine
