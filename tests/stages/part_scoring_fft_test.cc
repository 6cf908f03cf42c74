// Part scoring's FFT scorer (fft_scorer.h) against the GEMM scorer
// (template_scorer.h): random features and templates, levels of many sizes
// (smaller than a template plus its support, non-powers of 2, larger than
// one FFT plane so that they are tiled), plane sizes that tile finely;
// thread-count independence; the per-level FFT / GEMM choice under eval
// rectangles; the stage's `method` option.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "stages/part_scoring/fft_scorer.h"
#include "stages/part_scoring/part_scoring_stage.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/synthetic_model.h"

namespace orpose {
namespace {

FeaturePyramid RandomPyramid(int dims, uint32_t seed, const std::vector<std::pair<int, int>>& sizes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0, 1);
  FeaturePyramid p;
  p.descriptors = {"synthetic"};
  p.feature_dims = dims;
  double scale = 1;
  for (auto [rows, cols] : sizes) {
    FeatureLevel l = MakeFeatureLevel(rows, cols, dims, scale);
    float* f = reinterpret_cast<float*>(l.cells.data);
    for (size_t i = 0; i < l.cells.total(); ++i) f[i] = u01(rng);
    p.levels.push_back(l);
    scale *= 0.8;
  }
  return p;
}

// Template sizes 5x5 (odd), 4x6 (even) and 3x1, with random weights of both signs.
Pose3dpsModel MixedSizeModel(int dims) {
  SyntheticModelSpec spec;
  spec.parts = 4;
  spec.mixtures = 3;
  spec.feature_dims = dims;
  Pose3dpsModel m = MakeSyntheticModel(spec);
  std::mt19937 rng(7);
  std::normal_distribution<float> n01(0, 1);
  m.parts[1].filter_rows = 4, m.parts[1].filter_cols = 6;
  m.parts[2].filter_rows = 3, m.parts[2].filter_cols = 1;
  for (PartModel& p : m.parts) {
    for (MixtureModel& mx : p.mixtures) {
      mx.filter.resize(static_cast<size_t>(p.filter_rows) * p.filter_cols * dims);
      for (float& f : mx.filter) f = n01(rng);
    }
  }
  EXPECT_TRUE(m.Validate().ok()) << m.Validate().message();
  return m;
}

// max |a - b| over a level's maps relative to the largest |b| of the level
// (the FFT's rounding is relative to the signal, not to each value).
double LevelRelDiff(const ScoreLevel& a, const ScoreLevel& b) {
  double diff = 0, mag = 0;
  for (size_t m = 0; m < b.maps.size(); ++m) {
    EXPECT_EQ(a.maps[m].size(), b.maps[m].size());
    diff = std::max(diff, cv::norm(a.maps[m], b.maps[m], cv::NORM_INF));
    mag = std::max(mag, cv::norm(b.maps[m], cv::NORM_INF));
  }
  return diff / std::max(mag, 1e-30);
}

bool SameBytes(const ScoreMaps& a, const ScoreMaps& b) {
  if (a.levels.size() != b.levels.size()) return false;
  for (size_t l = 0; l < a.levels.size(); ++l) {
    if (a.levels[l].maps.size() != b.levels[l].maps.size()) return false;
    for (size_t m = 0; m < a.levels[l].maps.size(); ++m) {
      const cv::Mat& x = a.levels[l].maps[m];
      const cv::Mat& y = b.levels[l].maps[m];
      if (x.size() != y.size()) return false;
      for (int r = 0; r < x.rows; ++r)
        if (std::memcmp(x.ptr(r), y.ptr(r), sizeof(float) * x.cols)) return false;
    }
  }
  return true;
}

// Level l of `part`: inside its rectangles equal to `ref` within tol x the
// level's largest |score| (tol 0: exactly), -inf everywhere else.
void ExpectScoredInRects(const ScoreMaps& part, const ScoreMaps& ref, const std::vector<std::vector<CellRect>>& rects,
                         size_t l, double tol) {
  const float ninf = -std::numeric_limits<float>::infinity();
  cv::Mat in(ref.levels[l].rows, ref.levels[l].cols, CV_8U, cv::Scalar(0));
  for (const CellRect& b : rects[l]) in(cv::Range(b.row_begin, b.row_end), cv::Range(b.col_begin, b.col_end)).setTo(1);
  double mag = 0;
  for (const cv::Mat& m : ref.levels[l].maps) {
    cv::Mat finite = m.clone();
    finite.setTo(0, m == ninf);
    mag = std::max(mag, cv::norm(finite, cv::NORM_INF));
  }
  for (size_t m = 0; m < ref.levels[l].maps.size(); ++m) {
    const cv::Mat& a = part.levels[l].maps[m];
    const cv::Mat& b = ref.levels[l].maps[m];
    for (int r = 0; r < a.rows; ++r) {
      for (int c = 0; c < a.cols; ++c) {
        if (!in.at<uint8_t>(r, c)) {
          ASSERT_EQ(a.at<float>(r, c), ninf) << "level " << l << " at " << r << "," << c;
        } else if (tol == 0) {
          ASSERT_EQ(a.at<float>(r, c), b.at<float>(r, c)) << "level " << l << " map " << m << " at " << r << "," << c;
        } else {
          ASSERT_NEAR(a.at<float>(r, c), b.at<float>(r, c), tol * mag)
              << "level " << l << " map " << m << " at " << r << "," << c;
        }
      }
    }
  }
}

const std::vector<std::pair<int, int>> kSizes = {
    {80, 106},  // the 640x480 pyramid's first level: tiled
    {29, 31}, {17, 23}, {12, 9}, {5, 7}, {4, 5}, {3, 2}, {1, 1}, {2, 13}, {37, 3}};

TEST(PartScoringFft, EqualsGemmOnRandomLevels) {
  for (int dims : {13, 32}) {
    const Pose3dpsModel model = MixedSizeModel(dims);
    const FeaturePyramid pyr = RandomPyramid(dims, 11 + dims, kSizes);
    const ScoreMaps gemm = TemplateScorer(model, ScoringMethod::kGemm).Score(pyr);
    // 0: the default plane (32); 12 and 20 (not a power of 2): many tiles per
    // level, and tiles of one or two output cells at the levels' edges.
    for (int plane : {0, 12, 20}) {
      const TemplateScorer fft(model, ScoringMethod::kFft, plane);
      ASSERT_NE(fft.fft(), nullptr);
      const ScoreMaps got = fft.Score(pyr);
      EXPECT_EQ(got.model_hash, ModelHash(model));
      ASSERT_EQ(got.levels.size(), gemm.levels.size());
      for (size_t l = 0; l < gemm.levels.size(); ++l) {
        EXPECT_EQ(got.levels[l].rows, gemm.levels[l].rows);
        EXPECT_EQ(got.levels[l].cols, gemm.levels[l].cols);
        EXPECT_EQ(got.levels[l].scale, gemm.levels[l].scale);
        EXPECT_LT(LevelRelDiff(got.levels[l], gemm.levels[l]), 1e-5)
            << "dims " << dims << " plane " << fft.fft()->plane() << " level " << l << " (" << kSizes[l].first
            << "x" << kSizes[l].second << ")";
      }
    }
  }
}

TEST(PartScoringFft, OneLevelEqualsGemmAtTheFeatureStagesScale) {
  // Features in [0, 0.4] as HOG/HDD cells, D = 152, 5x5 templates: the
  // bench's setting, one small level so that the test stays quick.
  SyntheticModelSpec spec;
  spec.parts = 3;
  spec.mixtures = 2;
  spec.feature_dims = 152;
  const Pose3dpsModel model = MakeSyntheticModel(spec);
  FeaturePyramid pyr = RandomPyramid(152, 5, {{33, 41}, {6, 5}});
  for (FeatureLevel& l : pyr.levels) {
    float* f = reinterpret_cast<float*>(l.cells.data);
    for (size_t i = 0; i < l.cells.total(); ++i) f[i] *= 0.4f;
  }
  const ScoreMaps gemm = TemplateScorer(model, ScoringMethod::kGemm).Score(pyr);
  const ScoreMaps fft = TemplateScorer(model, ScoringMethod::kFft).Score(pyr);
  for (size_t l = 0; l < gemm.levels.size(); ++l) EXPECT_LT(LevelRelDiff(fft.levels[l], gemm.levels[l]), 1e-5) << l;
}

TEST(PartScoringFft, ResultsDoNotDependOnTheThreadCount) {
  const int dims = 13;
  const Pose3dpsModel model = MixedSizeModel(dims);
  // Enough planes for several batches (fft_scorer.cc: 32 planes a batch) at plane 12.
  std::vector<std::pair<int, int>> sizes = kSizes;
  sizes.push_back({61, 45});
  const FeaturePyramid pyr = RandomPyramid(dims, 3, sizes);
  const TemplateScorer fft(model, ScoringMethod::kFft, 12);
  std::vector<int> all(pyr.levels.size());
  for (size_t l = 0; l < all.size(); ++l) all[l] = static_cast<int>(l);
  EXPECT_GT(fft.fft()->PlaneCount(pyr, all), 64);
  const ScoreMaps one = fft.Score(pyr, 1);
  for (int threads : {2, 3, 8}) EXPECT_TRUE(SameBytes(one, fft.Score(pyr, threads))) << threads << " threads";
}

TEST(PartScoringFft, RectanglesGoToTheCheaperMethod) {
  const int dims = 13;
  const Pose3dpsModel model = MixedSizeModel(dims);
  const FeaturePyramid pyr = RandomPyramid(dims, 9, {{80, 106}, {80, 106}, {29, 31}, {12, 9}});
  const TemplateScorer fft(model, ScoringMethod::kFft);
  const TemplateScorer gemm(model, ScoringMethod::kGemm);
  // Level 0: all rows but one (dense: FFT, then -inf on that row); level 1:
  // one cell (sparse: GEMM); level 2: the whole level (FFT); level 3: no
  // rectangle (nothing to score: GEMM, all -inf).
  const std::vector<std::vector<CellRect>> rects = {
      {{0, 40, 0, 106}, {41, 80, 0, 106}}, {{10, 11, 20, 21}}, {{0, 29, 0, 31}}, {}};
  EXPECT_TRUE(fft.ScoresByFft(pyr.levels[0], &rects[0]));
  EXPECT_FALSE(fft.ScoresByFft(pyr.levels[1], &rects[1]));
  EXPECT_TRUE(fft.ScoresByFft(pyr.levels[2], &rects[2]));
  EXPECT_FALSE(fft.ScoresByFft(pyr.levels[3], &rects[3]));
  EXPECT_TRUE(fft.ScoresByFft(pyr.levels[1], nullptr));
  EXPECT_FALSE(gemm.ScoresByFft(pyr.levels[0], &rects[0]));
  const ScoreMaps whole = gemm.Score(pyr);
  const ScoreMaps gemm_part = gemm.Score(pyr, 1, &rects);
  const ScoreMaps part = fft.Score(pyr, 1, &rects);
  for (int threads : {2, 3}) EXPECT_TRUE(SameBytes(part, fft.Score(pyr, threads, &rects))) << threads;
  for (size_t l = 0; l < rects.size(); ++l) {
    if (l == 1) ExpectScoredInRects(part, gemm_part, rects, l, 0);  // the GEMM's rectangle
    else ExpectScoredInRects(part, whole, rects, l, 1e-5);
  }
}

// A depth-guided level's mask from a ceiling camera: separate blobs and a
// band. The FFT correlates only the tiles around them (fft_scorer.h), so it
// takes fewer planes and costs less than the whole level, and its scores in
// the rectangles are the whole level's up to rounding.
TEST(PartScoringFft, MaskedLevelsCorrelateOnlyTheTilesAroundTheirRectangles) {
  const int dims = 13;
  const Pose3dpsModel model = MixedSizeModel(dims);
  const FeaturePyramid pyr = RandomPyramid(dims, 11, {{80, 106}, {64, 85}, {40, 50}});
  const TemplateScorer fft(model, ScoringMethod::kFft);
  const TemplateScorer gemm(model, ScoringMethod::kGemm);
  const std::vector<std::vector<CellRect>> rects = {
      {{5, 13, 3, 40}, {13, 21, 10, 35}, {50, 58, 60, 104}, {58, 66, 70, 100}},  // two blobs
      {{30, 38, 0, 85}, {38, 46, 0, 85}},                                          // a band
      {{0, 40, 0, 50}}};                                                           // the whole level
  std::vector<int> all = {0, 1, 2};
  EXPECT_LT(fft.fft()->PlaneCount(pyr, all, &rects), fft.fft()->PlaneCount(pyr, all));
  for (int l : {0, 1}) {
    const FeatureLevel& level = pyr.levels[l];
    EXPECT_LT(fft.fft()->Cost(level.rows(), level.cols(), &rects[l]), fft.fft()->Cost(level.rows(), level.cols()));
    EXPECT_TRUE(fft.ScoresByFft(level, &rects[l])) << "level " << l;
  }
  EXPECT_EQ(fft.fft()->Cost(40, 50, &rects[2]), fft.fft()->Cost(40, 50));
  const ScoreMaps whole = gemm.Score(pyr);
  const ScoreMaps part = fft.Score(pyr, 1, &rects);
  for (int threads : {2, 3}) EXPECT_TRUE(SameBytes(part, fft.Score(pyr, threads, &rects))) << threads;
  for (size_t l = 0; l < rects.size(); ++l) ExpectScoredInRects(part, whole, rects, l, 1e-5);
}

TEST(PartScoringFft, TheStageOptionNamesTheMethod) {
  PartScoringOptions o;
  o.model = "model.json";
  std::string why;
  EXPECT_EQ(o.method, std::string(ScoringMethodName(kDefaultScoringMethod)));
  EXPECT_TRUE(o.Check(&why)) << why;
  o.method = "gemm";
  EXPECT_TRUE(o.Check(&why)) << why;
  o.method = "fftw";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("method: 'fftw'"), std::string::npos) << why;
  ScoringMethod m = ScoringMethod::kGemm;
  ASSERT_TRUE(ParseScoringMethod("fft", &m));
  EXPECT_EQ(m, ScoringMethod::kFft);
  EXPECT_STREQ(ScoringMethodName(ScoringMethod::kGemm), "gemm");
}

}  // namespace
}  // namespace orpose
