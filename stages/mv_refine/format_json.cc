#include "stages/mv_refine/format_json.h"

#include "io/atomic_file.h"

namespace orpose::mvrefine {

Status ReadFormatJson(const std::string& path, const std::string& format, int version, nlohmann::json* out) {
  std::string text;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &text));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error("'" + path + "': invalid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != format) {
    return Status::Error("'" + path + "': field 'format': expected \"" + format + "\"");
  }
  if (!j.contains("version") || j["version"] != version) {
    return Status::Error("'" + path + "': field 'version': this build reads " + std::to_string(version));
  }
  *out = std::move(j);
  return Status::Ok();
}

}  // namespace orpose::mvrefine
