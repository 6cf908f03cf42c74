// The tracker of thesis chapter 4 (stages/temporal/sequence_tracker.h):
// §4.2.1 root trajectory, §4.2.2 greedy initialisation with the default
// upright model, the coarse-to-fine MRF optimisation of §4.2.3.4 on the
// synthetic walker (synthetic_sequence.h), and endpoints from detections.
#include "stages/temporal/sequence_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "stages/temporal/synthetic_sequence.h"

namespace orpose::temporal {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

std::vector<std::vector<Blob>> NoBlobs(int frames) { return std::vector<std::vector<Blob>>(frames * kNumJoints); }

// The upright model at `neck`, rotated by `facing` about z.
Pose3 Upright(const Vec& neck, double facing) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(facing, Vec::UnitZ()).toRotationMatrix();
  Pose3 p;
  for (int j = 0; j < kNumJoints; ++j) p[j] = neck + R * DefaultUprightOffsets()[j];
  return p;
}

TEST(TemporalTracker, TreeAndDefaults) {
  const auto parent = TrackerParents();
  const std::array<int, kNumJoints> want = {1, -1, 1, 1, 1, 1, 2, 3, 6, 7};
  EXPECT_EQ(parent, want);
  EXPECT_EQ(TreeOrder()[0], kNeck);
  // Re-rooted at the head: the neck hangs off the head.
  EXPECT_EQ(TrackerParents(kHead)[kNeck], kHead);
  EXPECT_EQ(TrackerParents(kHead)[kHead], -1);
  const std::vector<double> mu = DefaultMeanLengths();
  EXPECT_NEAR(mu[kHead], 0.12, 1e-12);  // MVOR's mean head-neck distance
  EXPECT_EQ(mu[kNeck], 0.0);
  EXPECT_NEAR(DefaultMeanLengths(kHead)[kNeck], 0.12, 1e-12);
  EXPECT_NEAR(mu[kLeftHip], 0.51, 0.005);
  // Measured lengths: the mean over the poses with both joints, else the default.
  Pose3 a = Upright(Vec(0, 0, 1.5), 0), b = a;
  b[kHead] = b[kNeck] + Vec(0, 0, 0.2);
  a[kLeftWrist] = Vec(NAN, NAN, NAN);
  const std::vector<double> m = MeanLengthsFromPoses({a, b});
  EXPECT_NEAR(m[kHead], 0.5 * (0.12 + 0.2), 1e-9);
  EXPECT_NEAR(m[kLeftWrist], (b[kLeftWrist] - b[kLeftElbow]).norm(), 1e-12);
  EXPECT_NEAR(MeanLengthsFromPoses({})[kLeftHip], mu[kLeftHip], 1e-12);
  // Facing: the model's +x (the person's right) onto left -> right shoulder.
  EXPECT_NEAR(FacingAngle(Upright(Vec(1, 2, 1.5), 0.7)), 0.7, 1e-12);
  EXPECT_NEAR(FacingAngle(Upright(Vec(0, 0, 1.5), -2.5)), -2.5, 1e-12);
  EXPECT_EQ(FacingAngle(MissingPose()), 0.0);
}

// §4.2.1: the root follows a moving blob inside θ, ignores a stronger blob
// 0.5 m away (another person), and carries its position when there is none.
TEST(TemporalTracker, RootTrajectoryFollowsBlobsWithinTheta) {
  const int nf = 5;
  auto blobs = NoBlobs(nf);
  auto at = [&](int f, int part) -> std::vector<Blob>& { return blobs[f * kNumJoints + part]; };
  at(1, kNeck) = {{Vec(0.5, 0, 1.5), 1.0}, {Vec(0.1, 0, 1.5), 0.6}};  // the stronger one is 0.5 m away
  at(2, kNeck) = {{Vec(0.2, 0.05, 1.5), 0.3}, {Vec(0.2, 0.3, 1.5), 0.2}};
  // frame 3: none; frame 4: one 0.45 m away: also out of θ.
  at(4, kNeck) = {{Vec(0.65, 0.05, 1.5), 1.0}};
  const auto traj = RootTrajectory(Vec(0, 0, 1.5), blobs, nf, kNeck, 0.4);
  ASSERT_EQ(traj.size(), 5u);
  EXPECT_EQ(traj[0], Vec(0, 0, 1.5));
  EXPECT_EQ(traj[1], Vec(0.1, 0, 1.5));
  EXPECT_EQ(traj[2], Vec(0.2, 0.05, 1.5));
  EXPECT_EQ(traj[3], traj[2]);
  EXPECT_EQ(traj[4], traj[2]);

  PersonEndpoints p;
  p.first = Upright(Vec(0, 0, 1.5), 0);
  p.fixed_last = false;
  const auto track = InitialTrack(p, blobs, nf, TrackerOptions());
  for (int f = 0; f < nf; ++f) EXPECT_EQ(track[f][kNeck], traj[f]) << f;
}

