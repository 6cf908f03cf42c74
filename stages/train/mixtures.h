// Mixture labels and the model's geometry from the positives (§5.2.5 after
// Yang & Ramanan 2013: "mixtures from clustering"): per joint, k-means of
// the joint's offset from its parent (the root: its child's offset from it,
// the neck's from the head), in 2D cells of the positive's level (the thesis
// found clustering in 3D worse, §5.3.2; `3d` clusters the camera-frame 3D
// offsets instead, of positives with depth). Then per (joint, mixture) the
// means the pairwise terms are centred on: ac, ar (cells), ax, ay, az and
// the part length a (metres; the median length, robust to the depth noise
// at limbs' silhouettes).
#pragma once

#include <cstdint>
#include <vector>

#include "stages/pose3dps/model.h"
#include "stages/train/training_data.h"

namespace orpose::train {

struct MixtureAssignment {
  std::vector<std::vector<int>> labels;  // [positive][joint]
};

// k-means (OpenCV, k-means++ seeding, 5 attempts) with the seed; a joint with
// fewer positives than K is an error.
Status ClusterMixtures(const std::vector<PositiveExample>& positives, const std::vector<int>& parents, int K,
                       bool in_3d, uint64_t seed, MixtureAssignment* out);

// The model shape (templates zero, deformation at FMP's initial
// [0, -0.01, 0, -0.01]-like values: quadratic entries -0.01 in SVM units)
// with means from the labels, model_height_px, and per-edge longest parts
// from the positives' 3D lengths.
Pose3dpsModel MakeModelShape(const std::vector<PositiveExample>& positives, const MixtureAssignment& mixtures,
                             const std::vector<int>& parents, const ModelShapeOptions& shape,
                             const std::vector<std::string>& descriptors, int feature_dims, int cell_size);

// Recomputes every mixture's means from (new) labels, keeping the weights.
void UpdateMeans(const std::vector<PositiveExample>& positives, const MixtureAssignment& mixtures,
                 Pose3dpsModel* model);

}  // namespace orpose::train
