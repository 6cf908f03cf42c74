#include "stages/train/examples.h"

#include <limits>

namespace orpose::train {
namespace {

PartPlacement Place(const PositiveExample& pos, int j, int mixture, int patch_len) {
  PartPlacement p;
  p.mixture = mixture;
  p.patch = pos.patches.data() + static_cast<size_t>(j) * patch_len;
  p.col = pos.col[j];
  p.row = pos.row[j];
  p.x = pos.x[j];
  p.y = pos.y[j];
  p.z = pos.z[j];
  return p;
}

double Dot(const std::vector<float>& w, const float* f) {
  double s = 0;
  for (size_t i = 0; i < w.size(); ++i) s += static_cast<double>(w[i]) * f[i];
  return s;
}

}  // namespace

SparseVector PositiveFeatures(const Pose3dpsModel& model, const WeightLayout& layout, const PositiveExample& pos,
                              const std::vector<int>& mixtures) {
  std::vector<PartPlacement> parts;
  for (int j = 0; j < model.num_parts(); ++j) parts.push_back(Place(pos, j, mixtures[j], layout.filter_size(j)));
  return ConfigurationFeatures(model, layout, parts);
}

SparseVector CandidateFeatures(const Pose3dpsModel& model, const WeightLayout& layout, const FeaturePyramid& pyramid,
                               const SkeletonCandidate& candidate) {
  const FeatureLevel& level = pyramid.levels.at(candidate.level);
  std::vector<float> patches;
  for (int j = 0; j < model.num_parts(); ++j) {
    const JointCandidate& jc = candidate.joints[j];
    ExtractPatch(level, jc.cell_row, jc.cell_col, model.parts[j].filter_rows, model.parts[j].filter_cols, &patches);
  }
  std::vector<PartPlacement> parts;
  size_t at = 0;
  for (int j = 0; j < model.num_parts(); ++j) {
    const JointCandidate& jc = candidate.joints[j];
    PartPlacement p;
    p.mixture = jc.mixture;
    p.patch = patches.data() + at;
    at += layout.filter_size(j);
    p.col = jc.cell_col;
    p.row = jc.cell_row;
    p.x = jc.p_cam.x();
    p.y = jc.p_cam.y();
    p.z = jc.p_cam.z();
    parts.push_back(p);
  }
  return ConfigurationFeatures(model, layout, parts);
}

SparseVector PartFeatures(const WeightLayout& layout, int part, int mixture, const float* patch) {
  SparseVector v;
  v.Add(layout.filter_offset(part, mixture), patch, layout.filter_size(part));
  const int b = layout.bias_offset(part, mixture);
  v.Add(b, static_cast<float>(layout.scale()[b]));
  return v;
}

std::vector<int> BestMixtures(const Pose3dpsModel& model, const PositiveExample& pos, double* score) {
  const int P = model.num_parts();
  const double ninf = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> belief(P);
  std::vector<std::vector<int>> arg(P);  // arg[i][t_parent] = best k of child i
  for (int i = 0; i < P; ++i) {
    const PartModel& part = model.parts[i];
    const int len = part.filter_rows * part.filter_cols * model.feature_dims;
    const float* patch = pos.patches.data() + static_cast<size_t>(i) * len;
    for (int k = 0; k < part.num_mixtures(); ++k) {
      belief[i].push_back(Dot(part.mixtures[k].filter, patch) + part.mixtures[k].bias);
    }
  }
  const std::vector<int> order = model.PostOrder();  // children before parents, root last
  for (int i : order) {
    const PartModel& part = model.parts[i];
    if (part.parent < 0) continue;
    const int q = part.parent;
    Displacement d;
    d.dc = pos.col[i] - pos.col[q];
    d.dr = pos.row[i] - pos.row[q];
    d.dx = pos.x[i] - pos.x[q];
    d.dy = pos.y[i] - pos.y[q];
    d.dz = pos.z[i] - pos.z[q];
    const int Kq = model.parts[q].num_mixtures();
    arg[i].assign(Kq, 0);
    for (int t = 0; t < Kq; ++t) {
      double best = ninf;
      for (int k = 0; k < part.num_mixtures(); ++k) {
        const MixtureModel& m = part.mixtures[k];
        const double s = belief[i][k] + DeformationScore(model.pairwise, m.deformation.data(), d, m.mean) +
                         part.cooccurrence[k][t];
        if (s > best) {
          best = s;
          arg[i][t] = k;
        }
      }
      belief[q][t] += best;
    }
  }
  std::vector<int> labels(P, 0);
  const int root = model.root();
  double best = ninf;
  for (int k = 0; k < model.parts[root].num_mixtures(); ++k) {
    if (belief[root][k] > best) {
      best = belief[root][k];
      labels[root] = k;
    }
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {  // parents before children
    const int i = *it;
    if (model.parts[i].parent >= 0) labels[i] = arg[i][labels[model.parts[i].parent]];
  }
  if (score) *score = best;
  return labels;
}

}  // namespace orpose::train
