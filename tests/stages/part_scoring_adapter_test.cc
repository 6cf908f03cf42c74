// The features -> part scoring adapter (feature_adapter.h) and the four
// per-view stages through the engine: depth_decode -> features ->
// part_scoring -> pose3dps on a tiny recording with a random (untrained)
// model of the right shape, cached the second time.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "stages/features/feature_set.h"
#include "stages/part_scoring/feature_adapter.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/synthetic_model.h"
#include "tests/pipeline/fixtures.h"
#include "tests/stages/engine_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using testing_stages::FreshDir;

features::FeaturePyramid RampPyramid(const features::FeatureOptions& opts) {
  cv::Mat bgr(120, 160, CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 3 % 256, y * 5 % 256, (x * y) % 256);
  features::FeatureInput in{bgr, cv::Mat(), {}};
  features::FeaturePyramid pyr;
  const Status st = ComputeFeaturePyramid(in, opts, 1, &pyr);
  EXPECT_TRUE(st.ok()) << st.message();
  return pyr;
}

TEST(FeatureAdapter, ScoringCellIsTheHistogramCellWithTheSameCentre) {
  features::FeatureOptions opts;
  opts.descriptors = {"ihog"};
  const features::FeaturePyramid pyr = RampPyramid(opts);
  FeaturePyramid out;
  ASSERT_TRUE(ScoringPyramidFromFeatures(pyr, &out).ok());
  EXPECT_EQ(out.descriptors, std::vector<std::string>{"ihog"});
  EXPECT_EQ(out.feature_dims, 32);  // FMP's 31 + truncation
  EXPECT_EQ(out.cell_size, 6);
  ASSERT_EQ(out.levels.size(), pyr.levels.size());
  for (size_t l = 0; l < pyr.levels.size(); ++l) {
    const features::FeatureLevel& f = pyr.levels[l];
    const features::LevelGeometry& g = f.geometry;
    const FeatureLevel& s = out.levels[l];
    EXPECT_DOUBLE_EQ(s.scale, g.scale_x);
    EXPECT_EQ(s.rows(), g.out_y + 2);  // histogram cells: the cells inside the image
    EXPECT_EQ(s.cols(), g.out_x + 2);
    EXPECT_LE((s.cols() - 0.5) * 6 / s.scale - 0.5, 160 + 6 / s.scale) << "no cell centre beyond the image";
    // Scoring cell (r, c) is centred on ((c + 0.5) cs / s - 0.5); the
    // features' padded cell (r + pad - 1, c + pad - 1) is histogram cell
    // (r, c), whose level pixels are [c cs, (c + 1) cs): the same centre.
    for (int r : {0, 1, s.rows() / 2, s.rows() - 1}) {
      for (int c : {0, 2, s.cols() - 1}) {
        const float* a = s.cell(r, c);
        const float* b = f.Cell(r + pyr.pad - 1, c + pyr.pad - 1);
        for (int d = 0; d < 32; ++d) ASSERT_EQ(a[d], b[d]) << "level " << l << " cell " << r << "," << c;
      }
    }
    // Histogram cell 0 is FMP padding (truncation 1); histogram cell 1 is
    // the first interior cell (truncation 0).
    EXPECT_EQ(s.cell(0, 0)[31], 1.0f);
    if (g.out_x > 0 && g.out_y > 0) {
      EXPECT_EQ(s.cell(1, 1)[31], 0.0f);
    }
  }
}

TEST(FeatureAdapter, LeavesOutLevelsTheDepthGuideDidNotCompute) {
  features::FeatureOptions opts;
  opts.descriptors = {"ihog"};
  features::FeaturePyramid pyr = RampPyramid(opts);
  ASSERT_GE(pyr.levels.size(), 3u);
  pyr.levels[1].computed = false;
  FeaturePyramid out;
  ASSERT_TRUE(ScoringPyramidFromFeatures(pyr, &out).ok());
  ASSERT_EQ(out.levels.size(), pyr.levels.size() - 1);
  EXPECT_DOUBLE_EQ(out.levels[1].scale, pyr.levels[2].geometry.scale_x);
  for (auto& l : pyr.levels) l.computed = false;
  EXPECT_FALSE(ScoringPyramidFromFeatures(pyr, &out).ok());
}

TEST(FeatureAdapter, ExrSourceNamesTheMissingFile) {
  FeaturesExrSource source;
  FeaturePyramid out;
  const Status st = source.Load({FreshDir("adapter_missing")}, 0, 7, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("frame_000007.exr"), std::string::npos) << st.message();
}

TEST(Pose3dpsEngine, FourStagesRunThroughTheEngineAndAreCachedTheSecondTime) {
  const std::string root = FreshDir("pose3dps_engine");
  testing_stages::MakeTinyRecording(root + "/rec", 2, 4);
  SyntheticModelSpec spec;
  spec.pairwise = PairwiseType::kPsi3D4;
  spec.feature_dims = 32;
  spec.mixtures = 2;
  spec.filter_rows = spec.filter_cols = 3;
  Pose3dpsModel model = MakeSyntheticModel(spec);
  model.descriptors = {"ihog"};
  ASSERT_TRUE(WriteModelJson(root + "/model.json", model).ok());
  {
    std::ofstream out(root + "/pipeline.yaml");
    out << "workspace: " << root << "/ws\n"
        << "recording: " << root << "/rec\n"
        << "shards: { frames_per_shard: 2 }\n"
        << "executor: { threads: 2, progress_interval_s: 1000 }\n"
        << "stages:\n"
        << "  depth_decode: { median_window: 3 }\n"
        << "  features: { descriptors: [ihog], filter_cells: 3 }\n"
        << "  part_scoring: { model: " << root << "/model.json }\n"
        << "  pose3dps: { model: " << root << "/model.json, threshold: -1.0e9, max_candidates: 5 }\n";
  }
  testing_stages::ExpectRunThenCached(root + "/pipeline.yaml", 16);  // 4 stages x 2 views x 2 chunks
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root + "/ws/cache/pose3dps")) {
    if (e.path().extension() != ".json" || e.path().filename().string().rfind("frame_", 0) != 0) continue;
    ++files;
    std::string text;
    ASSERT_TRUE(ReadFileToString(e.path().string(), &text).ok());
    const nlohmann::json j = nlohmann::json::parse(text);
    EXPECT_EQ(j["format"], "orpose.skeleton_candidates");
    EXPECT_EQ(j["model_hash"], ModelHash(model));
    ASSERT_FALSE(j["candidates"].empty());  // threshold -1e9: every frame has candidates
    EXPECT_LE(j["candidates"].size(), 5u);
    for (const auto& joint : j["candidates"][0]["joints"]) {
      if (joint.is_null()) continue;
      EXPECT_TRUE(joint["camera"].is_array()) << "psi3d_4 places joints only where there is depth";
    }
  }
  EXPECT_EQ(files, 8);
}

}  // namespace
}  // namespace orpose
