// Running sweeps through real orpose commands (`orpose version`, `orpose eval
// pck` on a tiny MVOR-style ground truth): a re-run recomputes nothing, a
// changed grid runs only the new cells, a failed step is reported while the
// other cells finish, and the CLI prints the table and sets the exit code.
// Every child process goes through a wrapper that appends a line to a counter
// file, so "recomputes nothing" is counted, not inferred.
#include <sys/stat.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stages/sweep/sweep_runner.h"
#include "stages/sweep/sweep_summary.h"
#include "tests/stages/eval_test_util.h"
#include "tests/stages/sweep_test_util.h"

namespace orpose::sweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::LoadText;
using testing::WriteText;

const char* kSweep = R"(name: alpha sweep
workdir: out
parallel: 2
folds: {type: leave_one_group_out, groups: [g1, g2]}
grid:
  alpha: {key: ~, values: [0.05, 0.5]}
steps:
  - {args: [version], shared: true, name: fold setup}
  - [eval, pck, --gt, gt.json, --dt, dt.json, --alpha, "{value:alpha}", --out, "{cell_dir}/pck"]
metrics:
  - {name: PCK (%), file: pck.json, path: tables.id=pck.rows.0.Mean, decimals: 1}
)";

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

class SweepRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::absolute(testing_stages::FreshDir("sweep_runner")).string();
    WriteText(dir_ + "/gt.json", eval::testing::MvorFixture().dump());
    // One detection of the posed person, every joint 6 px to the right.
    const json k = eval::testing::Keypoints10(56);  // the fixture's are at x0 = 50
    json dt = json::array({{{"image_id", eval::testing::kCam1}, {"category_id", 1}, {"score", 0.9}, {"keypoints", k}}});
    WriteText(dir_ + "/dt.json", dt.dump());
    counter_ = dir_ + "/calls.txt";
    program_ = WriteText(dir_ + "/orpose-counted.sh", "#!/bin/sh\necho \"$*\" >> '" + counter_ + "'\nexec '" +
                                                          std::string(ORPOSE_EXE) + "' \"$@\"\n");
    ::chmod(program_.c_str(), 0755);
  }

  // Loads `yaml` (+ overrides), runs it and returns the report.
  SweepReport Run(const std::string& yaml, const std::vector<std::string>& sets = {}, bool force = false) {
    SweepConfig cfg;
    Status st = LoadText(dir_, yaml, &cfg, sets);
    EXPECT_TRUE(st.ok()) << st.message();
    st = MakePlan(cfg, &plan_);
    EXPECT_TRUE(st.ok()) << st.message();
    SweepRunOptions opt;
    opt.program = program_;
    opt.progress = false;
    opt.force = force;
    opt.out = std::fopen((dir_ + "/lines.txt").c_str(), "a");
    SweepReport report;
    st = RunSweep(cfg, plan_, opt, &report);
    std::fclose(opt.out);
    EXPECT_TRUE(st.ok()) << st.message();
    cfg_ = cfg;
    return report;
  }

  std::string dir_, counter_, program_;
  SweepConfig cfg_;
  SweepPlan plan_;
};

