// The pyramid (stages/features/pyramid.h, resample.h) and the feature set
// (feature_set.h): geometry, area resampling, NaN-aware depth, depth-guided
// level selection, guided == full where it computes, thread determinism.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "stages/features/feature_set.h"
#include "stages/features/pyramid.h"
#include "stages/features/resample.h"
#include "tests/stages/features_test_util.h"

namespace orpose::features {
namespace {
using testing::Image;

TEST(Pyramid, GeometryFollowsFmp) {
  const std::vector<LevelGeometry> g = PyramidGeometry(640, 480, 6, 10, 5);
  // max_scale = 1 + floor(log(480 / 30) / log(2^0.1)) = 41.
  ASSERT_EQ(g.size(), 41u);
  EXPECT_EQ(g[0].width, 640);
  EXPECT_EQ(g[0].blocks_x, 107);  // round(640 / 6)
  EXPECT_EQ(g[0].out_x, 105);
  EXPECT_EQ(g[0].out_y, 78);
  EXPECT_EQ(g[0].pad, 4);
  EXPECT_EQ(g[0].cols(), 113);
  EXPECT_EQ(g[1].width, 597);  // round(640 / 2^0.1)
  EXPECT_EQ(g[10].width, 320);
  EXPECT_EQ(g[10].height, 240);
  EXPECT_DOUBLE_EQ(g[10].scale, 0.5);
  EXPECT_DOUBLE_EQ(g[11].scale, 0.5 * g[1].scale);
  EXPECT_EQ(g[11].width, (g[1].width + 1) / 2);
  EXPECT_GE(std::min(g[40].width, g[40].height), 30);
}

TEST(Resample, AreaMeansConserveAndHalveExactly) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 100);
  const cv::Mat src = Image(40, 30, [&](int, int) { return u(rng); });
  cv::Mat half;
  AreaResize(src, cv::Size(20, 15), &half);
  for (int y = 0; y < 15; ++y)
    for (int x = 0; x < 20; ++x) {
      const float m = (src.at<float>(2 * y, 2 * x) + src.at<float>(2 * y, 2 * x + 1) + src.at<float>(2 * y + 1, 2 * x) +
                       src.at<float>(2 * y + 1, 2 * x + 1)) / 4;
      ASSERT_NEAR(half.at<float>(y, x), m, 1e-4);
    }
  // Any factor: a constant stays constant; the mean is kept.
  cv::Mat odd;
  AreaResize(src, cv::Size(29, 17), &odd);
  EXPECT_NEAR(cv::mean(odd)[0], cv::mean(src)[0], 1e-3);
  cv::Mat c;
  AreaResize(cv::Mat(30, 40, CV_32FC1, cv::Scalar(7.0f)), cv::Size(33, 19), &c);
  double lo, hi;
  cv::minMaxLoc(c, &lo, &hi);
  EXPECT_NEAR(lo, 7.0, 1e-5);
  EXPECT_NEAR(hi, 7.0, 1e-5);
  // Interleaved channels resample as separate planes would.
  cv::Mat two(30, 40, CV_32FC2), out2, plane;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) two.at<cv::Vec2f>(y, x) = {src.at<float>(y, x), 1.0f};
  AreaResize(two, cv::Size(29, 17), &out2);
  cv::extractChannel(out2, plane, 0);
  EXPECT_EQ(cv::countNonZero(plane != odd), 0);
}

// finite_nonnegative skips zero weights: the same floats, bit for bit, for
// every channel count and for steps below and at 2 (exact halving).
TEST(Resample, SkippingZeroWeightsOnFiniteNonNegativeValuesChangesNoBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 255);
  for (const int C : {1, 2, 4, 8}) {
    cv::Mat src(97, 131, CV_32FC(C));
    for (int y = 0; y < src.rows; ++y)
      for (int i = 0; i < src.cols * C; ++i) src.ptr<float>(y)[i] = i % 5 == 0 ? 0.0f : u(rng);
    for (const cv::Size s : {cv::Size(122, 90), cv::Size(101, 77), cv::Size(70, 52), cv::Size(66, 49)}) {
      cv::Mat plain, skip;
      AreaResize(src, s, &plain);
      AreaResize(src, s, &skip, true);
      ASSERT_EQ(plain.size(), skip.size());
      EXPECT_EQ(std::memcmp(plain.data, skip.data, plain.total() * plain.elemSize()), 0)
          << C << " channels to " << s.width << "x" << s.height;
    }
  }
}

