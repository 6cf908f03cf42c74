#include "stages/train/mixtures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "io/joints.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {
namespace {

// The joint whose offset labels `joint`'s mixtures, and the sign: child
// minus parent for every joint but the root, whose reference is its first
// child (offset taken child minus root as well).
int Reference(const std::vector<int>& parents, int joint) {
  if (parents[joint] >= 0) return parents[joint];
  for (size_t c = 0; c < parents.size(); ++c) {
    if (parents[c] == joint) return static_cast<int>(c);
  }
  return joint;
}

}  // namespace

Status ClusterMixtures(const std::vector<PositiveExample>& positives, const std::vector<int>& parents, int K,
                       bool in_3d, uint64_t seed, MixtureAssignment* out) {
  const int J = static_cast<int>(parents.size());
  out->labels.assign(positives.size(), std::vector<int>(J, 0));
  for (int j = 0; j < J; ++j) {
    const int ref = Reference(parents, j);
    const bool root = parents[j] < 0;
    std::vector<int> members;
    cv::Mat points(0, in_3d ? 3 : 2, CV_32F);
    for (size_t e = 0; e < positives.size(); ++e) {
      const PositiveExample& p = positives[e];
      const int a = root ? ref : j, b = root ? j : ref;  // offset a - b
      if (in_3d) {
        if (!std::isfinite(p.z[a]) || !std::isfinite(p.z[b])) continue;
        const float row[3] = {float(p.x[a] - p.x[b]), float(p.y[a] - p.y[b]), float(p.z[a] - p.z[b])};
        points.push_back(cv::Mat(1, 3, CV_32F, const_cast<float*>(row)));
      } else {
        const float row[2] = {float(p.col[a] - p.col[b]), float(p.row[a] - p.row[b])};
        points.push_back(cv::Mat(1, 2, CV_32F, const_cast<float*>(row)));
      }
      members.push_back(static_cast<int>(e));
    }
    if (static_cast<int>(members.size()) < K) {
      return Status::Error("joint " + std::string(kJointNames[j]) + ": " + std::to_string(members.size()) +
                           " positives for " + std::to_string(K) + " mixtures");
    }
    cv::theRNG().state = seed * 7919 + static_cast<uint64_t>(j) + 1;
    cv::Mat labels, centres;
    cv::kmeans(points, K, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4), 5,
               cv::KMEANS_PP_CENTERS, centres);
    // Order the clusters by their centre (x, then y) so labels do not depend
    // on k-means' arbitrary numbering.
    std::vector<int> order(K);
    for (int k = 0; k < K; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const float* ca = centres.ptr<float>(a);
      const float* cb = centres.ptr<float>(b);
      return std::make_pair(ca[0], ca[1]) < std::make_pair(cb[0], cb[1]);
    });
    std::vector<int> rank(K);
    for (int k = 0; k < K; ++k) rank[order[k]] = k;
    for (size_t m = 0; m < members.size(); ++m) out->labels[members[m]][j] = rank[labels.at<int>(static_cast<int>(m))];
  }
  return Status::Ok();
}

void UpdateMeans(const std::vector<PositiveExample>& positives, const MixtureAssignment& mixtures,
                 Pose3dpsModel* model) {
  for (int j = 0; j < model->num_parts(); ++j) {
    PartModel& part = model->parts[j];
    if (part.parent < 0) continue;
    const int q = part.parent;
    for (int k = 0; k < part.num_mixtures(); ++k) {
      double sc = 0, sr = 0, sx = 0, sy = 0, sz = 0;
      int n = 0, n3 = 0;
      std::vector<double> lengths;
      for (size_t e = 0; e < positives.size(); ++e) {
        if (mixtures.labels[e][j] != k) continue;
        const PositiveExample& p = positives[e];
        sc += p.col[j] - p.col[q];
        sr += p.row[j] - p.row[q];
        ++n;
        if (std::isfinite(p.z[j]) && std::isfinite(p.z[q])) {
          const double dx = p.x[j] - p.x[q], dy = p.y[j] - p.y[q], dz = p.z[j] - p.z[q];
          sx += dx;
          sy += dy;
          sz += dz;
          lengths.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
          ++n3;
        }
      }
      DisplacementMean& m = part.mixtures[k].mean;
      if (n > 0) {
        m.ac = sc / n;
        m.ar = sr / n;
      }
      if (n3 > 0) {
        m.ax = sx / n3;
        m.ay = sy / n3;
        m.az = sz / n3;
        std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
        m.length = lengths[lengths.size() / 2];
      }
    }
  }
}

Pose3dpsModel MakeModelShape(const std::vector<PositiveExample>& positives, const MixtureAssignment& mixtures,
                             const std::vector<int>& parents, const ModelShapeOptions& shape,
                             const std::vector<std::string>& descriptors, int feature_dims, int cell_size) {
  Pose3dpsModel m;
  m.descriptors = descriptors;
  m.feature_dims = feature_dims;
  m.cell_size = cell_size;
  ParsePairwiseType(shape.pairwise, &m.pairwise);
  m.max_dist_3d_m = shape.max_dist_3d_m;
  const int K = shape.mixtures;
  for (size_t j = 0; j < parents.size(); ++j) {
    PartModel part;
    part.joint = kJointNames[j];
    part.parent = parents[j];
    part.filter_rows = part.filter_cols = shape.filter_cells;
    part.mixtures.resize(K);
    for (MixtureModel& mix : part.mixtures) {
      mix.filter.assign(static_cast<size_t>(shape.filter_cells) * shape.filter_cells * feature_dims, 0.0f);
    }
    m.parts.push_back(std::move(part));
  }
  for (PartModel& part : m.parts) {
    if (part.parent < 0) continue;
    part.cooccurrence.assign(K, std::vector<double>(K, 0.0));
  }
  // Deformation: FMP starts from a small quadratic penalty, the bound itself.
  const WeightLayout layout(m);
  std::vector<double> v(layout.size(), 0.0);
  for (int d = 0; d < layout.size(); ++d) v[d] = std::min(0.0, layout.upper_bound()[d]);
  layout.ToModel(v, &m);
  UpdateMeans(positives, mixtures, &m);
  // The templates match a person model_height_px tall (training_data.h):
  // what depth gating needs (stages/pose3dps/infer_frame.h).
  m.model_height_px = shape.model_height_px;
  // Per-edge longest part (Alg. 5.1's maxDist3D per edge): the 99th
  // percentile of the positives' 3D lengths, +25 % and 5 cm for people
  // larger than the training set's, capped at maxDist3D.
  for (size_t j = 0; j < parents.size() && IsPsi3D(m.pairwise); ++j) {
    const int q = parents[j];
    if (q < 0) continue;
    std::vector<double> lengths;
    for (const PositiveExample& p : positives) {
      if (!std::isfinite(p.z[j]) || !std::isfinite(p.z[q])) continue;
      lengths.push_back(std::hypot(p.x[j] - p.x[q], p.y[j] - p.y[q], p.z[j] - p.z[q]));
    }
    if (lengths.size() < 20) continue;  // too few to say: maxDist3D
    std::sort(lengths.begin(), lengths.end());
    const double p99 = lengths[std::min(lengths.size() - 1, lengths.size() * 99 / 100)];
    m.parts[j].max_length_m = std::min(shape.max_dist_3d_m, 1.25 * p99 + 0.05);
  }
  return m;
}

}  // namespace orpose::train
