#include "stages/sweep/sweep_metrics.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "io/atomic_file.h"

namespace orpose::sweep {
namespace {

using nlohmann::json;

std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> segs;
  if (path.empty()) return segs;
  const bool pointer = path[0] == '/';
  const char sep = pointer ? '/' : '.';
  size_t start = pointer ? 1 : 0;
  for (;;) {
    const size_t end = path.find(sep, start);
    std::string s = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (pointer) {  // RFC 6901: ~1 is '/', ~0 is '~'
      for (size_t p = 0; (p = s.find("~1", p)) != std::string::npos;) s.replace(p, 2, "/");
      for (size_t p = 0; (p = s.find("~0", p)) != std::string::npos; ++p) s.replace(p, 2, "~");
    }
    segs.push_back(std::move(s));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return segs;
}

// A scalar's text for comparing with `key=value` and `where`.
std::string Text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer() || v.is_number_unsigned() || v.is_boolean()) return v.dump();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d == std::floor(d) && std::fabs(d) < 1e15) return std::to_string(static_cast<long long>(d));
    return v.dump();
  }
  return v.dump();
}

bool IsIndex(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

Status ToNumber(const json& v, double* out, std::string* why) {
  if (v.is_number()) return *out = v.get<double>(), Status::Ok();
  if (v.is_boolean()) return *out = v.get<bool>() ? 1 : 0, Status::Ok();
  if (v.is_null()) return *out = std::numeric_limits<double>::quiet_NaN(), Status::Ok();
  if (v.is_object() && v.contains("mean") && (v["mean"].is_number() || v["mean"].is_null()))
    return ToNumber(v["mean"], out, why);
  *why = "expected a number, got " + std::string(v.type_name()) + " " + v.dump().substr(0, 80);
  return Status::Error(*why);
}

}  // namespace

Status ResolveJsonPath(const json& doc, const std::string& path, const json** out) {
  const json* cur = &doc;
  std::string done;
  for (const std::string& seg : Segments(path)) {
    const std::string at = done.empty() ? "the top level" : "'" + done + "'";
    if (cur->is_object()) {
      if (!cur->contains(seg)) {
        std::string keys;
        int n = 0;
        for (auto it = cur->begin(); it != cur->end() && n < 12; ++it, ++n) keys += (keys.empty() ? "'" : ", '") + it.key() + "'";
        return Status::Error("no key '" + seg + "' at " + at + " (keys: " + keys + ")");
      }
      cur = &(*cur)[seg];
    } else if (cur->is_array()) {
      const size_t eq = seg.find('=');
      if (IsIndex(seg)) {
        const size_t i = std::stoul(seg);
        if (i >= cur->size())
          return Status::Error("index " + seg + " at " + at + ": the list has " + std::to_string(cur->size()) + " items");
        cur = &(*cur)[i];
      } else if (eq != std::string::npos) {
        const std::string k = seg.substr(0, eq), v = seg.substr(eq + 1);
        const json* hit = nullptr;
        for (const json& item : *cur)
          if (item.is_object() && item.contains(k) && Text(item[k]) == v) { hit = &item; break; }
        if (!hit) return Status::Error("no item with " + k + " = '" + v + "' in the list at " + at);
        cur = hit;
      } else {
        return Status::Error("'" + seg + "' at " + at + ": a list takes an index or key=value");
      }
    } else {
      return Status::Error("'" + seg + "' at " + at + ": " + cur->type_name() + " has no members");
    }
    done += (done.empty() ? "" : ".") + seg;
  }
  *out = cur;
  return Status::Ok();
}

Status ReadMetric(const MetricSpec& m, const std::string& file, double* value) {
  const std::string who = "metric '" + m.name + "' (" + m.loc.ToString() + "): '" + file + "'";
  std::string text;
  if (!ReadFileToString(file, &text).ok()) return Status::Error(who + ": cannot read the file");
  std::vector<json> records;
  json doc = json::parse(text, nullptr, false);
  if (!doc.is_discarded()) {
    if (doc.is_array() && (m.reduce.size() || !m.where.empty())) records.assign(doc.begin(), doc.end());
    else records.push_back(std::move(doc));
  } else {  // JSON Lines
    std::istringstream in(text);
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      json r = json::parse(line, nullptr, false);
      if (r.is_discarded()) return Status::Error(who + ": line " + std::to_string(line_no) + " is not JSON");
      records.push_back(std::move(r));
    }
  }
  std::vector<const json*> kept;
  for (const json& r : records) {
    bool ok = true;
    for (const auto& [k, v] : m.where) {
      const json* at = nullptr;
      ok = ok && ResolveJsonPath(r, k, &at).ok() && Text(*at) == v;
    }
    if (ok) kept.push_back(&r);
  }
  if (m.reduce == "count") return *value = static_cast<double>(kept.size()), Status::Ok();
  if (m.reduce.empty() && kept.size() != 1) {
    return Status::Error(who + ": " + std::to_string(kept.size()) +
                         " records match; without 'reduce' exactly one must (or set reduce: sum|mean|min|max|count)");
  }
  if (kept.empty()) return Status::Error(who + ": no record matches 'where'");
  std::vector<double> vals;
  for (const json* r : kept) {
    const json* at = nullptr;
    Status st = ResolveJsonPath(*r, m.path, &at);
    if (!st.ok()) return Status::Error(who + ": path '" + m.path + "': " + st.message());
    std::string why;
    double d = 0;
    if (!ToNumber(*at, &d, &why).ok()) return Status::Error(who + ": path '" + m.path + "': " + why);
    vals.push_back(d);
  }
  double acc = vals[0];
  for (size_t i = 1; i < vals.size(); ++i) {
    if (m.reduce == "sum" || m.reduce == "mean") acc += vals[i];
    else if (m.reduce == "min") acc = std::fmin(acc, vals[i]);
    else if (m.reduce == "max") acc = std::fmax(acc, vals[i]);
  }
  if (m.reduce == "mean") acc /= static_cast<double>(vals.size());
  if (!m.per.empty()) {
    double denom = 0;
    for (const json* r : kept) {
      const json* at = nullptr;
      Status st = ResolveJsonPath(*r, m.per, &at);
      if (!st.ok()) return Status::Error(who + ": per '" + m.per + "': " + st.message());
      std::string why;
      double d = 0;
      if (!ToNumber(*at, &d, &why).ok()) return Status::Error(who + ": per '" + m.per + "': " + why);
      denom += d;
    }
    acc = denom != 0 ? acc / denom : std::numeric_limits<double>::quiet_NaN();
  }
  *value = acc;
  return Status::Ok();
}

}  // namespace orpose::sweep
