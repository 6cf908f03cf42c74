// The rf_prior stage's `threshold` (stages/rf_prior/rf_prior_stage.h): by
// default (unset, or any negative value) the model file's own threshold
// (prior_model.h, the P(valid) `orpose train prior` reported accuracies at);
// an explicit value in [0, 1] overrides it. The threshold in effect is the
// one recorded in every output file's "prior_model" header.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/recording.h"
#include "stages/rf_prior/prior_candidates.h"
#include "stages/rf_prior/prior_model.h"
#include "stages/rf_prior/rf_prior_stage.h"
#include "tests/stages/rf_prior_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

using DirContext = rfprior_test::UpstreamDirsContext;

// Runs rf_prior with `threshold` ("" = unset) over the upstream in `in`;
// returns the thresholds recorded and the rejected flags of every candidate.
void RunPrior(const Recording& rec, const std::string& model, const std::string& in, const std::string& out,
              const std::string& threshold, std::vector<double>* recorded, std::vector<bool>* rejected,
              std::vector<double>* priors) {
  RfPriorStage stage;
  ConfigNode node = ConfigNode::Map();
  node.Set("model", ConfigNode::Scalar(model));
  if (!threshold.empty()) node.Set("threshold", ConfigNode::Scalar(threshold));
  const Status st = stage.Configure(node, "stages.rf_prior");
  ASSERT_TRUE(st.ok()) << st.message();
  DirContext ctx(rec, out, {in});
  const ShardSummary sum = stage.Run(ctx, ShardId{{0}, 0, 4});
  ASSERT_TRUE(sum.ok()) << sum.message;
  ASSERT_EQ(sum.items_ok, 4);
  for (int g = 0; g < 4; ++g) {
    rfprior::PriorCandidatesFile f;
    ASSERT_TRUE(rfprior::ReadPriorCandidates(out + "/" + RfPriorFileName(g), &f).ok());
    recorded->push_back(f.doc["prior_model"]["threshold"].get<double>());
    for (const auto& c : f.doc["candidates"]) {
      rejected->push_back(c["prior_rejected"].get<bool>());
      priors->push_back(c["prior"].get<double>());
    }
  }
}

TEST(RfPriorThreshold, DefaultsToTheModelsThresholdAndAnExplicitValueWins) {
  const std::string root = testing_stages::FreshDir("rf_prior_threshold");
  const std::string rec_dir = root + "/tiny_day1";
  rfprior_test::MakeRecording(rec_dir, "tiny_day1", 1, 4);
  Recording rec;
  ASSERT_TRUE(Recording::Open(rec_dir, &rec).ok());
  // A small model whose file says 0.8 (not the old fixed default 0.5).
  rfprior::PriorModel m;
  m.forest.trees = 10;
  m.forest.max_depth = 6;
  m.auto_context.layers = 2;
  rfprior::PriorTrainingData d;
  int block = 0;
  for (const auto& c : rfprior::ConstructedSkeletons(600, 5)) rfprior::AppendSample(c.skeleton, c.valid, block++, &d);
  ASSERT_TRUE(rfprior::TrainAutoContext(d, m.forest, m.auto_context, &m.layers).ok());
  m.threshold = 0.8;
  const std::string model = root + "/prior.yaml";
  ASSERT_TRUE(rfprior::WritePriorModel(model, m).ok());
  // The upstream candidates.
  rfprior_test::TcandsStage tc;
  ASSERT_TRUE(tc.Configure(ConfigNode::Map(), "stages.tcands").ok());
  DirContext up(rec, root + "/in", {});
  ASSERT_TRUE(tc.Run(up, ShardId{{0}, 0, 4}).ok());

  EXPECT_LT(RfPriorOptions().threshold, 0) << "the default means: the model's";
  std::vector<double> recorded, priors;
  std::vector<bool> rejected;
  RunPrior(rec, model, root + "/in", root + "/default", "", &recorded, &rejected, &priors);
  ASSERT_FALSE(priors.empty());
  for (double t : recorded) EXPECT_DOUBLE_EQ(t, 0.8);
  int between = 0;  // candidates that 0.5 and 0.8 decide differently
  for (size_t i = 0; i < priors.size(); ++i) {
    EXPECT_EQ(rejected[i], priors[i] < 0.8) << i;
    between += priors[i] >= 0.5 && priors[i] < 0.8;
  }
  // -1 spelled out is the default.
  std::vector<double> recorded2, priors2;
  std::vector<bool> rejected2;
  RunPrior(rec, model, root + "/in", root + "/minus1", "-1", &recorded2, &rejected2, &priors2);
  EXPECT_EQ(recorded2, recorded);
  EXPECT_EQ(rejected2, rejected);
  // An explicit threshold overrides the model's.
  std::vector<double> recorded3, priors3;
  std::vector<bool> rejected3;
  RunPrior(rec, model, root + "/in", root + "/half", "0.5", &recorded3, &rejected3, &priors3);
  for (double t : recorded3) EXPECT_DOUBLE_EQ(t, 0.5);
  ASSERT_EQ(priors3, priors);
  for (size_t i = 0; i < priors3.size(); ++i) EXPECT_EQ(rejected3[i], priors3[i] < 0.5) << i;
  if (between > 0) {
    EXPECT_NE(rejected3, rejected) << between << " candidates with P in [0.5, 0.8)";
  }
  // Below -1 or above 1 is refused.
  RfPriorStage s;
  ConfigNode node = ConfigNode::Map();
  node.Set("model", ConfigNode::Scalar(model));
  node.Set("threshold", ConfigNode::Scalar("-2"));
  EXPECT_FALSE(s.Configure(node, "stages.rf_prior").ok());
}

}  // namespace
}  // namespace orpose
