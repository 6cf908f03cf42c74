#include "stages/rf_prior/prior_model.h"

#include <filesystem>

#include "io/atomic_file.h"
#include "io/joints.h"

namespace orpose::rfprior {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  Status Error(const std::string& field, const std::string& what) const {
    return Status::Error("'" + path_ + "': field '" + field + "': " + what);
  }
  Status Map(const cv::FileNode& parent, const std::string& key, const std::string& field, cv::FileNode* out) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) return Error(field, "missing");
    if (!n.isMap()) return Error(field, "expected a map");
    *out = n;
    return Status::Ok();
  }
  Status Int(const cv::FileNode& parent, const std::string& key, const std::string& field, int* out) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) return Error(field, "missing");
    if (!n.isInt()) return Error(field, "expected an integer");
    *out = static_cast<int>(n);
    return Status::Ok();
  }
  Status Real(const cv::FileNode& parent, const std::string& key, const std::string& field, double* out) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) return Error(field, "missing");
    if (!n.isInt() && !n.isReal()) return Error(field, "expected a number");
    *out = static_cast<double>(n);
    return Status::Ok();
  }
  Status String(const cv::FileNode& parent, const std::string& key, const std::string& field,
                std::string* out) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) return Error(field, "missing");
    if (!n.isString()) return Error(field, "expected a string");
    *out = static_cast<std::string>(n);
    return Status::Ok();
  }
  Status Strings(const cv::FileNode& parent, const std::string& key, const std::string& field,
                 std::vector<std::string>* out) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) return Error(field, "missing");
    if (!n.isSeq()) return Error(field, "expected a list of strings");
    out->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[static_cast<int>(i)].isString()) return Error(field + "[" + std::to_string(i) + "]", "expected a string");
      out->push_back(static_cast<std::string>(n[static_cast<int>(i)]));
    }
    return Status::Ok();
  }

 private:
  const std::string& path_;
};

void WriteStrings(cv::FileStorage& fs, const char* key, const std::vector<std::string>& v) {
  fs << key << "[";
  for (const std::string& s : v) fs << s;
  fs << "]";
}

std::vector<std::string> JointNameList() { return std::vector<std::string>(kJointNames.begin(), kJointNames.end()); }

Status ParseStorage(const cv::FileStorage& fs, const std::string& path, PriorModel* out) {
  const Reader r(path);
  const cv::FileNode root = fs.root();
  std::string s;
  int i = 0;
  double d = 0;
  ORPOSE_RETURN_IF_ERROR(r.String(root, "format", "format", &s));
  if (s != kPriorModelFormat) return r.Error("format", std::string("expected \"") + kPriorModelFormat + "\", got \"" + s + "\"");
  ORPOSE_RETURN_IF_ERROR(r.Int(root, "version", "version", &i));
  if (i != kPriorModelVersion) {
    return r.Error("version", "this build reads version " + std::to_string(kPriorModelVersion) + ", the file is " +
                                  std::to_string(i));
  }
  ORPOSE_RETURN_IF_ERROR(r.String(root, "feature_layout", "feature_layout", &s));
  if (s != kFeatureLayout) return r.Error("feature_layout", std::string("expected \"") + kFeatureLayout + "\", got \"" + s + "\"");
  ORPOSE_RETURN_IF_ERROR(r.Int(root, "num_base_features", "num_base_features", &i));
  if (i != kNumBaseFeatures) return r.Error("num_base_features", "expected " + std::to_string(kNumBaseFeatures));
  ORPOSE_RETURN_IF_ERROR(r.Real(root, "missing_feature", "missing_feature", &d));
  if (static_cast<float>(d) != kMissingFeature) return r.Error("missing_feature", "expected " + std::to_string(kMissingFeature));
  std::vector<std::string> names;
  ORPOSE_RETURN_IF_ERROR(r.Strings(root, "joint_names", "joint_names", &names));
  if (names != JointNameList()) return r.Error("joint_names", "expected the MVOR joint order (io/joints.h)");
  ORPOSE_RETURN_IF_ERROR(r.Strings(root, "feature_names", "feature_names", &names));
  if (names != FeatureNames(2)) return r.Error("feature_names", "not the names of this build's feature layout");

  PriorModel m;
  cv::FileNode n;
  ORPOSE_RETURN_IF_ERROR(r.Map(root, "flip", "flip", &n));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "enabled", "flip.enabled", &i));
  m.flip = i != 0;
  ORPOSE_RETURN_IF_ERROR(r.String(n, "mirror_axis", "flip.mirror_axis", &s));
  if (!ParseMirrorAxis(s, &m.mirror_axis)) return r.Error("flip.mirror_axis", "expected none, x or y");
  ORPOSE_RETURN_IF_ERROR(r.Map(root, "forest", "forest", &n));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "trees", "forest.trees", &m.forest.trees));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "max_depth", "forest.max_depth", &m.forest.max_depth));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "min_sample_count", "forest.min_sample_count", &m.forest.min_sample_count));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "active_vars", "forest.active_vars", &m.forest.active_vars));
  ORPOSE_RETURN_IF_ERROR(r.Map(root, "auto_context", "auto_context", &n));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "layers", "auto_context.layers", &m.auto_context.layers));
  ORPOSE_RETURN_IF_ERROR(r.String(n, "context", "auto_context.context", &m.auto_context.context));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "folds", "auto_context.folds", &m.auto_context.folds));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "seed", "auto_context.seed", &m.auto_context.seed));
  ORPOSE_RETURN_IF_ERROR(r.Real(root, "threshold", "threshold", &m.threshold));
  ORPOSE_RETURN_IF_ERROR(r.Map(root, "training", "training", &n));
  TrainingCounts& t = m.training;
  ORPOSE_RETURN_IF_ERROR(r.Strings(n, "recordings", "training.recordings", &t.recordings));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "frames", "training.frames", &t.frames));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "candidates", "training.candidates", &t.candidates));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "positives", "training.positives", &t.positives));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "negatives", "training.negatives", &t.negatives));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "samples", "training.samples", &t.samples));
  ORPOSE_RETURN_IF_ERROR(r.Int(n, "unlabelled", "training.unlabelled", &t.unlabelled));

  const cv::FileNode layers = root["layers"];
  if (layers.empty() || layers.isNone()) return r.Error("layers", "missing");
  if (!layers.isSeq() || layers.size() == 0) return r.Error("layers", "expected a non-empty list of forests");
  if (static_cast<int>(layers.size()) != m.auto_context.layers) {
    return r.Error("layers", "holds " + std::to_string(layers.size()) + " forests, auto_context.layers says " +
                                 std::to_string(m.auto_context.layers));
  }
  for (size_t k = 0; k < layers.size(); ++k) {
    const std::string field = "layers[" + std::to_string(k) + "]";
    const cv::FileNode ln = layers[static_cast<int>(k)];
    if (!ln.isMap()) return r.Error(field, "expected a map (an OpenCV RTrees)");
    Forest f = cv::ml::RTrees::create();
    try {
      f->read(ln);
    } catch (const cv::Exception& e) {
      return r.Error(field, std::string("not a readable OpenCV RTrees: ") + e.what());
    }
    const int want = NumFeatures(static_cast<int>(k) + 1);
    if (!f->isTrained() || f->getVarCount() != want) {
      return r.Error(field, "expected a trained forest over " + std::to_string(want) + " features, got " +
                                (f->isTrained() ? std::to_string(f->getVarCount()) + " features" : "no trees"));
    }
    if (f->isClassifier()) return r.Error(field, "expected regression trees (P(valid) leaves), got a classifier");
    m.layers.push_back(f);
  }
  *out = std::move(m);
  return Status::Ok();
}

}  // namespace

