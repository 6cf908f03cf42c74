#include "pipeline/pipeline_config.h"

#include <filesystem>
#include <sstream>

namespace orpose {
namespace fs = std::filesystem;

bool SelectionOptions::Check(std::string* why) const {
  if (!frames.empty()) {
    if (frames.size() != 2) { *why = "select.frames must be [begin, end]"; return false; }
    if (frames[0] < 0 || (frames[1] != -1 && frames[1] < frames[0])) {
      *why = "select.frames must satisfy 0 <= begin <= end (or end = -1)";
      return false;
    }
  }
  for (int v : views) {
    if (v < 0) { *why = "select.views must be camera indices >= 0"; return false; }
  }
  return true;
}

Status ApplyOverride(const std::string& assignment, ConfigNode* root) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    return Status::Error("--set '" + assignment + "': expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  ConfigNode value;
  SourceLocation loc{"<--set " + path + ">", 0, 0};
  ORPOSE_RETURN_IF_ERROR(ParseConfigText(assignment.substr(eq + 1), loc.file, &value));
  if (value.IsNull() && assignment.size() == eq + 1) value = ConfigNode::Scalar("", loc);
  value.set_location(loc);
  std::vector<std::string> keys;
  for (size_t start = 0;;) {  // getline would drop a trailing empty key ("a.")
    const size_t dot = path.find('.', start);
    std::string k = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (k.empty()) return Status::Error("--set '" + assignment + "': empty key in '" + path + "'");
    keys.push_back(std::move(k));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // Build the overlay {a: {b: {c: value}}} and merge it, so it follows the
  // same rules as an including file.
  ConfigNode overlay = value;
  for (auto it = keys.rbegin(); it != keys.rend(); ++it) {
    ConfigNode m = ConfigNode::Map(loc);
    m.Set(*it, overlay, loc);
    overlay = m;
  }
  *root = ConfigNode::Merge(*root, overlay);
  return Status::Ok();
}

std::string ResolveConfigPath(const ConfigNode& root, const std::string& key, const std::string& value,
                              const std::string& top_file) {
  if (value.empty() || fs::path(value).is_absolute()) return value;
  const ConfigNode* n = &root;
  for (size_t at = 0; n && at <= key.size();) {
    const size_t dot = std::min(key.find('.', at), key.size());
    n = n->Find(key.substr(at, dot - at));
    at = dot + 1;
  }
  const std::string file = n ? n->location().file : top_file;
  if (file.empty() || file[0] == '<') return fs::absolute(value).lexically_normal().string();
  return (fs::absolute(file).parent_path() / value).lexically_normal().string();
}

Status LoadPipelineConfig(const std::string& path, const std::vector<std::string>& overrides,
                          PipelineConfig* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  PipelineConfig cfg;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &cfg));
  if (!cfg.stages.IsMap()) {
    return Status::Error(cfg.stages.location().ToString() + ": stages: expected a map of stage instances");
  }
  if (cfg.recording.empty()) {
    return Status::Error(path + ": recording: missing (the recording folder to process)");
  }
  cfg.workspace = ResolveConfigPath(root, "workspace", cfg.workspace, path);
  cfg.recording = ResolveConfigPath(root, "recording", cfg.recording, path);
  cfg.source_file = path;
  cfg.overrides = overrides;
  cfg.effective = root;
  *out = std::move(cfg);
  return Status::Ok();
}

}  // namespace orpose
