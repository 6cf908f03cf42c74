// Sweep configs are strict: every error names file:line:col and the key, and
// typos get a "did you mean".
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/stages/sweep_test_util.h"

namespace orpose::sweep {
namespace {

using testing::LoadText;

const char* kGood = R"(name: demo
workdir: out
parallel: 2
folds: {type: leave_one_group_out, groups: [day1, day2, day3]}
grid:
  stages.features.cell_size: [4, 6]
  descriptors:
    - {label: I-HOG, set: {stages.features.descriptors: [ihog]}}
    - {label: I-HOG+HDD, set: {stages.features.descriptors: [ihog, hdd]}}
  alpha: {key: ~, values: [0.1, 0.2]}
steps:
  - {args: [synth, data.yaml, --out, "{fold_dir}/data"], shared: true}
  - [run, p.yaml, "{sets}", --set, "workspace={workdir}/ws"]
  - [eval, pck, --alpha, "{value:alpha}", --out, "{cell_dir}/pck"]
metrics:
  - {name: PCK, file: pck.json, path: tables.id=pck.rows.0.Mean, decimals: 1}
)";

class SweepConfigTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_stages::FreshDir("sweep_config"); }
  // Loads kGood with `from` replaced by `to` and returns the error.
  std::string ErrorWith(const std::string& from, const std::string& to) {
    std::string text = kGood;
    const size_t p = text.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
    SweepConfig cfg;
    const Status st = LoadText(dir_, text, &cfg);
    EXPECT_FALSE(st.ok()) << "expected an error for " << to;
    return st.message();
  }
  std::string dir_;
};

TEST_F(SweepConfigTest, ReadsTheFullFormat) {
  SweepConfig cfg;
  const Status st = LoadText(dir_, kGood, &cfg);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(cfg.name, "demo");
  EXPECT_EQ(cfg.workdir, (std::filesystem::path(dir_) / "out").lexically_normal().string());
  EXPECT_EQ(cfg.config_dir, std::filesystem::absolute(dir_).lexically_normal().string());
  EXPECT_EQ(cfg.parallel, 2);
  EXPECT_EQ(cfg.folds.type, "leave_one_group_out");
  ASSERT_EQ(cfg.grid.size(), 3u);
  EXPECT_EQ(cfg.grid[0].key, "stages.features.cell_size");
  EXPECT_EQ(cfg.grid[0].values[1].label, "cell_size=6");
  EXPECT_TRUE(cfg.grid[1].values[1].variant);
  EXPECT_EQ(cfg.grid[1].values[1].label, "I-HOG+HDD");
  EXPECT_EQ(cfg.grid[2].key, "");  // placeholder only
  ASSERT_EQ(cfg.steps.size(), 3u);
  EXPECT_EQ(cfg.steps[0].scope, StepScope::kFold);
  EXPECT_EQ(cfg.steps[1].scope, StepScope::kCell);
  ASSERT_EQ(cfg.metrics.size(), 1u);
  EXPECT_EQ(cfg.metrics[0].decimals, 1);
  EXPECT_EQ(cfg.metrics[0].reduce, "");
}

TEST_F(SweepConfigTest, TypoInATopLevelKey) {
  const std::string e = ErrorWith("parallel: 2", "parralel: 2");
  EXPECT_NE(e.find("sweep.yaml:3:1: unknown key 'parralel' (did you mean 'parallel'?)"), std::string::npos) << e;
}

