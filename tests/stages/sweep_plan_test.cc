// Expansion of a sweep: grid x folds in a fixed order, labels and slugs,
// placeholders filled in, and digests that change exactly where they must.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "stages/sweep/sweep_runner.h"
#include "tests/stages/sweep_test_util.h"

namespace orpose::sweep {
namespace {

using testing::PlanOf;

const char* kSweep = R"(name: plan
workdir: /w
folds: {type: leave_one_group_out, groups: [day1, day2, day3]}
grid:
  stages.features.cell_size: [4, 6]
  descriptors:
    - {label: I-HOG, set: {stages.features.descriptors: [ihog]}}
    - {label: I-HOG+HDD, set: {stages.features.descriptors: [ihog, hdd], stages.features.hdd_steps: [1, 2]}}
steps:
  - {args: [synth, "{fold_dir}/data", "{test_groups}"], shared: true}
  - {args: [prepare, "{shared_dir}/x", "{workdir}"], shared: sweep, name: prep}
  - [run, "{sets}", --held-out, "{fold}", --train, "{train_groups}", --out, "{cell_dir}", "{{literal}}", "c={cell}"]
  - [eval, --v, "{value:descriptors}", --cs, "{value:stages.features.cell_size}"]
metrics:
  - {name: m, file: r.json, path: a}
  - {name: abs, file: "/abs/{cell}_{fold}.jsonl", path: a, reduce: sum}
)";

class SweepPlanTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_stages::FreshDir("sweep_plan"); }
  std::string dir_;
};

TEST_F(SweepPlanTest, GridTimesFoldsInOrder) {
  SweepConfig cfg;
  const SweepPlan plan = PlanOf(dir_, kSweep, &cfg);
  ASSERT_EQ(plan.folds.size(), 3u);
  EXPECT_EQ(plan.folds[1].name, "day2");
  EXPECT_EQ(plan.folds[1].test, std::vector<std::string>{"day2"});
  EXPECT_EQ(plan.folds[1].train, (std::vector<std::string>{"day1", "day3"}));
  ASSERT_EQ(plan.cells.size(), 4u);  // first parameter slowest
  const std::vector<std::string> labels = {"cell_size=4, I-HOG", "cell_size=4, I-HOG+HDD", "cell_size=6, I-HOG",
                                           "cell_size=6, I-HOG+HDD"};
  const std::vector<std::string> slugs = {"cell_size-4_i-hog", "cell_size-4_i-hog-hdd", "cell_size-6_i-hog",
                                          "cell_size-6_i-hog-hdd"};
  for (size_t c = 0; c < 4; ++c) {
    EXPECT_EQ(plan.cells[c].label, labels[c]);
    EXPECT_EQ(plan.cells[c].slug, slugs[c]);
  }
  EXPECT_EQ(plan.cells[3].SetArgs(),
            (std::vector<std::string>{"--set", "stages.features.cell_size=6", "--set",
                                      "stages.features.descriptors=[ihog, hdd]", "--set",
                                      "stages.features.hdd_steps=[1, 2]"}));
  // 1 sweep unit, 3 fold units, 4 x 3 cell units (cell slowest).
  ASSERT_EQ(plan.units.size(), 1u + 3u + 12u);
  EXPECT_EQ(plan.units[0].kind, UnitKind::kSweep);
  EXPECT_EQ(plan.units[0].dir, "/w/shared");
  EXPECT_EQ(plan.units[2].id, "fold day2");
  EXPECT_EQ(plan.units[2].deps, std::vector<int>{0});
  const int u = plan.CellUnit(1, 2);
  EXPECT_EQ(u, 4 + 1 * 3 + 2);
  EXPECT_EQ(plan.units[u].id, "cell_size-4_i-hog-hdd/day3");
  EXPECT_EQ(plan.units[u].dir, "/w/cells/cell_size-4_i-hog-hdd/day3");
  EXPECT_EQ(plan.units[u].deps, std::vector<int>{3});
}

TEST_F(SweepPlanTest, PlaceholdersAreFilledIn) {
  SweepConfig cfg;
  const SweepPlan plan = PlanOf(dir_, kSweep, &cfg);
  ASSERT_EQ(plan.units.size(), 16u);
  EXPECT_EQ(plan.units[0].commands, (std::vector<std::vector<std::string>>{{"prepare", "/w/shared/x", "/w"}}));
  EXPECT_EQ(plan.units[1].commands,
            (std::vector<std::vector<std::string>>{{"synth", "/w/folds/day1/data", "day1"}}));
  const Unit& cell = plan.units[plan.CellUnit(1, 0)];
  ASSERT_EQ(cell.commands.size(), 2u);
  EXPECT_EQ(cell.steps, (std::vector<int>{2, 3}));
  EXPECT_EQ(cell.commands[0],
            (std::vector<std::string>{"run", "--set", "stages.features.cell_size=4", "--set",
                                      "stages.features.descriptors=[ihog, hdd]", "--set",
                                      "stages.features.hdd_steps=[1, 2]", "--held-out", "day1", "--train",
                                      "day2,day3", "--out", "/w/cells/cell_size-4_i-hog-hdd/day1", "{literal}",
                                      "c=cell_size-4_i-hog-hdd"}));
  EXPECT_EQ(cell.commands[1], (std::vector<std::string>{"eval", "--v", "I-HOG+HDD", "--cs", "4"}));
  EXPECT_EQ(cell.metric_files,
            (std::vector<std::string>{"/w/cells/cell_size-4_i-hog-hdd/day1/r.json",
                                      "/abs/cell_size-4_i-hog-hdd_day1.jsonl"}));
}

