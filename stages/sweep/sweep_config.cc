// Strict reading of sweep configs: the fixed parts through io/options.h
// (unknown keys, types, ranges), the free-form parts (grid names, step
// arguments, placeholders) checked here with the same file:line:col messages.
#include "stages/sweep/sweep_config.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "io/options.h"
#include "pipeline/pipeline_config.h"
#include "stages/sweep/placeholders.h"

namespace orpose::sweep {
namespace fs = std::filesystem;

const char* StepScopeName(StepScope s) {
  switch (s) {
    case StepScope::kCell: return "cell";
    case StepScope::kFold: return "fold";
    case StepScope::kSweep: return "sweep";
  }
  return "?";
}

std::string StepSpec::Describe(int index) const {
  std::string what = name;
  if (what.empty()) {
    for (size_t i = 0; i < args.size() && i < 2; ++i) what += (i ? " " : "") + args[i].text;
  }
  return "step " + std::to_string(index + 1) + " (" + what + ")";
}

namespace {

struct TopOptions {
  std::string name, workdir;
  int parallel = 1;
  ConfigNode folds, grid, steps, metrics;
  void Describe(OptionsDescriber& d) {
    d.Field("name", &name, "the sweep's name: title of its summary table");
    d.Field("workdir", &workdir, "folder of the units, their logs and the summary; relative to this file");
    d.Field("parallel", &parallel, "units run at once").Range(1, 1024);
    d.Field("folds", &folds, "cross-validation folds: {type: leave_one_group_out|kfold|none, ...}");
    d.Field("grid", &grid, "parameter -> list of values or named variants; cells are their product");
    d.Field("steps", &steps, "commands per unit: argv lists for orpose, or {args, name, shared}");
    d.Field("metrics", &metrics, "values collected per unit: {name, file, path, where, reduce, scale, decimals}");
  }
};

struct FoldOptions {
  std::string type = "none";
  std::vector<std::string> groups, items;
  int k = 0;
  int64_t seed = 0;
  void Describe(OptionsDescriber& d) {
    d.Field("type", &type, "leave_one_group_out, kfold or none").OneOf({"leave_one_group_out", "kfold", "none"});
    d.Field("groups", &groups, "leave_one_group_out: the groups, each held out in turn");
    d.Field("k", &k, "kfold: number of folds").Range(2, 100000);
    d.Field("items", &items, "kfold: the items dealt into folds");
    d.Field("seed", &seed, "kfold: shuffle seed");
  }
};

struct ParamOptions {
  ConfigNode key, values;
  void Describe(OptionsDescriber& d) {
    d.Field("key", &key, "config key path the values are assigned to (~: none, only {value:NAME})");
    d.Field("values", &values, "the values");
  }
};

struct VariantOptions {
  std::string label;
  ConfigNode set;
  void Describe(OptionsDescriber& d) {
    d.Field("label", &label, "the variant's name in the summary table");
    d.Field("set", &set, "key path -> value, every assignment of this variant");
  }
};

struct StepOptions {
  std::string name;
  ConfigNode args, shared;
  void Describe(OptionsDescriber& d) {
    d.Field("name", &name, "name of the step in messages");
    d.Field("args", &args, "argv of an orpose command, placeholders allowed");
    d.Field("shared", &shared, "false: per cell and fold; true or fold: once per fold; sweep: once");
  }
};

struct MetricOptions {
  std::string name, file, path, reduce = "one", per;
  ConfigNode where;
  double scale = 1;
  int decimals = 3;
  void Describe(OptionsDescriber& d) {
    d.Field("name", &name, "column name in the summary");
    d.Field("file", &file, "JSON or JSON Lines file, relative to {cell_dir}; placeholders allowed");
    d.Field("path", &path, "JSON pointer (/a/0/b) or dotted path (a.0.b); key=value picks from a list");
    d.Field("where", &where, "keep only records (JSON Lines, or items of a top-level list) with these values");
    d.Field("reduce", &reduce, "one value, or reduce all kept records").OneOf({"one", "sum", "mean", "min", "max", "count"});
    d.Field("per", &per, "divide by the sum of this path over the same records (a rate, e.g. summary.items_ok)");
    d.Field("scale", &scale, "factor applied in the summary (e.g. 100 for %, 1000 for ms)");
    d.Field("decimals", &decimals, "decimals printed").Range(0, 12);
  }
};

Status At(const SourceLocation& loc, const std::string& key, const std::string& msg) {
  return Status::Error(loc.ToString() + ": " + key + ": " + msg);
}

// Names that become folder names and placeholders' values.
bool SafeName(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (unsigned char c : s)
    if (!std::isalnum(c) && c != '_' && c != '-' && c != '.') return false;
  return true;
}

Status CheckNames(const ConfigNode& list, const std::vector<std::string>& names, const std::string& key) {
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const SourceLocation& loc = list.items()[i].location();
    if (!SafeName(names[i]))
      return At(loc, key, "'" + names[i] + "' must be a plain name (letters, digits, '_', '-', '.')");
    if (!seen.insert(names[i]).second) return At(loc, key, "'" + names[i] + "' is listed twice");
  }
  return Status::Ok();
}

Status ReadFolds(const ConfigNode* node, const std::string& file, FoldSpec* out) {
  *out = FoldSpec{};
  if (!node || node->IsNull()) {
    out->loc = node ? node->location() : SourceLocation{file, 0, 0};
    return Status::Ok();
  }
  FoldOptions o;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(*node, "folds", &o));
  out->type = o.type;
  out->groups = o.groups;
  out->items = o.items;
  out->k = o.k;
  out->seed = o.seed;
  out->loc = node->location();
  auto only_for = [&](const char* key, const char* type) -> Status {
    if (node->Find(key) && o.type != type)
      return At(node->KeyLocation(key), std::string("folds.") + key, std::string("only for type ") + type);
    return Status::Ok();
  };
  if (o.type != "none") ORPOSE_RETURN_IF_ERROR(only_for("groups", "leave_one_group_out"));
  ORPOSE_RETURN_IF_ERROR(only_for("k", "kfold"));
  ORPOSE_RETURN_IF_ERROR(only_for("items", "kfold"));
  ORPOSE_RETURN_IF_ERROR(only_for("seed", "kfold"));
  if (o.type == "leave_one_group_out") {
    if (!node->Find("groups")) return At(node->location(), "folds.groups", "missing (the groups to hold out in turn)");
    if (o.groups.size() < 2)
      return At(node->Find("groups")->location(), "folds.groups", "needs at least 2 groups");
  }
  if (node->Find("groups")) ORPOSE_RETURN_IF_ERROR(CheckNames(*node->Find("groups"), o.groups, "folds.groups"));
  if (o.type == "kfold") {
    if (!node->Find("items")) return At(node->location(), "folds.items", "missing (the items to deal into folds)");
    if (!node->Find("k")) return At(node->location(), "folds.k", "missing (the number of folds)");
    ORPOSE_RETURN_IF_ERROR(CheckNames(*node->Find("items"), o.items, "folds.items"));
    if (static_cast<size_t>(o.k) > o.items.size()) {
      return At(node->Find("k")->location(), "folds.k",
                std::to_string(o.k) + " folds need at least as many items (" + std::to_string(o.items.size()) +
                    " given)");
    }
  }
  return Status::Ok();
}

