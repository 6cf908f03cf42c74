// The optimised feature pyramid (issue #4: level images, HDD) against the
// implementation it replaced (pyramid_reference.cc, hdd_reference.cc), on
// the real Kinect frame of datasets/pcl_people and on a synthetic scene,
// over every level and cell. The optimisations reorder memory, not
// arithmetic, so the two must agree to float rounding; a near-tie that
// rounds the other way would flip a HOG orientation or an HDD level and
// show up here as a difference of ~0.01 or more.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/core.hpp>

#include "io/depth_image.h"
#include "stages/features/feature_set.h"
#include "stages/features/hdd.h"
#include "stages/features/hog.h"
#include "tests/stages/features_test_util.h"

namespace orpose::features {
namespace {
using testing::Cells;
using testing::Geometry;

// Largest |a - b| over every level, cell and channel; both must have the same shape.
double WorstDifference(const FeaturePyramid& a, const FeaturePyramid& b) {
  EXPECT_EQ(a.layout.Describe(), b.layout.Describe());
  EXPECT_EQ(a.levels.size(), b.levels.size());
  double worst = 0;
  for (size_t l = 0; l < std::min(a.levels.size(), b.levels.size()); ++l) {
    const std::vector<float>&x = a.levels[l].data, &y = b.levels[l].data;
    EXPECT_EQ(x.size(), y.size()) << "level " << l;
    if (x.size() != y.size()) return 1e30;
    for (size_t i = 0; i < x.size(); ++i) {
      const double d = std::abs(static_cast<double>(x[i]) - y[i]);
      if (!(d <= worst)) worst = std::isnan(d) ? 1e30 : d;
    }
  }
  return worst;
}

FeatureInput PclFrame() {
  FeatureInput in;
  const std::string dir = std::string(ORPOSE_SOURCE_DIR) + "/datasets/pcl_people/cam1";
  cv::Mat raw;
  EXPECT_TRUE(ReadColorImage(dir + "/color/000000.jpg", &in.bgr).ok());
  EXPECT_TRUE(ReadDepthImage(dir + "/depth/000000.png", &raw).ok());
  // Millimetres to metres, 0 = invalid (NaN), no filtering: raw Kinect
  // holes and edges are the hardest case for the NaN-aware pyramid.
  in.depth_m = cv::Mat(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const uint16_t v = raw.at<uint16_t>(y, x);
      in.depth_m.at<float>(y, x) = v == 0 ? std::nanf("") : 0.001f * v;
    }
  in.K = {525, 525, 319.5, 239.5};
  return in;
}

FeatureInput SyntheticScene(int w, int h) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(0, 255);
  std::uniform_real_distribution<float> z(0.5f, 7.0f), p(0, 1);
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(u(rng), (x + 2 * y) % 256, (x * y) % 256);
  cv::Mat depth = testing::Image(w, h, [&](int x, int y) {
    const float r = p(rng);
    if (r < 0.05f) return std::nanf("");
    if (r < 0.06f) return 0.0f;  // 0 is not a depth either
    if (r < 0.10f) return z(rng);
    return 1.5f + 0.01f * x + 0.005f * y;
  });
  return {bgr, depth, {525.0 * w / 640, 525.0 * w / 640, (w - 1) / 2.0, (h - 1) / 2.0}};
}

void ExpectMatchesReference(const FeatureInput& in, const std::vector<std::string>& descriptors) {
  FeatureOptions o;
  o.descriptors = descriptors;
  FeaturePyramid fast, ref;
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 2, &fast).ok());
  ASSERT_TRUE(ComputeFeaturePyramidReference(in, o, &ref).ok());
  // Descriptor values are O(0.1) (L2-Hys, HOG truncated at 0.2).
  EXPECT_LE(WorstDifference(fast, ref), 1e-5);
}

TEST(FeatureReference, DefaultSetOnTheRealKinectFrameMatchesTheReference) {
  ExpectMatchesReference(PclFrame(), {"ihog", "hdd"});
}

TEST(FeatureReference, EveryDescriptorOnTheRealKinectFrameMatchesTheReference) {
  ExpectMatchesReference(PclFrame(), {"ihog", "dhog", "honv", "hdd"});
}

TEST(FeatureReference, SyntheticScenesOfOddSizesMatchTheReference) {
  for (const cv::Size s : {cv::Size(320, 240), cv::Size(211, 157), cv::Size(97, 61)}) {
    SCOPED_TRACE(std::to_string(s.width) + "x" + std::to_string(s.height));
    ExpectMatchesReference(SyntheticScene(s.width, s.height), {"ihog", "dhog", "honv", "hdd"});
    FeatureOptions gray;
    gray.ihog_channels = "gray";
    gray.descriptors = {"ihog"};
    FeaturePyramid fast, ref;
    const FeatureInput in = SyntheticScene(s.width, s.height);
    ASSERT_TRUE(ComputeFeaturePyramid(in, gray, 1, &fast).ok());
    ASSERT_TRUE(ComputeFeaturePyramidReference(in, gray, &ref).ok());
    EXPECT_LE(WorstDifference(fast, ref), 1e-5);
  }
}