TEST_F(SweepPlanTest, DigestsChangeWhereTheCommandsChange) {
  SweepConfig a, b, c;
  const SweepPlan pa = PlanOf(dir_, kSweep, &a);
  // Another value for cell_size 6: only the cell_size=6 cells change.
  std::string text = kSweep;
  text.replace(text.find("[4, 6]"), 6, "[4, 8]");
  const SweepPlan p2 = PlanOf(dir_, text, &b);
  ASSERT_EQ(p2.units.size(), pa.units.size());
  for (size_t u = 0; u < pa.units.size(); ++u) {
    const bool six = pa.units[u].kind == UnitKind::kCell && pa.cells[pa.units[u].cell].slug.rfind("cell_size-6", 0) == 0;
    if (six) EXPECT_NE(pa.units[u].id, p2.units[u].id);
    else EXPECT_EQ(pa.units[u].digest, p2.units[u].digest) << pa.units[u].id;
  }
  // A changed fold-shared step: every cell unit changes (Merkle chain), the sweep unit does not.
  text = kSweep;
  text.replace(text.find("\"{test_groups}\"]"), 16, "\"{test_groups}\", --v2]");
  const SweepPlan p3 = PlanOf(dir_, text, &c);
  EXPECT_EQ(pa.units[0].digest, p3.units[0].digest);
  for (size_t u = 1; u < pa.units.size(); ++u) EXPECT_NE(pa.units[u].digest, p3.units[u].digest) << pa.units[u].id;
  // A changed metric: the steps' digests stay, the metrics digest moves.
  text = kSweep;
  text.replace(text.find("path: a}"), 8, "path: b}");
  const SweepPlan p4 = PlanOf(dir_, text, &c);
  const int u = pa.CellUnit(0, 0);
  EXPECT_EQ(pa.units[u].digest, p4.units[u].digest);
  EXPECT_NE(pa.units[u].metrics_digest, p4.units[u].metrics_digest);
}

TEST_F(SweepPlanTest, OnlySelectsCellsAndTheSharedUnitsTheyNeed) {
  SweepConfig cfg;
  const SweepPlan plan = PlanOf(dir_, kSweep, &cfg);
  std::vector<bool> sel;
  ASSERT_TRUE(SelectCells(plan, {"I-HOG+HDD"}, &sel).ok());  // a value's label: every cell with it
  EXPECT_EQ(sel, (std::vector<bool>{false, true, false, true}));
  ASSERT_TRUE(SelectCells(plan, {"cell_size-6_i-hog", "cell_size=4, I-HOG"}, &sel).ok());  // slug, label
  EXPECT_EQ(sel, (std::vector<bool>{true, false, true, false}));
  const std::vector<bool> needed = NeededUnits(plan, sel);
  EXPECT_EQ(std::count(needed.begin(), needed.end(), true), 1 + 3 + 2 * 3);
  EXPECT_TRUE(needed[0]);
  EXPECT_FALSE(needed[plan.CellUnit(1, 0)]);
  const Status st = SelectCells(plan, {"cell_size-6_i-hgo"}, &sel);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("(did you mean 'cell_size-6_i-hog'?)"), std::string::npos) << st.message();
}

TEST(SweepFolds, KFoldPartitionsDeterministically) {
  FoldSpec spec;
  spec.type = "kfold";
  spec.k = 3;
  spec.items = {"a", "b", "c", "d", "e"};
  spec.seed = 1;
  const std::vector<Fold> f = MakeFolds(spec);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].name, "fold1");
  EXPECT_EQ(f[0].test.size(), 2u);
  EXPECT_EQ(f[1].test.size(), 2u);
  EXPECT_EQ(f[2].test.size(), 1u);
  std::multiset<std::string> all;
  for (const Fold& x : f) {
    all.insert(x.test.begin(), x.test.end());
    EXPECT_EQ(x.test.size() + x.train.size(), 5u);
    for (const auto& t : x.test) EXPECT_EQ(std::count(x.train.begin(), x.train.end(), t), 0);
  }
  EXPECT_EQ(all, (std::multiset<std::string>{"a", "b", "c", "d", "e"}));
  const std::vector<Fold> again = MakeFolds(spec);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(again[i].test, f[i].test);
  // Some seed gives another deal (the shuffle depends on it).
  bool differs = false;
  for (int64_t s = 2; s < 10 && !differs; ++s) {
    spec.seed = s;
    differs = MakeFolds(spec)[0].test != f[0].test;
  }
  EXPECT_TRUE(differs);
}

TEST(SweepFolds, NoneIsOneFoldOverEverything) {
  FoldSpec spec;
  spec.groups = {"a", "b"};
  const std::vector<Fold> f = MakeFolds(spec);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].name, "all");
  EXPECT_EQ(f[0].train, spec.groups);
}

TEST(SweepSlug, Slugify) {
  EXPECT_EQ(Slugify("I-HOG+HDD"), "i-hog-hdd");
  EXPECT_EQ(Slugify("λ1=2, λ2=0.5"), "1-2-2-0.5");
  EXPECT_EQ(Slugify("+++"), "x");
}

}  // namespace
}  // namespace orpose::sweep
