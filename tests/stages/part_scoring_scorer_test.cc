// Part scoring: the GEMM scorer against the direct correlation, mixed
// template sizes, and the score-map EXR contract (score_maps.h). The FFT
// scorer against the GEMM one: part_scoring_fft_test.cc.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/score_maps.h"
#include "stages/pose3dps/synthetic_model.h"
#include "tests/pipeline/fixtures.h"

namespace orpose {
namespace {

FeaturePyramid RandomPyramid(int dims, uint32_t seed, std::vector<std::pair<int, int>> sizes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0, 1);
  FeaturePyramid p;
  p.descriptors = {"synthetic"};
  p.feature_dims = dims;
  p.cell_size = 6;
  double scale = 1;
  for (auto [rows, cols] : sizes) {
    FeatureLevel l = MakeFeatureLevel(rows, cols, dims, scale);
    float* f = reinterpret_cast<float*>(l.cells.data);
    for (size_t i = 0; i < l.cells.total(); ++i) f[i] = u01(rng);
    p.levels.push_back(l);
    scale *= std::pow(2.0, -1.0 / 5);
  }
  return p;
}

Pose3dpsModel MixedSizeModel(int dims) {
  SyntheticModelSpec spec;
  spec.parts = 4;
  spec.mixtures = 3;
  spec.feature_dims = dims;
  Pose3dpsModel m = MakeSyntheticModel(spec);
  // Other template sizes for two parts (even and odd): groups in the scorer.
  std::mt19937 rng(3);
  std::normal_distribution<float> n01(0, 1);
  m.parts[1].filter_rows = 4;
  m.parts[1].filter_cols = 6;
  m.parts[2].filter_rows = 3;
  m.parts[2].filter_cols = 1;
  for (int i : {1, 2}) {
    for (MixtureModel& mx : m.parts[i].mixtures) {
      mx.filter.resize(static_cast<size_t>(m.parts[i].filter_rows) * m.parts[i].filter_cols * dims);
      for (float& f : mx.filter) f = n01(rng);
    }
  }
  EXPECT_TRUE(m.Validate().ok()) << m.Validate().message();
  return m;
}

TEST(PartScoring, GemmEqualsDirectCorrelation) {
  const int dims = 13;
  const Pose3dpsModel model = MixedSizeModel(dims);
  // Levels smaller than the templates included (3 x 2).
  const FeaturePyramid pyr = RandomPyramid(dims, 1, {{17, 23}, {12, 9}, {5, 7}, {3, 2}});
  const ScoreMaps ref = ScoreNaive(model, pyr);
  for (int threads : {1, 3}) {
    const ScoreMaps fast = TemplateScorer(model, ScoringMethod::kGemm).Score(pyr, threads);
    ASSERT_EQ(fast.levels.size(), ref.levels.size());
    EXPECT_EQ(fast.model_hash, ModelHash(model));
    for (size_t l = 0; l < ref.levels.size(); ++l) {
      ASSERT_EQ(fast.levels[l].maps.size(), ref.levels[l].maps.size());
      for (size_t m = 0; m < ref.levels[l].maps.size(); ++m) {
        const cv::Mat& a = fast.levels[l].maps[m];
        const cv::Mat& b = ref.levels[l].maps[m];
        ASSERT_EQ(a.size(), b.size());
        for (int r = 0; r < a.rows; ++r) {
          for (int c = 0; c < a.cols; ++c) {
            ASSERT_NEAR(a.at<float>(r, c), b.at<float>(r, c), 1e-4 * (1 + std::fabs(b.at<float>(r, c))))
                << "level " << l << " map " << m << " at " << r << "," << c;
          }
        }
      }
    }
  }
}

TEST(PartScoring, RectanglesScoreTheirCellsAsTheWholeLevelAndNothingElse) {
  const int dims = 13;
  const Pose3dpsModel model = MixedSizeModel(dims);
  const FeaturePyramid pyr = RandomPyramid(dims, 4, {{17, 23}, {12, 9}, {5, 7}, {6, 8}});
  const ScoreMaps whole = TemplateScorer(model, ScoringMethod::kGemm).Score(pyr);
  // At the corners and edges, inside, one cell, a whole row, none; the
  // whole level as one rectangle.
  const std::vector<std::vector<CellRect>> rects = {
      {{0, 2, 0, 5}, {7, 8, 3, 4}, {14, 17, 19, 23}, {9, 12, 0, 23}}, {{3, 9, 2, 7}}, {}, {{0, 6, 0, 8}}};
  for (int threads : {1, 3}) {
    const ScoreMaps part = TemplateScorer(model, ScoringMethod::kGemm).Score(pyr, threads, &rects);
    ASSERT_EQ(part.levels.size(), whole.levels.size());
    for (size_t l = 0; l < whole.levels.size(); ++l) {
      cv::Mat in(whole.levels[l].rows, whole.levels[l].cols, CV_8U, cv::Scalar(0));
      for (const CellRect& b : rects[l])
        in(cv::Range(b.row_begin, b.row_end), cv::Range(b.col_begin, b.col_end)).setTo(1);
      for (size_t m = 0; m < whole.levels[l].maps.size(); ++m) {
        const cv::Mat& a = part.levels[l].maps[m];
        const cv::Mat& b = whole.levels[l].maps[m];
        ASSERT_EQ(a.size(), b.size());
        for (int r = 0; r < a.rows; ++r) {
          for (int c = 0; c < a.cols; ++c) {
            if (l == 3) {
              ASSERT_EQ(a.at<float>(r, c), b.at<float>(r, c)) << "the whole level: the same GEMM";
            } else if (in.at<uint8_t>(r, c)) {
              ASSERT_NEAR(a.at<float>(r, c), b.at<float>(r, c), 1e-5 * (1 + std::fabs(b.at<float>(r, c))))
                  << "level " << l << " map " << m << " at " << r << "," << c;
            } else {
              ASSERT_EQ(a.at<float>(r, c), -std::numeric_limits<float>::infinity()) << "not evaluated";
            }
          }
        }
      }
    }
  }
}

TEST(PartScoring, ScoreMapsExrRoundTripsByChannelName) {
  const int dims = 5;
  const Pose3dpsModel model = MixedSizeModel(dims);
  const FeaturePyramid pyr = RandomPyramid(dims, 2, {{10, 14}, {8, 11}, {6, 9}});
  const ScoreMaps maps = TemplateScorer(model).Score(pyr);
  const std::string path = testing_stages::FreshDir("part_scoring_exr") + "/frame_000003.exr";
  ASSERT_TRUE(WriteScoreMapsExr(path, maps, {{"camera", "cam1"}, {"group", "3"}}).ok());
  ScoreMaps back;
  std::map<std::string, std::string> meta;
  Status st = ReadScoreMapsExr(path, &back, &meta);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(back.joints, maps.joints);
  EXPECT_EQ(back.mixtures, maps.mixtures);
  EXPECT_EQ(back.model_hash, maps.model_hash);
  EXPECT_EQ(meta["camera"], "cam1");
  EXPECT_EQ(meta["bias"], "excluded");
  EXPECT_EQ(meta["level_offsets"], "0 10 18");
  ASSERT_EQ(back.levels.size(), 3u);
  for (size_t l = 0; l < 3; ++l) {
    EXPECT_EQ(back.levels[l].scale, maps.levels[l].scale);  // exact decimals
    for (int m = 0; m < maps.num_maps(); ++m) {
      EXPECT_EQ(cv::norm(back.levels[l].maps[m], maps.levels[l].maps[m], cv::NORM_INF), 0.0);
    }
  }
  // A reader asking for a channel that is not there, by name: the contract's names.
  EXPECT_EQ(ScoreMaps::ChannelName("left_wrist", 5), "left_wrist.m5");
}

TEST(PartScoring, PyramidShapeIsChecked) {
  FeaturePyramid p = RandomPyramid(4, 1, {{5, 5}});
  EXPECT_TRUE(CheckFeaturePyramid(p, "features").ok());
  p.feature_dims = 5;
  Status st = CheckFeaturePyramid(p, "features");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("level 0: 4 values per cell, the pyramid declares 5"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace orpose