// §4.2.2: a part takes the best blob within its neighbourhood of the parent;
// without one it goes to the upright default, on the person's own side.
TEST(TemporalTracker, PartsFromBlobsElseTheUprightDefaultOnTheCorrectSide) {
  const int nf = 3;
  const double facing = kPi / 2;  // the person's right is +y: its left is -y
  PersonEndpoints p;
  p.first = Upright(Vec(1, 1, 1.5), facing);
  p.first[kRightElbow] = Vec::Constant(NAN);  // filled by the default model
  p.last = Upright(Vec(1.2, 1, 1.5), facing);
  p.fixed_last = true;
  auto blobs = NoBlobs(nf);
  auto at = [&](int f, int part) -> std::vector<Blob>& { return blobs[f * kNumJoints + part]; };
  at(1, kNeck) = {{Vec(1.1, 1, 1.5), 1.0}};
  at(1, kHead) = {{Vec(1.1, 1, 1.63), 1.0}};
  at(1, kLeftShoulder) = {{Vec(1.1, 1 - 0.7, 1.5), 1.0},   // 0.7 m: outside the neighbourhood
                          {Vec(1.1, 1 - 0.17, 1.46), 0.2}};  // near: taken despite the lower confidence
  const TrackerOptions o;
  const auto track = InitialTrack(p, blobs, nf, o);
  ASSERT_EQ(track.size(), 3u);
  // Given frames as given; the missing elbow from the default model.
  for (int j = 0; j < kNumJoints; ++j) {
    if (j != kRightElbow) {
      EXPECT_EQ(track[0][j], p.first[j]) << j;
    }
    EXPECT_EQ(track[2][j], p.last[j]) << j;
  }
  EXPECT_TRUE(track[0][kRightElbow].isApprox(Upright(Vec(1, 1, 1.5), facing)[kRightElbow], 1e-12));
  const Pose3& x = track[1];
  EXPECT_EQ(x[kNeck], Vec(1.1, 1, 1.5));
  EXPECT_EQ(x[kHead], Vec(1.1, 1, 1.63));
  EXPECT_EQ(x[kLeftShoulder], Vec(1.1, 1 - 0.17, 1.46));
  // No blobs: the default, rotated to the facing; left parts at -y, right at +y.
  const Pose3 model = Upright(Vec(1.1, 1, 1.5), facing);
  for (int j : {kRightShoulder, kLeftHip, kRightHip, kRightElbow, kRightWrist}) {
    EXPECT_TRUE(x[j].isApprox(model[j], 1e-12)) << kJointNames[j];
  }
  EXPECT_LT(x[kLeftWrist].y(), 1 - 0.1);
  EXPECT_GT(x[kRightWrist].y(), 1 + 0.1);
  EXPECT_LT(x[kLeftHip].y(), 1.0);
  EXPECT_NEAR(x[kLeftWrist].x(), 1.1, 1e-12);
  EXPECT_LT(x[kLeftWrist].z(), x[kLeftShoulder].z() - 0.35);  // arms down by the side
  // The left elbow and wrist hang off the chosen left shoulder blob.
  EXPECT_TRUE(x[kLeftElbow].isApprox(
      x[kLeftShoulder] + Eigen::AngleAxisd(facing, Vec::UnitZ()).toRotationMatrix() *
                             (DefaultUprightOffsets()[kLeftElbow] - DefaultUprightOffsets()[kLeftShoulder]),
      1e-12));
}

// The synthetic walker as a PersonEndpoints + noisy initial track.
struct Walker {
  SequenceMrfInput in;
  std::vector<Vec> truth;
  PersonEndpoints p;
  std::vector<Pose3> init;
};

Walker MakeWalker(int frames, uint64_t seed) {
  Walker w;
  SyntheticSequenceOptions so;
  so.num_frames = frames;
  so.seed = seed;
  so.position_noise = 0.1;
  w.in = SyntheticSequence(so, &w.truth);
  w.init.resize(frames);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < kNumJoints; ++j) w.init[f][j] = w.in.position[f * kNumJoints + j];
  w.p.first = w.init[0];
  w.p.last = w.init[frames - 1];
  w.p.fixed_last = true;
  w.p.source = "annotation";
  return w;
}

