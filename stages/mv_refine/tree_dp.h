// Exact min-sum over the skeleton forest: the inference of one
// coarse-to-fine round of §6.2.4.2.
//
// The thesis solves eq. 6.2 with Fast-PD (Komodakis 2008), a general MRF
// solver. Its graph is the 3DPS tree with head and neck fixed, i.e. a forest
// (one tree per shoulder), on which min-sum dynamic programming is exact:
// messages from the leaves to the roots,
//   m_j(l_p) = min_{l_j} [ U_j(l_j) + Σ_{c ∈ ch(j)} m_c(l_j) + E_j(l_j, l_p) ],
// then the roots' minimisers and back-tracking. O(Σ_edges L_j L_p).
#pragma once

#include <array>
#include <vector>

#include "io/joints.h"

namespace orpose::mvrefine {

struct TreeMinSumProblem {
  std::array<bool, kNumJoints> active{};     // variables of this problem
  std::array<int, kNumJoints> parent{};      // an active parent, or -1 (a root); parent < child
  std::array<int, kNumJoints> num_labels{};  // per active joint, >= 1
  std::array<std::vector<double>, kNumJoints> unary;  // per active joint: num_labels entries
  // Per active joint with an active parent: edge[j][l_j * num_labels[parent] + l_parent].
  std::array<std::vector<double>, kNumJoints> edge;
};

// The minimum energy; `labels` (may be null) gets a minimiser (-1 for
// inactive joints). Ties go to the lowest label.
double SolveTreeMinSum(const TreeMinSumProblem& problem, std::array<int, kNumJoints>* labels);

// The energy of a labelling.
double EvaluateLabels(const TreeMinSumProblem& problem, const std::array<int, kNumJoints>& labels);

// Every labelling enumerated (tests and the benchmark's baseline; the label
// space must stay small). Ties go to the lexicographically first labelling.
double BruteForceMinSum(const TreeMinSumProblem& problem, std::array<int, kNumJoints>* labels);

}  // namespace orpose::mvrefine
