// Multi-view fusion (§6.2.4.1) on constructed skeleton sets: merging,
// refusing at 31 cm, never within a view, closest pair first, shoulder
// association, side votes and ties; the candidates reader against pose3dps's
// writer; the 3D skeletons file against `orpose eval 3d`'s reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "io/atomic_file.h"
#include "stages/eval/skeletons3d_io.h"
#include "stages/fusion/candidates_reader.h"
#include "stages/fusion/fusion.h"
#include "stages/fusion/skeletons_json.h"
#include "stages/pose3dps/candidates_json.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::fusion {
namespace {

// An upright person facing +y at (x, y): its left is -x... the person's own
// left is at +x here; what matters is that the two sides are 0.4 m apart.
Joints3 Person(double x, double y) {
  Joints3 j;
  const double z = 1.0;
  j[kHead] = {x, y, z + 0.65};
  j[kNeck] = {x, y, z + 0.50};
  j[kLeftShoulder] = {x + 0.20, y, z + 0.45};
  j[kRightShoulder] = {x - 0.20, y, z + 0.45};
  j[kLeftHip] = {x + 0.15, y, z + 0.0};
  j[kRightHip] = {x - 0.15, y, z + 0.0};
  j[kLeftElbow] = {x + 0.25, y + 0.1, z + 0.20};
  j[kRightElbow] = {x - 0.25, y + 0.1, z + 0.20};
  j[kLeftWrist] = {x + 0.20, y + 0.35, z + 0.15};
  j[kRightWrist] = {x - 0.20, y + 0.35, z + 0.15};
  return j;
}

ViewSkeleton Det(int view, const Joints3& j, double score = 1, int candidate = 0) {
  ViewSkeleton s;
  s.view = view;
  s.camera = "cam" + std::to_string(view + 1);
  s.candidate = candidate;
  s.score = score;
  s.level = 2;
  s.scale = 0.6;
  s.room = j;
  return s;
}

Joints3 Shift(Joints3 j, const Eigen::Vector3d& d) {
  for (auto& p : j) p += d;
  return j;
}

TEST(FusionMerge, MergesOnePersonAcrossViewsAndKeepsAnotherApart) {
  const Joints3 a = Person(0, 0), b = Person(1.2, 0);
  std::vector<ViewSkeleton> in = {Det(0, Shift(a, {0.03, 0, 0}), 2.0), Det(1, Shift(a, {-0.03, 0.02, 0}), 1.0),
                                  Det(2, Shift(a, {0, -0.02, 0.01}), 1.5), Det(0, b, 0.5, 1),
                                  Det(1, Shift(b, {0.05, 0, 0}), 0.7, 1)};
  FusionStats st;
  const std::vector<FusedSkeleton> out = FuseSkeletons(in, {}, &st);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(st.merges, 3);
  EXPECT_EQ(out[0].num_views(), 3);  // score 2.0 (max) first
  EXPECT_DOUBLE_EQ(out[0].score, 2.0);
  EXPECT_EQ(out[1].num_views(), 2);
  EXPECT_EQ(out[0].support[0].view, 0);
  EXPECT_EQ(out[0].support[2].view, 2);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_LT((out[0].room[j] - (a[j] + Eigen::Vector3d(0, 0, 0.01 / 3))).norm(), 1e-9) << kJointNames[j];
    EXPECT_LT((out[1].room[j] - (b[j] + Eigen::Vector3d(0.025, 0, 0))).norm(), 1e-9) << kJointNames[j];
  }
  for (const Support& s : out[0].support) EXPECT_FALSE(s.flipped);
}

