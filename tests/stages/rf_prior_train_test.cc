// `orpose train prior` (stages/rf_prior/train_prior.h, §6.3.2, Fig. 6.6a)
// through RunCli: three tiny recordings named <name>_day<D> whose candidates
// come from the test upstream `tcands` (constructed skeletons,
// rf_prior_test_util.h) and MVOR-style ground truth annotating their valid
// ones. The command runs the pipeline per recording, labels the candidates by
// PCK, trains both flip variants, and writes the model, the eval JSON with
// held-out accuracy per layer, the plot and the held-out results, which
// `orpose eval 3d --prior`'s evaluator scores identically; a second run
// writes the same model bytes; bad configs are usage errors naming the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "pipeline/cli.h"
#include "tests/stages/cli_test_util.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/prior_accuracy.h"
#include "stages/eval/results_io.h"
#include "stages/register_stages.h"
#include "stages/rf_prior/prior_model.h"
#include "stages/rf_prior/train_prior.h"
#include "tests/stages/rf_prior_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kPerFrame = 8, kFrames = 10, kCameras = 2;

using Result = testing_stages::CliResult;

Result Cli(std::vector<std::string> args) {
  StageRegistry registry;
  RegisterStages(&registry);
  registry.Register<rfprior_test::TcandsStage>("test candidates");
  CommandTable table;
  AddEngineCommands(&table);
  AddStageCommands(&table);
  return testing_stages::RunCliCaptured(registry, table, args);
}

struct Dataset {
  std::string root, config;
  std::vector<rfprior_test::TestRecording> recordings;
};

const Dataset& Data() {
  static std::unique_ptr<Dataset> d;
  if (!d) {
    d = std::make_unique<Dataset>();
    d->root = testing_stages::FreshDir("rf_prior_train");
    for (int day = 1; day <= 3; ++day) {
      rfprior_test::TestRecording r;
      r.dir = d->root + "/data/day" + std::to_string(day);
      r.name = "tiny_day" + std::to_string(day);
      r.day = day;
      r.cameras = kCameras;
      r.frames = kFrames;
      rfprior_test::MakeRecording(r.dir, r.name, kCameras, kFrames);
      d->recordings.push_back(r);
    }
    rfprior_test::WriteAnnotations(d->root + "/data/annotations.json", d->recordings, kPerFrame);
    std::ofstream(d->root + "/pipeline.yaml") << "workspace: ws\nrecording: data/day1\n"
                                              << "shards: { frames_per_shard: 5 }\n"
                                              << "executor: { threads: 2, progress_interval_s: 1000 }\n"
                                              << "stages:\n  pose3dps: { type: tcands, per_frame: " << kPerFrame
                                              << " }\n";
    d->config = d->root + "/prior.yaml";
    std::ofstream(d->config) << "# test\npipeline: pipeline.yaml\ndataset: data\ntrain: [day1, day2]\n"
                             << "heldout: [day3]\nmodel: out/prior-model.yaml\n"
                             << "forest: { trees: 20, max_depth: 8 }\nauto_context: { layers: 3 }\n";
  }
  return *d;
}