TEST_F(SweepConfigTest, TypoInsideFoldsAndMetrics) {
  std::string e = ErrorWith("{type: leave_one_group_out", "{tpye: leave_one_group_out");
  EXPECT_NE(e.find("sweep.yaml:4:9: unknown key 'tpye' in folds (did you mean 'type'?)"), std::string::npos) << e;
  e = ErrorWith("type: leave_one_group_out", "type: leave_one_group_ot");
  EXPECT_NE(e.find("sweep.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("folds.type: expected one of"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'leave_one_group_out'"), std::string::npos) << e;
  e = ErrorWith("decimals: 1", "decimal: 1");
  EXPECT_NE(e.find("sweep.yaml:16:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'decimal' in metrics[0] (did you mean 'decimals'?)"), std::string::npos) << e;
  e = ErrorWith("{args: [synth", "{arg: [synth");
  EXPECT_NE(e.find("sweep.yaml:12:"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'args'?"), std::string::npos) << e;
  e = ErrorWith("{label: I-HOG,", "{lable: I-HOG,");
  EXPECT_NE(e.find("sweep.yaml:8:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'lable' in grid.descriptors (did you mean 'label'?)"), std::string::npos) << e;
}

TEST_F(SweepConfigTest, PlaceholderErrorsNameTheArgument) {
  std::string e = ErrorWith("{cell_dir}/pck", "{cel_dir}/pck");
  EXPECT_NE(e.find("sweep.yaml:14:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown placeholder {cel_dir} (did you mean {cell_dir}?)"), std::string::npos) << e;
  e = ErrorWith("{value:alpha}", "{value:alpah}");
  EXPECT_NE(e.find("no grid parameter 'alpah' (did you mean 'alpha'?)"), std::string::npos) << e;
  e = ErrorWith("{fold_dir}/data", "{cell_dir}/data");
  EXPECT_NE(e.find("sweep.yaml:12:"), std::string::npos) << e;
  EXPECT_NE(e.find("{cell_dir} depends on the cell; a step shared by a fold cannot use it"), std::string::npos) << e;
  e = ErrorWith("\"{sets}\"", "\"x{sets}\"");
  EXPECT_NE(e.find("{sets} must be a whole argument"), std::string::npos) << e;
  e = ErrorWith("{workdir}/ws", "{workdir/ws");
  EXPECT_NE(e.find("unmatched '{'"), std::string::npos) << e;
  e = ErrorWith("shared: true", "shared: sweep");
  EXPECT_NE(e.find("{fold_dir} depends on the fold; a step shared by the sweep cannot use it"), std::string::npos) << e;
  e = ErrorWith("shared: true", "shared: yes please");
  EXPECT_NE(e.find("steps[0].shared: expected false, true (= fold), fold or sweep"), std::string::npos) << e;
}

TEST_F(SweepConfigTest, StructuralErrors) {
  std::string e = ErrorWith("groups: [day1, day2, day3]", "groups: [day1]");
  EXPECT_NE(e.find("folds.groups: needs at least 2 groups"), std::string::npos) << e;
  e = ErrorWith("groups: [day1, day2, day3]", "groups: [day1, day1]");
  EXPECT_NE(e.find("folds.groups: 'day1' is listed twice"), std::string::npos) << e;
  e = ErrorWith("groups: [day1, day2, day3]", "groups: [day1, \"day 2\"]");
  EXPECT_NE(e.find("must be a plain name"), std::string::npos) << e;
  e = ErrorWith("{type: leave_one_group_out, groups: [day1, day2, day3]}", "{type: kfold, k: 4, items: [a, b, c]}");
  EXPECT_NE(e.find("sweep.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("folds.k: 4 folds need at least as many items (3 given)"), std::string::npos) << e;
  e = ErrorWith("{type: leave_one_group_out, groups: [day1, day2, day3]}", "{type: kfold, k: 2, groups: [a, b]}");
  EXPECT_NE(e.find("folds.groups: only for type leave_one_group_out"), std::string::npos) << e;
  e = ErrorWith("{label: I-HOG, set:", "{set:");
  EXPECT_NE(e.find("a variant needs a 'label'"), std::string::npos) << e;
  e = ErrorWith("[4, 6]", "[]");
  EXPECT_NE(e.find("grid.stages.features.cell_size: expected a non-empty list of values"), std::string::npos) << e;
  e = ErrorWith("[4, 6]", "[4, 4]");
  EXPECT_NE(e.find("label 'cell_size=4' appears twice"), std::string::npos) << e;
  e = ErrorWith("path: tables.id=pck.rows.0.Mean, ", "");
  EXPECT_NE(e.find("sweep.yaml:16:5: metrics[0].path: missing"), std::string::npos) << e;
  e = ErrorWith("workdir: out\n", "");
  EXPECT_NE(e.find("workdir: missing"), std::string::npos) << e;
  e = ErrorWith("parallel: 2", "parallel: 0");
  EXPECT_NE(e.find("sweep.yaml:3:11: parallel: expected an integer in [1, 1024], got 0"), std::string::npos) << e;
}

TEST_F(SweepConfigTest, DuplicateCellFoldersAreAnError) {
  std::string text = kGood;
  const std::string from = "label: I-HOG,";
  text.replace(text.find(from), from.size(), "label: I-HOG-HDD,");
  SweepConfig cfg;
  ASSERT_TRUE(LoadText(dir_, text, &cfg).ok());
  SweepPlan plan;
  const Status st = MakePlan(cfg, &plan);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("share the folder name 'cell_size-4_i-hog-hdd_alpha-0.1'"), std::string::npos)
      << st.message();
}

TEST_F(SweepConfigTest, SetOverridesTheSweepConfig) {
  SweepConfig cfg;
  Status st = LoadText(dir_, kGood, &cfg, {"parallel=5", "grid.alpha.values=[0.3]", "workdir=/tmp/elsewhere"});
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(cfg.parallel, 5);
  ASSERT_EQ(cfg.grid[2].values.size(), 1u);
  EXPECT_EQ(cfg.grid[2].values[0].label, "alpha=0.3");
  EXPECT_EQ(cfg.workdir, "/tmp/elsewhere");
  st = LoadText(dir_, kGood, &cfg, {"paralel=5"});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("unknown key 'paralel' (did you mean 'parallel'?)"), std::string::npos) << st.message();
}

TEST(SweepFlowYaml, RoundTripsThroughTheYamlParser) {
  const std::string text = R"(a: [ihog, hdd]
b: "7"
c: {x: 1, y: [true, "a b"], "k:z": ~}
d: "quote \" and \\ and ,"
e: 0.5
f: plain text
)";
  ConfigNode root;
  ASSERT_TRUE(ParseConfigText(text, "t.yaml", &root).ok());
  EXPECT_EQ(FlowYaml(*root.Find("a")), "[ihog, hdd]");
  EXPECT_EQ(FlowYaml(*root.Find("b")), "\"7\"");
  EXPECT_EQ(FlowYaml(*root.Find("e")), "0.5");
  for (const auto& [k, v] : root.entries()) {
    ConfigNode back;
    ASSERT_TRUE(ParseConfigText(FlowYaml(v), "back", &back).ok()) << FlowYaml(v);
    EXPECT_EQ(ToYaml(back), ToYaml(v)) << k << ": " << FlowYaml(v);
    EXPECT_EQ(FlowYaml(back), FlowYaml(v));
  }
}

}  // namespace
}  // namespace orpose::sweep