bool IsPriorModelPath(const std::string& path, std::string* why) {
  const std::string ext = Extension(path);
  if (ext == ".yaml" || ext == ".yml" || ext == ".json") return true;
  *why = "'" + path + "': a prior model file ends in .yaml, .yml or .json (OpenCV FileStorage)";
  return false;
}

Status PriorModelToString(const PriorModel& m, const std::string& path, std::string* out) {
  std::string why;
  if (!IsPriorModelPath(path, &why)) return Status::Error(why);
  ORPOSE_CHECK(m.num_layers() == m.auto_context.layers && m.num_layers() > 0);
  try {
    cv::FileStorage fs(Extension(path), cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "format" << kPriorModelFormat;
    fs << "version" << kPriorModelVersion;
    fs << "feature_layout" << kFeatureLayout;
    fs << "num_base_features" << kNumBaseFeatures;
    fs << "missing_feature" << static_cast<double>(kMissingFeature);
    WriteStrings(fs, "joint_names", JointNameList());
    WriteStrings(fs, "feature_names", FeatureNames(2));
    fs << "flip" << "{" << "enabled" << (m.flip ? 1 : 0) << "mirror_axis" << MirrorAxisName(m.mirror_axis) << "}";
    fs << "forest" << "{" << "trees" << m.forest.trees << "max_depth" << m.forest.max_depth << "min_sample_count"
       << m.forest.min_sample_count << "active_vars" << m.forest.active_vars << "}";
    fs << "auto_context" << "{" << "layers" << m.auto_context.layers << "context" << m.auto_context.context
       << "folds" << m.auto_context.folds << "seed" << m.auto_context.seed << "}";
    fs << "threshold" << m.threshold;
    const TrainingCounts& t = m.training;
    fs << "training" << "{";
    WriteStrings(fs, "recordings", t.recordings);
    fs << "frames" << t.frames << "candidates" << t.candidates << "positives" << t.positives << "negatives"
       << t.negatives << "samples" << t.samples << "unlabelled" << t.unlabelled << "}";
    fs << "layers" << "[";
    for (const Forest& f : m.layers) {
      fs << "{";
      f->write(fs);
      fs << "}";
    }
    fs << "]";
    *out = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return Status::Error("'" + path + "': OpenCV FileStorage: " + e.what());
  }
  return Status::Ok();
}

Status WritePriorModel(const std::string& path, const PriorModel& model) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(PriorModelToString(model, path, &text));
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) ORPOSE_RETURN_IF_ERROR(MakeDirs(parent.string()));
  return WriteFileAtomic(path, text);
}

Status ParsePriorModel(const std::string& text, const std::string& path, PriorModel* model) {
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) return Status::Error("'" + path + "': not an OpenCV FileStorage (YAML/JSON) file");
    return ParseStorage(fs, path, model);
  } catch (const cv::Exception& e) {
    return Status::Error("'" + path + "': not a readable OpenCV FileStorage (YAML/JSON) file: " + e.what());
  }
}

Status ReadPriorModel(const std::string& path, PriorModel* model) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  if (text.empty()) return Status::Error("'" + path + "': empty file (expected an RF prior model)");
  return ParsePriorModel(text, path, model);
}

}  // namespace orpose::rfprior
