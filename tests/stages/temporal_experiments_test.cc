// The pieces of `orpose experiment temporal` (stages/temporal/
// temporal_experiments.h): the error measures of §4.3, the misdetection rate
// of Table 4.1, the endpoints and the noise of Table 4.2, the BPD stand-in
// on a real depth frame, and the config's errors.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "io/recording.h"
#include "stages/temporal/oracle_detector.h"
#include "stages/temporal/temporal_experiment_config.h"
#include "stages/temporal/temporal_experiments.h"
#include "stages/temporal/track_metrics.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::temporal {
namespace {

namespace fs = std::filesystem;

Pose3 PoseAt(const Eigen::Vector3d& neck) {
  Pose3 p;
  for (int j = 0; j < kNumJoints; ++j) p[j] = neck + Eigen::Vector3d(0.01 * j, 0, -0.05 * j);
  return p;
}

SequenceTruth TruthOfOnePerson(int frames, int id) {
  SequenceTruth t;
  t.frames.resize(frames);
  for (int f = 0; f < frames; ++f) t.frames[f][id].room = PoseAt(Eigen::Vector3d(0.1 * f, 0, 1.5));
  return t;
}

TEST(TemporalMetrics, SummariseIsPopulationMeanAndStd) {
  const MeanStd s = Summarise({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(1.25), 1e-12);
  EXPECT_EQ(s.n, 4);
  EXPECT_EQ(Summarise({}).n, 0);
}

TEST(TemporalMetrics, TrackErrorsSkipFixedFramesAndMissingJoints) {
  const SequenceTruth truth = TruthOfOnePerson(4, 7);
  std::vector<Pose3> track;
  for (int f = 0; f < 4; ++f) {
    Pose3 p = truth.frames[f].at(7).room;
    p[kHead] += Eigen::Vector3d(0, 0, 0.1 * (f + 1));  // head off by 0.1 (f + 1)
    track.push_back(p);
  }
  track[2][kNeck] = Eigen::Vector3d::Constant(NAN);  // a missing joint is skipped
  const PartErrors both = TrackErrors(track, truth, 7, true, true);
  ASSERT_EQ(both.part[kHead].size(), 2u);  // frames 1 and 2
  EXPECT_NEAR(both.part[kHead][0], 0.2, 1e-12);
  EXPECT_NEAR(both.part[kHead][1], 0.3, 1e-12);
  EXPECT_EQ(both.part[kNeck].size(), 1u);
  const PartErrors free_last = TrackErrors(track, truth, 7, true, false, {kHead});
  ASSERT_EQ(free_last.part[kHead].size(), 3u);
  EXPECT_NEAR(free_last.part[kHead][2], 0.4, 1e-12);
  EXPECT_TRUE(free_last.part[kNeck].empty());         // not selected
  EXPECT_TRUE(TrackErrors(track, truth, 8, true, true).All().empty());  // unknown person
}

TEST(TemporalMetrics, MisdetectionCountsPartsWithoutANearBlob) {
  const SequenceTruth truth = TruthOfOnePerson(2, 0);
  std::vector<std::vector<Blob>> blobs(2 * kNumJoints);
  // Frame 0: head detected 5 cm off; neck only 30 cm off (a miss at 0.2 m).
  blobs[kHead].push_back({truth.frames[0].at(0).room[kHead] + Eigen::Vector3d(0.05, 0, 0), 1});
  blobs[kNeck].push_back({truth.frames[0].at(0).room[kNeck] + Eigen::Vector3d(0.3, 0, 0), 1});
  // Frame 1: every part detected exactly.
  for (int j = 0; j < kNumJoints; ++j) blobs[kNumJoints + j].push_back({truth.frames[1].at(0).room[j], 1});
  const Misdetection m = MisdetectionRates(blobs, truth, 0.2);
  EXPECT_DOUBLE_EQ(m.part[kHead], 0.0);
  EXPECT_DOUBLE_EQ(m.part[kNeck], 0.5);
  EXPECT_DOUBLE_EQ(m.part[kRightWrist], 0.5);
  EXPECT_DOUBLE_EQ(m.all, 9.0 / 20.0);
}

TEST(TemporalExperiments, EndpointsFromTruthFixLastOnlyWhenAnnotated) {
  SequenceTruth t = TruthOfOnePerson(3, 1);
  t.frames[0][2].room = PoseAt(Eigen::Vector3d(2, 0, 1.5));  // person 2: first frame only
  const std::vector<PersonEndpoints> e = EndpointsFromTruth(t, 0, 2);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].id, 1);
  EXPECT_TRUE(e[0].fixed_last);
  EXPECT_EQ(e[0].last[kNeck], t.frames[2].at(1).room[kNeck]);
  EXPECT_EQ(e[1].id, 2);
  EXPECT_FALSE(e[1].fixed_last);
  EXPECT_EQ(e[1].source, "annotation");
}

TEST(TemporalExperiments, NoiseIsBoundedAndSparesFixedFrames) {
  std::vector<Pose3> track(5, PoseAt(Eigen::Vector3d(0, 0, 1.5)));
  const std::vector<Pose3> noisy = AddUniformNoise(track, {kRightHip}, 0.5, true, 3);
  EXPECT_EQ(noisy[0][kRightHip], track[0][kRightHip]);
  EXPECT_EQ(noisy[4][kRightHip], track[4][kRightHip]);
  double moved = 0;
  for (int f = 1; f < 4; ++f) {
    const Eigen::Vector3d d = noisy[f][kRightHip] - track[f][kRightHip];
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.5);
    moved += d.norm();
    EXPECT_EQ(noisy[f][kHead], track[f][kHead]);  // other parts untouched
  }
  EXPECT_GT(moved, 0.1);
  EXPECT_EQ(AddUniformNoise(track, {kRightHip}, 0.5, true, 3)[2][kRightHip], noisy[2][kRightHip]);  // same seed
  EXPECT_NE(AddUniformNoise(track, {kRightHip}, 0.5, false, 3)[4][kRightHip], track[4][kRightHip]);
}