TEST(FusionMerge, HeadAndNeckMustBothBeWithin30cm) {
  const Joints3 a = Person(0, 0);
  for (double d : {0.29, 0.31}) {
    // The head alone moved by d (neck equal)...
    Joints3 b = a;
    b[kHead].x() += d;
    EXPECT_EQ(FuseSkeletons({Det(0, a), Det(1, b)}, {}).size(), d < 0.30 ? 1u : 2u) << "head " << d;
    // ...the neck alone...
    b = a;
    b[kNeck].y() += d;
    EXPECT_EQ(FuseSkeletons({Det(0, a), Det(1, b)}, {}).size(), d < 0.30 ? 1u : 2u) << "neck " << d;
    // ...the whole skeleton.
    EXPECT_EQ(FuseSkeletons({Det(0, a), Det(1, Shift(a, {0, 0, d}))}, {}).size(), d < 0.30 ? 1u : 2u)
        << "all " << d;
  }
  // T_s is an option.
  FusionOptions o;
  o.merge_distance_m = 0.35;
  EXPECT_EQ(FuseSkeletons({Det(0, a), Det(1, Shift(a, {0.31, 0, 0}))}, o).size(), 1u);
}

TEST(FusionMerge, NeverMergesTwoSkeletonsOfOneView) {
  const Joints3 a = Person(0, 0);
  EXPECT_EQ(FuseSkeletons({Det(0, a, 1, 0), Det(0, Shift(a, {0.05, 0, 0}), 1, 1)}, {}).size(), 2u);
  // Nor two clusters that share a view: view 0's two detections each take
  // one of views 1 and 2 at most, never both into one person.
  const std::vector<FusedSkeleton> out =
      FuseSkeletons({Det(0, a, 1, 0), Det(0, Shift(a, {0.10, 0, 0}), 1, 1), Det(1, Shift(a, {0.01, 0, 0}))}, {});
  ASSERT_EQ(out.size(), 2u);
  for (const FusedSkeleton& f : out) {
    std::set<int> views;
    for (const Support& s : f.support) EXPECT_TRUE(views.insert(s.view).second);
  }
}

TEST(FusionMerge, ClosestPairMergesFirst) {
  const Joints3 a = Person(0, 0);
  // Views 1 and 2 each offer two candidates near a; the closest of each joins.
  const std::vector<FusedSkeleton> out =
      FuseSkeletons({Det(0, a), Det(1, Shift(a, {0.20, 0, 0}), 1, 0), Det(1, Shift(a, {0.05, 0, 0}), 1, 1),
                     Det(2, Shift(a, {-0.25, 0, 0}), 1, 0), Det(2, Shift(a, {0, 0.04, 0}), 1, 1)},
                    {});
  ASSERT_EQ(out.size(), 3u);
  int found = 0;
  for (const FusedSkeleton& f : out) {
    if (f.num_views() != 3) continue;
    ++found;
    EXPECT_EQ(f.support[1].candidate, 1);
    EXPECT_EQ(f.support[2].candidate, 1);
  }
  EXPECT_EQ(found, 1);
}

TEST(FusionMerge, ShouldersAssociateSwappedSideLabels) {
  const Joints3 a = Person(0, 0);
  // View 1 labelled the person's sides the other way round (a mirror
  // confusion); the more confident view 0 decides the tie.
  const std::vector<FusedSkeleton> out = FuseSkeletons({Det(0, a, 2.0), Det(1, MirrorLabels(a), 1.0)}, {});
  ASSERT_EQ(out.size(), 1u);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LT((out[0].room[j] - a[j]).norm(), 1e-12) << kJointNames[j];
  EXPECT_FALSE(out[0].support[0].flipped);
  EXPECT_TRUE(out[0].support[1].flipped);
  EXPECT_TRUE(SidesSwapped(a, MirrorLabels(a)));
  EXPECT_FALSE(SidesSwapped(a, Shift(a, {0.1, 0, 0})));
  // Without shoulders the next pair (hips) decides.
  Joints3 b = MirrorLabels(a), c = a;
  b[kLeftShoulder] = b[kRightShoulder] = Eigen::Vector3d::Constant(kMissing);
  EXPECT_TRUE(SidesSwapped(c, b));
}

