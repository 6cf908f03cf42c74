// The RF prior's features (stages/rf_prior/prior_features.h, §6.2.3) on a
// hand-made skeleton: positions, all pairwise displacements, the score, the
// present flags, the missing-joint encoding and the auto-context column; the
// left/right flip (mirrored and swapped); the training set's flipped copies.
#include <gtest/gtest.h>

#include <set>

#include <Eigen/Geometry>

#include "io/joints.h"
#include "stages/rf_prior/constructed_skeletons.h"
#include "stages/rf_prior/prior_features.h"
#include "stages/rf_prior/prior_forest.h"
#include "stages/rf_prior/train_prior.h"

namespace orpose::rfprior {
namespace {

// Joint j at (j, 10 j, 100 j) / 100 m: every coordinate tells its joint.
PriorSkeleton HandMade() {
  PriorSkeleton s;
  for (int j = 0; j < kNumJoints; ++j) s.room[j] = Eigen::Vector3d(0.01 * j, 0.1 * j, 1.0 * j);
  s.score = 1.25;
  return s;
}

TEST(RfPriorFeatures, LayoutSizesAndNames) {
  EXPECT_EQ(kNumJointPairs, 45);
  EXPECT_EQ(kNumBaseFeatures, 30 + 135 + 1 + 10);
  EXPECT_EQ(NumFeatures(1), 176);
  EXPECT_EQ(NumFeatures(2), 177);
  EXPECT_EQ(NumFeatures(4), 177);
  const std::vector<std::string> n1 = FeatureNames(1), n2 = FeatureNames(2);
  ASSERT_EQ(n1.size(), 176u);
  ASSERT_EQ(n2.size(), 177u);
  EXPECT_EQ(std::set<std::string>(n2.begin(), n2.end()).size(), 177u) << "names are unique";
  EXPECT_EQ(n1[0], "head.x");
  EXPECT_EQ(n1[29], "right_wrist.z");
  EXPECT_EQ(n1[30], "disp.head-neck.x");
  EXPECT_EQ(n1[kDisplacementOffset + 3 * PairIndex(8, 9) + 2], "disp.left_wrist-right_wrist.z");
  EXPECT_EQ(n1[kScoreIndex], "score");
  EXPECT_EQ(n1[kPresentOffset], "present.head");
  EXPECT_EQ(n1[kPresentOffset + 9], "present.right_wrist");
  EXPECT_EQ(n2[kContextIndex], "context");
  // Pairs in lexicographic order, each once.
  int k = 0;
  for (int a = 0; a < kNumJoints; ++a) {
    for (int b = a + 1; b < kNumJoints; ++b) EXPECT_EQ(PairIndex(a, b), k++);
  }
}

TEST(RfPriorFeatures, PositionsDisplacementsScoreAndFlags) {
  const PriorSkeleton s = HandMade();
  std::vector<float> f(kNumBaseFeatures);
  BaseFeatures(s, f.data());
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_FLOAT_EQ(f[3 * j + 0], 0.01f * j);
    EXPECT_FLOAT_EQ(f[3 * j + 1], 0.1f * j);
    EXPECT_FLOAT_EQ(f[3 * j + 2], 1.0f * j);
    EXPECT_EQ(f[kPresentOffset + j], 1.0f);
  }
  for (int a = 0; a < kNumJoints; ++a) {
    for (int b = a + 1; b < kNumJoints; ++b) {
      const int at = kDisplacementOffset + 3 * PairIndex(a, b);
      EXPECT_NEAR(f[at + 0], 0.01 * (b - a), 1e-6) << a << "," << b;  // p_b - p_a
      EXPECT_NEAR(f[at + 1], 0.1 * (b - a), 1e-6);
      EXPECT_NEAR(f[at + 2], 1.0 * (b - a), 1e-5);
    }
  }
  EXPECT_FLOAT_EQ(f[kScoreIndex], 1.25f);
}

TEST(RfPriorFeatures, MissingJointIsSentinelAndFlag) {
  PriorSkeleton s = HandMade();
  s.room[kLeftElbow] = Eigen::Vector3d::Constant(fusion::kMissing);
  std::vector<float> f(kNumBaseFeatures);
  BaseFeatures(s, f.data());
  for (int c = 0; c < 3; ++c) EXPECT_EQ(f[3 * kLeftElbow + c], kMissingFeature);
  EXPECT_EQ(f[kPresentOffset + kLeftElbow], 0.0f);
  EXPECT_EQ(f[kPresentOffset + kRightElbow], 1.0f);
  int missing = 0;
  for (int a = 0; a < kNumJoints; ++a) {
    for (int b = a + 1; b < kNumJoints; ++b) {
      const int at = kDisplacementOffset + 3 * PairIndex(a, b);
      const bool involves = a == kLeftElbow || b == kLeftElbow;
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(f[at + c] == kMissingFeature, involves) << a << "," << b;
        missing += f[at + c] == kMissingFeature;
      }
    }
  }
  EXPECT_EQ(missing, 27);  // 9 pairs x 3
  // The sentinel lies below anything a room can hold.
  for (float v : f) EXPECT_TRUE(v == kMissingFeature || v > -20) << v;
}

