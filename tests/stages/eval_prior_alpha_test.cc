// `orpose eval 3d --prior --alpha`: the PCK factor of the RF prior's
// valid/spurious labels (§6.2.3: head, neck and both shoulders correct by the
// thesis's PCK) is a flag, 0.2 by default (the thesis), and the output JSON
// says which one labelled.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "pipeline/cli.h"
#include "tests/stages/cli_test_util.h"
#include "stages/eval/eval_commands.h"
#include "tests/stages/eval_test_util.h"

namespace orpose::eval {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using Result = testing_stages::CliResult;

Result Eval(std::vector<std::string> args) {
  StageRegistry registry;
  CommandTable table;
  AddEvalCommands(&table);
  args.insert(args.begin(), "eval");
  return testing_stages::RunCliCaptured(registry, table, args);
}

json ReadJson(const std::string& path) { return testing_stages::ReadJsonFile(path); }

TEST(EvalPriorAlpha, LabelsWithTheGivenAlphaAndReportsIt) {
  const std::string dir =
      (fs::temp_directory_path() / ("orpose_eval_prior_alpha_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  const std::string gt = dir + "/gt.json";
  ASSERT_TRUE(WriteFileAtomic(gt, testing::MvorFixture().dump()).ok());
  // The posed person (x 50..130, y 100..108: scale max(w, h) = 81 px) found
  // 25 px to the right: wrong at 0.2 (16 px), right at 0.5 (40 px). The prior
  // keeps it (0.8 >= 0.5).
  const std::string dt = dir + "/dt.json";
  ASSERT_TRUE(WriteFileAtomic(dt, json::array({{{"image_id", testing::kCam1},
                                                {"score", 0.9},
                                                {"keypoints", testing::Keypoints10(75)},
                                                {"prior", 0.8}}})
                                      .dump())
                  .ok());
  Result r = Eval({"3d", "--gt", gt, "--prior", dt, "--out", dir + "/default"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PCK@0.2"), std::string::npos) << r.out;
  const json a = ReadJson(dir + "/default.json");
  EXPECT_DOUBLE_EQ(a["prior_alpha"].get<double>(), 0.2) << a.dump();
  r = Eval({"3d", "--gt", gt, "--prior", dt, "--alpha", "0.5", "--out", dir + "/half"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PCK@0.5"), std::string::npos) << r.out;
  const json b = ReadJson(dir + "/half.json");
  EXPECT_DOUBLE_EQ(b["prior_alpha"].get<double>(), 0.5);
  // The labels differ, so do the tables: a false positive at 0.2, a true positive at 0.5.
  EXPECT_NE(a["tables"].dump(), b["tables"].dump());
  // A non-positive alpha is a usage error.
  r = Eval({"3d", "--gt", gt, "--prior", dt, "--alpha", "0"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("alpha"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace orpose::eval
