#include "stages/mv_refine/part_lengths.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "stages/mv_refine/format_json.h"

namespace orpose::mvrefine {
using nlohmann::json;

PartLengths DefaultPartLengths() {
  PartLengths p;
  // MVOR annotations3D means, metres (1056-1061 poses per edge).
  p.to_parent = {0, 0.11924, 0.19200, 0.19353, 0.41357, 0.40979, 0.24213, 0.24620, 0.18044, 0.18585};
  p.source = "built-in: MVOR annotations3D means (camma_mvor_2018.json)";
  return p;
}

Status MeanPartLengths(const std::vector<fusion::Joints3>& poses, PartLengths* out) {
  PartLengths p;
  for (int j = 0; j < kNumJoints; ++j) {
    if (kTreeParent[j] < 0) continue;
    double sum = 0;
    int n = 0;
    for (const fusion::Joints3& pose : poses) {
      if (!fusion::Has(pose, j) || !fusion::Has(pose, kTreeParent[j])) continue;
      sum += (pose[j] - pose[kTreeParent[j]]).norm();
      ++n;
    }
    if (n == 0) {
      return Status::Error(std::string("part lengths: no pose has both ") + kJointNames[j] + " and " +
                           kJointNames[kTreeParent[j]]);
    }
    p.to_parent[j] = sum / n;
  }
  p.source = "means over " + std::to_string(poses.size()) + " poses";
  *out = p;
  return Status::Ok();
}

Status MedianPartLengths(const std::vector<fusion::Joints3>& poses, PartLengths* out) {
  PartLengths p;
  for (int j = 0; j < kNumJoints; ++j) {
    if (kTreeParent[j] < 0) continue;
    std::vector<double> l;
    for (const fusion::Joints3& pose : poses) {
      if (fusion::Has(pose, j) && fusion::Has(pose, kTreeParent[j])) l.push_back((pose[j] - pose[kTreeParent[j]]).norm());
    }
    if (l.empty()) {
      return Status::Error(std::string("part lengths: no pose has both ") + kJointNames[j] + " and " +
                           kJointNames[kTreeParent[j]]);
    }
    std::sort(l.begin(), l.end());
    const size_t n = l.size();
    p.to_parent[j] = n % 2 ? l[n / 2] : 0.5 * (l[n / 2 - 1] + l[n / 2]);
  }
  p.source = "medians over " + std::to_string(poses.size()) + " poses";
  *out = p;
  return Status::Ok();
}

Status ReadPartLengthsFile(const std::string& path, PartLengths* out) {
  json j;
  ORPOSE_RETURN_IF_ERROR(ReadFormatJson(path, "orpose.part_lengths", 1, &j));
  if (!j.contains("lengths_m") || !j["lengths_m"].is_object()) {
    return Status::Error("'" + path + "': field 'lengths_m': expected an object joint -> metres");
  }
  PartLengths p;
  const json& l = j["lengths_m"];
  for (int k = 0; k < kNumJoints; ++k) {
    if (kTreeParent[k] < 0) continue;
    const std::string field = std::string("lengths_m.") + kJointNames[k];
    if (!l.contains(kJointNames[k]) || !l[kJointNames[k]].is_number()) {
      return Status::Error("'" + path + "': field '" + field + "': expected a length in metres");
    }
    p.to_parent[k] = l[kJointNames[k]].get<double>();
    if (!(p.to_parent[k] > 0 && p.to_parent[k] < 2)) {
      return Status::Error("'" + path + "': field '" + field + "': expected a length in (0, 2) metres");
    }
  }
  for (const auto& [name, v] : l.items()) {
    const int k = JointIndex(name);
    if (k < 0 || kTreeParent[k] < 0) {
      return Status::Error("'" + path + "': field 'lengths_m." + name + "': not a child joint of the tree");
    }
  }
  p.source = j.value("source", std::string("'") + path + "'");
  *out = p;
  return Status::Ok();
}

Status WritePartLengthsFile(const std::string& path, const PartLengths& p) {
  json l = json::object();
  for (int k = 0; k < kNumJoints; ++k)
    if (kTreeParent[k] >= 0) l[kJointNames[k]] = p.to_parent[k];
  json j = {{"format", "orpose.part_lengths"}, {"version", 1}, {"source", p.source}, {"lengths_m", l}};
  return WriteFileAtomic(path, j.dump(1) + "\n");
}

}  // namespace orpose::mvrefine
