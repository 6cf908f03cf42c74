#include "stages/pose3dps/model.h"

#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "io/joints.h"

namespace orpose {

int Pose3dpsModel::root() const {
  for (int i = 0; i < num_parts(); ++i) {
    if (parts[i].parent < 0) return i;
  }
  return -1;
}

std::vector<int> Pose3dpsModel::Children(int part) const {
  std::vector<int> out;
  for (int i = 0; i < num_parts(); ++i) {
    if (parts[i].parent == part) out.push_back(i);
  }
  return out;
}

std::vector<int> Pose3dpsModel::PostOrder() const {
  std::vector<int> order;
  std::function<void(int)> visit = [&](int p) {
    for (int c : Children(p)) visit(c);
    order.push_back(p);
  };
  if (root() >= 0) visit(root());
  return order;
}

namespace {
std::string Number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool AllFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
}  // namespace

Status Pose3dpsModel::Validate() const {
  if (parts.empty()) return Status::Error("parts: the model has no parts");
  if (feature_dims <= 0) return Status::Error("feature_dims: must be positive, got " + std::to_string(feature_dims));
  if (cell_size <= 0) return Status::Error("cell_size: must be positive, got " + std::to_string(cell_size));
  if (!(max_dist_3d_m > 0) || !std::isfinite(max_dist_3d_m)) {
    return Status::Error("max_dist_3d_m: must be a positive number of metres");
  }
  if (!(model_height_px >= 0) || !std::isfinite(model_height_px)) {
    return Status::Error("model_height_px: must be a non-negative number of pixels (0 = unknown)");
  }
  std::set<std::string> names;
  int roots = 0;
  const int dims = PsiDims(pairwise);
  for (int i = 0; i < num_parts(); ++i) {
    const PartModel& p = parts[i];
    const std::string at = "parts[" + std::to_string(i) + "]";
    if (JointIndex(p.joint) < 0) return Status::Error(at + ".joint: '" + p.joint + "' is not an MVOR joint name");
    if (!names.insert(p.joint).second) return Status::Error(at + ".joint: '" + p.joint + "' appears twice");
    if (p.parent < -1 || p.parent >= num_parts() || p.parent == i) {
      return Status::Error(at + ".parent: not a valid part index");
    }
    roots += p.parent < 0;
    if (p.filter_rows <= 0 || p.filter_cols <= 0) return Status::Error(at + ".filter_size: must be positive");
    if (p.mixtures.empty()) return Status::Error(at + ".mixtures: a part needs at least one mixture");
    if (p.max_length_m != 0) {
      if (!std::isfinite(p.max_length_m) || p.max_length_m < 0 || p.max_length_m > max_dist_3d_m) {
        return Status::Error(at + ".max_length_m: must be in (0, max_dist_3d_m = " + Number(max_dist_3d_m) +
                             "] metres, or 0 for max_dist_3d_m");
      }
      if (p.parent < 0) return Status::Error(at + ".max_length_m: the root part has no edge to a parent");
      if (!IsPsi3D(pairwise)) return Status::Error(at + ".max_length_m: psi2d has no 3D part length");
    }
    const size_t filter_len = static_cast<size_t>(p.filter_rows) * p.filter_cols * feature_dims;
    for (int k = 0; k < p.num_mixtures(); ++k) {
      const MixtureModel& m = p.mixtures[k];
      const std::string mat = at + ".mixtures[" + std::to_string(k) + "]";
      if (!std::isfinite(m.bias)) return Status::Error(mat + ".bias: not finite");
      if (m.filter.size() != filter_len) {
        return Status::Error(mat + ".filter: has " + std::to_string(m.filter.size()) + " values, filter_size x " +
                             "feature_dims needs " + std::to_string(filter_len));
      }
      for (float f : m.filter) {
        if (!std::isfinite(f)) return Status::Error(mat + ".filter: not finite");
      }
      if (p.parent < 0) {
        if (!m.deformation.empty()) return Status::Error(mat + ".deformation: the root part has no deformation");
        continue;
      }
      if (static_cast<int>(m.deformation.size()) != dims) {
        return Status::Error(mat + ".deformation: " + std::string(PairwiseTypeName(pairwise)) + " needs " +
                             std::to_string(dims) + " weights, got " + std::to_string(m.deformation.size()));
      }
      if (!AllFinite(m.deformation)) return Status::Error(mat + ".deformation: not finite");
      if (pairwise == PairwiseType::kPsi2D && !(m.deformation[1] < 0 && m.deformation[3] < 0)) {
        return Status::Error(mat + ".deformation: psi2d needs negative quadratic weights (entries 1 and 3) for "
                             "the generalised distance transform");
      }
      const DisplacementMean& a = m.mean;
      if (!AllFinite({a.ac, a.ar, a.ax, a.ay, a.az, a.length})) return Status::Error(mat + ".mean: not finite");
    }
    if (p.parent >= 0) {
      const int kp = parts[p.parent].num_mixtures();
      if (static_cast<int>(p.cooccurrence.size()) != p.num_mixtures()) {
        return Status::Error(at + ".cooccurrence: needs one row per mixture of the part (" +
                             std::to_string(p.num_mixtures()) + ")");
      }
      for (const auto& row : p.cooccurrence) {
        if (static_cast<int>(row.size()) != kp) {
          return Status::Error(at + ".cooccurrence: rows need one value per parent mixture (" + std::to_string(kp) +
                               ")");
        }
        if (!AllFinite(row)) return Status::Error(at + ".cooccurrence: not finite");
      }
    } else if (!p.cooccurrence.empty()) {
      return Status::Error(at + ".cooccurrence: the root part has no co-occurrence biases");
    }
  }
  if (roots != 1) return Status::Error("parts: a tree needs exactly one root (parent null), found " + std::to_string(roots));
  if (static_cast<int>(PostOrder().size()) != num_parts()) {
    return Status::Error("parts: the parent links do not form one tree (a cycle or a part unreachable from the root)");
  }
  return Status::Ok();
}

std::vector<int> MvorTreeParents() {
  std::vector<int> p(kNumJoints, -1);
  p[kNeck] = kHead;
  p[kLeftShoulder] = kNeck;
  p[kRightShoulder] = kNeck;
  p[kLeftElbow] = kLeftShoulder;
  p[kRightElbow] = kRightShoulder;
  p[kLeftWrist] = kLeftElbow;
  p[kRightWrist] = kRightElbow;
  p[kLeftHip] = kLeftShoulder;
  p[kRightHip] = kRightShoulder;
  return p;
}

}  // namespace orpose
