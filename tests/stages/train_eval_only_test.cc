// `orpose train parts --eval-only` (stages/train/eval_only.h): the held-out
// evaluation of an existing model gives the numbers training wrote for the
// same options, leaves training's files alone, a depth-guided pyramid that
// needs every cell of every level gives the full pyramid's numbers (the
// part-scoring mask is exact), and a missing model is an error naming it.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/generator.h"
#include "datasets/synth_config.h"
#include "io/atomic_file.h"
#include "stages/train/eval_only.h"
#include "stages/train/trainer.h"
#include "tests/pipeline/fixtures.h"
#include "tests/stages/train_test_util.h"

namespace orpose::train {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string MakeDataset() { return testing_stages::MakeTinyTrainDataset("train_eval_only_data"); }

// A small psi3d_4 model on I-HOG + HDD (the default model's kind), short schedule.
TrainPartsOptions Options(const std::string& out) {
  TrainPartsOptions o;
  o.name = "eval-only";
  o.output = out + "/model.json";
  o.workdir = out + "/work";
  o.dataset.root = MakeDataset();
  o.dataset.recordings = {"day1"};
  o.features.descriptors = {"ihog", "hdd"};
  o.features.levels_per_octave = 5;
  o.model.pairwise = "psi3d_4";
  o.model.mixtures = 2;
  o.schedule.part_negatives = 100;
  o.schedule.joint_rounds = 1;
  o.schedule.latent_rounds = 0;
  o.schedule.mine_negative_frames = 6;
  o.schedule.mine_positive_frames = 6;
  o.evaluation.recordings = {"day2"};
  o.evaluation.max_frames = 12;
  o.threads = 2;
  return o;
}

// The trained model of every test here (trained once).
const TrainPartsOptions& Trained() {
  static const TrainPartsOptions o = [] {
    TrainPartsOptions t = Options(testing_stages::FreshDir("train_eval_only_model"));
    const Status st = TrainParts(t);
    EXPECT_TRUE(st.ok()) << st.message();
    return t;
  }();
  return o;
}

json ReadJson(const std::string& path) {
  std::string text;
  EXPECT_TRUE(ReadFileToString(path, &text).ok()) << path;
  return text.empty() ? json() : json::parse(text);
}

// The accuracy numbers of an evaluation JSON (not its times or paths).
void ExpectSameScores(const json& a, const json& b, const std::string& what) {
  for (const char* k : {"frames", "persons", "detections", "pck_thesis", "pck_mvor", "ap_voc_normal", "ap_voc_difficult"})
    EXPECT_EQ(a[k], b[k]) << what << ": " << k;
}

TEST(TrainEvalOnly, GivesTheNumbersTrainingWroteAndLeavesTrainingsFilesAlone) {
  const TrainPartsOptions& o = Trained();
  const std::string stem = o.output.substr(0, o.output.size() - 5);
  std::string model_before, eval_before, results_before;
  ASSERT_TRUE(ReadFileToString(o.output, &model_before).ok());
  ASSERT_TRUE(ReadFileToString(stem + ".eval.json", &eval_before).ok());
  ASSERT_TRUE(ReadFileToString(stem + ".results.json", &results_before).ok());
  const json trained = json::parse(eval_before);
  TrainPartsOptions e = o;
  e.threads = 1;  // another thread count: results do not depend on it
  json out;
  std::string written;
  const Status st = EvaluateOnly(e, {}, &out, &written);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(written, stem + ".eval-only.json");
  ExpectSameScores(out, trained, "eval-only vs training's .eval.json");
  ExpectSameScores(ReadJson(written), trained, "the written eval-only JSON");
  EXPECT_GT(trained["persons"].get<int>(), 5);
  EXPECT_EQ(out["features"]["pyramid"], "full");
  EXPECT_EQ(out["cells_per_frame"]["evaluated_fraction"].get<double>(), 1.0);
  EXPECT_GT(out["timing_s_per_frame"]["scoring"].get<double>(), 0);
  std::string results;
  ASSERT_TRUE(ReadFileToString(stem + ".eval-only.results.json", &results).ok());
  EXPECT_EQ(results, results_before) << "the same detections, to the byte";
  std::string model_after, eval_after, results_after;
  ASSERT_TRUE(ReadFileToString(o.output, &model_after).ok());
  ASSERT_TRUE(ReadFileToString(stem + ".eval.json", &eval_after).ok());
  ASSERT_TRUE(ReadFileToString(stem + ".results.json", &results_after).ok());
  EXPECT_EQ(model_after, model_before);
  EXPECT_EQ(eval_after, eval_before);
  EXPECT_EQ(results_after, results_before);
}

TEST(TrainEvalOnly, ADepthGuidedPyramidThatNeedsEveryCellScoresAsTheFullOne) {
  const TrainPartsOptions& o = Trained();
  const json trained = ReadJson(o.output.substr(0, o.output.size() - 5) + ".eval.json");
  TrainPartsOptions e = o;
  e.features.pyramid = "depth_guided";
  e.features.margin_levels = 64;          // every level for every block with depth
  e.features.holes_all_levels = true;     // and for blocks without
  EvalOnlyOptions eo;
  eo.out_path = fs::path(o.output).parent_path().string() + "/guided-all.json";
  json all;
  Status st = EvaluateOnly(e, eo, &all);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(all["cells_per_frame"]["evaluated_fraction"].get<double>(), 1.0);
  EXPECT_EQ(all["cells_per_frame"]["features_fraction"].get<double>(), 1.0);
  EXPECT_EQ(all["cells_per_frame"]["scored_fraction"].get<double>(), 1.0);
  ExpectSameScores(all, trained, "guided, every cell");
  EXPECT_EQ(all["features"]["model_height_px"].get<double>(), o.model.model_height_px)
      << "the model records the height its templates match";

  // The default guide evaluates fewer cells; its numbers are its own.
  e.features.margin_levels = 0;
  e.features.holes_all_levels = false;
  eo.out_path = fs::path(o.output).parent_path().string() + "/guided-0.json";
  json tight;
  st = EvaluateOnly(e, eo, &tight);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_LT(tight["cells_per_frame"]["evaluated_fraction"].get<double>(), 1.0);
  EXPECT_LT(tight["cells_per_frame"]["scored_fraction"].get<double>(), 1.0) << "scoring skips cells too";
  EXPECT_GE(tight["cells_per_frame"]["scored_fraction"].get<double>(),
            tight["cells_per_frame"]["evaluated_fraction"].get<double>());
  EXPECT_LT(tight["cells_per_frame"]["feature_cells_computed"].get<double>(),
            all["cells_per_frame"]["feature_cells_computed"].get<double>());
  EXPECT_EQ(tight["frames"], trained["frames"]);
  EXPECT_TRUE(fs::exists(eo.out_path));
}

TEST(TrainEvalOnly, AMissingModelIsAnErrorNamingIt) {
  TrainPartsOptions o = Options(testing_stages::FreshDir("train_eval_only_missing"));
  json out;
  const Status st = EvaluateOnly(o, {}, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(o.output), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("does not exist"), std::string::npos) << st.message();
  EXPECT_FALSE(fs::exists(o.output.substr(0, o.output.size() - 5) + ".eval-only.json"));
}

TEST(TrainEvalOnly, RefusesToOverwriteWhatTrainingWrote) {
  const TrainPartsOptions& o = Trained();
  const std::string stem = o.output.substr(0, o.output.size() - 5);
  for (const std::string& target : {o.output, stem + ".eval.json", stem + ".train.json"}) {
    EvalOnlyOptions eo;
    eo.out_path = target;
    json out;
    const Status st = EvaluateOnly(o, eo, &out);
    EXPECT_FALSE(st.ok()) << target;
    EXPECT_NE(st.message().find("would overwrite"), std::string::npos) << st.message();
  }
}

TEST(TrainPartsOptions, TrainingRefusesADepthGuidedPyramid) {
  TrainPartsOptions o = Options(testing_stages::FreshDir("train_eval_only_guided_training"));
  o.features.pyramid = "depth_guided";
  std::string why;
  EXPECT_TRUE(o.Check(&why)) << why << ": evaluation may use it";
  EXPECT_FALSE(o.CheckForTraining(&why));
  EXPECT_NE(why.find("features.pyramid"), std::string::npos) << why;
  const Status st = TrainParts(o);
  EXPECT_FALSE(st.ok());
}

}  // namespace
}  // namespace orpose::train
