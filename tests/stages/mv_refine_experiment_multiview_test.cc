// `orpose experiment multiview` (stages/experiments/multiview.h: thesis §6.3,
// Table 6.2, Fig. 6.6a/b by cross-validation) through RunCli on a tiny
// rendered multi-view dataset (2 ceiling cameras, 2 recordings, 3 frame
// groups each): the real chain (depth_decode, features, part_scoring and
// pose3dps with the shipped model, fusion), per fold the RF prior and
// mv_refine's calibration trained on the other recording, the held-out one
// through rf_prior, fusion and mv_refine with and without Φdepth. The run
// writes Table 6.2 with its joint rows, the detection table with the four
// variants, the prior table with a row per layer, both pictures and the
// copies for the repository. Bad configs (a missing recording, an unknown
// key) are usage errors naming the file and the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "pipeline/cli.h"
#include "tests/stages/cli_test_util.h"
#include "stages/experiments/multiview.h"
#include "stages/register_stages.h"
#include "tests/stages/train_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using Result = testing_stages::CliResult;

Result Cli(std::vector<std::string> args) {
  StageRegistry registry;
  RegisterStages(&registry);
  CommandTable table;
  AddEngineCommands(&table);
  AddStageCommands(&table);
  return testing_stages::RunCliCaptured(registry, table, args);
}

struct MvSetup {
  std::string root, data, config;
};

// Two 2-camera recordings (<name>_day1, _day2) of 1-2 staff, and the
// pipeline, trainer and experiment configs over them.
const MvSetup& Data() {
  static const MvSetup s = [] {
    MvSetup s;
    s.root = testing_stages::FreshDir("experiment_multiview");
    const std::string cfg = s.root + "/synth.yaml";
    std::ofstream(cfg) << "name: tinymv\nseed: 5\nscene: {kind: ct}\n"
                          "cameras: {layout: ceiling, num_cameras: 2}\n"
                          "timeline: {groups: 2, duration_s: 300, annotated_frames: 14, negative_frames: 6}\n"
                          "people: {min_people: 1, max_people: 2, empty_start_s: 30, empty_end_s: 30}\n";
    synth::SynthOptions o;
    Status st = synth::LoadSynthConfig(cfg, &o);
    EXPECT_TRUE(st.ok()) << st.message();
    synth::GenerateSummary summary;
    st = synth::GenerateDataset(o, s.root + "/data", &summary);
    EXPECT_TRUE(st.ok()) << st.message();
    s.data = s.root + "/data";
    const std::string model = std::string(ORPOSE_SOURCE_DIR) + "/models/sv-ct-ihog-hdd-psi3d4.json";
    std::ofstream(s.root + "/pipeline.yaml")
        << "workspace: ws\nrecording: data/day1\nshards: { frames_per_shard: 3 }\n"
        << "executor: { threads: 2, progress_interval_s: 1000 }\nstages:\n"
        << "  depth_decode: { median_window: 7 }\n"
        << "  features: { descriptors: [ihog, hdd], levels_per_octave: 5 }\n"
        << "  part_scoring: { model: " << model << " }\n"
        << "  pose3dps: { model: " << model << ", threshold: -1 }\n"
        << "  fusion: { merge_distance_m: 0.3 }\n";
    std::ofstream(s.root + "/prior.yaml")
        << "pipeline: pipeline.yaml\ndataset: data\ntrain: [day1]\nheldout: [day2]\nmodel: out/prior.yaml\n"
        << "alpha: 1.0\nforest: { trees: 10, max_depth: 6 }\nauto_context: { layers: 2, context: in_sample }\n";
    std::ofstream(s.root + "/calibration.yaml")
        << "pipeline: pipeline.yaml\ndataset: data\ntrain: [day1]\nplatt: out/platt.json\n"
        << "lengths: out/lengths.json\nmin_joint_positives: 5\n";
    s.config = s.root + "/multiview.yaml";
    std::ofstream(s.config) << "# test\npipeline: pipeline.yaml\ndataset: data\nrecordings: [day1, day2]\nfolds: 2\n"
                            << "frames: [6, 9]\nprior: prior.yaml\ncalibration: calibration.yaml\nthreads: 2\n"
                            << "out: out/multiview\nresults: results/multiview\n";
    return s;
  }();
  return s;
}

json ReadJson(const std::string& path) { return testing_stages::ReadJsonFile(path); }