std::string LastSegment(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// A plain value's label text: scalars as written, lists joined by '+'.
std::string ValueText(const ConfigNode& v, const char* sep) {
  if (v.IsScalar()) return v.scalar();
  if (v.IsSequence()) {
    std::string s;
    for (const ConfigNode& item : v.items()) s += (s.empty() ? "" : sep) + ValueText(item, sep);
    return s;
  }
  return FlowYaml(v);
}

Status ReadGridValue(const ConfigNode& item, const GridParam& param, GridValue* out) {
  const std::string key = "grid." + param.name;
  out->loc = item.location();
  if (item.IsMap() && (item.Find("label") || item.Find("set"))) {
    VariantOptions v;
    ORPOSE_RETURN_IF_ERROR(ReadOptions(item, key, &v));
    if (v.label.empty()) return At(item.location(), key, "a variant needs a 'label' (its row name in the summary)");
    if (!item.Find("set") || !v.set.IsMap())
      return At(item.location(), key + "." + v.label, "a variant needs 'set': a map of key path -> value");
    out->variant = true;
    out->label = v.label;
    for (const auto& [k, value] : v.set.entries()) out->sets.emplace_back(k, value);
    return Status::Ok();
  }
  out->value = item;
  out->label = LastSegment(param.name) + "=" + ValueText(item, "+");
  if (!param.key.empty()) out->sets.emplace_back(param.key, item);
  return Status::Ok();
}

Status ReadGrid(const ConfigNode* node, std::vector<GridParam>* out) {
  out->clear();
  if (!node || node->IsNull()) return Status::Ok();
  if (!node->IsMap()) return At(node->location(), "grid", "expected a map: parameter -> list of values");
  for (const auto& [name, value] : node->entries()) {
    GridParam p;
    p.name = name;
    p.loc = node->KeyLocation(name);
    const std::string key = "grid." + name;
    const ConfigNode* values = &value;
    ParamOptions po;
    if (value.IsMap()) {
      ORPOSE_RETURN_IF_ERROR(ReadOptions(value, key, &po));
      if (!value.Find("values")) return At(value.location(), key + ".values", "missing (the list of values)");
      values = &po.values;
      if (po.key.IsScalar()) p.key = po.key.scalar();
      else if (!po.key.IsNull()) return At(po.key.location(), key + ".key", "expected a key path or ~");
      if (!value.Find("key")) p.key = name;
    } else {
      p.key = name;
    }
    if (!values->IsSequence() || values->items().empty()) {
      return At(values->location(), key, "expected a non-empty list of values (or {key, values})");
    }
    std::set<std::string> labels;
    for (const ConfigNode& item : values->items()) {
      GridValue v;
      ORPOSE_RETURN_IF_ERROR(ReadGridValue(item, p, &v));
      if (!labels.insert(v.label).second) return At(item.location(), key, "label '" + v.label + "' appears twice");
      p.values.push_back(std::move(v));
    }
    out->push_back(std::move(p));
  }
  return Status::Ok();
}

Status ReadStepArgs(const ConfigNode& list, const std::string& key, StepSpec* out) {
  if (!list.IsSequence() || list.items().empty())
    return At(list.location(), key, "expected a non-empty list of arguments (an orpose command line)");
  for (const ConfigNode& a : list.items()) {
    if (!a.IsScalar()) return At(a.location(), key, "arguments must be strings or numbers, not a list or map");
    out->args.push_back({a.scalar(), a.location()});
  }
  return Status::Ok();
}

Status ReadSteps(const ConfigNode* node, const std::string& file, const std::vector<GridParam>& grid,
                 std::vector<StepSpec>* out) {
  out->clear();
  if (!node) return At({file, 0, 0}, "steps", "missing (the commands each unit runs)");
  if (!node->IsSequence() || node->items().empty())
    return At(node->location(), "steps", "expected a non-empty list of commands");
  std::vector<std::string> params;
  for (const GridParam& p : grid) params.push_back(p.name);
  for (size_t i = 0; i < node->items().size(); ++i) {
    const ConfigNode& item = node->items()[i];
    const std::string key = "steps[" + std::to_string(i) + "]";
    StepSpec s;
    s.loc = item.location();
    if (item.IsSequence()) {
      ORPOSE_RETURN_IF_ERROR(ReadStepArgs(item, key, &s));
    } else if (item.IsMap()) {
      StepOptions o;
      ORPOSE_RETURN_IF_ERROR(ReadOptions(item, key, &o));
      if (!item.Find("args")) return At(item.location(), key + ".args", "missing (the command's arguments)");
      ORPOSE_RETURN_IF_ERROR(ReadStepArgs(o.args, key + ".args", &s));
      s.name = o.name;
      if (!o.shared.IsNull()) {
        const std::string v = o.shared.IsScalar() ? o.shared.scalar() : "";
        if (v == "false" || v == "cell") s.scope = StepScope::kCell;
        else if (v == "true" || v == "fold") s.scope = StepScope::kFold;
        else if (v == "sweep") s.scope = StepScope::kSweep;
        else return At(o.shared.location(), key + ".shared", "expected false, true (= fold), fold or sweep");
      }
    } else {
      return At(item.location(), key, "expected an argument list or {args, name, shared}");
    }
    for (const StepArg& a : s.args) ORPOSE_RETURN_IF_ERROR(CheckArg(a, s.scope, params));
    out->push_back(std::move(s));
  }
  return Status::Ok();
}

Status ReadMetrics(const ConfigNode* node, const std::vector<GridParam>& grid, std::vector<MetricSpec>* out) {
  out->clear();
  if (!node || node->IsNull()) return Status::Ok();
  if (!node->IsSequence()) return At(node->location(), "metrics", "expected a list of {name, file, path}");
  std::vector<std::string> params;
  for (const GridParam& p : grid) params.push_back(p.name);
  std::set<std::string> names;
  for (size_t i = 0; i < node->items().size(); ++i) {
    const ConfigNode& item = node->items()[i];
    const std::string key = "metrics[" + std::to_string(i) + "]";
    MetricOptions o;
    ORPOSE_RETURN_IF_ERROR(ReadOptions(item, key, &o));
    if (!item.IsMap()) return At(item.location(), key, "expected {name, file, path}");
    for (const char* req : {"name", "file", "path"}) {
      if (!item.Find(req) || (item.Find(req)->IsScalar() && item.Find(req)->scalar().empty()))
        return At(item.location(), key + "." + req, "missing");
    }
    if (!names.insert(o.name).second) return At(item.Find("name")->location(), key + ".name", "'" + o.name + "' appears twice");
    MetricSpec m;
    m.name = o.name;
    m.file = o.file;
    m.path = o.path;
    m.reduce = o.reduce == "one" ? "" : o.reduce;
    m.per = o.per;
    m.scale = o.scale;
    m.decimals = o.decimals;
    m.loc = item.location();
    const StepArg file_arg{o.file, item.Find("file")->location()};
    ORPOSE_RETURN_IF_ERROR(CheckArg(file_arg, StepScope::kCell, params));
    if (o.file.find("{sets}") != std::string::npos) return At(file_arg.loc, key + ".file", "{sets} is not a file name");
    if (!o.where.IsNull()) {
      if (!o.where.IsMap()) return At(o.where.location(), key + ".where", "expected a map: dotted path -> value");
      for (const auto& [k, v] : o.where.entries()) {
        if (!v.IsScalar()) return At(v.location(), key + ".where." + k, "expected a scalar value");
        m.where.emplace_back(k, v.scalar());
      }
    }
    out->push_back(std::move(m));
  }
  return Status::Ok();
}

std::string ResolveAgainst(const ConfigNode& root, const std::string& key, const std::string& value,
                           const std::string& top_file) {
  if (value.empty() || fs::path(value).is_absolute()) return fs::path(value).lexically_normal().string();
  const ConfigNode* n = root.Find(key);
  const std::string file = n ? n->location().file : top_file;
  if (file.empty() || file[0] == '<') return fs::absolute(value).lexically_normal().string();
  return (fs::absolute(file).parent_path() / value).lexically_normal().string();
}

bool PlainSafe(const std::string& s) {
  if (s.empty() || s == "-" || s.front() == ' ' || s.back() == ' ' || s.rfind("- ", 0) == 0) return false;
  for (unsigned char c : s)
    if (!std::isalnum(c) && c != '_' && c != '.' && c != '/' && c != '+' && c != '-' && c != ' ') return false;
  return true;
}

std::string DoubleQuoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

}  // namespace

