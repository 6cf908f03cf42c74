// The 3DPS model as one weight vector, and configurations as sparse feature
// vectors Phi(I, D, l, t), so that S(I, D, l, t) = w . Phi (eq. 5.2) and the
// structured SVM of Yang & Ramanan 2013 (§5.2.5: "using the same approach")
// can learn every parameter at once.
//
// Layout (WeightLayout), per part i and mixture k: the template w_i^k
// (filter_rows x filter_cols x D, the model's [r][c][d] order), the bias
// b_i^k; per non-root part i and child mixture k: the deformation w_ij^k
// (PsiDims values, pairwise.h); per non-root part i: the co-occurrence
// biases b_ij^{k,t} (K_i x K_parent).
//
// The SVM works in a rescaled space: the learned vector v and the features
// phi' = phi * s carry a per-entry scale s and the model's weights are
// w = v * s, so w . phi = v . phi'. The scale only changes what the
// regulariser 1/2 |v|^2 costs per entry:
//  - biases: s = 10, DPM's bias feature value (Felzenszwalb et al. 2010,
//    voc-release "model.features.bias = 10"), so biases are cheap to move;
//  - metric pairwise entries (psi_3D: dx, |d3D| ...): s = 10 per metre,
//    i.e. decimetres, and 100 for squared metres: a displacement of a few
//    centimetres would otherwise need weights in the hundreds to matter
//    next to the cell entries (FMP's dx is in cells, ~1);
//  - templates and cell entries: s = 1.
// Bounds (FMP keeps the quadratic deformation weights bounded away from
// zero, "model.defs{i}.w >= 0.01" on the negated quadratic terms): every
// squared entry (dc^2, dr^2, dx^2, dy^2, dz^2) has v <= -0.01, which also
// gives psi2d the concave deformation its distance transform needs.
#pragma once

#include <cstdint>
#include <vector>

#include "stages/pose3dps/model.h"

namespace orpose::train {

// A sparse vector: contiguous segments of the weight vector.
struct SparseVector {
  struct Segment {
    int32_t offset = 0;  // first entry in the weight vector
    int32_t length = 0;
    int32_t start = 0;   // first value in `values`
  };
  std::vector<Segment> segments;
  std::vector<float> values;

  void Add(int offset, const float* v, int n);
  void Add(int offset, float v) { Add(offset, &v, 1); }
  double Dot(const std::vector<double>& w) const;
  // Dot with another sparse vector; both must have segments in increasing,
  // non-overlapping offset order (every vector built here has).
  double Dot(const SparseVector& other) const;
  double SquaredNorm() const;
  // w += a * this
  void AddTo(double a, std::vector<double>* w) const;
};

class WeightLayout {
 public:
  // The model's shape: parts, parents, mixtures, filter sizes, feature_dims,
  // pairwise type (weights are ignored).
  explicit WeightLayout(const Pose3dpsModel& shape);

  int size() const { return size_; }
  int filter_offset(int part, int k) const { return filter_[part][k]; }
  int bias_offset(int part, int k) const { return bias_[part][k]; }
  int deformation_offset(int part, int k) const { return deformation_[part][k]; }
  int cooccurrence_offset(int part, int k, int t) const;
  int filter_size(int part) const { return filter_len_[part]; }
  int psi_dims() const { return psi_dims_; }

  // Per-entry scale s (see above) and upper bound (+inf when none).
  const std::vector<double>& scale() const { return scale_; }
  const std::vector<double>& upper_bound() const { return upper_; }

  // v (SVM space) -> the model's weights (w = v * s), and back.
  void ToModel(const std::vector<double>& v, Pose3dpsModel* model) const;
  std::vector<double> FromModel(const Pose3dpsModel& model) const;

 private:
  std::vector<std::vector<int>> filter_, bias_, deformation_;
  std::vector<int> cooc_, filter_len_, parent_mixtures_, mixtures_;
  std::vector<double> scale_, upper_;
  int psi_dims_ = 0;
  int size_ = 0;
};

// Scale of each psi entry of a pairwise type (pairwise.h order).
std::vector<double> PsiScale(PairwiseType type);
// Which psi entries are squared (bounded above by -0.01).
std::vector<bool> PsiSquared(PairwiseType type);

// What a configuration needs per part to make its feature vector.
struct PartPlacement {
  int mixture = 0;
  const float* patch = nullptr;  // filter_rows x filter_cols x D features under the template
  double col = 0, row = 0;       // cell coordinates at the configuration's level
  double x = 0, y = 0, z = 0;    // camera frame, metres (3D types)
};

// Phi' (SVM space) of a full configuration of `model` (means from it).
SparseVector ConfigurationFeatures(const Pose3dpsModel& model, const WeightLayout& layout,
                                   const std::vector<PartPlacement>& parts);

}  // namespace orpose::train