TEST(RfPriorTrain, TrainsWritesModelEvalPlotAndResultsThatEval3dAgreesWith) {
  const Dataset& d = Data();
  Result r = Cli({"train", "prior", d.config, "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string model_path = d.root + "/out/prior-model.yaml";
  EXPECT_NE(r.out.find(model_path), std::string::npos) << r.out;
  rfprior::PriorModel model;
  Status st = rfprior::ReadPriorModel(model_path, &model);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(model.num_layers(), 3);
  EXPECT_EQ(model.forest.trees, 20);
  EXPECT_TRUE(model.flip);
  EXPECT_EQ(model.training.recordings, (std::vector<std::string>{"tiny_day1", "tiny_day2"}));
  const int candidates = 2 * kCameras * kFrames * kPerFrame;
  EXPECT_EQ(model.training.candidates, candidates);
  EXPECT_EQ(model.training.samples, 2 * candidates) << "flipped copies";
  EXPECT_EQ(model.training.frames, 2 * kFrames);
  EXPECT_EQ(model.training.unlabelled, 0);
  // Labels: the annotated (valid) constructed skeletons are the positives.
  int valid = 0;
  for (int day = 1; day <= 2; ++day) {
    for (int c = 0; c < kCameras; ++c) {
      for (int f = 0; f < kFrames; ++f) {
        for (const auto& s : rfprior_test::FrameSamples("tiny_day" + std::to_string(day), c, f, kPerFrame)) valid += s.valid;
      }
    }
  }
  EXPECT_GE(model.training.positives, valid);
  EXPECT_LE(model.training.positives, valid + 10) << "a spurious skeleton rarely lands on an annotated person";
  EXPECT_EQ(model.training.positives + model.training.negatives, candidates);

  json e;
  {
    std::string text;
    ASSERT_TRUE(ReadFileToString(model_path + ".eval.json", &text).ok());
    e = json::parse(text);
  }
  EXPECT_EQ(e["format"], "orpose.rf_prior_eval");
  EXPECT_EQ(e["heldout"]["candidates"], candidates / 2);
  EXPECT_EQ(e["heldout"]["recordings"], json::array({"tiny_day3"}));
  ASSERT_EQ(e["variants"].size(), 2u);
  EXPECT_EQ(e["variants"][0]["flip"], true);
  EXPECT_EQ(e["variants"][0]["is_model"], true);
  EXPECT_EQ(e["variants"][1]["flip"], false);
  EXPECT_EQ(e["variants"][1]["samples"], candidates);
  for (const json& v : e["variants"]) {
    ASSERT_EQ(v["layers"].size(), 3u);
    for (const json& l : v["layers"]) {
      EXPECT_GT(l["heldout"]["accuracy"].get<double>(), 80.0) << l.dump();
      EXPECT_EQ(l["heldout"]["tp"].get<int>() + l["heldout"]["tn"].get<int>() + l["heldout"]["fp"].get<int>() +
                    l["heldout"]["fn"].get<int>(),
                candidates / 2);
    }
    EXPECT_GT(v["train_seconds"].get<double>(), 0);
  }
  // The plot is a PNG.
  std::string png;
  ASSERT_TRUE(ReadFileToString(model_path + ".eval.png", &png).ok());
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // `orpose eval 3d --prior`'s evaluator on the held-out results gives the same accuracies.
  eval::EvalGroundTruth gt;
  ASSERT_TRUE(eval::ReadEvalGroundTruth(d.root + "/data/annotations.json", &gt).ok());
  std::vector<eval::Detection2D> dt;
  st = eval::ReadDetections2D(model_path + ".heldout.json", gt, &dt);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(dt.size(), static_cast<size_t>(candidates / 2));
  const eval::PriorAccuracyResult pa = eval::EvaluatePriorAccuracy(gt.PosePersons(), dt, {});
  ASSERT_EQ(pa.layers.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(pa.layers[k].accuracy, e["variants"][0]["layers"][k]["heldout"]["accuracy"].get<double>());
  }
  EXPECT_EQ(pa.valid, e["heldout"]["positives"].get<int>());
  // The same data and seed: the same model bytes (the pipeline is cached now).
  std::string first, second;
  ASSERT_TRUE(ReadFileToString(model_path, &first).ok());
  r = Cli({"train", "prior", d.config, "--set", "compare_flip=false"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(ReadFileToString(model_path, &second).ok());
  EXPECT_EQ(first, second);
}

TEST(RfPriorTrain, WithoutHeldOutOnlyTrainingAccuracy) {
  const Dataset& d = Data();
  // A --set path resolves against the working directory: give it absolute.
  Result r = Cli({"train", "prior", d.config, "--set", "heldout=[]", "--set", "model=" + d.root + "/out2/p.json", "--set",
                  "auto_context.layers=2", "--set", "auto_context.context=out_of_fold"});
  ASSERT_EQ(r.code, 0) << r.err;
  rfprior::PriorModel m;
  ASSERT_TRUE(rfprior::ReadPriorModel(d.root + "/out2/p.json", &m).ok());
  EXPECT_EQ(m.num_layers(), 2);
  EXPECT_EQ(m.auto_context.context, "out_of_fold");
  std::string text;
  ASSERT_TRUE(ReadFileToString(d.root + "/out2/p.json.eval.json", &text).ok());
  const json e = json::parse(text);
  EXPECT_TRUE(e["heldout"].is_null());
  EXPECT_TRUE(e["variants"][0]["layers"][0]["heldout"].is_null());
  EXPECT_GT(e["variants"][0]["layers"][1]["train"]["accuracy"].get<double>(), 80.0);
  EXPECT_FALSE(fs::exists(d.root + "/out2/p.json.eval.png"));
}

TEST(RfPriorTrain, BadConfigsAreUsageErrorsNamingTheKey) {
  const Dataset& d = Data();
  Result r = Cli({"train", "prior", d.config, "--set", "forest.tress=5"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("tress"), std::string::npos) << r.err;
  r = Cli({"train", "prior", d.config, "--set", "heldout=[day1]"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("heldout"), std::string::npos) << r.err;
  r = Cli({"train", "prior", d.config, "--set", "model=" + d.root + "/out/m.txt"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find(".yaml"), std::string::npos) << r.err;
  r = Cli({"train", "prior", d.config, "--set", "mirror_axis=z"});
  EXPECT_EQ(r.code, kExitUsage);
  r = Cli({"train", "prior", d.root + "/absent.yaml"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("absent.yaml"), std::string::npos) << r.err;
  // A recording that is not there: the work fails (exit 1) and says which.
  r = Cli({"train", "prior", d.config, "--set", "train=[day9]", "--set", "heldout=[]"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("day9"), std::string::npos) << r.err;
  // `train parts` is still there.
  r = Cli({"train", "parts", "--help"});
  EXPECT_EQ(r.code, 0);
}

}  // namespace
}  // namespace orpose