TEST(ExperimentMultiview, FoldsAreContiguousGroups) {
  experiments::MultiviewExperimentOptions o;
  o.recordings = {"a", "b", "c", "d", "e"};
  o.folds = 2;
  const auto f = experiments::FoldRecordings(o);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(f[1], (std::vector<std::string>{"d", "e"}));
  o.folds = 0;
  EXPECT_EQ(experiments::FoldRecordings(o).size(), 5u);
}

TEST(ExperimentMultiview, RunsTwoFoldsEndToEndAndWritesTheTables) {
  const MvSetup& s = Data();
  const Result r = Cli({"experiment", "multiview", s.config});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string out = s.root + "/out/multiview";
  for (const char* f : {"/multiview.md", "/multiview.csv", "/multiview.json", "/fig-6-6a.png", "/fig-6-6b.png",
                        "/fold1/prior.yaml", "/fold2/prior.yaml.eval.json", "/fold1/platt.json",
                        "/fold2/part-lengths.json"}) {
    EXPECT_TRUE(fs::exists(out + f)) << f;
  }
  for (const char* f : {"/multiview.md", "/fig-6-6a.png", "/fig-6-6b.png"}) {
    EXPECT_TRUE(fs::exists(s.root + "/results/multiview" + f)) << f;
  }
  const json j = ReadJson(out + "/multiview.json");
  std::map<std::string, json> tables;
  for (const json& t : j["tables"]) tables[t["id"]] = t;
  ASSERT_TRUE(tables.count("table_6_2") && tables.count("detection3d") && tables.count("fig_6_6a")) << j.dump();
  // Table 6.2: the joint rows, then the skeleton counts; columns per views group x 3 variants + "all".
  const json& t62 = tables["table_6_2"];
  std::vector<std::string> labels;
  for (const json& row : t62["rows"]) labels.push_back(row["Joint"]);
  EXPECT_EQ(labels, (std::vector<std::string>{"Head", "Neck", "Shoulder", "Hip", "Elbow", "Wrist", "avg†",
                                              "skeletons"}));
  const size_t columns = t62["columns"].size();
  EXPECT_EQ((columns - 1) % 3, 0u);
  EXPECT_GE(columns, 4u);
  EXPECT_EQ(t62["columns"][columns - 1], "all: w/o Φdepth");
  EXPECT_EQ(tables["detection3d"]["rows"].size(), 4u);
  EXPECT_EQ(tables["fig_6_6a"]["rows"].size(), 3u) << "one row per auto-context layer, then the majority baseline";
  EXPECT_EQ(j["folds"].size(), 2u);
  EXPECT_EQ(j["folds"][0]["heldout"][0], "day1");
  EXPECT_EQ(j["folds"][1]["train"][0], "day1");
  // Every fold evaluated its 3 frame groups.
  EXPECT_EQ(j["folds"][0]["frames_day1"], 3);
  // The prior-kept fusion never has more skeletons than the fusion of all candidates,
  // and the refinements keep the prior-kept skeletons (head and neck fixed, §6.3.3).
  const json& det = tables["detection3d"]["rows"];
  EXPECT_LE(det[1]["detections"].get<int>(), det[0]["detections"].get<int>());
  EXPECT_EQ(det[2]["detections"], det[1]["detections"]);
  EXPECT_EQ(det[3]["detections"], det[1]["detections"]);
  EXPECT_EQ(det[2]["TP"], det[1]["TP"]) << "head and neck are fixed: the same true positives";
  std::string md;
  ASSERT_TRUE(ReadFileToString(out + "/multiview.md", &md).ok());
  for (const char* k : {"Table 6.2", "Fig. 6.6a", "Fig. 6.6b", "Wrist", "w/o Φdepth"}) {
    EXPECT_NE(md.find(k), std::string::npos) << k;
  }
}

TEST(ExperimentMultiview, BadConfigsAreUsageErrorsNamingFileAndField) {
  const MvSetup& s = Data();
  Result r = Cli({"experiment", "multiview", s.config, "--set", "recordings=[day1, day9]"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("recordings"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("day9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.config), std::string::npos) << r.err;
  r = Cli({"experiment", "multiview", s.config, "--set", "fodls=2"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("fodls"), std::string::npos) << r.err;
  r = Cli({"experiment", "multiview", s.config, "--set", "folds=3"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("folds"), std::string::npos) << r.err;
  r = Cli({"experiment", "multiview", s.config, "--set", "prior=absent.yaml"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("prior"), std::string::npos) << r.err;
  r = Cli({"experiment", "multiview", s.root + "/absent.yaml"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("absent.yaml"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace orpose
