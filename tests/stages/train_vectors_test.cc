// The SVM's feature vectors (stages/train/weight_layout.h, examples.h): the
// model's score of every configuration 3DPS finds equals w . Phi of the
// vector training builds for it, for 2D and 3D pairwise types; the layout's
// weights round-trip through the model; the latent step equals brute force.
#include <random>

#include <gtest/gtest.h>

#include "stages/pose3dps/synthetic_model.h"
#include "stages/train/examples.h"
#include "stages/train/mining.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {
namespace {

LoadedFrame MakeFrame() {
  LoadedFrame f;
  f.bgr = cv::Mat(120, 160, CV_8UC3);
  f.depth_m = cv::Mat(120, 160, CV_32FC1);
  std::mt19937 rng(5);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      f.bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(rng() % 256, (x * 7) % 256, (y * 5) % 256);
      f.depth_m.at<float>(y, x) = x > 70 && x < 100 && y > 30 ? 1.8f : 2.5f + 0.005f * y;
    }
  }
  f.cam = {140, 140, 79.5, 59.5, 0};
  return f;
}

Pose3dpsModel RandomModel(PairwiseType type, int dims) {
  SyntheticModelSpec spec;
  spec.pairwise = type;
  spec.feature_dims = dims;
  spec.mixtures = 2;
  spec.filter_rows = spec.filter_cols = 3;
  Pose3dpsModel m = MakeSyntheticModel(spec);
  m.descriptors = {"ihog"};
  std::mt19937 rng(9);
  std::normal_distribution<float> n01(0, 0.3f);
  for (PartModel& p : m.parts) {
    for (MixtureModel& mix : p.mixtures) {
      for (float& w : mix.filter) w = n01(rng);
    }
  }
  return m;
}

TEST(TrainVectors, ModelScoreOfEveryCandidateEqualsWeightsDotFeatures) {
  const LoadedFrame frame = MakeFrame();
  features::FeatureOptions fo;
  fo.descriptors = {"ihog"};
  fo.filter_cells = 3;
  for (PairwiseType type : {PairwiseType::kPsi2D, PairwiseType::kPsi3D4, PairwiseType::kPsi3D2}) {
    const Pose3dpsModel model = RandomModel(type, 32);
    const WeightLayout layout(model);
    const std::vector<double> v = layout.FromModel(model);
    Pose3dpsModel back = model;
    layout.ToModel(v, &back);
    EXPECT_NEAR(back.parts[3].mixtures[1].deformation[1], model.parts[3].mixtures[1].deformation[1], 1e-12);
    EXPECT_EQ(back.parts[2].mixtures[0].filter, model.parts[2].mixtures[0].filter);

    FeaturePyramid pyramid;
    ASSERT_TRUE(FramePyramid(frame, fo, &pyramid).ok());
    MiningOptions mo;
    mo.infer.detection.threshold = -1e9;
    mo.infer.detection.max_candidates = 50;
    mo.infer.detection.nms_overlap = 1.0;  // no suppression: many configurations
    mo.keep = 50;
    std::vector<MinedNegative> found;
    ASSERT_TRUE(MineFrame(TemplateScorer(model, kDefaultScoringMethod), model, layout, frame, fo, 1, mo, &found).ok());
    ASSERT_GE(found.size(), 3u) << PairwiseTypeName(type);
    for (const MinedNegative& n : found) {
      EXPECT_NEAR(n.features.Dot(v), n.score, 1e-3 * std::max(1.0, std::abs(n.score))) << PairwiseTypeName(type);
    }
  }
}

TEST(TrainVectors, BestMixturesIsTheBruteForceArgmax) {
  for (PairwiseType type : {PairwiseType::kPsi2D, PairwiseType::kPsi3D4}) {
    SyntheticModelSpec spec;
    spec.pairwise = type;
    spec.parts = 4;
    spec.mixtures = 3;
    spec.feature_dims = 4;
    spec.filter_rows = spec.filter_cols = 1;
    const Pose3dpsModel model = MakeSyntheticModel(spec);
    const WeightLayout layout(model);
    const std::vector<double> v = layout.FromModel(model);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    PositiveExample pos;
    for (int j = 0; j < model.num_parts(); ++j) {
      pos.row.push_back(static_cast<int>(rng() % 10));
      pos.col.push_back(static_cast<int>(rng() % 10));
      pos.x.push_back(u(rng));
      pos.y.push_back(u(rng));
      pos.z.push_back(2 + u(rng));
      for (int d = 0; d < 4; ++d) pos.patches.push_back(static_cast<float>(u(rng)));
    }
    double best = -1e300;
    std::vector<int> arg;
    std::vector<int> labels(model.num_parts(), 0);
    for (int code = 0; code < 81; ++code) {
      for (int j = 0, c = code; j < 4; ++j, c /= 3) labels[j] = c % 3;
      const double s = PositiveFeatures(model, layout, pos, labels).Dot(v);
      if (s > best) {
        best = s;
        arg = labels;
      }
    }
    double score = 0;
    EXPECT_EQ(BestMixtures(model, pos, &score), arg);
    EXPECT_NEAR(score, best, 1e-6);  // the vectors hold float features
  }
}

}  // namespace
}  // namespace orpose::train
