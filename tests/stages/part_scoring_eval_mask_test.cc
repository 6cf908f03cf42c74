// Part scoring over a depth-guided features file (stages/part_scoring/
// eval_mask.h): the file's eval mask is carried into part scoring, only the
// rectangles around eval cells are scored, every other cell is -inf.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/exr.h"
#include "io/recording.h"
#include "stages/features/feature_io.h"
#include "stages/features/feature_set.h"
#include "stages/features/features_stage.h"
#include "stages/part_scoring/eval_mask.h"
#include "stages/part_scoring/feature_adapter.h"
#include "stages/part_scoring/part_scoring_stage.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/pose3dps_stage.h"
#include "stages/pose3dps/score_maps.h"
#include "stages/pose3dps/synthetic_model.h"
#include "tests/pipeline/fixtures.h"

namespace orpose {
namespace {
using testing_stages::FreshDir;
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
  std::vector<ShardId> InputShards(const std::string&) const override { return {}; }
  void Progress(int64_t) override {}
  bool cancelled() const override { return false; }

 private:
  const Recording& rec_;
  std::string out_;
  std::map<std::string, std::vector<std::string>> inputs_;
};

features::FeaturePyramid RampPyramid() {
  features::FeatureOptions opts;
  opts.descriptors = {"ihog"};
  cv::Mat bgr(120, 160, CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 3 % 256, y * 5 % 256, (x * y) % 256);
  features::FeatureInput in{bgr, cv::Mat(), {}};
  features::FeaturePyramid pyr;
  const Status st = ComputeFeaturePyramid(in, opts, 1, &pyr);
  EXPECT_TRUE(st.ok()) << st.message();
  return pyr;
}

Pose3dpsModel Model(int dims) {
  SyntheticModelSpec spec;
  spec.parts = 4;
  spec.mixtures = 2;
  spec.feature_dims = dims;
  return MakeSyntheticModel(spec);
}

// Writes `pyr` as group `group` into `dir` and loads it through the stage's source.
FeaturePyramid WriteAndLoad(const features::FeaturePyramid& pyr, const std::string& dir, int group) {
  const Status st = features::WriteFeaturePyramid(dir + "/" + FeaturesFileName(group), pyr, {}, PixelType::kFloat);
  EXPECT_TRUE(st.ok()) << st.message();
  FeaturePyramid out;
  FeaturesExrSource source;
  const Status ld = source.Load({dir}, 0, group, &out);
  EXPECT_TRUE(ld.ok()) << ld.message();
  EXPECT_TRUE(CheckFeaturePyramid(out, "test").ok());
  return out;
}

bool SameBytes(const ScoreMaps& a, const ScoreMaps& b) {
  if (a.levels.size() != b.levels.size()) return false;
  for (size_t l = 0; l < a.levels.size(); ++l) {
    if (a.levels[l].maps.size() != b.levels[l].maps.size()) return false;
    for (size_t m = 0; m < a.levels[l].maps.size(); ++m) {
      const cv::Mat& x = a.levels[l].maps[m];
      const cv::Mat& y = b.levels[l].maps[m];
      if (x.size() != y.size() || std::memcmp(x.data, y.data, x.total() * sizeof(float)) != 0) return false;
    }
  }
  return true;
}

// `full` with a tight guide: per level a box of interior cells, touching the
// left border on the even levels (border-ring cells take the flag of the
// nearest interior cell).
features::FeaturePyramid TightGuide(const features::FeaturePyramid& full) {
  features::FeaturePyramid guided = full;
  guided.mode = "depth_guided";
  for (size_t i = 0; i < guided.levels.size(); ++i) {
    auto& l = guided.levels[i];
    const features::LevelGeometry& g = l.geometry;
    l.eval.assign(static_cast<size_t>(g.rows()) * g.cols(), 0);
    const int c0 = i % 2 ? g.out_x / 3 : 0, c1 = std::max(c0 + 1, g.out_x * 2 / 3);
    const int r0 = g.out_y / 4, r1 = std::max(r0 + 1, g.out_y / 2);
    for (int r = r0; r < r1 && r < g.out_y; ++r)
      for (int c = c0; c < c1 && c < g.out_x; ++c) l.eval[static_cast<size_t>(g.pad + r) * g.cols() + g.pad + c] = 1;
  }
  return guided;
}

TEST(PartScoringEvalMask, GuideMarkingEveryCellScoresExactlyLikeTheFullPyramid) {
  const std::string dir = FreshDir("part_scoring_eval_all");
  const features::FeaturePyramid full = RampPyramid();
  features::FeaturePyramid guided = full;
  guided.mode = "depth_guided";
  for (auto& l : guided.levels) l.eval.assign(static_cast<size_t>(l.geometry.rows()) * l.geometry.cols(), 1);
  const FeaturePyramid a = WriteAndLoad(full, dir, 0);
  const FeaturePyramid b = WriteAndLoad(guided, dir, 1);
  EXPECT_FALSE(HasEvalMask(a));
  ASSERT_TRUE(HasEvalMask(b));
  const Pose3dpsModel model = Model(a.feature_dims);
  const TemplateScorer scorer(model);
  const ScoreMaps today = scorer.Score(a, 2);
  std::vector<std::vector<CellRect>> rects;
  const ScoreMaps sa = ScoreEvaluated(scorer, a, 2);
  const ScoreMaps sb = ScoreEvaluated(scorer, b, 2, &rects);
  EXPECT_TRUE(SameBytes(today, sa)) << "no mask: exactly today's scoring";
  EXPECT_TRUE(SameBytes(today, sb)) << "an everywhere-eval guide: exactly the full pyramid";
  for (size_t l = 0; l < rects.size(); ++l) {
    ASSERT_EQ(rects[l].size(), 1u);
    EXPECT_EQ(rects[l][0].row_end, b.levels[l].rows());
    EXPECT_EQ(rects[l][0].col_end, b.levels[l].cols());
  }
}

TEST(PartScoringEvalMask, CellsOutsideATightGuideAreMinusInfInsideAsFullScoring) {
  const std::string dir = FreshDir("part_scoring_eval_tight");
  const features::FeaturePyramid full = RampPyramid();
  const features::FeaturePyramid guided = TightGuide(full);
  const FeaturePyramid a = WriteAndLoad(full, dir, 0);
  const FeaturePyramid b = WriteAndLoad(guided, dir, 1);
  const Pose3dpsModel model = Model(a.feature_dims);
  const TemplateScorer scorer(model);
  const ScoreMaps ref = scorer.Score(a, 1);
  const ScoreMaps got = ScoreEvaluated(scorer, b, 2);
  // Through the score-map file pose3dps reads: -inf survives.
  const std::string path = dir + "/scores.exr";
  ASSERT_TRUE(WriteScoreMapsExr(path, got, {}, "zip").ok());
  ScoreMaps back;
  const Status rd = ReadScoreMapsExr(path, &back);
  ASSERT_TRUE(rd.ok()) << rd.message();
  ASSERT_EQ(back.levels.size(), ref.levels.size());
  int64_t inside = 0, outside = 0;
  for (size_t l = 0; l < ref.levels.size(); ++l) {
    const features::LevelGeometry& g = full.levels[l].geometry;
    const FeatureLevel& fl = b.levels[l];
    ASSERT_EQ(fl.eval.size(), static_cast<size_t>(fl.rows()) * fl.cols());
    for (int r = 0; r < fl.rows(); ++r) {
      for (int c = 0; c < fl.cols(); ++c) {
        // The expected mask: scoring cell (r, c) = padded cell (r + pad - 1, c + pad - 1), clamped.
        const int pr = g.pad + std::clamp(r - 1, 0, g.out_y - 1), pc = g.pad + std::clamp(c - 1, 0, g.out_x - 1);
        const bool eval = guided.levels[l].eval[static_cast<size_t>(pr) * g.cols() + pc];
        ASSERT_EQ(fl.eval[static_cast<size_t>(r) * fl.cols() + c], eval) << l << " " << r << "," << c;
        for (size_t m = 0; m < ref.levels[l].maps.size(); ++m) {
          const float v = back.levels[l].maps[m].at<float>(r, c);
          const float want = ref.levels[l].maps[m].at<float>(r, c);
          if (eval) {
            ASSERT_NEAR(v, want, 1e-5 * std::max(1.0f, std::abs(want))) << l << " " << r << "," << c;
          } else {
            ASSERT_TRUE(std::isinf(v) && v < 0) << l << " " << r << "," << c << " = " << v;
          }
        }
        (eval ? inside : outside) += 1;
      }
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
}

// The stage itself: a full features file as before (the score channels of
// today), a depth-guided one -inf off its eval cells; pose3dps reads both.
TEST(PartScoringEvalMask, StageScoresTheFileItsMaskAndPose3dpsReadsTheMaps) {
  const std::string dir = FreshDir("part_scoring_eval_stage");
  testing_stages::MakeTinyRecording(dir + "/rec", 1, 2);
  Recording rec;
  ASSERT_TRUE(Recording::Open(dir + "/rec", &rec).ok());
  const features::FeaturePyramid full = RampPyramid();
  const features::FeaturePyramid guided = TightGuide(full);
  fs::create_directories(dir + "/features");
  ASSERT_TRUE(features::WriteFeaturePyramid(dir + "/features/" + FeaturesFileName(0), full, {}, PixelType::kHalf).ok());
  ASSERT_TRUE(features::WriteFeaturePyramid(dir + "/features/" + FeaturesFileName(1), guided, {}, PixelType::kHalf).ok());
  SyntheticModelSpec spec;
  spec.mixtures = 2;
  spec.feature_dims = 32;
  spec.pairwise = PairwiseType::kPsi3D4;
  Pose3dpsModel model = MakeSyntheticModel(spec);
  model.descriptors = {"ihog"};
  ASSERT_TRUE(WriteModelJson(dir + "/model.json", model).ok());
  PartScoringStage scoring;
  ConfigNode opts = ConfigNode::Map();
  opts.Set("model", ConfigNode::Scalar(dir + "/model.json"));
  ASSERT_TRUE(scoring.Configure(opts, "stages.part_scoring").ok());
  FakeContext sctx(rec, dir + "/scores", {{"features", {dir + "/features"}}});
  ShardSummary s = scoring.Run(sctx, ShardId{{0}, 0, 2});
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(s.items_ok, 2) << (s.item_errors.empty() ? "" : s.item_errors[0]);

  FeaturesExrSource source;
  FeaturePyramid a, b;
  ASSERT_TRUE(source.Load({dir + "/features"}, 0, 0, &a).ok());
  ASSERT_TRUE(source.Load({dir + "/features"}, 0, 1, &b).ok());
  const TemplateScorer scorer(model);
  ScoreMaps m0, m1;
  ASSERT_TRUE(ReadScoreMapsExr(dir + "/scores/" + PartScoringFileName(0), &m0).ok());
  ASSERT_TRUE(ReadScoreMapsExr(dir + "/scores/" + PartScoringFileName(1), &m1).ok());
  EXPECT_TRUE(SameBytes(m0, scorer.Score(a, 1))) << "a full pyramid: today's scores";
  const ScoreMaps ref = scorer.Score(a, 1);  // same features: group 1 is group 0 with a guide
  int64_t ninf = 0;
  for (size_t l = 0; l < m1.levels.size(); ++l) {
    for (size_t m = 0; m < m1.levels[l].maps.size(); ++m) {
      for (int r = 0; r < m1.levels[l].rows; ++r) {
        for (int c = 0; c < m1.levels[l].cols; ++c) {
          const float v = m1.levels[l].maps[m].at<float>(r, c);
          if (b.levels[l].eval[static_cast<size_t>(r) * m1.levels[l].cols + c]) {
            const float want = ref.levels[l].maps[m].at<float>(r, c);
            ASSERT_NEAR(v, want, 1e-5 * std::max(1.0f, std::abs(want)));
          } else {
            ASSERT_TRUE(std::isinf(v) && v < 0);
            ++ninf;
          }
        }
      }
    }
  }
  EXPECT_GT(ninf, 0);

  // pose3dps over both: depth 2 m at the features' image size.
  fs::create_directories(dir + "/depth");
  for (int g = 0; g < 2; ++g) {
    ExrImage img;
    img.width = 160;
    img.height = 120;
    img.channels.push_back({"depth.Z", PixelType::kFloat, cv::Mat(120, 160, CV_32FC1, cv::Scalar(2.0f))});
    ASSERT_TRUE(WriteExr(dir + "/depth/" + PartScoringFileName(g), img).ok());
  }
  Pose3dpsStage pose;
  opts.Set("threshold", ConfigNode::Scalar("-1000"));
  ASSERT_TRUE(pose.Configure(opts, "stages.pose3dps").ok());
  FakeContext pctx(rec, dir + "/pose", {{"part_scoring", {dir + "/scores"}}, {"depth_decode", {dir + "/depth"}}});
  s = pose.Run(pctx, ShardId{{0}, 0, 2});
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.items_ok, 2) << (s.item_errors.empty() ? "" : s.item_errors[0]);
  std::ifstream in(dir + "/pose/frame_000001.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_FALSE(j["candidates"].empty());
  for (const auto& cand : j["candidates"]) EXPECT_TRUE(std::isfinite(cand["score"].get<double>())) << cand.dump();
}

}  // namespace
}  // namespace orpose
