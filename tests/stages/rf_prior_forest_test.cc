// The RF prior's forests and model file (stages/rf_prior/prior_forest.h,
// prior_model.h): trained on constructed skeletons (plausible upright people
// around the table against floating, sunk, wrong-length, inverted and
// scattered ones) they reach a high held-out accuracy that does not collapse
// with auto-context layers, in both context schemes; the same seed gives the
// same model bytes; the model file round-trips in YAML and JSON; a corrupt or
// foreign model file is an error naming the file and the field.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "io/atomic_file.h"
#include "stages/rf_prior/constructed_skeletons.h"
#include "stages/rf_prior/prior_forest.h"
#include "stages/rf_prior/prior_model.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::rfprior {
namespace {

PriorTrainingData Data(int n, uint64_t seed, bool flip) {
  PriorTrainingData d;
  int block = 0;
  for (const ConstructedSample& c : ConstructedSkeletons(n, seed)) {
    AppendSample(c.skeleton, c.valid, block, &d);
    if (flip) AppendSample(FlipSkeleton(c.skeleton, MirrorAxis::kY), c.valid, block, &d);
    ++block;
  }
  return d;
}

std::vector<double> AccuracyByLayer(const std::vector<Forest>& layers, const PriorTrainingData& test) {
  const std::vector<std::vector<double>> p = PredictLayers(layers, test.features);
  std::vector<double> acc(layers.size(), 0);
  for (int i = 0; i < test.size(); ++i) {
    for (size_t k = 0; k < layers.size(); ++k) acc[k] += ((p[i][k] >= 0.5) == (test.labels[i] == 1));
  }
  for (double& a : acc) a = 100.0 * a / test.size();
  return acc;
}

PriorModel SmallModel(int seed = 1, int layers = 2) {
  PriorModel m;
  m.forest.trees = 8;
  m.forest.max_depth = 5;
  m.auto_context.layers = layers;
  m.auto_context.seed = seed;
  m.training.recordings = {"constructed"};
  m.training.candidates = 300;
  const PriorTrainingData d = Data(300, 5, false);
  EXPECT_TRUE(TrainAutoContext(d, m.forest, m.auto_context, &m.layers).ok());
  m.training.positives = d.positives();
  m.training.negatives = d.size() - d.positives();
  m.training.samples = d.size();
  return m;
}

TEST(RfPriorForest, LearnsPlausibleSkeletonsAndLayersDoNotCollapse) {
  PriorTrainingData train = Data(1500, 1, true);
  const PriorTrainingData test = Data(1000, 2, false);
  EXPECT_EQ(train.size(), 3000);
  EXPECT_GT(train.positives(), 1200);
  EXPECT_LT(train.positives(), 1800);
  // 4 % label noise (both copies of a skeleton), as PCK labels of real candidates have.
  for (int i = 0; i < train.size(); i += 50) train.labels[i] = train.labels[i + 1] = 1 - train.labels[i];
  for (const char* context : {"in_sample", "out_of_fold"}) {
    ForestParams fp;  // the thesis's 100 trees of depth <= 10; fewer for the 4 x 6 forests of out_of_fold
    if (std::string(context) == "out_of_fold") fp.trees = 30;
    AutoContextParams ac;
    ac.layers = 4;
    ac.context = context;
    std::vector<Forest> layers;
    const auto t0 = std::chrono::steady_clock::now();
    Status st = TrainAutoContext(train, fp, ac, &layers);
    ASSERT_TRUE(st.ok()) << st.message();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<double> acc = AccuracyByLayer(layers, test);
    ASSERT_EQ(acc.size(), 4u);
    std::printf("%s: held-out accuracy by layer %.1f %.1f %.1f %.1f (%.1f s)\n", context, acc[0], acc[1], acc[2],
                acc[3], s);
    for (double a : acc) EXPECT_GT(a, 95.0) << context;
    EXPECT_GT(acc[3], acc[0] - 2.0) << context << ": the last layer collapsed";
  }
  // Score alone does not separate the classes (the forest must use the geometry).
  int right = 0;
  for (int i = 0; i < test.size(); ++i) right += (test.features.at<float>(i, kScoreIndex) >= 0.85f) == (test.labels[i] == 1);
  EXPECT_LT(100.0 * right / test.size(), 75.0);
}

TEST(RfPriorForest, SameSeedSameModelBytesOtherSeedOtherBytes) {
  std::string a, b, c;
  ASSERT_TRUE(PriorModelToString(SmallModel(7), "m.yaml", &a).ok());
  ASSERT_TRUE(PriorModelToString(SmallModel(7), "m.yaml", &b).ok());
  ASSERT_TRUE(PriorModelToString(SmallModel(8), "m.yaml", &c).ok());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Also when cv::theRNG() was used in between, and for out_of_fold context.
  cv::theRNG().next();
  ASSERT_TRUE(PriorModelToString(SmallModel(7), "m.yaml", &b).ok());
  EXPECT_EQ(a, b);
  const PriorTrainingData d = Data(300, 5, true);
  AutoContextParams ac;
  ac.layers = 3;
  ac.context = "out_of_fold";
  ForestParams fp;
  fp.trees = 5;
  std::vector<Forest> l1, l2;
  ASSERT_TRUE(TrainAutoContext(d, fp, ac, &l1).ok());
  ASSERT_TRUE(TrainAutoContext(d, fp, ac, &l2).ok());
  EXPECT_EQ(PredictLayers(l1, d.features), PredictLayers(l2, d.features));
}

TEST(RfPriorForest, NeedsBothClasses) {
  PriorTrainingData d;
  for (const ConstructedSample& c : ConstructedSkeletons(50, 4)) AppendSample(c.skeleton, false, 0, &d);
  std::vector<Forest> layers;
  Status st = TrainAutoContext(d, ForestParams{}, AutoContextParams{}, &layers);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("0 valid and 50 spurious"), std::string::npos) << st.message();
}

