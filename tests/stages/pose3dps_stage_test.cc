// The part_scoring and pose3dps stage classes run directly (outside the
// engine): a tiny recording, an in-memory feature source, a
// synthetic model; outputs read back; mismatches refused with messages.
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/exr.h"
#include "io/recording.h"
#include "stages/part_scoring/part_scoring_stage.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/pose3dps_stage.h"
#include "stages/pose3dps/score_maps.h"
#include "stages/pose3dps/synthetic_model.h"
#include "tests/pipeline/fixtures.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

class FakeContext : public StageContext {
 public:
  FakeContext(const Recording& rec, std::string out, std::map<std::string, std::vector<std::string>> inputs)
      : rec_(rec), out_(std::move(out)), inputs_(std::move(inputs)) {
    fs::create_directories(out_);
  }
  const Recording& recording() const override { return rec_; }
  int threads() const override { return 2; }
  const std::string& output_dir() const override { return out_; }
  std::vector<std::string> InputDirs(const std::string& input) const override {
    auto it = inputs_.find(input);
    return it == inputs_.end() ? std::vector<std::string>{} : it->second;
  }
  std::vector<ShardId> InputShards(const std::string& input) const override { return {}; }
  void Progress(int64_t n) override {}
  bool cancelled() const override { return false; }

 private:
  const Recording& rec_;
  std::string out_;
  std::map<std::string, std::vector<std::string>> inputs_;
};

class RandomFeatures : public FeatureSource {
 public:
  explicit RandomFeatures(int dims, std::vector<std::string> descriptors = {"synthetic"})
      : dims_(dims), descriptors_(std::move(descriptors)) {}
  Status Load(const std::vector<std::string>& dirs, int view, int group, FeaturePyramid* out) override {
    std::mt19937 rng(group + 1);
    std::uniform_real_distribution<float> u01(0, 1);
    out->descriptors = descriptors_;
    out->feature_dims = dims_;
    out->cell_size = 6;
    out->levels.clear();
    for (auto [rows, cols, scale] : {std::tuple{4, 5, 1.0}, std::tuple{3, 4, 0.75}}) {
      FeatureLevel l = MakeFeatureLevel(rows, cols, dims_, scale);
      float* f = reinterpret_cast<float*>(l.cells.data);
      for (size_t i = 0; i < l.cells.total(); ++i) f[i] = u01(rng);
      out->levels.push_back(l);
    }
    return Status::Ok();
  }

 private:
  int dims_;
  std::vector<std::string> descriptors_;
};

ConfigNode Options(const std::string& model, bool pose = true) {
  ConfigNode n = ConfigNode::Map();
  n.Set("model", ConfigNode::Scalar(model));
  if (pose) n.Set("threshold", ConfigNode::Scalar("-1000"));
  return n;
}

TEST(Pose3dpsStage, ScoresInfersAndWritesCandidates) {
  const std::string dir = testing_stages::FreshDir("pose3dps_stage");
  testing_stages::MakeTinyRecording(dir + "/rec", 1, 2);
  Recording rec;
  ASSERT_TRUE(Recording::Open(dir + "/rec", &rec).ok());
  SyntheticModelSpec spec;
  spec.mixtures = 2;
  spec.feature_dims = 4;
  spec.filter_rows = spec.filter_cols = 3;
  spec.pairwise = PairwiseType::kPsi3D4;
  const Pose3dpsModel model = MakeSyntheticModel(spec);
  ASSERT_TRUE(WriteModelJson(dir + "/model.json", model).ok());
  // depth_decode's output: depth.Z = 2 m, a hole in the middle.
  fs::create_directories(dir + "/depth");
  for (int g = 0; g < 2; ++g) {
    ExrImage img;
    img.width = 32;
    img.height = 24;
    cv::Mat z(24, 32, CV_32FC1, cv::Scalar(2.0f));
    z(cv::Rect(12, 12, 6, 6)).setTo(std::nanf(""));
    img.channels.push_back({"depth.Z", PixelType::kFloat, z});
    ASSERT_TRUE(WriteExr(dir + "/depth/" + PartScoringFileName(g), img).ok());
  }
  const ShardId shard{{0}, 0, 2};

  PartScoringStage scoring(std::make_shared<RandomFeatures>(4));
  ASSERT_TRUE(scoring.Configure(Options(dir + "/model.json", false), "stages.part_scoring").ok());
  FakeContext sctx(rec, dir + "/scores", {});
  ShardSummary s = scoring.Run(sctx, shard);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.items_ok, 2);
  ScoreMaps maps;
  std::map<std::string, std::string> meta;
  ASSERT_TRUE(ReadScoreMapsExr(dir + "/scores/frame_000001.exr", &maps, &meta).ok());
  EXPECT_EQ(maps.model_hash, ModelHash(model));
  EXPECT_EQ(meta["stage"], "part_scoring");
  EXPECT_EQ(maps.levels.size(), 2u);

  Pose3dpsStage pose;
  ConfigNode opts = Options(dir + "/model.json");
  ASSERT_TRUE(pose.Configure(opts, "stages.pose3dps").ok());
  FakeContext pctx(rec, dir + "/pose", {{"part_scoring", {dir + "/scores"}}, {"depth_decode", {dir + "/depth"}}});
  s = pose.Run(pctx, shard);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.items_ok, 2) << (s.item_errors.empty() ? "" : s.item_errors[0]);
  EXPECT_GT(s.counts["filled_depth_states"], 0);
  std::ifstream in(dir + "/pose/frame_000000.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["model_hash"], ModelHash(model));
  EXPECT_EQ(j["pairwise"], "psi3d_4");
  ASSERT_FALSE(j["candidates"].empty());
  EXPECT_EQ(j["candidates"][0]["joints"].size(), 10u);

  // Another model: the maps are refused, naming the file.
  Pose3dpsModel other = model;
  other.parts[0].mixtures[0].bias += 1;
  ASSERT_TRUE(WriteModelJson(dir + "/other.json", other).ok());
  Pose3dpsStage pose2;
  ASSERT_TRUE(pose2.Configure(Options(dir + "/other.json"), "stages.pose3dps").ok());
  FakeContext pctx2(rec, dir + "/pose2", {{"part_scoring", {dir + "/scores"}}, {"depth_decode", {dir + "/depth"}}});
  s = pose2.Run(pctx2, shard);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("were made by model"), std::string::npos) << s.message;

  // Features from another descriptor set: refused naming the model file and field.
  PartScoringStage wrong(std::make_shared<RandomFeatures>(4, std::vector<std::string>{"ihog"}));
  ASSERT_TRUE(wrong.Configure(Options(dir + "/model.json", false), "stages.part_scoring").ok());
  FakeContext wctx(rec, dir + "/scores2", {});
  s = wrong.Run(wctx, shard);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("model '" + dir + "/model.json': descriptors:"), std::string::npos) << s.message;

  // No depth for a 3D model: an item error per frame, the shard goes on.
  FakeContext nctx(rec, dir + "/pose3", {{"part_scoring", {dir + "/scores"}}});
  s = pose.Run(nctx, shard);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.items_ok, 0);
  ASSERT_EQ(s.item_errors.size(), 2u);
  EXPECT_NE(s.item_errors[0].find("psi3d_4 needs depth"), std::string::npos) << s.item_errors[0];
}

TEST(Pose3dpsStage, RequiresAModel) {
  Pose3dpsStage pose;
  Status st = pose.Configure(ConfigNode::Map(), "stages.pose3dps");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("model: a model file is required"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace orpose
