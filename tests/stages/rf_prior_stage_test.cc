// The stage `rf_prior` (stages/rf_prior/rf_prior_stage.h, §6.2.3) over a tiny
// 2-view recording whose candidates come from the test upstream `tcands`
// (constructed skeletons written by pose3dps's writer, rf_prior_test_util.h)
// and a model trained on other constructed skeletons. Through the engine: the
// output is the candidates format with every candidate annotated and none
// dropped, fusion takes it as its input and skips the rejected ones, the
// second run is fully cached, a changed model content (not path) re-runs the
// prior. Directly: a corrupt and a missing upstream file are item errors
// naming the file while the rest runs; bad models and options fail clearly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/digest.h"
#include "pipeline/runner.h"
#include "pipeline/session.h"
#include "stages/fusion/candidates_reader.h"
#include "stages/register_stages.h"
#include "stages/rf_prior/prior_candidates.h"
#include "stages/rf_prior/prior_model.h"
#include "stages/rf_prior/rf_prior_stage.h"
#include "tests/stages/rf_prior_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using rfprior_test::TcandsStage;

rfprior::PriorModel TrainModel(int seed) {
  rfprior::PriorModel m;
  m.forest.trees = 20;
  m.forest.max_depth = 8;
  m.auto_context.layers = 3;
  m.auto_context.seed = seed;
  rfprior::PriorTrainingData d;
  int block = 0;
  for (const auto& c : rfprior::ConstructedSkeletons(1500, 77)) rfprior::AppendSample(c.skeleton, c.valid, block++, &d);
  EXPECT_TRUE(rfprior::TrainAutoContext(d, m.forest, m.auto_context, &m.layers).ok());
  m.training.recordings = {"constructed"};
  m.training.samples = d.size();
  return m;
}

struct Fixture {
  std::string root, rec, model;
};

const Fixture& Shared() {
  static std::unique_ptr<Fixture> f;
  if (!f) {
    f = std::make_unique<Fixture>();
    f->root = testing_stages::FreshDir("rf_prior_stage");
    f->rec = f->root + "/tiny_day1";
    rfprior_test::MakeRecording(f->rec, "tiny_day1", 2, 6);
    f->model = f->root + "/prior.yaml";
    EXPECT_TRUE(rfprior::WritePriorModel(f->model, TrainModel(1)).ok());
  }
  return *f;
}

using FakeContext = rfprior_test::UpstreamDirsContext;

std::string WritePipeline(const std::string& dir, const std::string& model, const std::string& extra = "") {
  const Fixture& fx = Shared();
  std::ofstream out(dir + "/pipeline.yaml");
  out << "workspace: " << dir << "/ws\n"
      << "recording: " << fx.rec << "\n"
      << "shards: { frames_per_shard: 3 }\n"
      << "executor: { threads: 2, progress_interval_s: 1000 }\n"
      << "stages:\n"
      << "  pose3dps: { type: tcands" << extra << " }\n"
      << "  rf_prior: { model: " << model << ", threshold: 0.5 }\n"
      << "  fusion: { inputs: [rf_prior], candidates_input: rf_prior }\n";
  return dir + "/pipeline.yaml";
}

StageRegistry Registry() {
  StageRegistry registry;
  RegisterStages(&registry);
  registry.Register<TcandsStage>("test candidates");
  return registry;
}

