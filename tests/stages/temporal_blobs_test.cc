// The blobs of the temporal stage (stages/temporal/blobs.h, the §4.2.1
// analogue): greedy weighted clustering of candidate joints per part and
// frame, and Conf = vote / largest vote of the same part in the same frame.
#include "stages/temporal/blobs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace orpose::temporal {
namespace {

using Vec = Eigen::Vector3d;

SkeletonObservation Obs(double score, std::initializer_list<std::pair<int, Vec>> joints) {
  SkeletonObservation s;
  s.score = score;
  for (const auto& [j, p] : joints) s.room[j] = p;
  return s;
}

double Sigmoid(double x) { return 1 / (1 + std::exp(-x)); }

TEST(TemporalBlobs, VoteWeightIsTheLogisticOfTheScore) {
  BlobOptions o;
  EXPECT_DOUBLE_EQ(VoteWeight(0, o), 0.5);
  EXPECT_NEAR(VoteWeight(1, o), Sigmoid(2), 1e-15);
  EXPECT_NEAR(VoteWeight(-1, o), Sigmoid(-2), 1e-15);
  EXPECT_EQ(VoteWeight(-1e6, o), 0.0);  // no overflow on either tail
  EXPECT_EQ(VoteWeight(1e6, o), 1.0);
  o.score_offset = 1;
  EXPECT_NEAR(VoteWeight(0, o), Sigmoid(1), 1e-15);
}

TEST(TemporalBlobs, ClustersAndNormalisesPerPartAndFrame) {
  const BlobOptions o;  // radius 0.1, w = σ(2 score)
  std::vector<std::vector<SkeletonObservation>> frames(3);
  frames[0] = {Obs(1, {{kNeck, Vec(0, 0, 0)}, {kHead, Vec(0, 0, 0.2)}}),
               Obs(0, {{kNeck, Vec(0.05, 0, 0)}}),           // joins the first neck
               Obs(0, {{kNeck, Vec(1, 0, 0)}, {kHead, Vec(1, 0, 0.2)}}),
               Obs(-2e9, {{kNeck, Vec(0.01, 0, 0)}})};       // below min_score: no vote
  // frame 1: nothing; frame 2: one candidate, its blobs have Conf 1.
  frames[2] = {Obs(-3, {{kLeftWrist, Vec(0.3, 0.2, 1)}})};
  const auto blobs = MakeBlobs(frames, o);
  ASSERT_EQ(blobs.size(), 3u * kNumJoints);

  const double w1 = Sigmoid(2), w0 = 0.5;
  const auto& neck = blobs[0 * kNumJoints + kNeck];
  ASSERT_EQ(neck.size(), 2u);
  EXPECT_EQ(neck[0].confidence, 1.0);  // exactly
  EXPECT_NEAR(neck[0].centroid.x(), w0 * 0.05 / (w1 + w0), 1e-15);
  EXPECT_EQ(neck[0].centroid.y(), 0.0);
  EXPECT_NEAR(neck[1].confidence, w0 / (w1 + w0), 1e-15);
  EXPECT_TRUE(neck[1].centroid.isApprox(Vec(1, 0, 0)));

  const auto& head = blobs[0 * kNumJoints + kHead];
  ASSERT_EQ(head.size(), 2u);
  EXPECT_EQ(head[0].confidence, 1.0);
  EXPECT_TRUE(head[0].centroid.isApprox(Vec(0, 0, 0.2)));
  EXPECT_NEAR(head[1].confidence, w0 / w1, 1e-15);
  EXPECT_TRUE(blobs[0 * kNumJoints + kLeftWrist].empty());

  for (int q = 0; q < kNumJoints; ++q) EXPECT_TRUE(blobs[1 * kNumJoints + q].empty());
  const auto& wrist = blobs[2 * kNumJoints + kLeftWrist];
  ASSERT_EQ(wrist.size(), 1u);
  EXPECT_EQ(wrist[0].confidence, 1.0);  // normalised within its own frame
  // Every non-empty part of every frame has its maximum exactly 1, all in (0, 1].
  for (const auto& part : blobs) {
    if (part.empty()) continue;
    EXPECT_EQ(part[0].confidence, 1.0);
    for (const Blob& b : part) EXPECT_TRUE(b.confidence > 0 && b.confidence <= 1);
  }
}

// Votes are taken heaviest first and the centroid follows them: a light vote
// 0.15 m from the seed joins once heavier ones have pulled the centroid over.
TEST(TemporalBlobs, CentroidFollowsTheHeavierVotesFirst) {
  BlobOptions o;
  std::vector<std::vector<SkeletonObservation>> frames(1);
  frames[0] = {Obs(0, {{kHead, Vec(0.15, 0, 0)}}), Obs(1, {{kHead, Vec(0, 0, 0)}}),
               Obs(0.99, {{kHead, Vec(0.09, 0, 0)}}), Obs(0.99, {{kHead, Vec(0.09, 0, 0)}})};
  const auto blobs = MakeBlobs(frames, o);
  const auto& head = blobs[kHead];
  ASSERT_EQ(head.size(), 1u);
  const double a = Sigmoid(2), b = Sigmoid(1.98), c = 0.5;
  EXPECT_NEAR(head[0].centroid.x(), (2 * b * 0.09 + c * 0.15) / (a + 2 * b + c), 1e-15);
  EXPECT_EQ(head[0].confidence, 1.0);
}

TEST(TemporalBlobs, OptionsCheck) {
  BlobOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why));
  o.cluster_radius_m = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("cluster_radius_m"), std::string::npos);
  o = BlobOptions();
  o.score_scale = -1;
  EXPECT_FALSE(o.Check(&why));
}

}  // namespace
}  // namespace orpose::temporal
