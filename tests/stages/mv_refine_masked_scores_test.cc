// Φconf (eq. 6.3, §6.2.4.2) on score maps of the depth-guided pyramid, where
// part scoring writes -inf in every cell outside its eval mask
// (stages/part_scoring/eval_mask.h): those cells have probability 0 before
// the distance transform whatever the Platt fit (also a degenerate A > 0,
// for which Probability(-inf) is 1), the DT and the bilinear reads stay
// finite (values and derivatives), a map that is -inf everywhere gives
// conf 0, the cells survive the EXR round trip, and the multi-view energy
// and its gradient are finite with such maps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/energy.h"
#include "stages/pose3dps/score_maps.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::mvrefine {
namespace {

constexpr float kNotEvaluated = -std::numeric_limits<float>::infinity();

// 12 x 16 cells: background -2, a peak of 6 at (5, 7), the left 5 columns
// and the bottom row not evaluated, one NaN cell.
cv::Mat MaskedMap() {
  cv::Mat m(12, 16, CV_32FC1, cv::Scalar(-2));
  m.at<float>(5, 7) = 6;
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < 5; ++c) m.at<float>(r, c) = kNotEvaluated;
  for (int c = 0; c < m.cols; ++c) m.at<float>(11, c) = kNotEvaluated;
  m.at<float>(2, 12) = std::numeric_limits<float>::quiet_NaN();
  return m;
}

TEST(MvRefineMaskedScores, NotEvaluatedCellsHaveProbabilityZeroWhateverThePlattSign) {
  const cv::Mat m = MaskedMap();
  for (const PlattParams platt : {PlattParams{-1.2, 0.5}, PlattParams{0.7, -0.3}}) {
    const auto raw = ScoreMapConfidence({m}, 8, platt, 0);
    const cv::Mat& v = raw->values();
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols; ++c) {
        const float s = m.at<float>(r, c);
        const double p = v.at<double>(r, c);
        ASSERT_TRUE(std::isfinite(p)) << r << "," << c;
        if (!std::isfinite(s)) {
          EXPECT_EQ(p, 0.0) << "A " << platt.A << " cell " << r << "," << c;
        } else {
          EXPECT_DOUBLE_EQ(p, platt.Probability(s));
        }
      }
    }
  }
}

TEST(MvRefineMaskedScores, DistanceTransformAndReadsStayFinite) {
  const PlattParams platt{-1.2, 0.5};
  const double dt_quad = 0.05, stride = 8;
  const auto conf = ScoreMapConfidence({MaskedMap()}, stride, platt, dt_quad);
  const cv::Mat& v = conf->values();
  const double peak = platt.Probability(6);
  for (int r = 0; r < v.rows; ++r) {
    for (int c = 0; c < v.cols; ++c) {
      const double x = v.at<double>(r, c);
      ASSERT_TRUE(std::isfinite(x)) << r << "," << c;
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
      // The max-form DT: at least the peak's spread, never more than 1.
      const double d2 = (r - 5) * (r - 5) + (c - 7) * (c - 7);
      EXPECT_GE(x + 1e-12, peak - dt_quad * d2) << r << "," << c;
    }
  }
  // A not-evaluated cell next to the peak takes the peak's spread, not 0 or NaN.
  EXPECT_NEAR(v.at<double>(5, 4), peak - dt_quad * 9, 1e-9);
  // Bilinear reads everywhere (also over not-evaluated cells and the image border) are finite.
  for (double u = -20; u < 16 * stride + 20; u += 3.7) {
    for (double y = -20; y < 12 * stride + 20; y += 4.1) {
      double du = 0, dv = 0;
      const double c = conf->At(u, y, &du, &dv);
      ASSERT_TRUE(std::isfinite(c) && std::isfinite(du) && std::isfinite(dv)) << u << "," << y;
    }
  }
  // A map evaluated nowhere: conf 0 everywhere, with or without the DT.
  const cv::Mat none(6, 6, CV_32FC1, cv::Scalar(kNotEvaluated));
  for (double q : {0.0, dt_quad}) {
    const auto z = ScoreMapConfidence({none, none}, stride, platt, q);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) EXPECT_EQ(z->values().at<double>(r, c), 0.0) << q;
  }
}

TEST(MvRefineMaskedScores, SurviveTheExrRoundTripAndTheEnergyIsFinite) {
  const std::string dir = testing_stages::FreshDir("mv_refine_masked");
  ScoreMaps maps;
  for (int j = 0; j < kNumJoints; ++j) {
    maps.joints.push_back(kJointNames[j]);
    maps.mixtures.push_back(2);
  }
  maps.cell_size = 6;
  maps.model_hash = "test";
  ScoreLevel level;
  level.rows = 12;
  level.cols = 16;
  level.scale = 0.75;
  for (int k = 0; k < 2 * kNumJoints; ++k) level.maps.push_back(MaskedMap());
  maps.levels.push_back(level);
  const std::string path = dir + "/frame_000000.exr";
  Status st = WriteScoreMapsExr(path, maps, {});
  ASSERT_TRUE(st.ok()) << st.message();
  ScoreMaps back;
  st = ReadScoreMapsExr(path, &back);
  ASSERT_TRUE(st.ok()) << st.message();
  const cv::Mat& m = back.levels[0].maps[back.Index(0, 1)];
  EXPECT_TRUE(std::isinf(m.at<float>(3, 2)) && m.at<float>(3, 2) < 0) << "-inf is kept";
  EXPECT_EQ(m.at<float>(5, 7), 6.0f);

  // One camera looking down +z from the room origin; stride 8 px per cell.
  CameraCalibration cam;
  cam.name = "cam1";
  cam.width = 128;
  cam.height = 96;
  cam.K << 100, 0, 64, 0, 100, 48, 0, 0, 1;
  const double stride = back.cell_size / back.levels[0].scale;
  ViewInput in;
  in.camera = &cam;
  for (int j = 0; j < kNumJoints; ++j) {
    std::vector<cv::Mat> mixtures;
    for (int k = 0; k < back.mixtures[j]; ++k) mixtures.push_back(back.levels[0].maps[back.Index(j, k)]);
    in.conf[j] = ScoreMapConfidence(mixtures, stride, PlattParams{0.7, -0.3}, 0.05);
  }
  EnergyOptions eo;
  eo.lambda_depth = 0;
  const MultiViewEnergy energy({in}, eo);
  // Points projecting onto not-evaluated cells (left columns, bottom row), the peak, the NaN cell, off the image.
  for (const Eigen::Vector3d& P : {Eigen::Vector3d(-0.5, 0, 1), Eigen::Vector3d(0, 0.45, 1),
                                  Eigen::Vector3d((7.5 * 8 - 64) / 100.0, (5.5 * 8 - 48) / 100.0, 1),
                                  Eigen::Vector3d(0.36, -0.28, 1), Eigen::Vector3d(3, 3, 1)}) {
    for (int j = 0; j < kNumJoints; ++j) {
      Eigen::Vector3d g;
      UnaryTerms t;
      const double e = energy.Unary(j, P, 0, &t, &g);
      ASSERT_TRUE(std::isfinite(e) && g.allFinite()) << P.transpose() << " joint " << j;
      EXPECT_GE(t.conf, 0.0);
      EXPECT_LE(t.conf, 1.0);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace orpose::mvrefine
