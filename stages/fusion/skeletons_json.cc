#include "stages/fusion/skeletons_json.h"

#include "io/atomic_file.h"

namespace orpose::fusion {
namespace {
using nlohmann::json;

json PointJson(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return nullptr;
  return json::array({p.x(), p.y(), p.z()});
}

Status Err(const std::string& path, const std::string& field, const std::string& what) {
  return Status::Error("'" + path + "': field '" + field + "': " + what);
}

}  // namespace

std::string SkeletonsFrameToJson(const SkeletonsFrame& f) {
  json j;
  j["format"] = kSkeletonsFormat;
  j["version"] = 1;
  j["stage"] = f.stage;
  j["recording"] = f.recording;
  j["group"] = f.group;
  j["frame"] = f.frame;
  j["units"] = "m";
  j["joints"] = json::array();
  for (const char* n : kJointNames) j["joints"].push_back(n);
  j["reference_camera"] = f.reference_camera;
  json m = json::array();
  const Eigen::Matrix4d T = f.reference_to_room.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(T(r, c));
  j["reference_to_room"] = m;
  const Eigen::Isometry3d room_to_ref = f.reference_to_room.inverse(Eigen::Isometry);
  json skels = json::array();
  for (size_t i = 0; i < f.skeletons.size(); ++i) {
    const FusedSkeleton& s = f.skeletons[i];
    json js = i < f.extra.size() && f.extra[i].is_object() ? f.extra[i] : json::object();
    js["score"] = s.score;
    js["views"] = s.num_views();
    json names = json::array(), support = json::array();
    for (const Support& m : s.support) {
      names.push_back(m.camera);
      support.push_back({{"camera", m.camera}, {"view", m.view}, {"candidate", m.candidate}, {"score", m.score},
                         {"level", m.level}, {"scale", m.scale}, {"flipped", m.flipped}});
    }
    js["supporting_views"] = names;
    js["support"] = support;
    json kp = json::array(), room = json::array();
    for (int k = 0; k < kNumJoints; ++k) {
      kp.push_back(Has(s.room, k) ? PointJson(room_to_ref * s.room[k]) : json(nullptr));
      room.push_back(PointJson(s.room[k]));
    }
    js["keypoints"] = kp;
    js["room_keypoints"] = room;
    skels.push_back(std::move(js));
  }
  j["skeletons"] = std::move(skels);
  return j.dump() + "\n";
}

Status WriteSkeletonsFrame(const std::string& path, const SkeletonsFrame& frame) {
  return WriteFileAtomic(path, SkeletonsFrameToJson(frame));
}

static Status ParseFrameImpl(const std::string& text, const std::string& path, SkeletonsFrame* out) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return Status::Error("'" + path + "': invalid JSON: " + e.what());
  }
  auto str = [&](const char* key, std::string* v) -> Status {
    if (!j.contains(key) || !j[key].is_string()) return Err(path, key, "expected a string");
    *v = j[key].get<std::string>();
    return Status::Ok();
  };
  SkeletonsFrame f;
  std::string format, units;
  ORPOSE_RETURN_IF_ERROR(str("format", &format));
  if (format != kSkeletonsFormat) return Err(path, "format", std::string("expected \"") + kSkeletonsFormat + "\"");
  if (!j.contains("version") || j["version"] != 1) return Err(path, "version", "this build reads version 1");
  ORPOSE_RETURN_IF_ERROR(str("stage", &f.stage));
  ORPOSE_RETURN_IF_ERROR(str("recording", &f.recording));
  ORPOSE_RETURN_IF_ERROR(str("frame", &f.frame));
  ORPOSE_RETURN_IF_ERROR(str("units", &units));
  if (units != "m") return Err(path, "units", "expected \"m\"");
  ORPOSE_RETURN_IF_ERROR(str("reference_camera", &f.reference_camera));
  if (!j.contains("group") || !j["group"].is_number_integer()) return Err(path, "group", "expected an integer");
  f.group = j["group"].get<int>();
  if (!j.contains("joints") || !j["joints"].is_array()) return Err(path, "joints", "expected a list");
  std::vector<int> order;
  for (size_t k = 0; k < j["joints"].size(); ++k) {
    const json& n = j["joints"][k];
    const int idx = n.is_string() ? JointIndex(n.get<std::string>()) : -1;
    if (idx < 0) return Err(path, "joints[" + std::to_string(k) + "]", "not an MVOR joint name");
    order.push_back(idx);
  }
  const json& m = j.value("reference_to_room", json());
  if (!m.is_array() || m.size() != 16) return Err(path, "reference_to_room", "expected 16 numbers");
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) {
    if (!m[i].is_number()) return Err(path, "reference_to_room", "expected 16 numbers");
    T(i / 4, i % 4) = m[i].get<double>();
  }
  f.reference_to_room.matrix() = T;
  if (!j.contains("skeletons") || !j["skeletons"].is_array()) return Err(path, "skeletons", "expected a list");
  for (size_t i = 0; i < j["skeletons"].size(); ++i) {
    const std::string w = "skeletons[" + std::to_string(i) + "]";
    const json& s = j["skeletons"][i];
    if (!s.is_object()) return Err(path, w, "expected an object");
    FusedSkeleton fs;
    if (!s.contains("score") || !s["score"].is_number()) return Err(path, w + ".score", "expected a number");
    fs.score = s["score"].get<double>();
    const json& room = s.value("room_keypoints", json());
    if (!room.is_array() || room.size() != order.size()) {
      return Err(path, w + ".room_keypoints", "expected " + std::to_string(order.size()) + " entries (one per joints)");
    }
    for (size_t k = 0; k < order.size(); ++k) {
      if (room[k].is_null()) continue;
      const json& p = room[k];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
        return Err(path, w + ".room_keypoints[" + std::to_string(k) + "]", "expected [x, y, z] or null");
      }
      fs.room[order[k]] = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
    const json& sup = s.value("support", json());
    if (!sup.is_array()) return Err(path, w + ".support", "expected a list");
    for (size_t k = 0; k < sup.size(); ++k) {
      const std::string ws = w + ".support[" + std::to_string(k) + "]";
      const json& e = sup[k];
      if (!e.is_object() || !e.contains("camera") || !e["camera"].is_string() || !e.contains("view") ||
          !e["view"].is_number_integer() || !e.contains("level") || !e["level"].is_number_integer() ||
          !e.contains("scale") || !e["scale"].is_number()) {
        return Err(path, ws, "expected {camera, view, candidate, score, level, scale, flipped}");
      }
      Support m;
      m.camera = e["camera"].get<std::string>();
      m.view = e["view"].get<int>();
      m.candidate = e.value("candidate", 0);
      m.score = e.value("score", 0.0);
      m.level = e["level"].get<int>();
      m.scale = e["scale"].get<double>();
      m.flipped = e.value("flipped", false);
      fs.support.push_back(std::move(m));
    }
    f.skeletons.push_back(std::move(fs));
    f.extra.push_back(s);
  }
  *out = std::move(f);
  return Status::Ok();
}

Status ParseSkeletonsFrame(const std::string& text, const std::string& path, SkeletonsFrame* out) {
  try {
    return ParseFrameImpl(text, path, out);
  } catch (const json::exception& e) {  // a value of the wrong type in an optional field
    return Status::Error("'" + path + "': " + e.what());
  }
}

Status ReadSkeletonsFrame(const std::string& path, SkeletonsFrame* out) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  return ParseSkeletonsFrame(text, path, out);
}

}  // namespace orpose::fusion