TEST(RfPriorModel, RoundTripsInYamlAndJson) {
  const std::string dir = testing_stages::FreshDir("model");
  const PriorModel m = SmallModel(3, 3);
  const PriorTrainingData probe = Data(200, 9, false);
  const auto want = PredictLayers(m.layers, probe.features);
  for (const char* name : {"prior.yaml", "prior.json"}) {
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(WritePriorModel(path, m).ok());
    PriorModel r;
    Status st = ReadPriorModel(path, &r);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(r.num_layers(), 3);
    EXPECT_EQ(r.forest.trees, 8);
    EXPECT_EQ(r.forest.max_depth, 5);
    EXPECT_EQ(r.auto_context.seed, 3);
    EXPECT_EQ(r.auto_context.context, "in_sample");
    EXPECT_TRUE(r.flip);
    EXPECT_EQ(r.mirror_axis, MirrorAxis::kY);
    EXPECT_EQ(r.training.recordings, std::vector<std::string>{"constructed"});
    EXPECT_EQ(r.training.samples, 300);
    EXPECT_EQ(r.training.positives + r.training.negatives, 300);
    EXPECT_EQ(PredictLayers(r.layers, probe.features), want) << name;
    // Written again, the same bytes.
    std::string original, again;
    ASSERT_TRUE(ReadFileToString(path, &original).ok());
    ASSERT_TRUE(PriorModelToString(r, path, &again).ok());
    EXPECT_EQ(original, again) << name;
  }
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir + "/prior.yaml", &text).ok());
  EXPECT_NE(text.find("orpose.rf_prior_model"), std::string::npos);
  EXPECT_NE(text.find(kFeatureLayout), std::string::npos);
  EXPECT_NE(text.find("left_shoulder"), std::string::npos);
  std::string why;
  EXPECT_FALSE(IsPriorModelPath("prior.xml", &why));
  EXPECT_FALSE(WritePriorModel(dir + "/prior.txt", m).ok());
}

// Every corruption is an error naming the file and the field.
TEST(RfPriorModel, CorruptOrForeignFilesAreClearErrors) {
  const std::string dir = testing_stages::FreshDir("corrupt");
  const std::string good_path = dir + "/good.yaml";
  ASSERT_TRUE(WritePriorModel(good_path, SmallModel(1, 2)).ok());
  std::string good;
  ASSERT_TRUE(ReadFileToString(good_path, &good).ok());
  auto expect_error = [&](const std::string& name, const std::string& text, const std::string& field) {
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(WriteFileAtomic(path, text).ok());
    PriorModel m;
    Status st = ReadPriorModel(path, &m);
    ASSERT_FALSE(st.ok()) << name;
    EXPECT_NE(st.message().find(path), std::string::npos) << st.message();
    EXPECT_NE(st.message().find(field), std::string::npos) << name << ": " << st.message();
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  };
  expect_error("format.yaml", replaced("orpose.rf_prior_model", "orpose.other_model"), "field 'format'");
  expect_error("version.yaml", replaced("version: 1", "version: 7"), "field 'version'");
  expect_error("layout.yaml", replaced(kFeatureLayout, "orpose.rf_prior.features.v0"), "field 'feature_layout'");
  expect_error("joints.yaml", replaced("- left_shoulder", "- left_elbow"), "field 'joint_names'");
  expect_error("trees.yaml", replaced("trees: 8", "trees: eight"), "field 'forest.trees'");
  expect_error("axis.yaml", replaced("mirror_axis: y", "mirror_axis: z"), "field 'flip.mirror_axis'");
  expect_error("nlayers.yaml", replaced("layers: 2", "layers: 3"), "field 'layers'");
  // A layer 2 forest in layer 1's place reads 177 features, not 176.
  {
    PriorModel swapped = SmallModel(1, 2);
    std::swap(swapped.layers[0], swapped.layers[1]);
    std::string t;
    ASSERT_TRUE(PriorModelToString(swapped, "x.yaml", &t).ok());
    expect_error("swapped.yaml", t, "field 'layers[0]'");
  }
  expect_error("truncated.yaml", good.substr(0, good.size() / 2), "");
  expect_error("garbage.yaml", "this is not a model\n", "");
  expect_error("empty.yaml", "", "empty file");
  expect_error("json.json", "{\"format\": \"orpose.rf_prior_model\", \"version\": 1}", "field 'feature_layout'");
  PriorModel m;
  Status st = ReadPriorModel(dir + "/missing.yaml", &m);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("missing.yaml"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace orpose::rfprior
