#include "io/options.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

namespace orpose {

namespace {
// `value` against the directory of `file`; a value from no file ("<--set>",
// "<string>") against the working directory.
std::string ResolvePathAgainst(const std::string& file, const std::string& value) {
  namespace fs = std::filesystem;
  if (value.empty() || fs::path(value).is_absolute()) return value;
  if (file.empty() || file[0] == '<') return fs::absolute(value).lexically_normal().string();
  return (fs::absolute(file).parent_path() / value).lexically_normal().string();
}
}  // namespace
namespace {

std::string Join(const std::string& path, const std::string& name) {
  return path.empty() ? name : path + "." + name;
}

std::string FormatNumber(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string RangeText(const FieldSpec& f) {
  if (f.has_min && f.has_max) return " in [" + FormatNumber(f.min) + ", " + FormatNumber(f.max) + "]";
  if (f.has_min) return " >= " + FormatNumber(f.min);
  if (f.has_max) return " <= " + FormatNumber(f.max);
  return "";
}

std::string KindName(const ConfigNode& n) {
  switch (n.kind()) {
    case ConfigNode::Kind::kNull: return "null";
    case ConfigNode::Kind::kScalar: return "'" + n.scalar() + "'";
    case ConfigNode::Kind::kSequence: return "a list";
    case ConfigNode::Kind::kMap: return "a map";
  }
  return "?";
}

// Element type of a scalar or list field, for messages.
std::string ScalarTypeName(FieldType t) {
  switch (t) {
    case FieldType::kBool: return "a boolean (true or false)";
    case FieldType::kInt: case FieldType::kInt64: case FieldType::kIntList: return "an integer";
    case FieldType::kDouble: case FieldType::kDoubleList: return "a number";
    default: return "a string";
  }
}

bool ParseInt64(const std::string& s, int64_t* v) {
  const char* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, *v);
  return r.ec == std::errc() && r.ptr == end;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  const bool range_ok = errno == 0 || (errno == ERANGE && std::isfinite(*v) && *v != 0);
  return range_ok && end == s.c_str() + s.size() && !std::isnan(*v);
}

// Parses one scalar into `out` (a double for numeric types, for range checks).
// Returns an empty string on success, else the "expected ..." message.
std::string ParseScalar(const FieldSpec& f, FieldType elem, const ConfigNode& n, bool* b,
                        int64_t* i, double* d, std::string* s) {
  const std::string what = ScalarTypeName(elem);
  if (!n.IsScalar()) return "expected " + what + ", got " + KindName(n);
  const std::string& text = n.scalar();
  switch (elem) {
    case FieldType::kBool:
      if (n.quoted() || (text != "true" && text != "false")) return "expected " + what + ", got '" + text + "'";
      *b = text == "true";
      return "";
    case FieldType::kInt: case FieldType::kInt64: case FieldType::kIntList: {
      if (n.quoted() || !ParseInt64(text, i)) return "expected " + what + RangeText(f) + ", got '" + text + "'";
      const bool narrow = elem != FieldType::kInt64;
      if (narrow && (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max()))
        return "expected " + what + RangeText(f) + ", got " + text + " (out of 32-bit range)";
      *d = static_cast<double>(*i);
      break;
    }
    case FieldType::kDouble: case FieldType::kDoubleList:
      if (n.quoted() || !ParseDouble(text, d)) return "expected " + what + RangeText(f) + ", got '" + text + "'";
      break;
    default:
      *s = text;
      if (!f.one_of.empty() && std::find(f.one_of.begin(), f.one_of.end(), text) == f.one_of.end()) {
        std::string all;
        for (const auto& o : f.one_of) all += (all.empty() ? "" : "|") + o;
        std::string msg = "expected one of " + all + ", got '" + text + "'";
        const std::string near = NearestWord(text, f.one_of);
        if (!near.empty()) msg += " (did you mean '" + near + "'?)";
        return msg;
      }
      return "";
  }
  if ((f.has_min && *d < f.min) || (f.has_max && *d > f.max))
    return "expected " + what + RangeText(f) + ", got " + text;
  return "";
}

void ReadField(FieldSpec& f, const ConfigNode& n, const std::string& key_path, std::vector<std::string>* errors) {
  auto fail = [&](const ConfigNode& at, const std::string& msg) {
    errors->push_back(at.location().ToString() + ": " + key_path + ": " + msg);
  };
  bool b = false; int64_t i = 0; double d = 0; std::string s;
  switch (f.type) {
    case FieldType::kGroup: {
      Status st = ReadFields(n, key_path, f.group);
      if (!st.ok()) { errors->push_back(st.message()); return; }
      std::string why;
      if (f.check && !f.check(&why)) fail(n, why);
      return;
    }
    case FieldType::kNode:
      *static_cast<ConfigNode*>(f.ptr) = n;
      return;
    case FieldType::kIntList: case FieldType::kDoubleList: case FieldType::kStringList: {
      if (!n.IsSequence()) {
        const std::string elem = ScalarTypeName(f.type);  // "an integer", "a number", "a string"
        fail(n, "expected a list of " + elem.substr(elem.find(' ') + 1) + "s, got " + KindName(n));
        return;
      }
      std::vector<int> vi; std::vector<double> vd; std::vector<std::string> vs;
      for (const ConfigNode& item : n.items()) {
        const std::string msg = ParseScalar(f, f.type, item, &b, &i, &d, &s);
        if (!msg.empty()) { fail(item, msg); continue; }
        vi.push_back(static_cast<int>(i)); vd.push_back(d); vs.push_back(s);
      }
      if (f.type == FieldType::kIntList) *static_cast<std::vector<int>*>(f.ptr) = vi;
      if (f.type == FieldType::kDoubleList) *static_cast<std::vector<double>*>(f.ptr) = vd;
      if (f.type == FieldType::kStringList) *static_cast<std::vector<std::string>*>(f.ptr) = vs;
      return;
    }
    default: {
      const std::string msg = ParseScalar(f, f.type, n, &b, &i, &d, &s);
      if (!msg.empty()) { fail(n, msg); return; }
      if (f.type == FieldType::kBool) *static_cast<bool*>(f.ptr) = b;
      if (f.type == FieldType::kInt) *static_cast<int*>(f.ptr) = static_cast<int>(i);
      if (f.type == FieldType::kInt64) *static_cast<int64_t*>(f.ptr) = i;
      if (f.type == FieldType::kDouble) *static_cast<double*>(f.ptr) = d;
      if (f.type == FieldType::kString && f.is_path) s = ResolvePathAgainst(n.location().file, s);
      if (f.type == FieldType::kString) *static_cast<std::string*>(f.ptr) = s;
    }
  }
}

std::string ScalarText(const FieldSpec& f) {
  switch (f.type) {
    case FieldType::kBool: return *static_cast<const bool*>(f.ptr) ? "true" : "false";
    case FieldType::kInt: return std::to_string(*static_cast<const int*>(f.ptr));
    case FieldType::kInt64: return std::to_string(*static_cast<const int64_t*>(f.ptr));
    case FieldType::kDouble: return FormatNumber(*static_cast<const double*>(f.ptr));
    default: return *static_cast<const std::string*>(f.ptr);
  }
}

std::string HexDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v == 0.0 ? 0.0 : v);  // -0 and +0 hash alike
  return buf;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

FieldDecl OptionsDescriber::Add(const char* name, FieldType type, void* ptr, const char* doc) {
  FieldSpec spec;
  spec.name = name;
  spec.type = type;
  spec.ptr = ptr;
  spec.doc = doc;
  fields_.push_back(std::move(spec));
  return FieldDecl(&fields_.back());
}

Status ReadFields(const ConfigNode& node, const std::string& path, std::vector<FieldSpec>& fields) {
  if (node.IsNull()) return Status::Ok();
  if (!node.IsMap()) {
    return Status::Error(node.location().ToString() + ": " + (path.empty() ? "config" : path) +
                         ": expected a map of options, got " + KindName(node));
  }
  std::vector<std::string> errors;
  std::vector<std::string> names;
  for (const FieldSpec& f : fields) names.push_back(f.name);
  for (const auto& [key, value] : node.entries()) {
    auto it = std::find_if(fields.begin(), fields.end(), [&](const FieldSpec& f) { return f.name == key; });
    if (it == fields.end()) {
      std::string msg = node.KeyLocation(key).ToString() + ": unknown key '" + key + "'" +
                        (path.empty() ? "" : " in " + path);
      const std::string near = NearestWord(key, names);
      if (!near.empty()) {
        msg += " (did you mean '" + near + "'?)";
      } else {
        std::string all;
        for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
        msg += " (known keys: " + all + ")";
      }
      errors.push_back(msg);
      continue;
    }
    ReadField(*it, value, Join(path, key), &errors);
  }
  if (errors.empty()) return Status::Ok();
  std::string all;
  for (const auto& e : errors) all += (all.empty() ? "" : "\n") + e;
  return Status::Error(all);
}

ConfigNode FieldsToNode(const std::vector<FieldSpec>& fields, bool key_only) {
  ConfigNode map = ConfigNode::Map();
  for (const FieldSpec& f : fields) {
    if (key_only && !f.in_key) continue;
    switch (f.type) {
      case FieldType::kGroup: map.Set(f.name, FieldsToNode(f.group, key_only)); break;
      case FieldType::kNode: map.Set(f.name, *static_cast<const ConfigNode*>(f.ptr)); break;
      case FieldType::kIntList: case FieldType::kDoubleList: case FieldType::kStringList: {
        ConfigNode seq = ConfigNode::Sequence();
        if (f.type == FieldType::kIntList)
          for (int v : *static_cast<const std::vector<int>*>(f.ptr)) seq.Append(ConfigNode::Scalar(std::to_string(v)));
        if (f.type == FieldType::kDoubleList)
          for (double v : *static_cast<const std::vector<double>*>(f.ptr)) seq.Append(ConfigNode::Scalar(FormatNumber(v)));
        if (f.type == FieldType::kStringList)
          for (const auto& v : *static_cast<const std::vector<std::string>*>(f.ptr)) {
            ConfigNode s = ConfigNode::Scalar(v);
            s.set_quoted(true);
            seq.Append(s);
          }
        map.Set(f.name, seq);
        break;
      }
      default: {
        ConfigNode s = ConfigNode::Scalar(ScalarText(f));
        s.set_quoted(f.type == FieldType::kString);
        map.Set(f.name, s);
      }
    }
  }
  return map;
}

std::string CanonicalFields(const std::vector<FieldSpec>& fields) {
  std::vector<const FieldSpec*> sorted;
  for (const FieldSpec& f : fields) if (f.in_key) sorted.push_back(&f);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->name < b->name; });
  std::string out = "{";
  for (const FieldSpec* f : sorted) {
    out += Quote(f->name) + ":";
    switch (f->type) {
      case FieldType::kGroup: out += CanonicalFields(f->group); break;
      case FieldType::kNode: out += Quote(ToYaml(*static_cast<const ConfigNode*>(f->ptr))); break;
      case FieldType::kDouble: out += HexDouble(*static_cast<const double*>(f->ptr)); break;
      case FieldType::kString: out += Quote(*static_cast<const std::string*>(f->ptr)); break;
      case FieldType::kIntList:
        out += "[";
        for (int v : *static_cast<const std::vector<int>*>(f->ptr)) out += std::to_string(v) + ",";
        out += "]";
        break;
      case FieldType::kDoubleList:
        out += "[";
        for (double v : *static_cast<const std::vector<double>*>(f->ptr)) out += HexDouble(v) + ",";
        out += "]";
        break;
      case FieldType::kStringList:
        out += "[";
        for (const auto& v : *static_cast<const std::vector<std::string>*>(f->ptr)) out += Quote(v) + ",";
        out += "]";
        break;
      default: out += ScalarText(*f);
    }
    out += ";";
  }
  return out + "}";
}