TEST(FusionMerge, SideLabelsByMajorityVote) {
  const Joints3 a = Person(0, 0);
  // The first (reference) view is the odd one out: views 1 and 2 outvote it
  // although it is the most confident.
  const std::vector<FusedSkeleton> out =
      FuseSkeletons({Det(0, MirrorLabels(a), 5.0), Det(1, a, 1.0), Det(2, Shift(a, {0.02, 0, 0}), 1.0)}, {});
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].num_views(), 3);
  EXPECT_TRUE(out[0].support[0].flipped);
  EXPECT_FALSE(out[0].support[1].flipped);
  EXPECT_FALSE(out[0].support[2].flipped);
  EXPECT_LT((out[0].room[kLeftWrist] - (a[kLeftWrist] + Eigen::Vector3d(0.02 / 3, 0, 0))).norm(), 1e-12);
}

TEST(FusionMerge, TwoViewTieGoesToTheMostConfident) {
  const Joints3 a = Person(0, 0);
  FusionStats st;
  // The mirrored view is the more confident: its labels win.
  std::vector<FusedSkeleton> out = FuseSkeletons({Det(0, a, 1.0), Det(1, MirrorLabels(a), 3.0)}, {}, &st);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(st.ties, 1);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LT((out[0].room[j] - MirrorLabels(a)[j]).norm(), 1e-12);
  EXPECT_TRUE(out[0].support[0].flipped);
  EXPECT_FALSE(out[0].support[1].flipped);
  // Equal scores: the lower view decides.
  out = FuseSkeletons({Det(0, a, 1.0), Det(1, MirrorLabels(a), 1.0)}, {});
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LT((out[0].room[j] - a[j]).norm(), 1e-12);
}

TEST(FusionMerge, MissingJointsAndUnverifiableSkeletons) {
  const Joints3 a = Person(0, 0);
  Joints3 b = a, c = a;
  b[kLeftWrist] = Eigen::Vector3d::Constant(kMissing);  // no depth there
  c[kHead] = Eigen::Vector3d::Constant(kMissing);       // cannot be verified
  std::vector<FusedSkeleton> out = FuseSkeletons({Det(0, a), Det(1, Shift(b, {0.02, 0, 0})), Det(2, c)}, {});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].num_views(), 2);
  EXPECT_LT((out[0].room[kLeftWrist] - a[kLeftWrist]).norm(), 1e-12);  // the one member that has it
  EXPECT_FALSE(Has(out[1].room, kHead));
  // Score options and per-view selection.
  FusionOptions o;
  o.score = "sum";
  out = FuseSkeletons({Det(0, a, 1.0), Det(1, a, 2.0)}, o);
  EXPECT_DOUBLE_EQ(out[0].score, 3.0);
  o.score = "mean";
  o.max_per_view = 1;
  out = FuseSkeletons({Det(0, a, 1.0), Det(1, a, 2.0), Det(1, Shift(a, {0.01, 0, 0}), 0.5, 1)}, o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].score, 1.5);
  o.min_score = 1.5;
  EXPECT_EQ(FuseSkeletons({Det(0, a, 1.0), Det(1, a, 2.0)}, o)[0].num_views(), 1);
}