TEST(RfPriorFeatures, FlipMirrorsAndSwapsLeftRight) {
  const PriorSkeleton s = HandMade();
  const PriorSkeleton f = FlipSkeleton(s, MirrorAxis::kY);
  EXPECT_EQ(f.score, s.score);
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d& src = s.room[MirrorJoint(j)];
    EXPECT_EQ(f.room[j], Eigen::Vector3d(src.x(), -src.y(), src.z())) << kJointNames[j];
  }
  EXPECT_EQ(f.room[kHead], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(f.room[kLeftShoulder], Eigen::Vector3d(0.01 * 3, -0.1 * 3, 3));  // was right_shoulder (3)
  EXPECT_EQ(f.room[kRightWrist], Eigen::Vector3d(0.01 * 8, -0.1 * 8, 8));    // was left_wrist (8)
  // An involution.
  const PriorSkeleton back = FlipSkeleton(f, MirrorAxis::kY);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(back.room[j], s.room[j]);
  // x mirror, and labels only.
  const PriorSkeleton fx = FlipSkeleton(s, MirrorAxis::kX);
  EXPECT_EQ(fx.room[kLeftHip], Eigen::Vector3d(-0.01 * 5, 0.1 * 5, 5));
  const PriorSkeleton fn = FlipSkeleton(s, MirrorAxis::kNone);
  EXPECT_EQ(fn.room[kLeftHip], s.room[kRightHip]);
  EXPECT_EQ(fn.room[kNeck], s.room[kNeck]);
  // A missing joint moves with its label.
  PriorSkeleton m = s;
  m.room[kLeftWrist] = Eigen::Vector3d::Constant(fusion::kMissing);
  const PriorSkeleton fm = FlipSkeleton(m, MirrorAxis::kY);
  EXPECT_FALSE(fusion::Has(fm.room, kRightWrist));
  EXPECT_TRUE(fusion::Has(fm.room, kLeftWrist));
  // A mirrored upright person is an upright person: same part lengths, head on top.
  const PriorSkeleton up = UprightSkeleton({0.4, 0.9}, -1.2);
  const PriorSkeleton upf = FlipSkeleton(up, MirrorAxis::kY);
  for (const auto& [a, b] : kSkeletonEdges) {
    EXPECT_NEAR((up.room[a] - up.room[b]).norm(), (upf.room[a] - upf.room[b]).norm(), 1e-12);
  }
  // The person's own left stays on its left: (left - right) x forward keeps its sign.
  auto handedness = [](const PriorSkeleton& p) {
    const Eigen::Vector3d lr = p.room[kLeftShoulder] - p.room[kRightShoulder];
    const Eigen::Vector3d fwd = p.room[kLeftWrist] + p.room[kRightWrist] - p.room[kLeftShoulder] - p.room[kRightShoulder];
    return fwd.cross(lr).z();
  };
  EXPECT_GT(handedness(up), 0);
  EXPECT_GT(handedness(upf), 0);
  EXPECT_LT(handedness(FlipSkeleton(up, MirrorAxis::kNone)), 0) << "labels swapped alone make a mirror person";
}

