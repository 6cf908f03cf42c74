#include "stages/sweep/sweep_state.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "pipeline/cache_store.h"
#include "pipeline/cli.h"

namespace orpose::sweep {
namespace fs = std::filesystem;
using nlohmann::json;

const char* UnitStateName(UnitState s) {
  switch (s) {
    case UnitState::kDone: return "done";
    case UnitState::kStale: return "stale";
    case UnitState::kMetricsStale: return "metrics stale";
    case UnitState::kFailed: return "failed";
    case UnitState::kMissing: return "missing";
  }
  return "?";
}

namespace {
bool ReadJson(const std::string& path, json* out) {
  std::string text;
  if (!ReadFileToString(path, &text).ok()) return false;
  *out = json::parse(text, nullptr, false);
  return !out->is_discarded() && out->is_object();
}
}  // namespace

bool ReadDone(const std::string& dir, DoneRecord* out) {
  json j;
  if (!ReadJson(dir + "/done.json", &j)) return false;
  DoneRecord r;
  if (!j.contains("digest") || !j["digest"].is_string()) return false;
  r.digest = j["digest"].get<std::string>();
  r.metrics_digest = j.value("metrics_digest", "");
  r.wall_s = j.value("wall_s", 0.0);
  r.finished = j.value("finished", "");
  r.orpose = j.value("orpose", "");
  if (j.contains("metrics") && j["metrics"].is_object()) {
    for (auto it = j["metrics"].begin(); it != j["metrics"].end(); ++it) {
      r.metrics[it.key()] = it.value().is_number() ? it.value().get<double>() : std::numeric_limits<double>::quiet_NaN();
    }
  }
  *out = std::move(r);
  return true;
}

bool ReadFailed(const std::string& dir, FailedRecord* out) {
  json j;
  if (!ReadJson(dir + "/failed.json", &j)) return false;
  FailedRecord r;
  r.step = j.value("step", 0) - 1;  // written 1-based
  r.exit_code = j.value("exit_code", -1);
  r.signal = j.value("signal", 0);
  r.message = j.value("message", "");
  r.stderr_tail = j.value("stderr_tail", "");
  r.log = j.value("log", "");
  if (j.contains("command") && j["command"].is_array())
    for (const json& a : j["command"]) r.command.push_back(a.is_string() ? a.get<std::string>() : a.dump());
  *out = std::move(r);
  return true;
}

Status WriteDone(const Unit& unit, const DoneRecord& rec) {
  json metrics = json::object();
  for (const auto& [k, v] : rec.metrics) metrics[k] = std::isnan(v) ? json(nullptr) : json(v);
  json j = {{"unit", unit.id},         {"digest", rec.digest}, {"metrics_digest", rec.metrics_digest},
            {"metrics", metrics},      {"commands", unit.commands}, {"wall_s", rec.wall_s},
            {"finished", rec.finished.empty() ? NowUtcIso8601() : rec.finished},
            {"orpose", rec.orpose.empty() ? VersionString() : rec.orpose}};
  return WriteFileAtomic(unit.dir + "/done.json", j.dump(2) + "\n");
}

Status WriteFailed(const Unit& unit, const FailedRecord& rec) {
  json j = {{"unit", unit.id},           {"digest", unit.digest},     {"step", rec.step + 1},
            {"command", rec.command},    {"exit_code", rec.exit_code}, {"signal", rec.signal},
            {"message", rec.message},    {"stderr_tail", rec.stderr_tail}, {"log", rec.log},
            {"finished", NowUtcIso8601()}};
  return WriteFileAtomic(unit.dir + "/failed.json", j.dump(2) + "\n");
}

void ClearState(const std::string& dir) {
  std::error_code ec;
  fs::remove(dir + "/done.json", ec);
  fs::remove(dir + "/failed.json", ec);
}

UnitState InspectUnit(const Unit& unit, DoneRecord* done) {
  DoneRecord rec;
  if (ReadDone(unit.dir, &rec)) {
    if (done) *done = rec;
    if (rec.digest != unit.digest) return UnitState::kStale;
    if (unit.kind == UnitKind::kCell && rec.metrics_digest != unit.metrics_digest) return UnitState::kMetricsStale;
    return UnitState::kDone;
  }
  std::error_code ec;
  if (fs::exists(unit.dir + "/failed.json", ec)) return UnitState::kFailed;
  return UnitState::kMissing;
}

}  // namespace orpose::sweep
