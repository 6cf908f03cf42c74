// The temporal MRF of thesis §4.2.3 over a whole sequence (eq. 4.1):
//
//   E(D) = Σ_p φ_p(d_p) + λ^k Σ_{E^k} ψ^k_pq(d_p, d_q) + λ^t Σ_{E^t} ψ^t_pq(d_p, d_q)
//
// One node per (frame, part), id frame * num_parts + part; kinematic edges
// (parent, child) of the skeleton tree within each frame, temporal edges
// between the same part in consecutive frames (Fig. 4.3), so the graph has
// cycles as soon as a part has a parent and there are two frames. The nodes
// of the first and last frames keep their given positions (§4.2.3.4): one
// label, d = 0. This builds the energy; trws.h minimises it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/options.h"
#include "stages/temporal/displacement.h"
#include "stages/temporal/mrf_problem.h"

namespace orpose::temporal {

// §4.3.1: "λ^k = λ^t = 3, β = 5, α = 0.1, γ = 1.01" (grid search on S1).
struct TemporalEnergyParams {
  double lambda_k = 3.0;  // kinematic weight λ^k, eq. 4.1
  double lambda_t = 3.0;  // temporal weight λ^t, eq. 4.1
  double beta = 5.0;      // data cost of a part without detection, eq. 4.2
  double alpha = 0.1;     // scale of the robust error M, eq. 4.3 (metres)
  double gamma = 1.01;    // confidence offset of C, eq. 4.4 (> 1)
  bool robust_error = true;  // φ = M(C) (eq. 4.2-4.3); false: φ = C, Fig. 4.6 "without ROEF"

  void Describe(OptionsDescriber& d) {
    d.Field("lambda_k", &lambda_k, "kinematic weight lambda^k, eq. 4.1 (thesis: 3)").Min(0);
    d.Field("lambda_t", &lambda_t, "temporal weight lambda^t, eq. 4.1 (thesis: 3)").Min(0);
    d.Field("beta", &beta, "data cost of an undetected part, eq. 4.2 (thesis: 5)").Min(0);
    d.Field("alpha", &alpha, "robust error scale in metres, eq. 4.3 (thesis: 0.1)").Min(0);
    d.Field("gamma", &gamma, "blob confidence offset, eq. 4.4, must exceed 1 (thesis: 1.01)").Min(1);
    d.Field("robust_error", &robust_error,
            "data term M(C) with the robust error of eq. 4.3; false: C itself (Fig. 4.6 without ROEF)");
  }
  bool Check(std::string* why) const;
};

struct Blob {
  Eigen::Vector3d centroid;  // metres
  double confidence = 1;     // in [0, 1], §4.2.1
};

struct SequenceMrfInput {
  int num_parts = 0;
  int num_frames = 0;
  std::vector<int> parent;                 // kinematic tree over parts, −1 for the root (Fig. 4.2)
  std::vector<double> mean_length;         // μ_{p,parent(p)} in metres, eq. 4.5 (unused for roots)
  std::vector<Eigen::Vector3d> position;   // initial positions, [frame * num_parts + part]
  std::vector<std::vector<Blob>> blobs;    // detections, [frame * num_parts + part]
  bool fix_first_last = true;              // first and last frames keep their positions (§4.2.3.4)
  bool fix_last = true;                    // with fix_first_last: false leaves the last frame free (no given last pose)
};

// How the pairwise terms are stored (all give the same energy).
enum class PairwiseForm {
  kDense,            // tables L_p × L_q, evaluated once (memory: 8 L² bytes per edge)
  kFunction,         // DisplacementPairwise, on the fly
  kDifferenceTable,  // DisplacementPairwise with its difference table where both ends share the cube
};

// M(x) = x² / (x² + α²), eq. 4.3.
double RobustError(double x, double alpha);

// φ_p(d) for every label, eq. 4.2 with C of eq. 4.4 (φ = C when !params.robust_error).
std::vector<double> DataTerm(const Eigen::Vector3d& position, const DisplacementLabels& labels,
                             const std::vector<Blob>& blobs, const TemporalEnergyParams& params);

// Empty when `in` is consistent, else what is wrong (a user error).
std::string CheckSequenceInput(const SequenceMrfInput& in);

// The MRF of eq. 4.1; `in` must pass CheckSequenceInput (checked).
MrfProblem BuildSequenceMrf(const SequenceMrfInput& in, const TemporalEnergyParams& params,
                            std::shared_ptr<const DisplacementLabels> labels, PairwiseForm form);

}  // namespace orpose::temporal
