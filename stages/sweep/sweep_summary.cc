#include "stages/sweep/sweep_summary.h"

#include <cmath>
#include <limits>

#include "stages/sweep/sweep_pivot.h"

namespace orpose::sweep {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string FoldsText(const SweepConfig& cfg, size_t n) {
  if (cfg.folds.type == "leave_one_group_out") return "leave one group out over " + Join(cfg.folds.groups);
  if (cfg.folds.type == "kfold")
    return std::to_string(cfg.folds.k) + "-fold over " + std::to_string(cfg.folds.items.size()) + " items, seed " +
           std::to_string(cfg.folds.seed);
  return n == 1 ? "no cross-validation" : "";
}

json Num(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

}  // namespace

MeanStd Aggregate(const std::vector<double>& values) {
  MeanStd r;
  double sum = 0;
  for (double v : values)
    if (!std::isnan(v)) sum += v, ++r.n;
  if (r.n == 0) return {kNaN, kNaN, 0};
  r.mean = sum / r.n;
  if (r.n == 1) return r.std = kNaN, r;
  double ss = 0;
  for (double v : values)
    if (!std::isnan(v)) ss += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(ss / (r.n - 1));
  return r;
}

SweepSummary Summarize(const SweepConfig& cfg, const SweepPlan& plan, const std::vector<std::optional<DoneRecord>>& done) {
  const size_t nf = plan.folds.size();
  eval::Table agg, per;
  agg.id = "sweep";
  agg.title = cfg.name + ": mean ± std over " + std::to_string(nf) + " fold" + (nf == 1 ? "" : "s");
  const std::string folds_text = FoldsText(cfg, nf);
  if (!folds_text.empty()) agg.title += " (" + folds_text + ")";
  per.id = "sweep_folds";
  per.title = cfg.name + ": per fold";
  agg.header = {"Cell"};
  per.header = {"Cell"};
  for (const MetricSpec& m : cfg.metrics) {
    agg.header.push_back(m.name);
    for (const Fold& f : plan.folds) per.header.push_back(m.name + " [" + f.name + "]");
  }
  agg.header.push_back("Folds");

  json cells = json::array();
  bool partial = false;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const Cell& cell = plan.cells[c];
    std::vector<eval::Cell> arow{eval::TextCell(cell.label)}, prow{eval::TextCell(cell.label)};
    json jm = json::object();
    int folds_done = 0;
    json states = json::object();
    for (size_t f = 0; f < nf; ++f) {
      const int u = plan.CellUnit(static_cast<int>(c), static_cast<int>(f));
      const bool ok = u >= 0 && done[u].has_value();
      folds_done += ok;
      states[plan.folds[f].name] = ok ? "done" : "missing";
    }
    for (const MetricSpec& m : cfg.metrics) {
      std::vector<double> vals;
      json per_fold = json::object();
      for (size_t f = 0; f < nf; ++f) {
        const int u = plan.CellUnit(static_cast<int>(c), static_cast<int>(f));
        double v = kNaN;
        bool have = false;
        if (u >= 0 && done[u]) {
          auto it = done[u]->metrics.find(m.name);
          if (it != done[u]->metrics.end()) v = it->second * m.scale, have = true;
        }
        vals.push_back(v);
        per_fold[plan.folds[f].name] = Num(v);
        prow.push_back(have ? eval::NumberCell(v, m.decimals) : eval::TextCell("-"));
      }
      const MeanStd s = Aggregate(vals);
      eval::Cell cellv = eval::MeanStdCell(s.mean, std::isnan(s.std) ? 0 : s.std, s.n, m.decimals);
      if (s.n > 0 && std::isnan(s.std)) {  // one fold: no spread to show
        cellv = eval::NumberCell(s.mean, m.decimals);
        cellv.value = json{{"mean", s.mean}, {"std", nullptr}, {"n", s.n}};
      }
      if (s.n > 0 && static_cast<size_t>(s.n) < nf) {
        cellv.text += " (n=" + std::to_string(s.n) + ")";
        partial = true;
      }
      arow.push_back(cellv);
      jm[m.name] = {{"mean", Num(s.mean)}, {"std", Num(s.std)}, {"n", s.n}, {"folds", per_fold}};
    }
    arow.push_back(eval::TextCell(std::to_string(folds_done) + "/" + std::to_string(nf)));
    agg.rows.push_back(std::move(arow));
    per.rows.push_back(std::move(prow));
    json params = json::object();
    for (size_t p = 0; p < cfg.grid.size(); ++p) params[cfg.grid[p].name] = cell.value_labels[p];
    json sets = json::object();
    for (const auto& [k, v] : cell.sets) sets[k] = v;
    cells.push_back({{"cell", cell.slug}, {"label", cell.label}, {"params", params}, {"sets", sets},
                     {"folds_done", folds_done}, {"states", states}, {"metrics", jm}});
  }
  agg.notes.push_back("mean ± sample std (n - 1) over folds; per-fold values in summary.csv and summary.json");
  if (partial) agg.notes.push_back("(n=k): over the k folds that are done and defined; the others are missing or failed");
  json folds = json::array();
  for (const Fold& f : plan.folds) folds.push_back({{"name", f.name}, {"test", f.test}, {"train", f.train}});
  SweepSummary s;
  s.tables = {agg, per};
  s.extra = {{"sweep", cfg.name}, {"config", cfg.config_file}, {"workdir", cfg.workdir},
             {"fold_type", cfg.folds.type}, {"folds", folds}, {"cells", cells}};
  for (eval::Table& t : PivotTables(cfg, s)) s.tables.push_back(std::move(t));
  return s;
}

Status WriteSummary(const SweepConfig& cfg, const SweepSummary& s) {
  Status st = eval::WriteTables(cfg.workdir + "/summary", s.tables, s.extra);
  bool plotted = false;
  if (st.ok()) st = WritePivotPlot(cfg.workdir + "/summary.png", cfg, s, &plotted);
  return st;
}

}  // namespace orpose::sweep
