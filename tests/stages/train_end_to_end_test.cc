// `orpose train parts` end to end on rendered frames (datasets/): a model
// trained on one small synthetic recording finds the people of a held-out
// recording (PCK and AP from the held-out evaluation), and training stopped
// after a step and resumed gives the same model bytes as one uninterrupted run.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/generator.h"
#include "datasets/synth_config.h"
#include "io/atomic_file.h"
#include "stages/pose3dps/model_io.h"
#include "stages/train/examples.h"
#include "stages/train/mining.h"
#include "stages/train/mixtures.h"
#include "stages/train/trainer.h"
#include "stages/train/training_data.h"
#include "tests/pipeline/fixtures.h"
#include "tests/stages/train_test_util.h"

namespace orpose::train {
namespace {
namespace fs = std::filesystem;

std::string MakeDataset() { return testing_stages::MakeTinyTrainDataset("train_e2e_data"); }

TrainPartsOptions Options(const std::string& out) {
  TrainPartsOptions o;
  o.name = "e2e";
  o.output = out + "/model.json";
  o.workdir = out + "/work";
  o.dataset.root = MakeDataset();
  o.dataset.recordings = {"day1"};
  o.features.descriptors = {"ihog"};
  o.features.levels_per_octave = 5;
  o.model.pairwise = "psi2d";
  o.model.mixtures = 2;
  o.schedule.part_negatives = 100;
  o.schedule.mine_negative_frames = 6;
  o.schedule.mine_positive_frames = 6;
  o.threads = 2;
  return o;
}

TEST(TrainParts, AModelTrainedOnRenderedFramesFindsPeopleInAHeldOutRecording) {
  const std::string out = testing_stages::FreshDir("train_e2e_heldout");
  TrainPartsOptions o = Options(out);
  o.evaluation.recordings = {"day2"};
  TrainSummary summary;
  const Status st = TrainParts(o, &summary);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_GT(summary.positives, 10);
  Pose3dpsModel model;
  ASSERT_TRUE(ReadModelJson(o.output, &model).ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(out + "/model.eval.json", &text).ok());
  const nlohmann::json eval = nlohmann::json::parse(text);
  ASSERT_TRUE(ReadFileToString(out + "/model.train.json", &text).ok());
  const nlohmann::json train = nlohmann::json::parse(text);
  EXPECT_GT(train["peak_rss_mb"].get<double>(), 0);
  for (const auto& step : train["steps"]) EXPECT_FALSE(step["qp_passes"].empty());
  RecordProperty("pck_thesis", eval["pck_thesis"]["mean"].dump());
  RecordProperty("ap_voc_normal", eval["ap_voc_normal"].dump());
  std::printf("held-out: PCK (thesis) %.1f %%, head %.1f %%, AP N %.3f over %d persons\n",
              eval["pck_thesis"]["mean"].get<double>(), eval["pck_thesis"]["Head"].get<double>(),
              eval["ap_voc_normal"].get<double>(), eval["persons"].get<int>());
  EXPECT_GT(eval["persons"].get<int>(), 5);
  // An untrained (zero-template) model scores ~0 % here; these are far
  // below what training reaches and far above chance.
  EXPECT_GT(eval["pck_thesis"]["Head"].get<double>(), 30.0);
  EXPECT_GT(eval["ap_voc_normal"].get<double>(), 0.2);
}

TEST(TrainParts, StoppedAndResumedGivesTheSameModelAsOneRun) {
  const std::string a = testing_stages::FreshDir("train_e2e_resume_a");
  const std::string b = testing_stages::FreshDir("train_e2e_resume_b");
  TrainPartsOptions oa = Options(a), ob = Options(b);
  oa.schedule.joint_rounds = ob.schedule.joint_rounds = 1;
  oa.schedule.latent_rounds = ob.schedule.latent_rounds = 1;
  oa.threads = 1;  // and another thread count
  oa.stop_after_step = 2;
  ASSERT_TRUE(TrainParts(oa).ok());
  EXPECT_FALSE(fs::exists(oa.output)) << "stopped before the end: no model yet";
  oa.stop_after_step = 0;
  ASSERT_TRUE(TrainParts(oa).ok());
  ASSERT_TRUE(TrainParts(ob).ok());
  std::string ma, mb;
  ASSERT_TRUE(ReadFileToString(oa.output, &ma).ok());
  ASSERT_TRUE(ReadFileToString(ob.output, &mb).ok());
  EXPECT_EQ(ma, mb);
}

// #5's synthetic sanity check: a hand-built model whose templates are the
// features of a rendered person (one mixture, means at the person's own
// offsets) finds that person again, with psi2D and psi3D^4.
TEST(HandBuiltModel, TemplatesFromARenderedPersonRecoverThatPerson) {
  DatasetOptions d;
  d.root = MakeDataset();
  std::unique_ptr<Dataset> data;
  ASSERT_TRUE(Dataset::Open(d, &data, {"day1"}).ok());
  features::FeatureOptions fo;
  fo.descriptors = {"ihog", "hdd"};
  fo.levels_per_octave = 5;
  ModelShapeOptions shape;
  shape.mixtures = 1;
  int tested = 0;
  for (const FrameEntry& e : data->frames()) {
    if (e.poses.empty() || tested >= 2) continue;
    LoadedFrame frame;
    FeaturePyramid pyr;
    ASSERT_TRUE(LoadFrame(*data, e, false, &frame).ok());
    ASSERT_TRUE(FramePyramid(frame, fo, &pyr).ok());
    const std::vector<PositiveExample> pos = ExtractPositives(frame, pyr, shape, 10, {});
    if (pos.empty() || !pos[0].has_3d()) continue;
    ++tested;
    for (const char* pairwise : {"psi2d", "psi3d_4"}) {
      shape.pairwise = pairwise;
      MixtureAssignment mix;
      mix.labels.assign(1, std::vector<int>(kNumJoints, 0));
      Pose3dpsModel model =
          MakeModelShape({pos[0]}, mix, MvorTreeParents(), shape, pyr.descriptors, pyr.feature_dims, pyr.cell_size);
      const int len = shape.filter_cells * shape.filter_cells * pyr.feature_dims;
      for (int j = 0; j < kNumJoints; ++j) {
        const float* patch = pos[0].patches.data() + static_cast<size_t>(j) * len;
        double mean = 0;
        for (int i = 0; i < len; ++i) mean += patch[i];
        mean /= len;
        MixtureModel& m = model.parts[j].mixtures[0];
        for (int i = 0; i < len; ++i) m.filter[i] = static_cast<float>(patch[i] - mean);
        if (model.parts[j].parent < 0) continue;
        for (size_t k = 0; k < m.deformation.size(); ++k) {
          if (m.deformation[k] < 0) m.deformation[k] = -0.05;  // the quadratic terms
        }
        if (model.pairwise == PairwiseType::kPsi3D4) m.deformation[0] = -2.0;  // |d3D| (metres)
      }
      InferOptions infer;
      infer.detection.threshold = -1e9;
      std::vector<SkeletonCandidate> found;
      ASSERT_TRUE(DetectFrame(model, frame, fo, infer, &found).ok());
      ASSERT_FALSE(found.empty());
      const SkeletonCandidate& best = found[0];
      EXPECT_EQ(best.level, pos[0].level) << pairwise;
      int near = 0;
      for (int j = 0; j < kNumJoints; ++j) {
        near += std::abs(best.joints[j].cell_row - pos[0].row[j]) <= 1 &&
                std::abs(best.joints[j].cell_col - pos[0].col[j]) <= 1;
      }
      EXPECT_GE(near, 9) << pairwise << ": joints within one cell of the person's";
    }
  }
  EXPECT_EQ(tested, 2);
}

}  // namespace
}  // namespace orpose::train