TEST(RfPriorStage, ThroughTheEngineAnnotatesEveryCandidateFusionSkipsRejectedThenCached) {
  const Fixture& fx = Shared();
  const std::string dir = testing_stages::FreshDir("engine");
  const std::string config = WritePipeline(dir, fx.model);
  const StageRegistry registry = Registry();
  ASSERT_TRUE(registry.Has("rf_prior"));
  EXPECT_NE(registry.Summary("rf_prior").find("§6.2.3"), std::string::npos);
  rfprior::PriorModel model;
  ASSERT_TRUE(rfprior::ReadPriorModel(fx.model, &model).ok());
  std::string hash;
  ASSERT_TRUE(DigestFile(fx.model, &hash).ok());
  const size_t shards = 4 + 4 + 2;  // tcands, rf_prior: 2 views x 2 chunks; fusion: 2 chunks
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<Session> session;
    Status st = Session::Open(config, {}, registry, &session);
    ASSERT_TRUE(st.ok()) << st.message();
    RunReport report;
    st = RunPipeline(*session, {}, &report);
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_TRUE(report.ok());
    ASSERT_EQ(report.results.size(), shards);
    EXPECT_EQ(report.Count(pass == 0 ? ShardOutcome::kRan : ShardOutcome::kCached), static_cast<int>(shards));
    if (pass == 1) break;
    const int prior = session->graph().Find("rf_prior"), cands = session->graph().Find("pose3dps");
    const int fusion = session->graph().Find("fusion");
    int64_t total = 0, kept = 0, right = 0, fused_candidates = 0;
    for (size_t si = 0; si < report.plan.shards.size(); ++si) {
      const PlannedShard& ps = report.plan.shards[si];
      const ShardSummary& sum = report.results[si].summary;
      if (ps.node == fusion) fused_candidates += sum.counts.count("candidates") ? sum.counts.at("candidates") : 0;
      if (ps.node != prior) continue;
      EXPECT_TRUE(sum.item_errors.empty());
      EXPECT_EQ(sum.items_ok, 3);
      EXPECT_EQ(sum.counts.at("candidates"), 3 * 8);
      EXPECT_EQ(sum.counts.at("rejected") + sum.counts.at("kept"), 3 * 8);
      EXPECT_TRUE(sum.timings_s.count("predict"));
      const std::string out = session->cache().ShardDir("rf_prior", session->key(prior), ps.id.Name());
      const std::string in = session->cache().ShardDir("tcands", session->key(cands), ps.id.Name());
      for (int g = ps.id.begin; g < ps.id.end; ++g) {
        const std::string path = out + "/" + RfPriorFileName(g);
        rfprior::PriorCandidatesFile file, upstream;
        Status rs = rfprior::ReadPriorCandidates(path, &file);
        ASSERT_TRUE(rs.ok()) << rs.message();
        ASSERT_TRUE(rfprior::ReadPriorCandidates(in + "/" + RfPriorFileName(g), &upstream).ok());
        ASSERT_EQ(file.candidates.size(), upstream.candidates.size()) << "nothing is dropped";
        EXPECT_EQ(file.doc["stage"], "rf_prior");
        EXPECT_EQ(file.doc["prior_model"]["model_hash"], hash);
        EXPECT_EQ(file.doc["prior_model"]["layer"], 3);
        EXPECT_EQ(file.doc["prior_model"]["input_stage"], "pose3dps");
        EXPECT_EQ(file.doc["camera"], upstream.doc["camera"]);
        const auto truth = rfprior_test::FrameSamples("tiny_day1", ps.id.views[0], g, 8);
        std::vector<int> kept_index;
        for (size_t i = 0; i < file.candidates.size(); ++i) {
          const auto& c = file.doc["candidates"][i];
          const std::vector<double> want = rfprior::PredictSkeleton(model.layers, upstream.candidates[i].skeleton);
          EXPECT_EQ(c["prior_layers"].get<std::vector<double>>(), want);
          EXPECT_EQ(c["prior"].get<double>(), want[2]);
          EXPECT_EQ(c["prior_rejected"].get<bool>(), want[2] < 0.5);
          EXPECT_EQ(c["joints"], upstream.doc["candidates"][i]["joints"]) << "the candidate itself is unchanged";
          EXPECT_EQ(c["score"], upstream.doc["candidates"][i]["score"]);
          ++total;
          if (!c["prior_rejected"].get<bool>()) kept_index.push_back(static_cast<int>(i)), ++kept;
          right += !c["prior_rejected"].get<bool>() == truth[i].valid;
        }
        // Fusion's reader skips the rejected candidates and keeps the others' positions.
        fusion::CandidatesFile fused;
        rs = fusion::ReadCandidatesJson(path, ps.id.views[0], &fused);
        ASSERT_TRUE(rs.ok()) << rs.message();
        ASSERT_EQ(fused.skeletons.size(), kept_index.size());
        for (size_t k = 0; k < kept_index.size(); ++k) EXPECT_EQ(fused.skeletons[k].candidate, kept_index[k]);
      }
    }
    EXPECT_EQ(total, 2 * 6 * 8);
    EXPECT_GT(kept, 0);
    EXPECT_LT(kept, total);
    EXPECT_GT(100.0 * right / total, 85.0) << "the prior separates the constructed skeletons";
    EXPECT_EQ(fused_candidates, kept) << "fusion read only the kept candidates";
  }
  // The model's content is in the key, its path is not.
  const std::string copy = dir + "/copy-of-prior.yaml";
  fs::copy_file(fx.model, copy);
  const std::string config2 = WritePipeline(dir, copy);
  {
    std::unique_ptr<Session> session;
    ASSERT_TRUE(Session::Open(config2, {}, registry, &session).ok());
    RunReport report;
    ASSERT_TRUE(RunPipeline(*session, {}, &report).ok());
    EXPECT_EQ(report.Count(ShardOutcome::kCached), static_cast<int>(shards)) << "same content, other path";
  }
  ASSERT_TRUE(rfprior::WritePriorModel(copy, TrainModel(2)).ok());
  {
    std::unique_ptr<Session> session;
    ASSERT_TRUE(Session::Open(config2, {}, registry, &session).ok());
    RunReport report;
    ASSERT_TRUE(RunPipeline(*session, {}, &report).ok());
    EXPECT_EQ(report.Count(ShardOutcome::kCached), 4) << "tcands only";
    EXPECT_EQ(report.Count(ShardOutcome::kRan), 6) << "rf_prior and fusion";
  }
}

