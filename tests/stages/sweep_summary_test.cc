// The aggregate table: mean ± sample std over folds checked against values
// computed by hand, per-fold values kept, missing folds counted.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "stages/sweep/sweep_summary.h"
#include "tests/stages/sweep_test_util.h"

namespace orpose::sweep {
namespace {

using testing::PlanOf;

TEST(SweepAggregate, MeanAndSampleStd) {
  // 1, 2, 3, 4: mean 2.5; squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5; 5 / 3 -> std 1.2909944
  MeanStd s = Aggregate({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, 1.2909944487358056, 1e-15);
  EXPECT_EQ(s.n, 4);
  s = Aggregate({10, NAN, 20});  // undefined values stay out
  EXPECT_DOUBLE_EQ(s.mean, 15);
  EXPECT_NEAR(s.std, 7.0710678118654755, 1e-14);
  EXPECT_EQ(s.n, 2);
  s = Aggregate({3});
  EXPECT_EQ(s.mean, 3);
  EXPECT_TRUE(std::isnan(s.std));
  s = Aggregate({});
  EXPECT_EQ(s.n, 0);
  EXPECT_TRUE(std::isnan(s.mean));
}

TEST(SweepSummary, TableOfHandComputedValues) {
  const std::string dir = testing_stages::FreshDir("sweep_summary");
  SweepConfig cfg;
  const SweepPlan plan = PlanOf(dir, R"(name: hand
workdir: out
folds: {type: leave_one_group_out, groups: [d1, d2, d3]}
grid:
  descriptors:
    - {label: I-HOG, set: {a: 1}}
    - {label: I-HOG+HDD, set: {a: 2}}
steps: [[version]]
metrics:
  - {name: PCK (%), file: m.json, path: p, scale: 100, decimals: 1}
  - {name: AP, file: m.json, path: ap, decimals: 3}
)", &cfg);
  ASSERT_EQ(plan.cells.size(), 2u);
  std::vector<std::optional<DoneRecord>> done(plan.units.size());
  auto set = [&](int cell, int fold, double p, double ap) {
    DoneRecord r;
    r.metrics = {{"PCK (%)", p}, {"AP", ap}};
    done[plan.CellUnit(cell, fold)] = r;
  };
  set(0, 0, 0.60, 0.5);
  set(0, 1, 0.70, 0.6);
  set(0, 2, 0.80, 0.7);
  set(1, 0, 0.90, NAN);  // AP undefined on d1
  set(1, 2, 0.70, 0.9);  // d2 not done
  const SweepSummary s = Summarize(cfg, plan, done);
  ASSERT_EQ(s.tables.size(), 2u);
  const eval::Table& t = s.tables[0];
  EXPECT_EQ(t.header, (std::vector<std::string>{"Cell", "PCK (%)", "AP", "Folds"}));
  // Cell 0: PCK 60, 70, 80 -> 70.0 ± 10.0; AP 0.5, 0.6, 0.7 -> 0.600 ± 0.100.
  EXPECT_EQ(t.rows[0][0].text, "I-HOG");
  EXPECT_EQ(t.rows[0][1].text, "70.0 ± 10.0");
  EXPECT_EQ(t.rows[0][2].text, "0.600 ± 0.100");
  EXPECT_EQ(t.rows[0][3].text, "3/3");
  // Cell 1: PCK 90, 70 -> 80.0 ± 14.1 over 2 folds; AP only 0.9 -> no spread.
  EXPECT_EQ(t.rows[1][1].text, "80.0 ± 14.1 (n=2)");
  EXPECT_EQ(t.rows[1][2].text, "0.900 (n=1)");
  EXPECT_EQ(t.rows[1][3].text, "2/3");
  EXPECT_NEAR(t.rows[1][1].value["std"].get<double>(), std::sqrt(200.0), 1e-9);
  // Per fold: kept as values; not done is "-", undefined "n/a".
  const eval::Table& pf = s.tables[1];
  EXPECT_EQ(pf.header[1], "PCK (%) [d1]");
  EXPECT_EQ(pf.header[4], "AP [d1]");
  EXPECT_EQ(pf.rows[1][1].text, "90.0");
  EXPECT_EQ(pf.rows[1][2].text, "-");
  EXPECT_EQ(pf.rows[1][4].text, "n/a");
  const nlohmann::json& c1 = s.extra["cells"][1];
  EXPECT_EQ(c1["label"], "I-HOG+HDD");
  EXPECT_EQ(c1["params"]["descriptors"], "I-HOG+HDD");
  EXPECT_EQ(c1["sets"]["a"], "2");
  EXPECT_EQ(c1["folds_done"], 2);
  EXPECT_DOUBLE_EQ(c1["metrics"]["PCK (%)"]["mean"].get<double>(), 80.0);
  EXPECT_TRUE(c1["metrics"]["PCK (%)"]["folds"]["d2"].is_null());
  EXPECT_DOUBLE_EQ(c1["metrics"]["PCK (%)"]["folds"]["d3"].get<double>(), 70.0);
  EXPECT_EQ(c1["states"]["d2"], "missing");
  // Written as Markdown, CSV and JSON.
  ASSERT_TRUE(WriteSummary(cfg, s).ok());
  std::string csv;
  ASSERT_TRUE(ReadFileToString(cfg.workdir + "/summary.csv", &csv).ok());
  EXPECT_NE(csv.find("sweep,I-HOG,PCK (%),70"), std::string::npos) << csv;
  EXPECT_NE(csv.find("sweep_folds,I-HOG+HDD,PCK (%) [d3],70"), std::string::npos) << csv;
  std::string md;
  ASSERT_TRUE(ReadFileToString(cfg.workdir + "/summary.md", &md).ok());
  EXPECT_NE(md.find("| I-HOG | 70.0 ± 10.0 | 0.600 ± 0.100 | 3/3 |"), std::string::npos) << md;
}

// A two-parameter grid also comes out as Table 5.1 lays it out: rows the
// first parameter, columns the second, mean ± std per metric; a row nobody
// ran is left out, and the first metric is drawn as summary.png.
TEST(SweepSummary, TwoParameterGridPivotsIntoRowsAndColumns) {
  const std::string dir = testing_stages::FreshDir("sweep_pivot");
  SweepConfig cfg;
  const SweepPlan plan = PlanOf(dir, R"(name: pivot
workdir: out
folds: {type: leave_one_group_out, groups: [d1, d2]}
grid:
  appearance:
    - {label: I-HOG, set: {a: 1}}
    - {label: HDD, set: {a: 2}}
    - {label: HONV, set: {a: 3}}
  pairwise:
    - {label: psi2D, set: {b: 1}}
    - {label: psi3D4, set: {b: 2}}
steps: [[version]]
metrics:
  - {name: PCK (%), file: m.json, path: p, scale: 100, decimals: 1}
)", &cfg);
  ASSERT_EQ(plan.cells.size(), 6u);  // appearance-major: (I-HOG, psi2D), (I-HOG, psi3D4), (HDD, psi2D), ...
  std::vector<std::optional<DoneRecord>> done(plan.units.size());
  auto set = [&](int cell, int fold, double p) {
    DoneRecord r;
    r.metrics = {{"PCK (%)", p}};
    done[plan.CellUnit(cell, fold)] = r;
  };
  set(0, 0, 0.10), set(0, 1, 0.20);  // I-HOG, psi2D: 15.0 ± 7.1
  set(1, 0, 0.30);                   // I-HOG, psi3D4: 30.0, one fold
  set(4, 0, 0.50), set(4, 1, 0.70);  // HONV, psi2D: 60.0 ± 14.1; HDD not run
  const SweepSummary s = Summarize(cfg, plan, done);
  ASSERT_EQ(s.tables.size(), 3u);
  const eval::Table& t = s.tables[2];
  EXPECT_EQ(t.header, (std::vector<std::string>{"appearance", "psi2D", "psi3D4"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][0].text, "I-HOG");
  EXPECT_EQ(t.rows[0][1].text, "15.0 ± 7.1");
  EXPECT_EQ(t.rows[0][2].text, "30.0 (n=1)");
  EXPECT_EQ(t.rows[1][0].text, "HONV");
  EXPECT_EQ(t.rows[1][1].text, "60.0 ± 14.1");
  EXPECT_EQ(t.rows[1][2].text, "-");
  ASSERT_TRUE(WriteSummary(cfg, s).ok());
  std::string png;
  ASSERT_TRUE(ReadFileToString(cfg.workdir + "/summary.png", &png).ok());
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // One parameter: no pivot, no chart.
  SweepConfig one;
  const SweepPlan p1 = PlanOf(testing_stages::FreshDir("sweep_pivot_one"), R"(name: one
workdir: out
folds: {type: none}
grid: {x: [1, 2]}
steps: [[version]]
metrics: [{name: m, file: m.json, path: p}]
)", &one);
  EXPECT_EQ(Summarize(one, p1, std::vector<std::optional<DoneRecord>>(p1.units.size())).tables.size(), 2u);
}

}  // namespace
}  // namespace orpose::sweep