// The tiny recording's cam1: K = (30, 30, 15.5, 11.5), cam_to_room a pure
// translation by (0, 0, 2.5), 32 x 24; its depth is replaced by a plane 2 m away.
TEST(OracleDetector, SeesSurfacePartsAndMissesHiddenOnes) {
  const std::string dir = testing_stages::FreshDir("oracle_detector");
  testing_stages::MakeTinyRecording(dir, 1, 2);
  for (int f = 0; f < 2; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "/cam1/depth/%06d.png", f);
    ASSERT_TRUE(cv::imwrite(dir + name, cv::Mat(24, 32, CV_16UC1, cv::Scalar(2000))));
  }
  Recording rec;
  Status st = Recording::Open(dir, &rec);
  ASSERT_TRUE(st.ok()) << st.message();
  SequenceTruth truth;
  truth.frames.resize(2);
  Pose3 p = MissingPose();
  p[kHead] = Eigen::Vector3d(0, 0, 2.5 + 2.05);   // 5 cm behind the surface: seen
  p[kNeck] = Eigen::Vector3d(0.1, 0, 2.5 + 3.0);  // 1 m behind it: hidden
  p[kLeftHip] = Eigen::Vector3d(5, 0, 2.5 + 2.0); // outside the image
  truth.frames[0][0].room = p;
  OracleDetectorOptions o;
  o.miss_rate = 0;
  o.clutter_per_frame = 0;
  o.centroid_sigma_m = 0;
  std::vector<std::vector<Blob>> blobs;
  OracleStats stats;
  st = OracleBlobs(truth, rec, o, &blobs, &stats);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(blobs.size(), 2u * kNumJoints);
  ASSERT_EQ(blobs[kHead].size(), 1u);
  EXPECT_NEAR(blobs[kHead][0].centroid.z(), 2.5 + 2.0, 1e-9);  // on the measured surface
  EXPECT_NEAR(blobs[kHead][0].centroid.x(), 0.0, 0.02);
  EXPECT_DOUBLE_EQ(blobs[kHead][0].confidence, 1.0);  // normalised per part and frame (§4.2.1)
  EXPECT_TRUE(blobs[kNeck].empty());
  EXPECT_TRUE(blobs[kLeftHip].empty());
  EXPECT_EQ(stats.parts, 3);
  EXPECT_EQ(stats.seen, 1);
  // Clutter adds low-vote blobs; the same seed gives the same blobs.
  o.clutter_per_frame = 5;
  std::vector<std::vector<Blob>> a, b;
  ASSERT_TRUE(OracleBlobs(truth, rec, o, &a, &stats).ok());
  ASSERT_TRUE(OracleBlobs(truth, rec, o, &b).ok());
  EXPECT_GT(stats.clutter, 0);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (size_t k = 0; k < a[i].size(); ++k) EXPECT_EQ(a[i][k].centroid, b[i][k].centroid);
  }
  // A depth frame that cannot be read is an error naming it.
  std::ofstream(dir + "/cam1/depth/000000.png", std::ios::trunc) << "not a png";
  st = OracleBlobs(truth, rec, o, &blobs);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("000000.png"), std::string::npos) << st.message();
}

TEST(TemporalExperimentConfig, ErrorsNameTheFileAndField) {
  const std::string dir = testing_stages::FreshDir("temporal_experiment_config");
  auto load = [&](const std::string& text, std::string* message) {
    std::ofstream(dir + "/c.yaml") << text;
    TemporalExperimentOptions o;
    Status st = LoadTemporalExperimentOptions(dir + "/c.yaml", {}, &o);
    *message = st.message();
    return st.ok();
  };
  const std::string base = "pipeline: p.yaml\ndataset: data\nsequences: [day1, day2, day3]\nout: res\n";
  std::string m;
  ASSERT_TRUE(load(base, &m)) << m;
  EXPECT_FALSE(load(base + "detectors: [pose3dps, bpd]\n", &m));
  EXPECT_NE(m.find("detectors"), std::string::npos) << m;
  EXPECT_FALSE(load(base + "noisy_init: {part: right_hipp}\n", &m));
  EXPECT_NE(m.find("right_hipp"), std::string::npos) << m;
  EXPECT_FALSE(load(base + "robust_error: {sequence: 4}\n", &m));
  EXPECT_NE(m.find("only 3 sequences"), std::string::npos) << m;
  EXPECT_FALSE(load(base + "schedule: {shrinkk: 0.2}\n", &m));
  EXPECT_NE(m.find("c.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("shrinkk"), std::string::npos) << m;
  // Paths resolve against the config file.
  TemporalExperimentOptions o;
  std::ofstream(dir + "/c.yaml") << base;
  ASSERT_TRUE(LoadTemporalExperimentOptions(dir + "/c.yaml", {}, &o).ok());
  EXPECT_EQ(fs::path(o.annotations), fs::path(dir) / "data" / "annotations.json");
}

}  // namespace
}  // namespace orpose::temporal