std::string FieldTypeName(const FieldSpec& f) {
  switch (f.type) {
    case FieldType::kBool: return "bool";
    case FieldType::kInt: return "int";
    case FieldType::kInt64: return "int64";
    case FieldType::kDouble: return "number";
    case FieldType::kString: return "string";
    case FieldType::kIntList: return "list of int";
    case FieldType::kDoubleList: return "list of number";
    case FieldType::kStringList: return "list of string";
    case FieldType::kGroup: return "group";
    case FieldType::kNode: return "map";
  }
  return "?";
}

std::string DocumentFields(const std::vector<FieldSpec>& fields, const std::string& indent) {
  std::string out;
  for (const FieldSpec& f : fields) {
    out += indent + f.name + " (" + FieldTypeName(f);
    if (f.type != FieldType::kGroup && f.type != FieldType::kNode) {
      std::vector<FieldSpec> one{f};
      const ConfigNode v = FieldsToNode(one).entries()[0].second;
      auto line = [](const ConfigNode& n) { std::string t = ToYaml(n); t.pop_back(); return t; };
      std::string value;
      if (v.IsSequence()) {
        for (const ConfigNode& item : v.items()) value += (value.empty() ? "" : ", ") + line(item);
        value = "[" + value + "]";
      } else {
        value = line(v);
      }
      out += ", default " + value;
    }
    out += RangeText(f);
    if (!f.one_of.empty()) {
      std::string all;
      for (const auto& o : f.one_of) all += (all.empty() ? "" : "|") + o;
      out += ", one of " + all;
    }
    if (!f.in_key) out += ", not in cache key";
    out += "): " + f.doc + "\n";
    if (f.type == FieldType::kGroup) out += DocumentFields(f.group, indent + "  ");
  }
  return out;
}

}  // namespace orpose
