#include "stages/sweep/sweep_plan.h"

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <map>

#include "io/digest.h"

namespace orpose::sweep {
namespace fs = std::filesystem;

namespace {

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// {value:NAME}: scalars as written, list items joined by commas, variants by label.
std::string PlaceholderText(const GridValue& v) {
  if (v.variant) return v.label;
  if (v.value.IsScalar()) return v.value.scalar();
  if (v.value.IsSequence()) {
    std::string s;
    for (const ConfigNode& item : v.value.items()) s += (s.empty() ? "" : ",") + (item.IsScalar() ? item.scalar() : FlowYaml(item));
    return s;
  }
  return FlowYaml(v.value);
}

}  // namespace

std::vector<std::string> Cell::SetArgs() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : sets) {
    out.push_back("--set");
    out.push_back(k + "=" + v);
  }
  return out;
}

int SweepPlan::CellUnit(int cell, int fold) const {
  const size_t i = static_cast<size_t>(cell) * folds.size() + static_cast<size_t>(fold);
  return i < cell_unit.size() ? cell_unit[i] : -1;
}

std::vector<Fold> MakeFolds(const FoldSpec& spec) {
  std::vector<Fold> folds;
  if (spec.type == "leave_one_group_out") {
    for (const std::string& g : spec.groups) {
      Fold f{g, {g}, {}};
      for (const std::string& o : spec.groups)
        if (o != g) f.train.push_back(o);
      folds.push_back(std::move(f));
    }
  } else if (spec.type == "kfold") {
    std::vector<std::string> items = spec.items;
    uint64_t state = static_cast<uint64_t>(spec.seed);
    for (size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[SplitMix64(&state) % i]);
    const size_t n = items.size(), k = static_cast<size_t>(spec.k);
    size_t begin = 0;
    for (size_t f = 0; f < k; ++f) {
      const size_t size = n / k + (f < n % k ? 1 : 0);
      Fold fold{"fold" + std::to_string(f + 1), {}, {}};
      for (size_t i = 0; i < n; ++i) (i >= begin && i < begin + size ? fold.test : fold.train).push_back(items[i]);
      begin += size;
      folds.push_back(std::move(fold));
    }
  } else {
    folds.push_back({"all", spec.groups, spec.groups});
  }
  return folds;
}

std::string Slugify(const std::string& label) {
  std::string s;
  for (unsigned char c : label) {
    if (std::isalnum(c) || c == '.' || c == '_') s += static_cast<char>(std::tolower(c));
    else if (!s.empty() && s.back() != '-') s += '-';
  }
  while (!s.empty() && (s.back() == '-' || s.back() == '.')) s.pop_back();
  while (!s.empty() && s.front() == '.') s.erase(s.begin());
  return s.empty() ? "x" : s;
}

Status ExpandCells(const SweepConfig& cfg, std::vector<Cell>* out) {
  out->clear();
  const size_t np = cfg.grid.size();
  std::vector<int> idx(np, 0);
  std::map<std::string, std::string> by_slug;
  for (;;) {
    Cell c;
    std::vector<std::string> slugs;
    for (size_t p = 0; p < np; ++p) {
      const GridParam& param = cfg.grid[p];
      const GridValue& v = param.values[idx[p]];
      c.value_index.push_back(idx[p]);
      c.value_labels.push_back(v.label);
      slugs.push_back(Slugify(v.label));
      for (const auto& [k, value] : v.sets) c.sets.emplace_back(k, FlowYaml(value));
      c.values["value:" + param.name] = PlaceholderText(v);
    }
    c.label = np ? Join(c.value_labels, ", ") : "baseline";
    c.slug = np ? Join(slugs, "_") : "baseline";
    auto [it, fresh] = by_slug.emplace(c.slug, c.label);
    if (!fresh) {
      return Status::Error(cfg.config_file + ": grid: cells '" + it->second + "' and '" + c.label +
                           "' share the folder name '" + c.slug + "'; give the values distinct labels");
    }
    out->push_back(std::move(c));
    // Odometer: the last parameter varies fastest.
    int p = static_cast<int>(np) - 1;
    for (; p >= 0; --p) {
      if (++idx[p] < static_cast<int>(cfg.grid[p].values.size())) break;
      idx[p] = 0;
    }
    if (p < 0) break;
  }
  return Status::Ok();
}