TEST(Resample, DepthHolesAverageOnlyValidPixels) {
  // Left half valid at 2 m, right half NaN, a 2x reduction: output pixels
  // on the left are 2 m, on the right NaN; straddling footprints are not.
  const cv::Mat depth = Image(40, 30, [](int x, int) { return x < 21 ? 2.0f : std::nanf(""); });
  std::vector<float> base_store[2], store[2];
  LevelImages base, half;
  PackFrame(cv::Mat(), false, false, depth, base_store, &base);
  ResampleLevel(base, cv::Size(20, 15), store, &half);
  LevelPlanes planes;
  UnpackLevel(half, &planes);
  for (int y = 0; y < 15; ++y) {
    for (int x = 0; x < 10; ++x) ASSERT_FLOAT_EQ(planes.depth_m.at<float>(y, x), 2.0f);
    // Pixel 10 covers source 20 (valid) and 21 (hole): half valid -> 2 m.
    ASSERT_FLOAT_EQ(planes.depth_m.at<float>(y, 10), 2.0f);
    for (int x = 11; x < 20; ++x) ASSERT_TRUE(std::isnan(planes.depth_m.at<float>(y, x)));
  }
}

FeatureInput Scene(int w, int h) {
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> u(0, 255);
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(u(rng), u(rng), (x * 3 + y) % 256);
  // A floor receding from 1.5 m (bottom) to 6 m (top), a box at 2.5 m, holes.
  cv::Mat depth = Image(w, h, [&](int x, int y) {
    if ((x * 7 + y * 13) % 97 == 0) return std::nanf("");
    if (x > w / 3 && x < w / 2 && y > h / 3) return 2.5f;
    return 6.0f - 4.5f * y / (h - 1);
  });
  return {bgr, depth, {525.0 * w / 640, 525.0 * w / 640, (w - 1) / 2.0, (h - 1) / 2.0}};
}

TEST(DepthGuide, AConstantDepthCallsForTheLevelsItsPersonsNeed) {
  // Z = 2.5 m, fy = 525, persons 1.4-2.0 m, model 200 px: levels
  // [floor(10 log2(525 * 1.4 / 500)), ceil(10 log2(525 * 2 / 500))] = [5, 11],
  // and 2 more either side.
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.5f));
  const std::vector<LevelGeometry> geo = PyramidGeometry(640, 480, 6, 10, 5);
  const DepthGuide guide = MakeDepthGuide(depth, 525, 10, static_cast<int>(geo.size()), GuideOptions{}, 6);
  for (const LevelGeometry& g : geo) {
    std::vector<uint8_t> eval;
    CellSpans spans;
    const bool needed = GuideLevel(g, guide, 5, &eval, &spans);
    EXPECT_EQ(needed, g.index >= 3 && g.index <= 13) << "level " << g.index;
    if (needed) {
      EXPECT_EQ(std::count(eval.begin(), eval.end(), 1), g.out_x * g.out_y) << g.index;
    }
  }
}

