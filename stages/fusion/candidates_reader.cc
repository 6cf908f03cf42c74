#include "stages/fusion/candidates_reader.h"

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace orpose::fusion {
namespace {
using nlohmann::json;

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  Status Error(const std::string& field, const std::string& what) const {
    return Status::Error("'" + path_ + "': field '" + field + "': " + what);
  }
  Status Get(const json& obj, const std::string& key, const std::string& field, const json** out) const {
    if (!obj.is_object() || !obj.contains(key)) return Error(field, "missing");
    *out = &obj.at(key);
    return Status::Ok();
  }
  Status Number(const json& v, const std::string& field, double* out) const {
    if (!v.is_number()) return Error(field, "expected a number");
    *out = v.get<double>();
    return Status::Ok();
  }
  Status Vec(const json& v, const std::string& field, int n, double* out) const {
    if (!v.is_array() || static_cast<int>(v.size()) != n) return Error(field, "expected " + std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) {
      if (!v[i].is_number()) return Error(field, "expected " + std::to_string(n) + " numbers");
      out[i] = v[i].get<double>();
    }
    return Status::Ok();
  }

 private:
  const std::string& path_;
};

}  // namespace

Status ParseCandidatesJson(const std::string& text, const std::string& path, int view, CandidatesFile* out,
                           const CandidatesReadOptions& options, json* doc) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return Status::Error("'" + path + "': invalid JSON: " + e.what());
  }
  const Reader r(path);
  const json *format, *version, *camera, *group, *names, *cands;
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "format", "format", &format));
  if (!format->is_string() || format->get<std::string>() != "orpose.skeleton_candidates") {
    return r.Error("format", "expected \"orpose.skeleton_candidates\"");
  }
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "version", "version", &version));
  if (!version->is_number_integer() || version->get<int>() != 1) return r.Error("version", "this build reads version 1");
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "camera", "camera", &camera));
  if (!camera->is_string()) return r.Error("camera", "expected a string");
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "group", "group", &group));
  if (!group->is_number_integer()) return r.Error("group", "expected an integer");
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "joint_names", "joint_names", &names));
  if (!names->is_array()) return r.Error("joint_names", "expected a list");
  std::vector<int> order;
  for (size_t k = 0; k < names->size(); ++k) {
    const json& n = (*names)[k];
    const int idx = n.is_string() ? JointIndex(n.get<std::string>()) : -1;
    if (idx < 0) return r.Error("joint_names[" + std::to_string(k) + "]", "not an MVOR joint name (io/joints.h)");
    order.push_back(idx);
  }
  ORPOSE_RETURN_IF_ERROR(r.Get(j, "candidates", "candidates", &cands));
  if (!cands->is_array()) return r.Error("candidates", "expected a list");
  CandidatesFile f;
  f.camera = camera->get<std::string>();
  f.group = group->get<int>();
  for (size_t i = 0; i < cands->size(); ++i) {
    const std::string w = "candidates[" + std::to_string(i) + "]";
    const json& c = (*cands)[i];
    ViewSkeleton s;
    s.view = view;
    s.camera = f.camera;
    s.candidate = static_cast<int>(i);
    // rf_prior's output (stages/rf_prior/rf_prior_stage.h): a flagged candidate is left out.
    if (c.is_object() && c.contains("prior_rejected")) {
      if (!c["prior_rejected"].is_boolean()) return r.Error(w + ".prior_rejected", "expected true or false");
      if (c["prior_rejected"].get<bool>() && !options.keep_rejected) continue;
    }
    const json *score, *level, *scale, *joints;
    ORPOSE_RETURN_IF_ERROR(r.Get(c, "score", w + ".score", &score));
    ORPOSE_RETURN_IF_ERROR(r.Number(*score, w + ".score", &s.score));
    ORPOSE_RETURN_IF_ERROR(r.Get(c, "level", w + ".level", &level));
    if (!level->is_number_integer() || level->get<int>() < 0) return r.Error(w + ".level", "expected an integer >= 0");
    s.level = level->get<int>();
    ORPOSE_RETURN_IF_ERROR(r.Get(c, "scale", w + ".scale", &scale));
    ORPOSE_RETURN_IF_ERROR(r.Number(*scale, w + ".scale", &s.scale));
    if (!(s.scale > 0)) return r.Error(w + ".scale", "expected a positive number");
    ORPOSE_RETURN_IF_ERROR(r.Get(c, "joints", w + ".joints", &joints));
    if (!joints->is_array() || joints->size() != order.size()) {
      return r.Error(w + ".joints", "expected " + std::to_string(order.size()) + " entries (one per joint_names)");
    }
    for (size_t k = 0; k < order.size(); ++k) {
      const json& jt = (*joints)[k];
      if (jt.is_null()) continue;
      const std::string wj = w + ".joints[" + std::to_string(k) + "]";
      if (!jt.is_object()) return r.Error(wj, "expected an object or null");
      if (jt.contains("name") && (!jt["name"].is_string() || jt["name"].get<std::string>() != kJointNames[order[k]])) {
        return r.Error(wj + ".name", std::string("expected \"") + kJointNames[order[k]] + "\" (joint_names order)");
      }
      double p[3];
      if (jt.contains("uv")) {
        ORPOSE_RETURN_IF_ERROR(r.Vec(jt["uv"], wj + ".uv", 2, p));
        s.uv[order[k]] = Eigen::Vector2d(p[0], p[1]);
      }
      const json* room;
      ORPOSE_RETURN_IF_ERROR(r.Get(jt, "room", wj + ".room", &room));
      if (room->is_null()) continue;
      ORPOSE_RETURN_IF_ERROR(r.Vec(*room, wj + ".room", 3, p));
      s.room[order[k]] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    f.skeletons.push_back(std::move(s));
  }
  *out = std::move(f);
  if (doc) *doc = std::move(j);
  return Status::Ok();
}

Status ReadCandidatesJson(const std::string& path, int view, CandidatesFile* out) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  return ParseCandidatesJson(text, path, view, out);
}

Status ReadGroupCandidates(const std::string& path, const RigCalibration& rig, int group,
                           const std::vector<bool>& seen, CandidatesFile* out, int* view) {
  ORPOSE_RETURN_IF_ERROR(ReadCandidatesJson(path, -1, out));
  *view = -1;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    if (rig.cameras[c].name == out->camera) *view = static_cast<int>(c);
  }
  if (*view < 0) return Status::Error("'" + path + "': camera '" + out->camera + "' is not in the calibration");
  if (out->group != group) {
    return Status::Error("'" + path + "': group " + std::to_string(out->group) + ", expected " + std::to_string(group));
  }
  if (*view < static_cast<int>(seen.size()) && seen[*view]) {
    return Status::Error("'" + path + "': a second candidates file for " + out->camera);
  }
  for (ViewSkeleton& s : out->skeletons) s.view = *view;
  return Status::Ok();
}

}  // namespace orpose::fusion
