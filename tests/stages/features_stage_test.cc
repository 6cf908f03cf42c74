// The features stage: options, per-frame errors, the file it writes (read
// back by name, HALF and FLOAT), and the stage through the engine after
// depth_decode, cached the second time.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "io/calibration.h"
#include "io/exr.h"
#include "io/recording.h"
#include "pipeline/runner.h"
#include "stages/depth_decode/depth_decode.h"
#include "stages/features/feature_io.h"
#include "stages/features/features_stage.h"
#include "stages/register_stages.h"
#include "tests/pipeline/fixtures.h"
#include "tests/stages/engine_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using testing_stages::FreshDir;

// 96x72, 3 frames: colour ramps, depth a slanted floor (mm) with a hole;
// frame 2's depth is all invalid, so depth_decode writes nothing for it.
void WriteRecording(const std::string& dir) {
  RecordingInfo info{"ft", 30, 0.001, "2026-01-02T08:00:00Z", true, "calibration.yaml", {{"cam1", ""}}};
  RigCalibration rig;
  CameraCalibration cal;
  cal.name = "cam1";
  cal.width = 96;
  cal.height = 72;
  cal.K << 80, 0, 47.5, 0, 80, 35.5, 0, 0, 1;
  rig.cameras.push_back(cal);
  fs::create_directories(dir + "/cam1/color");
  fs::create_directories(dir + "/cam1/depth");
  for (int f = 0; f < 3; ++f) {
    cv::Mat color(72, 96, CV_8UC3), depth(72, 96, CV_16UC1);
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x) {
        color.at<cv::Vec3b>(y, x) = cv::Vec3b((x * 5 + f) % 256, (y * 3) % 256, (x * y) % 256);
        depth.at<uint16_t>(y, x) = f == 2 ? 0 : static_cast<uint16_t>(3000 - 20 * y + (x > 50 ? 400 : 0));
      }
    depth(cv::Rect(10, 10, 8, 8)).setTo(0);
    char stem[16];
    std::snprintf(stem, sizeof stem, "%06d", f);
    ASSERT_TRUE(cv::imwrite(dir + "/cam1/color/" + stem + ".png", color));
    ASSERT_TRUE(cv::imwrite(dir + "/cam1/depth/" + stem + ".png", depth));
  }
  ASSERT_TRUE(WriteCalibrationYaml(dir + "/calibration.yaml", rig).ok());
  ASSERT_TRUE(WriteRecordingYaml(dir + "/recording.yaml", info).ok());
}

class TestContext : public StageContext {
 public:
  TestContext(const std::string& rec, const std::string& out, std::vector<std::string> depth_dirs, int threads)
      : out_(out), depth_dirs_(std::move(depth_dirs)), threads_(threads) {
    EXPECT_TRUE(Recording::Open(rec, &rec_).ok());
    fs::create_directories(out);
  }
  const Recording& recording() const override { return rec_; }
  int threads() const override { return threads_; }
  const std::string& output_dir() const override { return out_; }
  std::vector<std::string> InputDirs(const std::string& input) const override {
    EXPECT_EQ(input, "depth_decode");
    return depth_dirs_;
  }
  std::vector<ShardId> InputShards(const std::string&) const override { return {}; }
  void Progress(int64_t n) override { progress += n; }
  bool cancelled() const override { return false; }
  int64_t progress = 0;

 private:
  Recording rec_;
  std::string out_;
  std::vector<std::string> depth_dirs_;
  int threads_;
};

template <class S>
S Make(const std::string& yaml) {
  S stage;
  ConfigNode node;
  EXPECT_TRUE(ParseConfigText(yaml, "test.yaml", &node).ok());
  const Status st = stage.Configure(node, "stages.x");
  EXPECT_TRUE(st.ok()) << st.message();
  return stage;
}

ShardId Shard(int begin, int end) {
  ShardId s;
  s.views = {0};
  s.begin = begin;
  s.end = end;
  return s;
}

TEST(FeaturesOptions, CheckRejectsBadDescriptorListsAndHddSteps) {
  for (const std::string bad :
       {"descriptors: [ihog, hod]", "descriptors: []", "descriptors: [hdd, hdd]", "pyramid: sometimes",
        "{descriptors: [hdd], hdd_steps: [1, 2, 4]}", "hdd_edges: [0.1, 0.0]", "person_height_m: [2.0, 1.0]",
        "pixel_type: double", "compression: pxr24", "cell_size: 1"}) {
    FeaturesStage stage;
    ConfigNode node;
    ASSERT_TRUE(ParseConfigText(bad, "bad.yaml", &node).ok());
    EXPECT_FALSE(stage.Configure(node, "stages.features").ok()) << bad;
  }
  // HDD's steps only matter when HDD is used; threads-like options stay out of the key.
  Make<FeaturesStage>("{descriptors: [ihog], cell_size: 8}");
  EXPECT_EQ(Make<FeaturesStage>("depth_input: dd2").CanonicalOptions(), Make<FeaturesStage>("{}").CanonicalOptions());
  EXPECT_NE(Make<FeaturesStage>("pixel_type: float").CanonicalOptions(), Make<FeaturesStage>("{}").CanonicalOptions());
}