std::string FlowYaml(const ConfigNode& n) {
  switch (n.kind()) {
    case ConfigNode::Kind::kNull: return "~";
    case ConfigNode::Kind::kScalar:
      return n.quoted() || !PlainSafe(n.scalar()) ? DoubleQuoted(n.scalar()) : n.scalar();
    case ConfigNode::Kind::kSequence: {
      std::string s;
      for (const ConfigNode& item : n.items()) s += (s.empty() ? "" : ", ") + FlowYaml(item);
      return "[" + s + "]";
    }
    case ConfigNode::Kind::kMap: {
      std::string s;
      for (const auto& [k, v] : n.entries())
        s += (s.empty() ? "" : ", ") + (PlainSafe(k) ? k : DoubleQuoted(k)) + ": " + FlowYaml(v);
      return "{" + s + "}";
    }
  }
  return "~";
}

Status ReadSweepConfig(const ConfigNode& root, const std::string& path, SweepConfig* out) {
  TopOptions top;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &top));
  const SourceLocation file_loc{path, 0, 0};
  if (!root.IsMap()) return At(root.location(), "sweep", "expected a map");
  if (top.name.empty()) return At(root.Find("name") ? root.Find("name")->location() : file_loc, "name", "missing");
  if (top.workdir.empty())
    return At(root.Find("workdir") ? root.Find("workdir")->location() : file_loc, "workdir",
              "missing (the folder for the units and the summary)");
  SweepConfig cfg;
  cfg.name = top.name;
  cfg.config_file = path;
  cfg.config_dir = fs::absolute(path).parent_path().lexically_normal().string();
  cfg.workdir = ResolveAgainst(root, "workdir", top.workdir, path);
  cfg.parallel = top.parallel;
  ORPOSE_RETURN_IF_ERROR(ReadFolds(root.Find("folds"), path, &cfg.folds));
  ORPOSE_RETURN_IF_ERROR(ReadGrid(root.Find("grid"), &cfg.grid));
  ORPOSE_RETURN_IF_ERROR(ReadSteps(root.Find("steps"), path, cfg.grid, &cfg.steps));
  ORPOSE_RETURN_IF_ERROR(ReadMetrics(root.Find("metrics"), cfg.grid, &cfg.metrics));
  cfg.effective = root;
  *out = std::move(cfg);
  return Status::Ok();
}

Status LoadSweepConfig(const std::string& path, const std::vector<std::string>& overrides, SweepConfig* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  return ReadSweepConfig(root, path, out);
}

}  // namespace orpose::sweep