Status MakePlan(const SweepConfig& cfg, SweepPlan* out) {
  SweepPlan plan;
  plan.folds = MakeFolds(cfg.folds);
  ORPOSE_RETURN_IF_ERROR(ExpandCells(cfg, &plan.cells));
  const fs::path work(cfg.workdir);
  Vars base{{"workdir", cfg.workdir}, {"shared_dir", (work / "shared").string()}, {"config_dir", cfg.config_dir}};

  auto fill = [&](Unit* u, StepScope scope, const Vars& vars, const std::vector<std::string>& sets) {
    for (size_t s = 0; s < cfg.steps.size(); ++s) {
      if (cfg.steps[s].scope != scope) continue;
      std::vector<std::string> argv;
      for (const StepArg& a : cfg.steps[s].args) Expand(a.text, vars, sets, &argv);
      u->steps.push_back(static_cast<int>(s));
      u->commands.push_back(std::move(argv));
    }
    Hasher h;
    h.Add("orpose-sweep-unit/1").Add(u->id).Add(cfg.config_dir);
    for (const auto& argv : u->commands) {
      h.Add("command").Add(std::to_string(argv.size()));
      for (const auto& a : argv) h.Add(a);
    }
    for (int d : u->deps) h.Add("dep").Add(plan.units[d].digest);
    u->digest = h.Hex();
  };
  auto has_scope = [&](StepScope s) {
    for (const StepSpec& st : cfg.steps)
      if (st.scope == s) return true;
    return false;
  };

  int sweep_unit = -1;
  if (has_scope(StepScope::kSweep)) {
    Unit u;
    u.kind = UnitKind::kSweep;
    u.id = "shared";
    u.dir = base["shared_dir"];
    fill(&u, StepScope::kSweep, base, {});
    sweep_unit = static_cast<int>(plan.units.size());
    plan.units.push_back(std::move(u));
  }
  std::vector<Vars> fold_vars;
  std::vector<int> fold_unit(plan.folds.size(), sweep_unit);
  for (size_t f = 0; f < plan.folds.size(); ++f) {
    Vars v = base;
    v["fold"] = plan.folds[f].name;
    v["test_groups"] = Join(plan.folds[f].test, ",");
    v["train_groups"] = Join(plan.folds[f].train, ",");
    v["fold_dir"] = (work / "folds" / plan.folds[f].name).string();
    fold_vars.push_back(v);
    if (!has_scope(StepScope::kFold)) continue;
    Unit u;
    u.kind = UnitKind::kFold;
    u.fold = static_cast<int>(f);
    u.id = "fold " + plan.folds[f].name;
    u.dir = v["fold_dir"];
    if (sweep_unit >= 0) u.deps.push_back(sweep_unit);
    fill(&u, StepScope::kFold, v, {});
    fold_unit[f] = static_cast<int>(plan.units.size());
    plan.units.push_back(std::move(u));
  }
  plan.cell_unit.assign(plan.cells.size() * plan.folds.size(), -1);
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const Cell& cell = plan.cells[c];
    for (size_t f = 0; f < plan.folds.size(); ++f) {
      Vars v = fold_vars[f];
      v.insert(cell.values.begin(), cell.values.end());
      v["cell"] = cell.slug;
      v["cell_dir"] = (work / "cells" / cell.slug / plan.folds[f].name).string();
      v["sets"] = "";  // whole-argument only; Expand splices the list
      Unit u;
      u.kind = UnitKind::kCell;
      u.cell = static_cast<int>(c);
      u.fold = static_cast<int>(f);
      u.id = cell.slug + "/" + plan.folds[f].name;
      u.dir = v["cell_dir"];
      if (fold_unit[f] >= 0) u.deps.push_back(fold_unit[f]);
      fill(&u, StepScope::kCell, v, cell.SetArgs());
      Hasher mh;
      mh.Add("orpose-sweep-metrics/1");
      for (const MetricSpec& m : cfg.metrics) {
        const fs::path file(ExpandOne(m.file, v));
        u.metric_files.push_back((file.is_absolute() ? file : fs::path(u.dir) / file).lexically_normal().string());
        mh.Add(m.name).Add(u.metric_files.back()).Add(m.path).Add(m.reduce).Add(m.per);
        for (const auto& [k, val] : m.where) mh.Add(k).Add(val);
      }
      u.metrics_digest = mh.Hex();
      plan.cell_unit[c * plan.folds.size() + f] = static_cast<int>(plan.units.size());
      plan.units.push_back(std::move(u));
    }
  }
  *out = std::move(plan);
  return Status::Ok();
}

}  // namespace orpose::sweep