TEST_F(SweepRunnerTest, ReRunRecomputesNothingAndAddsOnlyWhatIsNew) {
  SweepReport r = Run(kSweep);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 2 + 4);  // 2 fold units, 2 cells x 2 folds
  EXPECT_EQ(CountLines(counter_), 6);
  SweepSummary s = Summarize(cfg_, plan_, r.done);
  ASSERT_EQ(s.tables[0].rows.size(), 2u);
  EXPECT_EQ(s.tables[0].rows[0][0].text, "alpha=0.05");
  EXPECT_EQ(s.tables[0].rows[0][1].text, "0.0 ± 0.0");  // 6 px off, 5 % of the scale is less
  // alpha 0.5: every labelled joint is right; the fixture's right wrist is
  // unlabelled, so the wrist group is 50 % and the mean of the 5 groups 90 %.
  EXPECT_EQ(s.tables[0].rows[1][1].text, "90.0 ± 0.0");
  EXPECT_EQ(s.tables[0].rows[1][2].text, "2/2");
  const std::string first = FormatJson(s.tables, s.extra);
  for (const Unit& u : plan_.units) EXPECT_TRUE(fs::exists(u.dir + "/done.json")) << u.id;
  EXPECT_TRUE(fs::exists(plan_.units[plan_.CellUnit(1, 0)].dir + "/logs/step2.out"));

  // Again: nothing runs, the summary is the same.
  r = Run(kSweep);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.Count(UnitOutcome::kCached), 6);
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 0);
  EXPECT_EQ(CountLines(counter_), 6);
  s = Summarize(cfg_, plan_, r.done);
  EXPECT_EQ(FormatJson(s.tables, s.extra), first);
  std::string lines;
  ASSERT_TRUE(ReadFileToString(dir_ + "/lines.txt", &lines).ok());
  EXPECT_NE(lines.find("cached      alpha-0.5/g2"), std::string::npos) << lines;

  // One more value: only its two units run.
  r = Run(kSweep, {"grid.alpha.values=[0.05, 0.5, 0.2]"});
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 2);
  EXPECT_EQ(r.Count(UnitOutcome::kCached), 6);
  EXPECT_EQ(CountLines(counter_), 8);

  // Another metric: values re-read from the outputs, nothing runs.
  std::string more = kSweep;
  more += "  - {name: Head, file: pck.json, path: tables.id=pck.rows.0.Head}\n";
  r = Run(more);
  EXPECT_EQ(r.Count(UnitOutcome::kReread), 4);
  EXPECT_EQ(r.Count(UnitOutcome::kCached), 2);  // the fold units
  EXPECT_EQ(CountLines(counter_), 8);
  s = Summarize(cfg_, plan_, r.done);
  EXPECT_EQ(s.tables[0].header, (std::vector<std::string>{"Cell", "PCK (%)", "Head", "Folds"}));
  EXPECT_EQ(s.tables[0].rows[1][2].text, "100.000 ± 0.000");

  // A changed fold step re-runs everything downstream of it.
  std::string changed = more;
  changed.replace(changed.find("[version]"), 9, "[version, --help]");
  r = Run(changed);
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 6);
  EXPECT_EQ(CountLines(counter_), 14);

  // --force re-runs even what is done.
  r = Run(changed, {}, /*force=*/true);
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 6);
  EXPECT_EQ(CountLines(counter_), 20);
}