double MeanError(const std::vector<Pose3>& x, const std::vector<Vec>& truth) {
  double sum = 0;
  int n = 0;
  for (size_t f = 1; f + 1 < x.size(); ++f)
    for (int j = 0; j < kNumJoints; ++j) sum += (x[f][j] - truth[f * kNumJoints + j]).norm(), ++n;
  return sum / n;
}

TrackerOptions FastOptions() {
  TrackerOptions o;
  o.trws.max_iterations = 30;
  return o;
}

// §4.3.3: the optimisation lowers the error clearly; each iteration's energy
// is at most that of keeping the previous positions (label 0), and that is
// the previous iteration's energy (the same E of the positions).
TEST(TemporalTracker, TrackPersonLowersTheErrorMonotonically) {
  const Walker w = MakeWalker(30, 4);
  const TrackerOptions o = FastOptions();
  const PersonTrack t = TrackPerson(w.p, w.in.blobs, 30, o, &w.init);
  ASSERT_EQ(t.optimized.size(), 30u);
  // 0.6 m shrinking by 20 % to below 5 cm: 0.6 · 0.8^k >= 0.05 for k = 0..11.
  ASSERT_EQ(t.iterations.size(), 12u);
  for (size_t k = 0; k < t.iterations.size(); ++k) {
    const IterationReport& r = t.iterations[k];
    EXPECT_EQ(r.labels, 27);
    EXPECT_LE(r.energy, r.energy_zero) << k;
    EXPECT_LE(r.lower_bound, r.energy + 1e-9 * std::max(1.0, std::abs(r.energy))) << k;
    if (k > 0) {
      EXPECT_NEAR(r.energy_zero, t.iterations[k - 1].energy, 1e-7 * std::max(1.0, r.energy)) << k;
    }
  }
  EXPECT_NEAR(t.iterations[0].radius_m, 0.6, 1e-12);
  EXPECT_LT(t.iterations.back().energy, 0.8 * t.iterations.front().energy_zero);
  const double before = MeanError(w.init, w.truth), after = MeanError(t.optimized, w.truth);
  std::printf("synthetic walker, 30 frames: mean error %.3f m -> %.3f m, E %.1f -> %.1f\n", before, after,
              t.iterations.front().energy_zero, t.iterations.back().energy);
  EXPECT_LT(after, 0.7 * before);
  // The given frames are not moved, bit for bit.
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(t.optimized[0][j], w.init[0][j]);
    EXPECT_EQ(t.optimized[29][j], w.init[29][j]);
  }
  // Deterministic.
  const PersonTrack again = TrackPerson(w.p, w.in.blobs, 30, o, &w.init);
  for (int f = 0; f < 30; ++f)
    for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(again.optimized[f][j], t.optimized[f][j]);
}

TEST(TemporalTracker, SparseSamplingAndFreeLastFrameAndNoRobustError) {
  const Walker w = MakeWalker(20, 11);
  TrackerOptions o = FastOptions();
  const double before = MeanError(w.init, w.truth);
  const PersonTrack dense = TrackPerson(w.p, w.in.blobs, 20, o, &w.init);

  TrackerOptions sparse = o;
  sparse.schedule.sampling = "sparse";
  sparse.schedule.samples = 2;
  const PersonTrack ts = TrackPerson(w.p, w.in.blobs, 20, sparse, &w.init);
  ASSERT_FALSE(ts.iterations.empty());
  EXPECT_EQ(ts.iterations[0].labels, 1 + 14 * 2);
  EXPECT_NEAR(ts.iterations[0].step_m, 0.3, 1e-12);
  for (const IterationReport& r : ts.iterations) EXPECT_LE(r.energy, r.energy_zero);
  EXPECT_LT(MeanError(ts.optimized, w.truth), 0.8 * before);

  // A free last frame moves; the first does not.
  PersonEndpoints free_last = w.p;
  free_last.fixed_last = false;
  const PersonTrack tf = TrackPerson(free_last, w.in.blobs, 20, o, &w.init);
  EXPECT_FALSE(tf.fixed_last);
  bool moved = false;
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(tf.optimized[0][j], w.init[0][j]);
    moved = moved || tf.optimized[19][j] != w.init[19][j];
  }
  EXPECT_TRUE(moved);

  // Without the robust error (Fig. 4.6): another result, still an improvement.
  TrackerOptions plain = o;
  plain.robust_error = false;
  const PersonTrack tp = TrackPerson(w.p, w.in.blobs, 20, plain, &w.init);
  double diff = 0;
  for (int f = 0; f < 20; ++f)
    for (int j = 0; j < kNumJoints; ++j) diff += (tp.optimized[f][j] - dense.optimized[f][j]).norm();
  EXPECT_GT(diff, 1e-3);
  for (const IterationReport& r : tp.iterations) EXPECT_LE(r.energy, r.energy_zero);
  std::printf("20 frames: init %.3f, dense %.3f, sparse L(2) %.3f, no ROEF %.3f m\n", before,
              MeanError(dense.optimized, w.truth), MeanError(ts.optimized, w.truth), MeanError(tp.optimized, w.truth));
}

