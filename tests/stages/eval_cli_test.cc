// `orpose eval pck|ap|3d` through RunCli: tables on stdout, --out and --plot
// files, and exit codes (0 ok, 1 failure, 2 usage: bad flags, bad files named
// with their field).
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

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("orpose_eval_cli_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
    json gt = testing::MvorFixture();
    for (int k = 0; k < 3; ++k) gt["annotations3D"][0]["keypoints3D"][k] = 1000.0 * (k + 1);  // label the head
    gt_ = Put("gt.json", gt.dump());
    // The ground truth's posed person, detected exactly, with a prior; a false
    // positive box elsewhere.
    dt_ = Put("dt.json", json::array({{{"image_id", testing::kCam1}, {"score", 0.9}, {"bbox", {10, 20, 100, 200}},
                                        {"keypoints", testing::Keypoints10(50)}, {"prior", 0.8}},
                                       {{"image_id", testing::kCam2}, {"score", 0.5}, {"bbox", {0, 0, 50, 50}},
                                        {"prior", 0.9}}})
                             .dump());
    json k = json::array();
    for (int j = 0; j < kNumJoints; ++j) k.push_back({1001.0 + j, 2000.0, 3000.0});
    dt3_ = Put("dt3.json", json{{"frame", testing::kFrame}, {"units", "mm"},
                                {"joints", std::vector<std::string>(kJointNames.begin(), kJointNames.end())},
                                {"skeletons", {{{"score", 0.9}, {"views", 3}, {"keypoints", k}}}}}
                               .dump());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Put(const std::string& name, const std::string& text) {
    EXPECT_TRUE(WriteFileAtomic(dir_ + "/" + name, text).ok());
    return dir_ + "/" + name;
  }
  std::string dir_, gt_, dt_, dt3_;
};

TEST_F(EvalCli, Pck) {
  Result r = Eval({"pck", "--gt", gt_, "--dt", dt_, "--out", dir_ + "/mvor"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PCK@0.2 (%), MVOR protocol"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Wrist"), std::string::npos);
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir_ + "/mvor.json", &text).ok());
  // MVOR protocol: the unlabelled right wrist counts as wrong: Wrist 50.0, mean 90.0.
  const json row = json::parse(text)["tables"][0]["rows"][0];
  EXPECT_DOUBLE_EQ(row["Wrist"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(row["Mean"].get<double>(), 90.0);
  r = Eval({"pck", "--gt", gt_, "--dt", dt_, "--protocol", "thesis", "--out", dir_ + "/pck", "--plot",
            dir_ + "/pck.svg"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("thesis protocol"), std::string::npos);
  std::string md, js;
  ASSERT_TRUE(ReadFileToString(dir_ + "/pck.md", &md).ok());
  EXPECT_NE(md.find("| PCK | 100.0 | 100.0 | 100.0 | 100.0 | 100.0 | 100.0 |"), std::string::npos) << md;
  ASSERT_TRUE(ReadFileToString(dir_ + "/pck.json", &js).ok());
  EXPECT_EQ(json::parse(js)["protocol"], "thesis");
  EXPECT_TRUE(fs::exists(dir_ + "/pck.csv"));
  EXPECT_TRUE(fs::exists(dir_ + "/pck.svg"));
}

TEST_F(EvalCli, ApVocAndCoco) {
  Result r = Eval({"ap", "--gt", gt_, "--dt", dt_, "--plot", dir_ + "/pr.png", "--out", dir_ + "/voc"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("all-point interpolation"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.500"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ + "/pr.png"));
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir_ + "/voc.json", &text).ok());
  // 2 boxes, 1 found first, then a false positive: AP 0.5 in both cases.
  const json voc = json::parse(text)["tables"][0]["rows"];
  EXPECT_DOUBLE_EQ(voc[0]["AP"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(voc[1]["AP"].get<double>(), 0.5);
  EXPECT_EQ(voc[1]["Positives"], 2);
  r = Eval({"ap", "--protocol", "coco", "--gt", gt_, "--dt", dt_, "--out", dir_ + "/coco"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("AP50"), std::string::npos);
  std::string js;
  ASSERT_TRUE(ReadFileToString(dir_ + "/coco.json", &js).ok());
  // 101-point: recall 0..0.50 read precision 1, the rest 0.
  EXPECT_NEAR(json::parse(js)["stats"]["AP50"].get<double>(), 51.0 / 101, 1e-9);
}

TEST_F(EvalCli, ThreeD) {
  Result r = Eval({"3d", "--gt", gt_, "--dt", dt3_, "--prior", dt_, "--plot", dir_ + "/pr3.svg"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3D person detection"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 views"), std::string::npos);
  EXPECT_NE(r.out.find("RF prior accuracy"), std::string::npos);
  EXPECT_NE(r.out.find("50.0"), std::string::npos);  // 1 of 2 skeletons classified right
  EXPECT_TRUE(fs::exists(dir_ + "/pr3.svg"));
  EXPECT_EQ(Eval({"3d", "--gt", gt_, "--prior", dt_, "--plot", dir_ + "/prior.png"}).code, 0);
  EXPECT_TRUE(fs::exists(dir_ + "/prior.png"));
}

TEST_F(EvalCli, ExitCodes) {
  EXPECT_EQ(Eval({}).code, 2);
  EXPECT_EQ(Eval({"pck", "--help"}).code, 0);
  EXPECT_EQ(Eval({"pck", "--dt", dt_}).code, 2);  // --gt missing
  EXPECT_EQ(Eval({"pck", "--gt", gt_, "--dt", dt_, "--protocol", "pckh"}).code, 2);
  EXPECT_EQ(Eval({"ap", "--gt", gt_, "--dt", dt_, "--plot", dir_ + "/x.jpg"}).code, 2);
  EXPECT_EQ(Eval({"3d", "--gt", gt_}).code, 2);
  // A bad result file: exit 2, the message names the file and the field.
  const std::string bad = Put("bad.json", R"([{"image_id": 10010000000, "score": "high", "bbox": [0, 0, 1, 1]}])");
  Result r = Eval({"ap", "--gt", gt_, "--dt", bad});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'" + bad + "': field '[0].score': expected a finite number"), std::string::npos) << r.err;
  r = Eval({"pck", "--gt", dir_ + "/absent.json", "--dt", dt_});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("absent.json"), std::string::npos) << r.err;
  // Results without a prior for --prior.
  r = Eval({"3d", "--gt", gt_, "--prior", Put("noprior.json", R"([{"image_id": 10010000000, "score": 1, "bbox": [0, 0, 1, 1]}])")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs 'prior'"), std::string::npos) << r.err;
  // An output that cannot be written is a failure of the work: exit 1.
  const std::string file = Put("plain", "x");
  EXPECT_EQ(Eval({"pck", "--gt", gt_, "--dt", dt_, "--out", file + "/sub/report"}).code, 1);
}

}  // namespace
}  // namespace orpose::eval