TEST(FusionIo, ReadsWhatPose3dpsWrites) {
  SkeletonCandidate c;
  c.score = 1.25;
  c.level = 3;
  c.scale = 0.57;
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kRightWrist) continue;  // a model without this joint writes null
    JointCandidate jc;
    jc.part = j;
    jc.joint = kJointNames[j];
    jc.mixture = 1;
    jc.u = 10 + j;
    jc.v = 20;
    if (j != kLeftWrist) {  // no depth: room null
      jc.depth = DepthKind::kMeasured;
      jc.p_cam = {0.1 * j, 0.2, 2.0};
      jc.p_room = {0.1 * j, 1.0, 1.5};
    }
    c.joints.push_back(jc);
  }
  const std::string text = CandidatesToJson({"cam2", 12, "000012", "hash", "psi3d_4"}, {c});
  CandidatesFile f;
  Status st = ParseCandidatesJson(text, "x.json", 1, &f);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(f.camera, "cam2");
  EXPECT_EQ(f.group, 12);
  ASSERT_EQ(f.skeletons.size(), 1u);
  const ViewSkeleton& s = f.skeletons[0];
  EXPECT_EQ(s.view, 1);
  EXPECT_DOUBLE_EQ(s.score, 1.25);
  EXPECT_EQ(s.level, 3);
  EXPECT_DOUBLE_EQ(s.scale, 0.57);
  EXPECT_LT((s.room[kNeck] - Eigen::Vector3d(0.1, 1.0, 1.5)).norm(), 1e-12);
  EXPECT_FALSE(Has(s.room, kLeftWrist));
  EXPECT_FALSE(Has(s.room, kRightWrist));
  // Errors name the file and the field.
  st = ParseCandidatesJson("{\"format\": \"other\"}", "x.json", 0, &f);
  EXPECT_NE(st.message().find("'x.json': field 'format'"), std::string::npos) << st.message();
  std::string bad = text;
  bad.replace(bad.find("\"score\": 1.25"), 13, "\"score\": \"hi\"");
  st = ParseCandidatesJson(bad, "x.json", 0, &f);
  EXPECT_NE(st.message().find("candidates[0].score"), std::string::npos) << st.message();
}

TEST(FusionIo, SkeletonsFileRoundTripsAndEvaluates) {
  SkeletonsFrame f;
  f.stage = "fusion";
  f.recording = "demo_day1";
  f.group = 2;
  f.frame = "10010000017_10020000017_10030000017";
  f.reference_camera = "cam1";
  f.reference_to_room.translation() = Eigen::Vector3d(1, 2, 3);
  f.reference_to_room.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  FusedSkeleton s;
  s.room = Person(0.5, 0.5);
  s.room[kRightHip] = Eigen::Vector3d::Constant(kMissing);
  s.score = 0.75;
  s.support = {{0, "cam1", 3, 0.75, 2, 0.6, false}, {2, "cam3", 0, 0.5, 1, 0.8, true}};
  f.skeletons = {s};
  f.extra = {{{"energy", {{"after", 1.0}}}}};
  const std::string text = SkeletonsFrameToJson(f);
  EXPECT_EQ(text.find('\n'), text.size() - 1);  // one line: frames concatenate into JSON Lines
  SkeletonsFrame back;
  Status st = ParseSkeletonsFrame(text, "f.json", &back);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(back.skeletons.size(), 1u);
  EXPECT_EQ(back.frame, f.frame);
  EXPECT_EQ(back.group, 2);
  EXPECT_TRUE(back.reference_to_room.isApprox(f.reference_to_room));
  EXPECT_EQ(back.skeletons[0].num_views(), 2);
  EXPECT_TRUE(back.skeletons[0].support[1].flipped);
  EXPECT_EQ(back.skeletons[0].support[1].camera, "cam3");
  EXPECT_FALSE(Has(back.skeletons[0].room, kRightHip));
  EXPECT_LT((back.skeletons[0].room[kHead] - s.room[kHead]).norm(), 1e-12);
  EXPECT_EQ(back.extra[0]["energy"]["after"], 1.0);

  // `orpose eval 3d` reads it: keypoints in the reference camera's frame.
  const std::string dir = testing_stages::FreshDir("skel");
  ASSERT_TRUE(WriteFileAtomic(dir + "/dt.jsonl", text + text).ok());
  eval::EvalGroundTruth gt;
  gt.frames = {f.frame};
  std::vector<eval::Detection3D> dt;
  st = eval::ReadDetections3D(dir + "/dt.jsonl", gt, &dt);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(dt.size(), 2u);
  EXPECT_EQ(dt[0].views, 2);
  EXPECT_DOUBLE_EQ(dt[0].score, 0.75);
  EXPECT_TRUE(dt[0].pose[kHead].present);
  EXPECT_FALSE(dt[0].pose[kRightHip].present);
  EXPECT_LT((f.reference_to_room * dt[0].pose[kHead].p - s.room[kHead]).norm(), 1e-9);
}

}  // namespace
}  // namespace orpose::fusion