TEST(FeaturesStage, WritesOneReadableFilePerFrameAndReportsTheOthers) {
  const std::string root = FreshDir("features_stage");
  WriteRecording(root + "/rec");
  TestContext dctx(root + "/rec", root + "/depth", {}, 1);
  ASSERT_TRUE(Make<DepthDecodeStage>("median_window: 3").Run(dctx, Shard(0, 3)).ok());
  ASSERT_FALSE(fs::exists(root + "/depth/frame_000002.exr"));

  for (const std::string type : {"half", "float"}) {
    TestContext ctx(root + "/rec", root + "/out_" + type, {root + "/depth"}, 2);
    const ShardSummary s = Make<FeaturesStage>("{pixel_type: " + type + ", descriptors: [ihog, hdd]}").Run(ctx, Shard(0, 3));
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(s.items_ok, 2);
    ASSERT_EQ(s.item_errors.size(), 1u);
    EXPECT_NE(s.item_errors[0].find("group 2, cam1"), std::string::npos) << s.item_errors[0];
    EXPECT_NE(s.item_errors[0].find("no depth_decode output"), std::string::npos) << s.item_errors[0];
    EXPECT_EQ(ctx.progress, 3);
    EXPECT_GT(s.counts.at("bytes"), 0);
    EXPECT_TRUE(s.timings_s.count("cpu_hdd"));

    // Read back by name and compare with the library computed here.
    features::FeaturePyramid back;
    std::map<std::string, std::string> meta;
    const Status st = features::ReadFeaturePyramid(ctx.output_dir() + "/frame_000001.exr", &back, &meta);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(meta["stage"], "features");
    EXPECT_EQ(meta["frame"], "000001");
    EXPECT_EQ(meta["color_file"], "cam1/color/000001.png");
    EXPECT_EQ(meta["depth_registration"], "recording");
    EXPECT_EQ(meta["fx"], "80");
    EXPECT_EQ(meta["layout"], "ihog:0+31 hdd:31+120 trunc:151+1");
    ExrImage depth;
    ASSERT_TRUE(ReadExr(root + "/depth/frame_000001.exr", &depth, {"depth.Z"}).ok());
    cv::Mat bgr = cv::imread(root + "/rec/cam1/color/000001.png", cv::IMREAD_COLOR);
    features::FeatureOptions o;
    features::FeaturePyramid want;
    ASSERT_TRUE(features::ComputeFeaturePyramid({bgr, depth.channels[0].data, {80, 80, 47.5, 35.5}}, o, 1, &want).ok());
    ASSERT_EQ(back.levels.size(), want.levels.size());
    double worst = 0;
    for (size_t l = 0; l < want.levels.size(); ++l) {
      ASSERT_EQ(back.levels[l].geometry.cols(), want.levels[l].geometry.cols());
      ASSERT_EQ(back.levels[l].data.size(), want.levels[l].data.size());
      for (size_t i = 0; i < want.levels[l].data.size(); ++i)
        worst = std::max(worst, std::abs(double(back.levels[l].data[i]) - want.levels[l].data[i]));
    }
    // FLOAT is exact; HALF keeps 11 bits (features are below 1: <= 2^-11).
    EXPECT_LE(worst, type == "float" ? 0.0 : 1.0 / 2048) << type;
  }
  // A file of another stage is refused by name.
  features::FeaturePyramid p;
  EXPECT_NE(features::ReadFeaturePyramid(root + "/depth/frame_000000.exr", &p).message().find("features_format"),
            std::string::npos);
}

TEST(FeaturesStage, DepthGuidedFilesCarryTheEvalMask) {
  const std::string root = FreshDir("features_guided");
  WriteRecording(root + "/rec");
  TestContext dctx(root + "/rec", root + "/depth", {}, 1);
  ASSERT_TRUE(Make<DepthDecodeStage>("{}").Run(dctx, Shard(0, 1)).ok());
  TestContext ctx(root + "/rec", root + "/out", {root + "/depth"}, 1);
  ASSERT_TRUE(Make<FeaturesStage>("{pyramid: depth_guided, model_height_px: 40}").Run(ctx, Shard(0, 1)).ok());
  features::FeaturePyramid back;
  ASSERT_TRUE(features::ReadFeaturePyramid(ctx.output_dir() + "/frame_000000.exr", &back).ok());
  EXPECT_EQ(back.mode, "depth_guided");
  int64_t eval = 0;
  for (const auto& l : back.levels) eval += std::count(l.eval.begin(), l.eval.end(), 1);
  EXPECT_GT(eval, 0);
}

TEST(FeaturesEngine, RunsAfterDepthDecodeAndIsCachedTheSecondTime) {
  const std::string root = FreshDir("features_engine");
  testing_stages::MakeTinyRecording(root + "/rec", 2, 4);
  {
    std::ofstream out(root + "/pipeline.yaml");
    out << "workspace: " << root << "/ws\n"
        << "recording: " << root << "/rec\n"
        << "shards: { frames_per_shard: 2 }\n"
        << "executor: { threads: 2, progress_interval_s: 1000 }\n"
        << "stages:\n"
        << "  depth_decode: { median_window: 3 }\n"
        << "  features: { descriptors: [ihog, hdd, honv] }\n";
  }
  testing_stages::ExpectRunThenCached(root + "/pipeline.yaml", 8);  // 2 stages x 2 views x 2 chunks
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root + "/ws/cache/features")) {
    if (e.path().extension() != ".exr") continue;
    ++files;
    features::FeaturePyramid p;
    const Status st = features::ReadFeaturePyramid(e.path().string(), &p);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(p.layout.dims, 31 + 120 + 32 + 1);
  }
  EXPECT_EQ(files, 8);
}

}  // namespace
}  // namespace orpose