// Without an `initial` track: InitialTrack from the blobs, then the MRF.
TEST(TemporalTracker, TrackPersonFromItsOwnInitialisation) {
  Walker w = MakeWalker(25, 5);
  // The given poses are the truth (manual annotation, §4.2).
  for (int j = 0; j < kNumJoints; ++j) {
    w.p.first[j] = w.truth[j];
    w.p.last[j] = w.truth[24 * kNumJoints + j];
  }
  const PersonTrack t = TrackPerson(w.p, w.in.blobs, 25, FastOptions());
  const double before = MeanError(t.initial, w.truth), after = MeanError(t.optimized, w.truth);
  std::printf("walker from InitialTrack: %.3f m -> %.3f m\n", before, after);
  EXPECT_LT(before, 0.25);
  EXPECT_LE(after, before);
}

TEST(TemporalTracker, OptionsCheck) {
  TrackerOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why)) << why;
  o.schedule.shrink = 1;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("shrink"), std::string::npos);
  o = TrackerOptions();
  o.mean_length_m = {0.1, 0.2};
  EXPECT_FALSE(o.Check(&why));
  o = TrackerOptions();
  o.energy.gamma = 1;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("gamma"), std::string::npos);
}

SkeletonObservation Candidate(double score, const Vec& neck) {
  SkeletonObservation s;
  s.score = score;
  s.room = Upright(neck, 0);
  return s;
}

TEST(TemporalTracker, EndpointsFromDetections) {
  std::vector<std::vector<SkeletonObservation>> frames(3);
  frames[0] = {Candidate(1, Vec(2, 0, 1.5)),      // B
               Candidate(2, Vec(0, 0, 1.5)),      // A: the best
               Candidate(1.5, Vec(0.1, 0, 1.5)),  // a duplicate of A: suppressed by the neck NMS
               Candidate(-5, Vec(4, 0, 1.5))};    // below min_score
  SkeletonObservation no_neck = Candidate(3, Vec(6, 0, 1.5));
  no_neck.room[kNeck] = Vec::Constant(NAN);
  frames[0].push_back(no_neck);
  frames[1] = {Candidate(1, Vec(0.1, 0, 1.5)), Candidate(1, Vec(2, 0, 1.5))};
  frames[2] = {Candidate(1, Vec(3, 0, 1.5)), Candidate(0.5, Vec(0.25, 0, 1.5))};  // B has left; A moved on
  const TrackerOptions o;
  const auto people = EndpointsFromDetections(frames, 0.0, 0, o);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[0].id, 0);
  EXPECT_EQ(people[0].source, "detection");
  EXPECT_EQ(people[0].first[kNeck], Vec(0, 0, 1.5));
  EXPECT_TRUE(people[0].fixed_last);
  EXPECT_EQ(people[0].last[kNeck], Vec(0.25, 0, 1.5));
  EXPECT_EQ(people[1].id, 1);
  EXPECT_EQ(people[1].first[kNeck], Vec(2, 0, 1.5));
  EXPECT_FALSE(people[1].fixed_last);  // nothing within θ of its trajectory's end
  // max_people keeps the best; min_score can exclude everyone.
  EXPECT_EQ(EndpointsFromDetections(frames, 0.0, 1, o).size(), 1u);
  EXPECT_TRUE(EndpointsFromDetections(frames, 10.0, 0, o).empty());
  // One frame: the last pose is the first.
  const auto single = EndpointsFromDetections({frames[0]}, 0.0, 0, o);
  ASSERT_EQ(single.size(), 2u);
  EXPECT_TRUE(single[0].fixed_last);
  EXPECT_EQ(single[0].last[kHead], single[0].first[kHead]);
}

}  // namespace
}  // namespace orpose::temporal