TEST_F(SweepRunnerTest, AFailedStepIsReportedAndTheOthersFinish) {
  // alpha -1 makes `orpose eval pck` exit 2; fold g2's setup reads a file that does not exist.
  std::string yaml = kSweep;
  yaml.replace(yaml.find("[0.05, 0.5]"), 11, "[0.5, -1]");
  yaml.replace(yaml.find("[version]"), 9, "[eval, pck, --gt, \"{fold}.json\", --dt, dt.json]");
  WriteText(dir_ + "/g1.json", eval::testing::MvorFixture().dump());
  SweepReport r = Run(yaml);
  EXPECT_FALSE(r.ok());
  const int ok_cell = plan_.CellUnit(0, 0), bad_cell = plan_.CellUnit(1, 0);
  EXPECT_EQ(r.units[ok_cell].outcome, UnitOutcome::kRan) << r.units[ok_cell].message;
  EXPECT_EQ(r.units[bad_cell].outcome, UnitOutcome::kFailed);
  EXPECT_NE(r.units[bad_cell].message.find("step 2 (eval pck) exited with code 2"), std::string::npos)
      << r.units[bad_cell].message;
  FailedRecord f;
  ASSERT_TRUE(ReadFailed(plan_.units[bad_cell].dir, &f));
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_EQ(f.step, 1);
  EXPECT_NE(f.stderr_tail.find("alpha must be > 0"), std::string::npos) << f.stderr_tail;
  EXPECT_FALSE(fs::exists(plan_.units[bad_cell].dir + "/done.json"));
  // Fold g2's shared step failed: its cells are blocked, not run.
  EXPECT_EQ(r.units[1].outcome, UnitOutcome::kFailed);  // units: fold g1, fold g2, then the cells
  EXPECT_EQ(r.units[plan_.CellUnit(0, 1)].outcome, UnitOutcome::kBlocked);
  EXPECT_NE(r.units[plan_.CellUnit(0, 1)].message.find("needs fold g2, which failed"), std::string::npos);
  EXPECT_EQ(CountLines(counter_), 2 + 2);  // two fold steps, two cells of g1
  const SweepSummary s = Summarize(cfg_, plan_, r.done);
  EXPECT_EQ(s.tables[0].rows[0][1].text, "90.0 (n=1)");
  EXPECT_EQ(s.tables[0].rows[0][2].text, "1/2");
  EXPECT_EQ(s.tables[0].rows[1][2].text, "0/2");
  // Fixed: the failed units run again, the done ones do not.
  WriteText(dir_ + "/g2.json", eval::testing::MvorFixture().dump());
  r = Run(yaml, {"grid.alpha.values=[0.5, 0.1]"});
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.Count(UnitOutcome::kCached), 2);  // fold g1 and alpha=0.5 on g1
  EXPECT_EQ(r.Count(UnitOutcome::kRan), 4);
}

struct Cli {
  int code = -1;
  std::string out, err;
};

Cli RunCli(const std::string& dir, const std::string& args) {
  const std::string cmd = std::string(ORPOSE_EXE) + " " + args + " >" + dir + "/o.txt 2>" + dir + "/e.txt";
  const int rc = std::system(cmd.c_str());
  Cli r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  ReadFileToString(dir + "/o.txt", &r.out);
  ReadFileToString(dir + "/e.txt", &r.err);
  return r;
}

TEST_F(SweepRunnerTest, CommandLine) {
  const std::string config = WriteText(dir_ + "/sweep.yaml", kSweep);
  Cli r = RunCli(dir_, "sweep " + config + " --dry-run");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("alpha-0.05/g1 [missing] (cell alpha=0.05, fold g1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" eval pck --gt gt.json --dt dt.json --alpha 0.05 --out " + dir_ + "/out/cells/alpha-0.05/g1/pck"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("6 units: 0 done, 6 to run"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ + "/out/cells"));

  r = RunCli(dir_, "sweep " + config);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("alpha sweep: mean ± std over 2 folds (leave one group out over g1, g2)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("90.0 ± 0.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("units: 6 ran, 0 cached"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ + "/out/summary.md"));
  EXPECT_TRUE(fs::exists(dir_ + "/out/summary.json"));
  EXPECT_TRUE(fs::exists(dir_ + "/out/sweep.yaml"));

  r = RunCli(dir_, "sweep " + config + " --only alpha=0.5 --parallel 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("units: 0 ran, 4 cached"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alpha=0.05"), std::string::npos) << "unselected cells stay in the table";

  r = RunCli(dir_, "sweep " + config + " --only alpha=0.05 --dry-run");  // a value's label
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 units: 4 done"), std::string::npos) << r.out;

  r = RunCli(dir_, "sweep " + config + " --only alpha-05");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--only 'alpha-05': no such cell (did you mean 'alpha-0.5'?)"), std::string::npos) << r.err;

  r = RunCli(dir_, "sweep " + config + " --set paralel=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown key 'paralel' (did you mean 'parallel'?)"), std::string::npos) << r.err;

  r = RunCli(dir_, "sweep " + config + " --set grid.alpha.values=[0.5,-2]");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("FAILED alpha-2/g1: step 2 (eval pck) exited with code 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  | error: alpha must be > 0"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace orpose::sweep