TEST(FeatureSet, DepthGuidedEqualsFullWhereverAFilterOnAnEvalCellReads) {
  const FeatureInput in = Scene(320, 240);
  FeatureOptions o;
  o.descriptors = {"ihog", "dhog", "honv", "hdd"};
  FeaturePyramid full, guided;
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 1, &full).ok());
  o.pyramid = "depth_guided";
  o.model_height_px = 100;
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 2, &guided).ok());
  ASSERT_EQ(full.levels.size(), guided.levels.size());
  int64_t computed = 0, total = 0, eval_cells = 0;
  for (size_t l = 0; l < full.levels.size(); ++l) {
    const FeatureLevel &a = full.levels[l], &b = guided.levels[l];
    const LevelGeometry& g = a.geometry;
    total += static_cast<int64_t>(g.out_x) * g.out_y;
    computed += b.computed_cells;
    if (!b.computed) continue;
    ASSERT_EQ(b.eval.size(), static_cast<size_t>(g.rows() * g.cols()));
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c) {
        if (!b.eval[r * g.cols() + c]) continue;
        ++eval_cells;
        // The support of a 5x5 filter placed on the eval cell, either way round.
        for (int dr = -4; dr <= 4; ++dr)
          for (int dc = -4; dc <= 4; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= g.rows() || cc >= g.cols()) continue;
            for (int d = 0; d < a.dims; ++d)
              ASSERT_EQ(a.Cell(rr, cc)[d], b.Cell(rr, cc)[d]) << "level " << l << " cell " << rr << "," << cc;
          }
      }
  }
  EXPECT_GT(eval_cells, 0);
  EXPECT_LT(computed, total);  // it saved something on this scene
}

TEST(FeatureSet, SameFeaturesWhateverTheThreadCountAndNoNaN) {
  const FeatureInput in = Scene(200, 150);
  FeatureOptions o;
  o.descriptors = {"ihog", "dhog", "honv", "hdd"};
  FeaturePyramid a, b;
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 1, &a).ok());
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 4, &b).ok());
  ASSERT_TRUE(ComputeFeaturePyramid(in, o, 3, &b).ok());  // and reusing buffers changes nothing
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (size_t l = 0; l < a.levels.size(); ++l) {
    EXPECT_EQ(a.levels[l].data, b.levels[l].data) << "level " << l;
    EXPECT_TRUE(testing::AllFinite(a.levels[l].data));
    // Truncation feature: 1 in the padding, 0 inside.
    const LevelGeometry& g = a.levels[l].geometry;
    const int t = a.layout.Find("trunc")->offset;
    EXPECT_EQ(a.levels[l].Cell(0, 0)[t], 1.0f);
    if (g.out_x > 0 && g.out_y > 0) {
      EXPECT_EQ(a.levels[l].Cell(g.pad, g.pad)[t], 0.0f);
    }
  }
  EXPECT_EQ(a.layout.Describe(), "ihog:0+31 dhog:31+31 honv:62+32 hdd:94+120 trunc:214+1");
  EXPECT_EQ(a.layout.ChannelNames()[0], "ihog.00");
  EXPECT_EQ(a.layout.ChannelNames()[94], "hdd.000");
  EXPECT_EQ(a.layout.ChannelNames().back(), "trunc");
}

TEST(FeatureSet, UserErrorsAreStatuses) {
  FeatureOptions o;
  FeaturePyramid p;
  const FeatureInput in = Scene(64, 48);
  EXPECT_NE(ComputeFeaturePyramid({cv::Mat(), in.depth_m, in.K}, o, 1, &p).message().find("colour"), std::string::npos);
  EXPECT_NE(ComputeFeaturePyramid({in.bgr, cv::Mat(), in.K}, o, 1, &p).message().find("depth"), std::string::npos);
  EXPECT_NE(ComputeFeaturePyramid({in.bgr, in.depth_m(cv::Rect(0, 0, 60, 48)).clone(), in.K}, o, 1, &p)
                .message()
                .find("registered"),
            std::string::npos);
  o.descriptors = {"ihog"};
  EXPECT_TRUE(ComputeFeaturePyramid({in.bgr, cv::Mat(), Intrinsics{}}, o, 1, &p).ok());  // no depth needed
  o.pyramid = "depth_guided";
  EXPECT_FALSE(ComputeFeaturePyramid({in.bgr, in.depth_m, Intrinsics{}}, o, 1, &p).ok());  // needs K
}

}  // namespace
}  // namespace orpose::features
