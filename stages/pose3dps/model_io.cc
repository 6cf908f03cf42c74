#include "stages/pose3dps/model_io.h"

#include <nlohmann/json.hpp>
#include <set>

#include "io/atomic_file.h"
#include "io/digest.h"
#include "io/joints.h"

namespace orpose {
namespace {
using nlohmann::json;

// Strict field access with a path for messages; `err` collects the first error.
struct Reader {
  std::string source;
  std::string err;

  bool Fail(const std::string& path, const std::string& why) {
    if (err.empty()) err = "model '" + source + "': " + path + ": " + why;
    return false;
  }
  bool Keys(const json& j, const std::string& path, const std::set<std::string>& allowed) {
    if (!j.is_object()) return Fail(path.empty() ? "(top level)" : path, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!allowed.count(it.key())) return Fail(Join(path, it.key()), "unknown key");
    }
    return true;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const json* Get(const json& j, const std::string& path, const std::string& key, bool required = true) {
    auto it = j.find(key);
    if (it == j.end()) {
      if (required) Fail(Join(path, key), "missing");
      return nullptr;
    }
    return &*it;
  }
  bool Num(const json& j, const std::string& path, const std::string& key, double* v, bool required = true) {
    const json* f = Get(j, path, key, required);
    if (!f) return !required;
    if (!f->is_number()) return Fail(Join(path, key), "must be a number");
    *v = f->get<double>();
    return true;
  }
  bool Int(const json& j, const std::string& path, const std::string& key, int* v) {
    const json* f = Get(j, path, key);
    if (!f) return false;
    if (!f->is_number_integer()) return Fail(Join(path, key), "must be an integer");
    *v = f->get<int>();
    return true;
  }
  bool Str(const json& j, const std::string& path, const std::string& key, std::string* v, bool required = true) {
    const json* f = Get(j, path, key, required);
    if (!f) return !required;
    if (!f->is_string()) return Fail(Join(path, key), "must be a string");
    *v = f->get<std::string>();
    return true;
  }
  template <class T>
  bool NumList(const json& j, const std::string& path, std::vector<T>* v) {
    if (!j.is_array()) return Fail(path, "must be an array of numbers");
    v->clear();
    v->reserve(j.size());
    for (const json& x : j) {
      if (!x.is_number()) return Fail(path, "must be an array of numbers");
      v->push_back(x.get<T>());
    }
    return true;
  }
};

// Which `mean` keys a pairwise type reads.
std::set<std::string> RequiredMeanKeys(PairwiseType t) {
  switch (t) {
    case PairwiseType::kPsi2D: return {"ac_cells", "ar_cells"};
    case PairwiseType::kPsi3D1: return {"ax_m", "ay_m", "az_m"};
    case PairwiseType::kPsi3D2:
    case PairwiseType::kPsi3D3: return {"ax_m", "ay_m", "az_m", "length_m"};
    case PairwiseType::kPsi3D4: return {"ac_cells", "ar_cells", "length_m"};
  }
  return {};
}

bool ReadPart(Reader& r, const json& jp, const std::string& at, const Pose3dpsModel& model, int version,
              PartModel* part, std::string* parent_name) {
  if (!r.Keys(jp, at, {"joint", "parent", "filter_size", "mixtures", "cooccurrence", "max_length_m"})) return false;
  if (jp.contains("max_length_m")) {
    if (version < 2) return r.Fail(at + ".max_length_m", "needs format version 2, the file is version 1");
    if (!r.Num(jp, at, "max_length_m", &part->max_length_m)) return false;
  }
  if (!r.Str(jp, at, "joint", &part->joint)) return false;
  if (JointIndex(part->joint) < 0) return r.Fail(at + ".joint", "'" + part->joint + "' is not an MVOR joint name");
  const json* parent = r.Get(jp, at, "parent");
  if (!parent) return false;
  if (parent->is_null()) {
    parent_name->clear();
  } else if (parent->is_string()) {
    *parent_name = parent->get<std::string>();
  } else {
    return r.Fail(at + ".parent", "must be a joint name or null (the root)");
  }
  const json* fs = r.Get(jp, at, "filter_size");
  if (!fs) return false;
  if (!fs->is_array() || fs->size() != 2 || !(*fs)[0].is_number_integer() || !(*fs)[1].is_number_integer()) {
    return r.Fail(at + ".filter_size", "must be [rows, cols], two integers");
  }
  part->filter_rows = (*fs)[0].get<int>();
  part->filter_cols = (*fs)[1].get<int>();
  const json* mixtures = r.Get(jp, at, "mixtures");
  if (!mixtures) return false;
  if (!mixtures->is_array()) return r.Fail(at + ".mixtures", "must be an array");
  const bool is_root = parent->is_null();
  const std::set<std::string> need = RequiredMeanKeys(model.pairwise);
  for (size_t k = 0; k < mixtures->size(); ++k) {
    const json& jm = (*mixtures)[k];
    const std::string mat = at + ".mixtures[" + std::to_string(k) + "]";
    MixtureModel m;
    if (!r.Keys(jm, mat, {"bias", "filter", "deformation", "mean"})) return false;
    if (!r.Num(jm, mat, "bias", &m.bias)) return false;
    const json* filter = r.Get(jm, mat, "filter");
    if (!filter || !r.NumList(*filter, mat + ".filter", &m.filter)) return false;
    if (!is_root) {
      const json* w = r.Get(jm, mat, "deformation");
      if (!w || !r.NumList(*w, mat + ".deformation", &m.deformation)) return false;
      const json* mean = r.Get(jm, mat, "mean");
      const std::string mp = mat + ".mean";
      if (!mean || !r.Keys(*mean, mp, {"ac_cells", "ar_cells", "ax_m", "ay_m", "az_m", "length_m"})) return false;
      DisplacementMean& a = m.mean;
      if (!r.Num(*mean, mp, "ac_cells", &a.ac, need.count("ac_cells")) ||
          !r.Num(*mean, mp, "ar_cells", &a.ar, need.count("ar_cells")) ||
          !r.Num(*mean, mp, "ax_m", &a.ax, need.count("ax_m")) ||
          !r.Num(*mean, mp, "ay_m", &a.ay, need.count("ay_m")) ||
          !r.Num(*mean, mp, "az_m", &a.az, need.count("az_m")) ||
          !r.Num(*mean, mp, "length_m", &a.length, need.count("length_m"))) {
        return false;
      }
    } else if (jm.contains("deformation") || jm.contains("mean")) {
      return r.Fail(mat, "the root part has no deformation or mean");
    }
    part->mixtures.push_back(std::move(m));
  }
  if (!is_root) {
    const json* co = r.Get(jp, at, "cooccurrence");
    if (!co) return false;
    if (!co->is_array()) return r.Fail(at + ".cooccurrence", "must be an array of rows");
    for (size_t k = 0; k < co->size(); ++k) {
      std::vector<double> row;
      if (!r.NumList((*co)[k], at + ".cooccurrence[" + std::to_string(k) + "]", &row)) return false;
      part->cooccurrence.push_back(std::move(row));
    }
  } else if (jp.contains("cooccurrence")) {
    return r.Fail(at + ".cooccurrence", "the root part has no co-occurrence biases");
  }
  return true;
}

json MeanToJson(const DisplacementMean& a) {
  return json{{"ac_cells", a.ac}, {"ar_cells", a.ar}, {"ax_m", a.ax},
              {"ay_m", a.ay},     {"az_m", a.az},     {"length_m", a.length}};
}

// The lowest version that holds the model (model_io.h "Versions").
int VersionFor(const Pose3dpsModel& model) {
  if (model.model_height_px != 0) return 2;
  for (const PartModel& p : model.parts) {
    if (p.max_length_m != 0) return 2;
  }
  return 1;
}

json ToJson(const Pose3dpsModel& model) {
  json j;
  j["format"] = kModelFormatName;
  j["version"] = VersionFor(model);
  j["name"] = model.name;
  j["descriptors"] = model.descriptors;
  j["feature_dims"] = model.feature_dims;
  j["cell_size"] = model.cell_size;
  j["pairwise"] = PairwiseTypeName(model.pairwise);
  j["max_dist_3d_m"] = model.max_dist_3d_m;
  if (model.model_height_px != 0) j["model_height_px"] = model.model_height_px;
  json parts = json::array();
  for (const PartModel& p : model.parts) {
    json jp;
    jp["joint"] = p.joint;
    jp["parent"] = p.parent < 0 ? json(nullptr) : json(model.parts[p.parent].joint);
    jp["filter_size"] = {p.filter_rows, p.filter_cols};
    json mixtures = json::array();
    for (const MixtureModel& m : p.mixtures) {
      json jm{{"bias", m.bias}, {"filter", m.filter}};
      if (p.parent >= 0) {
        jm["deformation"] = m.deformation;
        jm["mean"] = MeanToJson(m.mean);
      }
      mixtures.push_back(std::move(jm));
    }
    jp["mixtures"] = std::move(mixtures);
    if (p.parent >= 0) jp["cooccurrence"] = p.cooccurrence;
    if (p.max_length_m != 0) jp["max_length_m"] = p.max_length_m;
    parts.push_back(std::move(jp));
  }
  j["parts"] = std::move(parts);
  return j;
}

}  // namespace

Status ParseModelJson(const std::string& text, const std::string& source, Pose3dpsModel* model) {
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::Error("model '" + source + "': not valid JSON");
  Reader r{source, ""};
  Pose3dpsModel m;
  std::string format, pairwise;
  int version = 0;
  auto fail = [&]() { return Status::Error(r.err); };
  if (!r.Keys(j, "", {"format", "version", "name", "descriptors", "feature_dims", "cell_size", "pairwise",
                      "max_dist_3d_m", "model_height_px", "parts"}) ||
      !r.Str(j, "", "format", &format)) {
    return fail();
  }
  if (format != kModelFormatName) {
    return Status::Error("model '" + source + "': format: expected '" + kModelFormatName + "', got '" + format + "'");
  }
  if (!r.Int(j, "", "version", &version)) return fail();
  if (version < kModelFormatMinVersion || version > kModelFormatVersion) {
    return Status::Error("model '" + source + "': version: this build reads versions " +
                         std::to_string(kModelFormatMinVersion) + " to " + std::to_string(kModelFormatVersion) +
                         ", the file is version " + std::to_string(version));
  }
  if (j.contains("model_height_px")) {
    if (version < 2) return Status::Error("model '" + source + "': model_height_px: needs format version 2, the file is version 1");
    if (!r.Num(j, "", "model_height_px", &m.model_height_px)) return fail();
  }
  if (!r.Str(j, "", "name", &m.name, false) || !r.Int(j, "", "feature_dims", &m.feature_dims) ||
      !r.Int(j, "", "cell_size", &m.cell_size) || !r.Str(j, "", "pairwise", &pairwise) ||
      !r.Num(j, "", "max_dist_3d_m", &m.max_dist_3d_m, false)) {
    return fail();
  }
  if (!ParsePairwiseType(pairwise, &m.pairwise)) {
    return Status::Error("model '" + source + "': pairwise: '" + pairwise +
                         "' is not one of psi2d, psi3d_1, psi3d_2, psi3d_3, psi3d_4");
  }
  const json* desc = r.Get(j, "", "descriptors");
  if (!desc) return fail();
  if (!desc->is_array() || desc->empty()) return Status::Error("model '" + source + "': descriptors: must be a non-empty array of names");
  for (const json& d : *desc) {
    if (!d.is_string()) return Status::Error("model '" + source + "': descriptors: must be strings");
    m.descriptors.push_back(d.get<std::string>());
  }
  const json* parts = r.Get(j, "", "parts");
  if (!parts) return fail();
  if (!parts->is_array()) return Status::Error("model '" + source + "': parts: must be an array");
  std::vector<std::string> parent_names;
  for (size_t i = 0; i < parts->size(); ++i) {
    PartModel p;
    std::string parent_name;
    if (!ReadPart(r, (*parts)[i], "parts[" + std::to_string(i) + "]", m, version, &p, &parent_name)) return fail();
    m.parts.push_back(std::move(p));
    parent_names.push_back(parent_name);
  }
  for (size_t i = 0; i < m.parts.size(); ++i) {
    if (parent_names[i].empty()) continue;
    int found = -1;
    for (size_t k = 0; k < m.parts.size(); ++k) {
      if (m.parts[k].joint == parent_names[i]) found = static_cast<int>(k);
    }
    if (found < 0) {
      return Status::Error("model '" + source + "': parts[" + std::to_string(i) + "].parent: no part '" +
                           parent_names[i] + "'");
    }
    m.parts[i].parent = found;
  }
  Status st = m.Validate();
  if (!st.ok()) return st.Prepend("model '" + source + "'");
  *model = std::move(m);
  return Status::Ok();
}

Status ReadModelJson(const std::string& path, Pose3dpsModel* model) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  return ParseModelJson(text, path, model);
}

