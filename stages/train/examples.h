// Feature vectors of the SVM's examples (weight_layout.h), and the latent
// step: the best mixtures of a positive at its annotated positions.
#pragma once

#include <vector>

#include "stages/part_scoring/feature_pyramid.h"
#include "stages/pose3dps/detection.h"
#include "stages/train/training_data.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {

// Phi' of a positive with the given mixture per joint.
SparseVector PositiveFeatures(const Pose3dpsModel& model, const WeightLayout& layout, const PositiveExample& pos,
                              const std::vector<int>& mixtures);

// Phi' of a detected configuration (pose3dps candidate) on `pyramid`, the
// pyramid the score maps were computed from (candidate.level indexes it).
SparseVector CandidateFeatures(const Pose3dpsModel& model, const WeightLayout& layout, const FeaturePyramid& pyramid,
                               const SkeletonCandidate& candidate);

// Phi' of one part's template alone (stage 1: parts trained independently):
// the patch at block (part, mixture) and its bias.
SparseVector PartFeatures(const WeightLayout& layout, int part, int mixture, const float* patch);

// The latent step (Yang & Ramanan's latent mixtures, positions fixed to the
// annotation): argmax over every joint's mixture of S at the positive's
// cells, by exact max-sum over the tree with K states per joint (unary
// w_i^k . patch + b_i^k, pairwise w_ij^k . psi_k + b_ij^{k,t}). 3D pairwise
// types need the positive's 3D (has_3d()).
std::vector<int> BestMixtures(const Pose3dpsModel& model, const PositiveExample& pos, double* score = nullptr);

}  // namespace orpose::train