TEST(RfPriorFeatures, TrainingSetHasFlippedCopiesWithTheSameLabelAndBlock) {
  CandidateSet set;
  for (int i = 0; i < 3; ++i) {
    LabelledCandidate c;
    c.skeleton = UprightSkeleton({0.5 * i, 1.0}, 0.3 * i);
    c.skeleton.score = i;
    c.valid = i != 1;
    c.block = 10 + i;
    set.candidates.push_back(c);
  }
  const PriorTrainingData plain = MakeTrainingData(set, false, MirrorAxis::kY);
  const PriorTrainingData aug = MakeTrainingData(set, true, MirrorAxis::kY);
  ASSERT_EQ(plain.size(), 3);
  ASSERT_EQ(aug.size(), 6);
  EXPECT_EQ(aug.positives(), 4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(aug.labels[2 * i], set.candidates[i].valid);
    EXPECT_EQ(aug.labels[2 * i + 1], set.candidates[i].valid);
    EXPECT_EQ(aug.blocks[2 * i + 1], 10 + i);
    std::vector<float> want(kNumBaseFeatures);
    BaseFeatures(FlipSkeleton(set.candidates[i].skeleton, MirrorAxis::kY), want.data());
    for (int k = 0; k < kNumBaseFeatures; ++k) EXPECT_EQ(aug.features.at<float>(2 * i + 1, k), want[k]);
    for (int k = 0; k < kNumBaseFeatures; ++k) EXPECT_EQ(aug.features.at<float>(2 * i, k), plain.features.at<float>(i, k));
  }
}

TEST(RfPriorFeatures, AutoContextLayerReadsThePreviousLayersConfidence) {
  PriorTrainingData data;
  int block = 0;
  for (const ConstructedSample& c : ConstructedSkeletons(400, 3)) AppendSample(c.skeleton, c.valid, block++, &data);
  ForestParams fp;
  fp.trees = 10;
  fp.max_depth = 6;
  AutoContextParams ac;
  ac.layers = 3;
  std::vector<Forest> layers;
  std::vector<std::vector<double>> conf;
  ASSERT_TRUE(TrainAutoContext(data, fp, ac, &layers, &conf).ok());
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_EQ(layers[0]->getVarCount(), NumFeatures(1));
  EXPECT_EQ(layers[1]->getVarCount(), NumFeatures(2));
  EXPECT_EQ(layers[2]->getVarCount(), NumFeatures(3));
  const PriorSkeleton s = UprightSkeleton({0.2, -0.9}, 1.4);
  const std::vector<double> p = PredictSkeleton(layers, s);
  ASSERT_EQ(p.size(), 3u);
  // Layer k's input is the base features followed by layer k-1's output.
  cv::Mat x(1, NumFeatures(2), CV_32F);
  BaseFeatures(s, x.ptr<float>(0));
  EXPECT_DOUBLE_EQ(PredictForest(layers[0], x.colRange(0, kNumBaseFeatures).clone())[0], p[0]);
  x.at<float>(0, kContextIndex) = static_cast<float>(p[0]);
  EXPECT_DOUBLE_EQ(PredictForest(layers[1], x)[0], p[1]);
  x.at<float>(0, kContextIndex) = static_cast<float>(p[1]);
  EXPECT_DOUBLE_EQ(PredictForest(layers[2], x)[0], p[2]);
  for (double v : p) EXPECT_TRUE(v >= 0 && v <= 1) << v;
  // In-sample context: what layer k+1 trained on is layer k's prediction on the training set.
  ASSERT_EQ(conf.size(), 400u);
  const std::vector<std::vector<double>> again = PredictLayers(layers, data.features);
  for (int i = 0; i < 400; ++i) {
    ASSERT_EQ(conf[i].size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(conf[i][k], again[i][k]);
  }
}

}  // namespace
}  // namespace orpose::rfprior