std::string ModelToJsonText(const Pose3dpsModel& model) { return ToJson(model).dump(1) + "\n"; }

Status WriteModelJson(const std::string& path, const Pose3dpsModel& model) {
  Status st = model.Validate();
  if (!st.ok()) return st.Prepend("refusing to write model '" + path + "'");
  return WriteFileAtomic(path, ModelToJsonText(model));
}

std::string ModelHash(const Pose3dpsModel& model) { return DigestString(ToJson(model).dump()); }

Status CheckFeatureContract(const Pose3dpsModel& model, const std::string& model_source,
                            const std::vector<std::string>& descriptors, int feature_dims, int cell_size) {
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : "+") + x;
    return s.empty() ? std::string("(none)") : s;
  };
  const std::string at = "model '" + model_source + "': ";
  if (descriptors != model.descriptors) {
    return Status::Error(at + "descriptors: the model expects " + list(model.descriptors) +
                         " but the features are " + list(descriptors));
  }
  if (feature_dims != model.feature_dims) {
    return Status::Error(at + "feature_dims: the model expects " + std::to_string(model.feature_dims) +
                         " values per cell but the features have " + std::to_string(feature_dims));
  }
  if (cell_size != model.cell_size) {
    return Status::Error(at + "cell_size: the model expects " + std::to_string(model.cell_size) +
                         "-pixel cells but the features use " + std::to_string(cell_size));
  }
  return Status::Ok();
}

}  // namespace orpose