TEST(RfPriorStage, CorruptUpstreamFileIsAnItemErrorThroughTheEngine) {
  const Fixture& fx = Shared();
  const std::string dir = testing_stages::FreshDir("corrupt_engine");
  const std::string config = WritePipeline(dir, fx.model, ", corrupt_group: 1");
  const StageRegistry registry = Registry();
  std::unique_ptr<Session> session;
  ASSERT_TRUE(Session::Open(config, {}, registry, &session).ok());
  RunRequest request;
  request.only_stage = "rf_prior";
  RunReport report;
  ASSERT_TRUE(RunPipeline(*session, request, &report).ok());
  EXPECT_TRUE(report.ok()) << "a bad frame does not fail its shard";
  const int prior = session->graph().Find("rf_prior");
  int errors = 0, frames = 0;
  for (size_t si = 0; si < report.plan.shards.size(); ++si) {
    if (report.plan.shards[si].node != prior) continue;
    const ShardSummary& sum = report.results[si].summary;
    frames += static_cast<int>(sum.items_ok);
    for (const std::string& e : sum.item_errors) {
      ++errors;
      EXPECT_NE(e.find("frame_000001.json"), std::string::npos) << e;
      EXPECT_NE(e.find("cam1 group 1"), std::string::npos) << e;
      EXPECT_NE(e.find("invalid JSON"), std::string::npos) << e;
    }
  }
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(frames, 2 * 6 - 1);
}

