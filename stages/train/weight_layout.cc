#include "stages/train/weight_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/status.h"

namespace orpose::train {

void SparseVector::Add(int offset, const float* v, int n) {
  if (n <= 0) return;
  if (!segments.empty()) {  // extend the last segment when contiguous
    Segment& last = segments.back();
    if (last.offset + last.length == offset && last.start + last.length == static_cast<int32_t>(values.size())) {
      last.length += n;
      values.insert(values.end(), v, v + n);
      return;
    }
  }
  segments.push_back({offset, n, static_cast<int32_t>(values.size())});
  values.insert(values.end(), v, v + n);
}

double SparseVector::Dot(const std::vector<double>& w) const {
  double s = 0;
  for (const Segment& g : segments) {
    const double* a = w.data() + g.offset;
    const float* b = values.data() + g.start;
    double acc = 0;
    for (int i = 0; i < g.length; ++i) acc += a[i] * b[i];
    s += acc;
  }
  return s;
}

double SparseVector::Dot(const SparseVector& o) const {
  double s = 0;
  size_t a = 0, b = 0;
  while (a < segments.size() && b < o.segments.size()) {
    const Segment& x = segments[a];
    const Segment& y = o.segments[b];
    const int lo = std::max(x.offset, y.offset);
    const int hi = std::min(x.offset + x.length, y.offset + y.length);
    for (int i = lo; i < hi; ++i) {
      s += static_cast<double>(values[x.start + i - x.offset]) * o.values[y.start + i - y.offset];
    }
    if (x.offset + x.length < y.offset + y.length) {
      ++a;
    } else {
      ++b;
    }
  }
  return s;
}

double SparseVector::SquaredNorm() const {
  double s = 0;
  for (float v : values) s += static_cast<double>(v) * v;
  return s;
}

void SparseVector::AddTo(double a, std::vector<double>* w) const {
  for (const Segment& g : segments) {
    double* out = w->data() + g.offset;
    const float* b = values.data() + g.start;
    for (int i = 0; i < g.length; ++i) out[i] += a * b[i];
  }
}

std::vector<double> PsiScale(PairwiseType type) {
  switch (type) {
    case PairwiseType::kPsi2D: return {1, 1, 1, 1};
    case PairwiseType::kPsi3D1: return {10, 100, 10, 100, 10, 100};
    case PairwiseType::kPsi3D2: return {10, 10, 100, 10, 100, 10, 100};
    case PairwiseType::kPsi3D3: return {10, 10, 10, 10};
    case PairwiseType::kPsi3D4: return {10, 1, 1, 1, 1};
  }
  return {};
}

std::vector<bool> PsiSquared(PairwiseType type) {
  switch (type) {
    case PairwiseType::kPsi2D: return {false, true, false, true};
    case PairwiseType::kPsi3D1: return {false, true, false, true, false, true};
    case PairwiseType::kPsi3D2: return {false, false, true, false, true, false, true};
    case PairwiseType::kPsi3D3: return {false, false, false, false};
    case PairwiseType::kPsi3D4: return {false, false, true, false, true};
  }
  return {};
}

namespace {
constexpr double kBiasScale = 10;        // DPM's bias feature
constexpr double kQuadraticBound = -0.01;  // FMP: quadratic deformation weights bounded away from 0
}  // namespace

WeightLayout::WeightLayout(const Pose3dpsModel& shape) {
  const int P = shape.num_parts();
  const int D = shape.feature_dims;
  psi_dims_ = PsiDims(shape.pairwise);
  const std::vector<double> psi_scale = PsiScale(shape.pairwise);
  const std::vector<bool> psi_sq = PsiSquared(shape.pairwise);
  const double inf = std::numeric_limits<double>::infinity();
  filter_.resize(P);
  bias_.resize(P);
  deformation_.resize(P);
  cooc_.assign(P, -1);
  filter_len_.resize(P);
  mixtures_.resize(P);
  parent_mixtures_.assign(P, 0);
  auto grow = [&](int n, double s, double ub) {
    const int at = size_;
    size_ += n;
    scale_.resize(size_, s);
    upper_.resize(size_, ub);
    return at;
  };
  for (int i = 0; i < P; ++i) {
    const PartModel& part = shape.parts[i];
    const int K = part.num_mixtures();
    mixtures_[i] = K;
    filter_len_[i] = part.filter_rows * part.filter_cols * D;
    for (int k = 0; k < K; ++k) {
      filter_[i].push_back(grow(filter_len_[i], 1, inf));
      bias_[i].push_back(grow(1, kBiasScale, inf));
    }
    if (part.parent < 0) continue;
    for (int k = 0; k < K; ++k) {
      const int at = grow(psi_dims_, 1, inf);
      for (int e = 0; e < psi_dims_; ++e) {
        scale_[at + e] = psi_scale[e];
        if (psi_sq[e]) upper_[at + e] = kQuadraticBound;
      }
      deformation_[i].push_back(at);
    }
    parent_mixtures_[i] = shape.parts[part.parent].num_mixtures();
    cooc_[i] = grow(K * parent_mixtures_[i], kBiasScale, inf);
  }
}

int WeightLayout::cooccurrence_offset(int part, int k, int t) const {
  return cooc_[part] + k * parent_mixtures_[part] + t;
}

void WeightLayout::ToModel(const std::vector<double>& v, Pose3dpsModel* model) const {
  ORPOSE_CHECK(static_cast<int>(v.size()) == size_);
  auto w = [&](int at) { return v[at] * scale_[at]; };
  for (int i = 0; i < model->num_parts(); ++i) {
    PartModel& part = model->parts[i];
    for (int k = 0; k < part.num_mixtures(); ++k) {
      MixtureModel& m = part.mixtures[k];
      m.filter.resize(filter_len_[i]);
      for (int e = 0; e < filter_len_[i]; ++e) m.filter[e] = static_cast<float>(w(filter_[i][k] + e));
      m.bias = w(bias_[i][k]);
      if (part.parent < 0) continue;
      m.deformation.resize(psi_dims_);
      for (int e = 0; e < psi_dims_; ++e) m.deformation[e] = w(deformation_[i][k] + e);
    }
    if (part.parent < 0) continue;
    part.cooccurrence.assign(part.num_mixtures(), std::vector<double>(parent_mixtures_[i], 0));
    for (int k = 0; k < part.num_mixtures(); ++k) {
      for (int t = 0; t < parent_mixtures_[i]; ++t) part.cooccurrence[k][t] = w(cooccurrence_offset(i, k, t));
    }
  }
}

std::vector<double> WeightLayout::FromModel(const Pose3dpsModel& model) const {
  std::vector<double> v(size_, 0);
  auto set = [&](int at, double w) { v[at] = w / scale_[at]; };
  for (int i = 0; i < model.num_parts(); ++i) {
    const PartModel& part = model.parts[i];
    for (int k = 0; k < part.num_mixtures(); ++k) {
      const MixtureModel& m = part.mixtures[k];
      for (int e = 0; e < filter_len_[i] && e < static_cast<int>(m.filter.size()); ++e) set(filter_[i][k] + e, m.filter[e]);
      set(bias_[i][k], m.bias);
      if (part.parent < 0) continue;
      for (int e = 0; e < psi_dims_ && e < static_cast<int>(m.deformation.size()); ++e) {
        set(deformation_[i][k] + e, m.deformation[e]);
      }
    }
    if (part.parent < 0) continue;
    for (int k = 0; k < static_cast<int>(part.cooccurrence.size()); ++k) {
      for (int t = 0; t < static_cast<int>(part.cooccurrence[k].size()); ++t) {
        set(cooccurrence_offset(i, k, t), part.cooccurrence[k][t]);
      }
    }
  }
  return v;
}

SparseVector ConfigurationFeatures(const Pose3dpsModel& model, const WeightLayout& layout,
                                   const std::vector<PartPlacement>& parts) {
  SparseVector out;
  const std::vector<double>& s = layout.scale();
  std::vector<float> buf;
  for (int i = 0; i < model.num_parts(); ++i) {
    const PartModel& part = model.parts[i];
    const PartPlacement& p = parts[i];
    const int k = p.mixture;
    out.Add(layout.filter_offset(i, k), p.patch, layout.filter_size(i));
    const int b = layout.bias_offset(i, k);
    out.Add(b, static_cast<float>(s[b]));  // phi' = phi * s, phi = 1
    if (part.parent < 0) continue;
    const PartPlacement& q = parts[part.parent];
    Displacement d;
    d.dc = p.col - q.col;
    d.dr = p.row - q.row;
    d.dx = p.x - q.x;
    d.dy = p.y - q.y;
    d.dz = p.z - q.z;
    const PsiVector psi = EvalPsi(model.pairwise, d, part.mixtures[k].mean);
    const int at = layout.deformation_offset(i, k);
    buf.resize(layout.psi_dims());
    for (int e = 0; e < layout.psi_dims(); ++e) buf[e] = static_cast<float>(psi[e] * s[at + e]);
    out.Add(at, buf.data(), layout.psi_dims());
    const int c = layout.cooccurrence_offset(i, k, q.mixture);
    out.Add(c, static_cast<float>(s[c]));
  }
  return out;
}

}  // namespace orpose::train
