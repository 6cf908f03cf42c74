#include "stages/sweep/sweep_pivot.h"

#include <algorithm>
#include <cmath>

#include "stages/eval/plots.h"

namespace orpose::sweep {
namespace {

using nlohmann::json;

// The mean, std and fold count of `metric` for every (row, column) pair.
struct Grid2 {
  std::vector<std::string> rows, cols;  // labels, grid order, only those with a value
  std::vector<std::vector<const json*>> stats;  // [row][col] -> {"mean","std","n"} or null
};

bool Has(const json* s) { return s != nullptr && s->value("n", 0) > 0; }

Grid2 Layout(const SweepConfig& cfg, const SweepSummary& summary, const std::string& metric) {
  Grid2 g;
  const GridParam& pr = cfg.grid[0];
  const GridParam& pc = cfg.grid[1];
  std::vector<std::vector<const json*>> all(pr.values.size(), std::vector<const json*>(pc.values.size(), nullptr));
  for (const json& cell : summary.extra.at("cells")) {
    const json& params = cell.at("params");
    const std::string r = params.at(pr.name), c = params.at(pc.name);
    size_t ri = 0, ci = 0;
    while (ri < pr.values.size() && pr.values[ri].label != r) ++ri;
    while (ci < pc.values.size() && pc.values[ci].label != c) ++ci;
    if (ri == pr.values.size() || ci == pc.values.size()) continue;
    auto it = cell.at("metrics").find(metric);
    if (it != cell.at("metrics").end()) all[ri][ci] = &*it;
  }
  std::vector<size_t> keep_r, keep_c;
  for (size_t r = 0; r < all.size(); ++r)
    if (std::any_of(all[r].begin(), all[r].end(), Has)) keep_r.push_back(r);
  for (size_t c = 0; c < pc.values.size(); ++c)
    if (std::any_of(all.begin(), all.end(), [&](const auto& row) { return Has(row[c]); })) keep_c.push_back(c);
  for (size_t r : keep_r) g.rows.push_back(pr.values[r].label);
  for (size_t c : keep_c) g.cols.push_back(pc.values[c].label);
  for (size_t r : keep_r) {
    g.stats.emplace_back();
    for (size_t c : keep_c) g.stats.back().push_back(all[r][c]);
  }
  return g;
}

double Get(const json& s, const char* key) {
  const json& v = s.at(key);
  return v.is_number() ? v.get<double>() : std::nan("");
}

}  // namespace

std::vector<eval::Table> PivotTables(const SweepConfig& cfg, const SweepSummary& summary) {
  std::vector<eval::Table> out;
  if (cfg.grid.size() != 2) return out;
  const int nf = static_cast<int>(summary.extra.at("folds").size());
  for (const MetricSpec& m : cfg.metrics) {
    const Grid2 g = Layout(cfg, summary, m.name);
    if (g.rows.empty()) continue;
    eval::Table t;
    t.id = "pivot_" + std::to_string(out.size());
    t.title = cfg.name + ": " + m.name + " (" + cfg.grid[0].name + " x " + cfg.grid[1].name + ")";
    t.header = {cfg.grid[0].name};
    t.header.insert(t.header.end(), g.cols.begin(), g.cols.end());
    bool partial = false;
    for (size_t r = 0; r < g.rows.size(); ++r) {
      std::vector<eval::Cell> row{eval::TextCell(g.rows[r])};
      for (const json* s : g.stats[r]) {
        if (!Has(s)) {
          row.push_back(eval::TextCell("-"));
          continue;
        }
        const int n = s->at("n").get<int>();
        const double sd = Get(*s, "std");
        eval::Cell cell = std::isnan(sd) ? eval::NumberCell(Get(*s, "mean"), m.decimals)
                                         : eval::MeanStdCell(Get(*s, "mean"), sd, n, m.decimals);
        if (n < nf) cell.text += " (n=" + std::to_string(n) + ")", partial = true;
        row.push_back(cell);
      }
      t.rows.push_back(std::move(row));
    }
    t.notes.push_back("mean ± sample std over folds; '-': not run");
    if (partial) t.notes.push_back("(n=k): over the k folds that are done");
    out.push_back(std::move(t));
  }
  return out;
}

Status WritePivotPlot(const std::string& path, const SweepConfig& cfg, const SweepSummary& summary, bool* written) {
  *written = false;
  if (cfg.grid.size() != 2 || cfg.metrics.empty()) return Status::Ok();
  const MetricSpec& m = cfg.metrics[0];
  const Grid2 g = Layout(cfg, summary, m.name);
  if (g.rows.empty()) return Status::Ok();
  eval::BarPlot plot;
  plot.title = cfg.name + ": " + m.name + ", mean over folds";
  plot.y_label = m.name;
  plot.categories = g.rows;
  double top = 0;
  for (size_t c = 0; c < g.cols.size(); ++c) {
    eval::Series s;
    s.label = g.cols[c];
    for (size_t r = 0; r < g.rows.size(); ++r) {
      const json* st = g.stats[r][c];
      const double v = Has(st) ? Get(*st, "mean") : std::nan("");  // not run: no bar (plots.h)
      s.y.push_back(v);
      if (!std::isnan(v)) top = std::max(top, v);
    }
    plot.series.push_back(std::move(s));
  }
  // A round axis a little above the tallest bar.
  const double step = top > 0 ? std::pow(10, std::floor(std::log10(top))) : 1;
  plot.y_max = std::max(step, std::ceil(top * 1.1 / step) * step);
  Status st = eval::WritePlot(path, plot);
  if (st.ok()) *written = true;
  return st;
}

}  // namespace orpose::sweep