TEST(FeatureReference, HddMatchesTheReferenceForOtherStepsEdgesAndSpans) {
  const cv::Mat depth = testing::RandomDepth(131, 97, 0.15, 3);
  const LevelGeometry g = Geometry(depth.cols, depth.rows);
  CellSpans spans = FullSpans(g);
  spans[1] = {2, 5};
  spans[4] = {};
  const HddParams params[] = {{{1, 2, 3}, {-0.2, -0.08, -0.03, -0.01, 0, 0.01, 0.03, 0.08, 0.2}, 0.2},
                              {{1, 3}, {-0.05, 0, 0.05}, 0.3},
                              {{2}, {0.0}, 0.2}};
  for (const HddParams& p : params) {
    Cells fast(g, p.dims()), ref(g, p.dims());
    ComputeHdd(depth, g, p, spans, fast.Target());
    ComputeHddReference(depth, g, p, spans, ref.Target());
    EXPECT_EQ(fast.data, ref.data) << p.dims() << " dims";
  }
}

// ComputeHog (rows scattered in pairs, vectorised snapping and texture
// sums) against its previous version, bit for bit: colour (3 planes) and one
// plane, full and partial spans, even and odd heights.
TEST(FeatureReference, HogMatchesThePreviousVersionExactly) {
  const FeatureInput in = PclFrame();
  std::vector<cv::Mat> bgr(3);
  cv::split(in.bgr, bgr);
  std::vector<cv::Mat> color;
  for (int c = 2; c >= 0; --c) {
    cv::Mat f;
    bgr[c].convertTo(f, CV_32F);
    color.push_back(f);
  }
  cv::Mat depth_mm = 1000.0f * testing::RandomDepth(131, 97, 0.15, 3);
  for (const auto& planes : {color, std::vector<cv::Mat>{depth_mm}, std::vector<cv::Mat>{color[0].rowRange(0, 413)}}) {
    const LevelGeometry g = Geometry(planes[0].cols, planes[0].rows);
    for (const bool partial : {false, true}) {
      CellSpans spans = FullSpans(g);
      if (partial) spans[1] = {2, 5}, spans[4] = {}, spans[g.out_y - 1] = {1, 3};
      Cells fast(g, kHogDims), ref(g, kHogDims);
      ComputeHog(planes, g, spans, fast.Target());
      ComputeHogReference(planes, g, spans, ref.Target());
      EXPECT_EQ(fast.data, ref.data) << planes.size() << " planes, " << g.width << "x" << g.height
                                     << (partial ? ", partial spans" : "");
    }
  }
}

// The AVX2 vote kernel and the baseline loop (SetHddAvx2(false)) on the
// same inputs, bit for bit, and the baseline against the reference: the
// path a CPU without AVX2 runs stays tested on one with it.
TEST(FeatureReference, HddAvx2AndBaselineVotesAgreeExactly) {
  const FeatureInput in = PclFrame();
  const cv::Mat random = testing::RandomDepth(131, 97, 0.15, 3);
  const HddParams params[] = {{{1, 2, 3}, {-0.2, -0.08, -0.03, -0.01, 0, 0.01, 0.03, 0.08, 0.2}, 0.2},
                              {{1, 3}, {-0.05, 0, 0.05}, 0.3},
                              {{2}, {0.0}, 0.2}};
  const bool was = SetHddAvx2(true);
  for (const cv::Mat& depth : {in.depth_m, random}) {
    const LevelGeometry g = Geometry(depth.cols, depth.rows);
    CellSpans spans = FullSpans(g);
    spans[1] = {2, 5};
    spans[4] = {};
    for (const HddParams& p : params) {
      Cells avx2(g, p.dims()), base(g, p.dims()), ref(g, p.dims());
      SetHddAvx2(true);
      ComputeHdd(depth, g, p, spans, avx2.Target());
      SetHddAvx2(false);
      ComputeHdd(depth, g, p, spans, base.Target());
      ComputeHddReference(depth, g, p, spans, ref.Target());
      EXPECT_EQ(avx2.data, base.data) << depth.cols << "x" << depth.rows << ", " << p.dims() << " dims";
      EXPECT_EQ(base.data, ref.data) << depth.cols << "x" << depth.rows << ", " << p.dims() << " dims";
    }
  }
  FeatureOptions o;
  o.descriptors = {"hdd"};
  FeaturePyramid base, ref;
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 1, &base).ok());
  ASSERT_TRUE(ComputeFeaturePyramidReference(in, o, &ref).ok());
  EXPECT_EQ(WorstDifference(base, ref), 0.0);
  SetHddAvx2(was);
}

}  // namespace
}  // namespace orpose::features