TEST(RfPriorStage, MissingAndCorruptFramesDirectlyTheRestRuns) {
  const Fixture& fx = Shared();
  const std::string dir = testing_stages::FreshDir("direct");
  Recording rec;
  ASSERT_TRUE(Recording::Open(fx.rec, &rec).ok());
  // Upstream: tcands for view 1, all 6 frames; then frame 2 removed, frame 4 corrupted.
  TcandsStage tc;
  ASSERT_TRUE(tc.Configure(ConfigNode::Map(), "stages.tcands").ok());
  FakeContext up(rec, dir + "/in", {});
  const ShardId shard{{1}, 0, 6};
  ASSERT_TRUE(tc.Run(up, shard).ok());
  const std::string missing = dir + "/in/frame_000002.json", corrupt = dir + "/in/frame_000004.json";
  fs::remove(missing);
  {
    std::ifstream in(corrupt);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("\"score\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 7, "\"scor\"");
    std::ofstream(corrupt) << text;
  }
  RfPriorStage stage;
  ConfigNode node = ConfigNode::Map();
  node.Set("model", ConfigNode::Scalar(fx.model));
  node.Set("layer", ConfigNode::Scalar("2"));
  ASSERT_TRUE(stage.Configure(node, "stages.rf_prior").ok());
  FakeContext ctx(rec, dir + "/out", {dir + "/in"});
  const ShardSummary sum = stage.Run(ctx, shard);
  ASSERT_TRUE(sum.ok()) << sum.message;
  EXPECT_EQ(sum.items_ok, 4);
  ASSERT_EQ(sum.item_errors.size(), 2u);
  EXPECT_NE(sum.item_errors[0].find("cam2 group 2"), std::string::npos) << sum.item_errors[0];
  EXPECT_NE(sum.item_errors[0].find("frame_000002.json"), std::string::npos) << sum.item_errors[0];
  EXPECT_NE(sum.item_errors[1].find(corrupt), std::string::npos) << sum.item_errors[1];
  EXPECT_NE(sum.item_errors[1].find("score"), std::string::npos) << sum.item_errors[1];
  for (int g : {0, 1, 3, 5}) EXPECT_TRUE(fs::exists(dir + "/out/" + RfPriorFileName(g))) << g;
  for (int g : {2, 4}) EXPECT_FALSE(fs::exists(dir + "/out/" + RfPriorFileName(g))) << g;
  rfprior::PriorCandidatesFile f;
  ASSERT_TRUE(rfprior::ReadPriorCandidates(dir + "/out/" + RfPriorFileName(3), &f).ok());
  EXPECT_EQ(f.doc["prior_model"]["layer"], 2);
  for (const auto& c : f.doc["candidates"]) EXPECT_EQ(c["prior"], c["prior_layers"][1]);
}

TEST(RfPriorStage, BadModelsAndOptionsFailClearly) {
  const Fixture& fx = Shared();
  const std::string dir = testing_stages::FreshDir("bad");
  Recording rec;
  ASSERT_TRUE(Recording::Open(fx.rec, &rec).ok());
  auto configure = [](const std::map<std::string, std::string>& kv, RfPriorStage* s) {
    ConfigNode node = ConfigNode::Map();
    for (const auto& [k, v] : kv) node.Set(k, ConfigNode::Scalar(v));
    return s->Configure(node, "stages.rf_prior");
  };
  RfPriorStage s;
  Status st = configure({}, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("model"), std::string::npos) << st.message();
  st = configure({{"model", dir + "/m.txt"}}, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(".yaml"), std::string::npos) << st.message();
  st = configure({{"model", fx.model}, {"threshold", "1.5"}}, &s);
  EXPECT_FALSE(st.ok());

  const ShardId shard{{0}, 0, 2};
  FakeContext ctx(rec, dir + "/out", {dir + "/in"});
  ASSERT_TRUE(configure({{"model", dir + "/absent.yaml"}}, &s).ok());
  ShardSummary sum = s.Run(ctx, shard);
  EXPECT_FALSE(sum.ok());
  EXPECT_NE(sum.message.find("absent.yaml"), std::string::npos) << sum.message;
  std::ofstream(dir + "/foreign.yaml") << "%YAML:1.0\n---\nformat: \"something.else\"\n";
  ASSERT_TRUE(configure({{"model", dir + "/foreign.yaml"}}, &s).ok());
  sum = s.Run(ctx, shard);
  EXPECT_FALSE(sum.ok());
  EXPECT_NE(sum.message.find("field 'format'"), std::string::npos) << sum.message;
  ASSERT_TRUE(configure({{"model", fx.model}, {"layer", "5"}}, &s).ok());
  sum = s.Run(ctx, shard);
  EXPECT_FALSE(sum.ok());
  EXPECT_NE(sum.message.find("3 auto-context layers"), std::string::npos) << sum.message;
}

}  // namespace
}  // namespace orpose
