// `orpose train calibration` (stages/mv_refine/train_calibration.h: mv_refine's
// Platt parameters, eq. 6.3, and mean part lengths, eq. 6.5) through RunCli
// on the tiny rendered dataset (train_test_util.h: day1 to fit, day2 held
// out; real depth_decode). Scores come from
//   - a stand-in scorer `tscores` (below): noise plus a blob at every visible
//     joint, strongest in the level of the person's metric size and masked
//     to -inf over the left fifth of every level (the depth-guided eval
//     mask's "not evaluated"): the fit separates joints from background, the
//     positives come from the matched level, -inf cells are never samples,
//     the same run writes the same bytes;
//   - the real chain (features, part_scoring with the shipped model) on three
//     frames per day: the command runs end to end on real score maps.
// Part lengths match the generator's skeleton (datasets/body_model.cc).
// Bad configs: a missing recording, annotations or stage instance, a stage
// that writes no score maps and an unknown key are errors naming file and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include <nlohmann/json.hpp>

#include "datasets/body_model.h"
#include "io/atomic_file.h"
#include "io/exr.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "pipeline/cli.h"
#include "tests/stages/cli_test_util.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/mv_refine/part_lengths.h"
#include "stages/mv_refine/platt.h"
#include "stages/mv_refine/train_calibration.h"
#include "stages/pose3dps/score_maps.h"
#include "stages/register_stages.h"
#include "tests/stages/train_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kLevelStep = 0.2;  // log2 scale between levels: 5 per octave, as the features stage's default
constexpr int kLevels = 10;
constexpr double kPeak = 5;         // blob amplitude in the person's level (2 one level off, 0 farther)

struct TscoresOptions {
  std::string annotations;
  void Describe(OptionsDescriber& d) { d.Field("annotations", &annotations, "MVOR-style ground truth").Path(); }
};

// Score maps with the part-scoring contract from the ground truth: per
// level l (scale 2^(-0.2 l)), joint and 2 mixtures, N(0, 1) noise; mixture 1
// of each visible joint's map gets a Gaussian blob (sigma 1 cell) at the
// joint's cell, kPeak high in the level nearest the person's metric size
// (training's rule: model height 200 px for 1.7 m at the median filtered
// depth of its labelled joints), 2 one level off, 0 farther: a model
// trained at that scale. Columns [0, cols / 5) of every level are -inf.
class TscoresStage : public StageWithOptions<TscoresOptions> {
 public:
  const char* type() const override { return "tscores"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  std::vector<std::string> default_inputs() const override { return {"depth_decode"}; }
  std::vector<std::string> KeyFiles() const override { return {options_.annotations}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override {
    const Recording& rec = ctx.recording();
    int view = -1;
    Status st = SingleViewOf(rec, shard, type(), &view);
    if (!st.ok()) return ShardSummary::Failed(st.message());
    const CameraCalibration& cam = rec.calibration().cameras.at(view);
    MvorAnnotations ann;
    st = ReadMvorAnnotations(options_.annotations, &ann);
    if (!st.ok()) return ShardSummary::Failed(st.message());
    ShardSummary out;
    for (int g = shard.begin; g < shard.end; ++g) {
      ScoreMaps maps;
      for (int j = 0; j < kNumJoints; ++j) {
        maps.joints.push_back(kJointNames[j]);
        maps.mixtures.push_back(2);
      }
      maps.model_hash = "tscores";
      std::mt19937 rng(1000 * view + g);
      std::normal_distribution<float> noise(0, 1);
      for (int l = 0; l < kLevels; ++l) {
        ScoreLevel lv;
        lv.scale = std::pow(2.0, -kLevelStep * l);
        lv.rows = static_cast<int>(cam.height * lv.scale / maps.cell_size);
        lv.cols = static_cast<int>(cam.width * lv.scale / maps.cell_size);
        for (int k = 0; k < maps.num_maps(); ++k) {
          cv::Mat m(lv.rows, lv.cols, CV_32FC1);
          for (int r = 0; r < lv.rows; ++r)
            for (int c = 0; c < lv.cols; ++c) m.at<float>(r, c) = noise(rng);
          lv.maps.push_back(m);
        }
        maps.levels.push_back(lv);
      }
      // The model's scale rule (stages/train/training_data.h): the median filtered depth at the labelled joints.
      cv::Mat depth;
      {
        char name[40];
        std::snprintf(name, sizeof name, "frame_%06d.exr", g);
        ExrImage img;
        for (const std::string& d : ctx.InputDirs("depth_decode"))
          if (fs::exists(d + "/" + name) && ReadExr(d + "/" + name, &img, {"depth.Z"}).ok()) {
            depth = img.channels[0].data;
          }
        if (depth.empty()) return ShardSummary::Failed(std::string("no depth_decode ") + name);
      }
      const FrameRef* f = rec.Frame(g, view);
      const std::string mv = MultiviewFrameId(rec, g, 0);
      MvorImageId id;
      const bool has_id = f && mv.find('_') == std::string::npos && DecodeMvorImageId(std::stoll(mv), &id);
      if (has_id && ann.FindImage(std::stoll(mv))) {
        for (int pi : ann.PersonsInImage(std::stoll(mv))) {
          const MvorPerson2D& p = ann.persons2d[pi];
          if (p.only_bbox) continue;
          std::vector<float> zs;
          for (const Keypoint2D& k : p.keypoints) {
            const int u = static_cast<int>(std::lround(k.x)), y = static_cast<int>(std::lround(k.y));
            if (k.v <= 0 || u < 0 || y < 0 || u >= depth.cols || y >= depth.rows) continue;
            if (std::isfinite(depth.at<float>(y, u)) && depth.at<float>(y, u) > 0) zs.push_back(depth.at<float>(y, u));
          }
          if (zs.size() < 2) continue;
          std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
          const double target = 200 * zs[zs.size() / 2] / (cam.K(1, 1) * 1.7);
          for (int l = 0; l < kLevels; ++l) {
            ScoreLevel& lv = maps.levels[l];
            const double off = std::abs(std::log2(lv.scale / target)) / kLevelStep;
            const double amp = off < 0.5 ? kPeak : off < 1.5 ? 2 : 0;
            for (int j = 0; j < kNumJoints && amp > 0; ++j) {
              if (p.keypoints[j].v != 2) continue;
              const double cj = (p.keypoints[j].x + 0.5) * lv.scale / maps.cell_size - 0.5;
              const double rj = (p.keypoints[j].y + 0.5) * lv.scale / maps.cell_size - 0.5;
              cv::Mat& m = lv.maps[maps.Index(j, 1)];
              for (int r = std::max(0, int(rj) - 3); r <= std::min(lv.rows - 1, int(rj) + 4); ++r)
                for (int c = std::max(0, int(cj) - 3); c <= std::min(lv.cols - 1, int(cj) + 4); ++c)
                  m.at<float>(r, c) += amp * std::exp(-0.5 * ((r - rj) * (r - rj) + (c - cj) * (c - cj)));
            }
          }
        }
      }
      for (ScoreLevel& lv : maps.levels)
        for (cv::Mat& m : lv.maps) m.colRange(0, lv.cols / 5).setTo(-std::numeric_limits<float>::infinity());
      char name[40];
      std::snprintf(name, sizeof name, "frame_%06d.exr", g);
      st = WriteScoreMapsExr(ctx.output_dir() + "/" + name, maps, {{"stage", "tscores"}, {"camera", cam.name}});
      if (!st.ok()) return ShardSummary::Failed(st.message());
      ++out.items_ok;
    }
    return out;
  }
};

StageRegistry Registry() {
  StageRegistry registry;
  RegisterStages(&registry);
  registry.Register<TscoresStage>("test score maps");
  return registry;
}

using Result = testing_stages::CliResult;

Result Cli(std::vector<std::string> args) {
  const StageRegistry registry = Registry();
  CommandTable table;
  AddEngineCommands(&table);
  AddStageCommands(&table);
  return testing_stages::RunCliCaptured(registry, table, args);
}

json ReadJson(const std::string& path) { return testing_stages::ReadJsonFile(path); }

// A config over the tiny dataset; `scores` the pipeline's score instance.
struct CalibSetup {
  std::string root, data, pipeline, config;
};

CalibSetup MakeSetup(const std::string& name, bool real_chain) {
  CalibSetup s;
  s.data = testing_stages::MakeTinyTrainDataset("mv_refine_train_calibration_data");
  s.root = testing_stages::FreshDir(name);
  s.pipeline = s.root + "/pipeline.yaml";
  std::ofstream p(s.pipeline);
  p << "workspace: ws\nrecording: " << s.data << "/day1\nshards: { frames_per_shard: " << (real_chain ? 3 : 10)
    << " }\nexecutor: { threads: 2, progress_interval_s: 1000 }\n";
  if (real_chain) {
    // Groups 6-8 (one shard): 1, 1 and 2 people in day1's frames, one in each of day2's.
    p << "select: { frames: [6, 9] }\nstages:\n  depth_decode: { median_window: 7 }\n"
      << "  features: { descriptors: [ihog, hdd], levels_per_octave: 5 }\n"
      << "  part_scoring: { model: " << ORPOSE_SOURCE_DIR << "/models/sv-ct-ihog-hdd-psi3d4.json }\n";
  } else {
    p << "stages:\n  depth_decode: { median_window: 7 }\n"
      << "  scores: { type: tscores, annotations: " << s.data << "/annotations.json }\n";
  }
  p.close();
  s.config = s.root + "/calibration.yaml";
  std::ofstream(s.config) << "pipeline: pipeline.yaml\ndataset: " << s.data << "\ntrain: [day1]\nheldout: [day2]\n"
                          << "platt: out/platt.json\nlengths: out/lengths.json\nthreads: 2\n"
                          << "scores_stage: " << (real_chain ? "part_scoring" : "scores") << "\n"
                          << "min_joint_positives: 5\n";
  return s;
}

// The generator's part lengths for a 1.75 m person of build 1 (lengths do not depend on the pose).
std::array<double, kNumJoints> GeneratorLengths() {
  synth::BodyShape shape;
  const synth::BodyJoints j = synth::ForwardKinematics(shape, synth::PoseParams());
  std::array<double, kNumJoints> l{};
  for (int k = 0; k < kNumJoints; ++k)
    if (mvrefine::kTreeParent[k] >= 0) l[k] = (j[k] - j[mvrefine::kTreeParent[k]]).norm();
  return l;
}

TEST(MvRefineTrainCalibration, StandInScoresSeparateJointsFromBackgroundAndLengthsMatchTheGenerator) {
  const CalibSetup s = MakeSetup("standin", false);
  Result r = Cli({"train", "calibration", s.config});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(s.root + "/out/platt.json"), std::string::npos) << r.out;
  mvrefine::PlattCalibration cal;
  Status st = mvrefine::ReadPlattFile(s.root + "/out/platt.json", &cal);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_LT(cal.global.A, 0) << "higher scores, higher probability";
  EXPECT_NE(cal.source.find("tiny_day1"), std::string::npos) << cal.source;
  const json rep = ReadJson(s.root + "/out/platt.report.json");
  EXPECT_EQ(rep["format"], "orpose.calibration_report");
  EXPECT_GT(rep["train"]["positives"].get<int>(), 60) << rep["train"].dump();
  EXPECT_GT(rep["train"]["cells_not_evaluated"].get<int>(), 0) << "the masked fifth is never sampled";
  EXPECT_GT(rep["train_auc"].get<double>(), 0.97);
  ASSERT_TRUE(rep["heldout"].is_object());
  EXPECT_GT(rep["heldout"]["auc"].get<double>(), 0.97) << rep["heldout"].dump();
  ASSERT_EQ(rep["heldout"]["reliability_as_fitted"].size(), 10u);
  EXPECT_TRUE(fs::exists(s.root + "/out/platt.report.md"));

  // Held-out, directly: the calibrated probability at a true joint beats the
  // background's in nearly every (joint, background) pair, and the samples
  // are finite (no -inf cell became one).
  mvrefine::TrainCalibrationOptions o;
  ASSERT_TRUE(mvrefine::LoadTrainCalibrationOptions(s.config, {}, &o).ok());
  MvorAnnotations ann;
  ASSERT_TRUE(ReadMvorAnnotations(o.annotations, &ann).ok());
  mvrefine::CalibrationSamples held;
  const StageRegistry registry = Registry();
  st = mvrefine::CollectCalibrationSamples(o, registry, ann, s.data + "/day2", &held);
  ASSERT_TRUE(st.ok()) << st.message();
  int own = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    own += cal.has_joint[j];
    std::vector<double> p;
    std::vector<int> y;
    double pos = 0, neg = 0;
    int np = 0, nn = 0;
    for (size_t i = 0; i < held.scores[j].size(); ++i) {
      ASSERT_TRUE(std::isfinite(held.scores[j][i]));
      p.push_back(cal.For(j).Probability(held.scores[j][i]));
      y.push_back(held.labels[j][i]);
      (y.back() ? pos : neg) += p.back();
      (y.back() ? np : nn) += 1;
    }
    if (np == 0) continue;
    EXPECT_GT(mvrefine::RocAuc(p, y), 0.95) << kJointNames[j];
    EXPECT_GT(pos / np, 0.8) << kJointNames[j] << ": balanced prior, a clear blob";
    EXPECT_LT(neg / nn, 0.2) << kJointNames[j] << ": N(0, 1) noise, a few joints fitted from 5-8 positives";
  }
  EXPECT_GE(own, 5) << "joints with enough positives get their own (A, B)";
  // The positives come from the level of the person's size: nearly all carry
  // the full blob (kPeak, >= 3.9 at the joint's cell, on N(0, 1) noise), not
  // a level-off one (2, on the same noise).
  int full = 0, total = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    for (size_t i = 0; i < held.scores[j].size(); ++i) {
      if (!held.labels[j][i]) continue;
      ++total;
      full += held.scores[j][i] > 3;
    }
  }
  ASSERT_GT(total, 0);
  EXPECT_GT(static_cast<double>(full) / total, 0.8) << full << " of " << total;

  // Part lengths: the generator's skeleton (heights 1.55-1.95 m, builds
  // 0.85-1.25 scale it within ~12 %), and exactly the medians of day1's 3D
  // ground truth (the held-out day is not in them).
  mvrefine::PartLengths lengths;
  st = mvrefine::ReadPartLengthsFile(s.root + "/out/lengths.json", &lengths);
  ASSERT_TRUE(st.ok()) << st.message();
  const auto gen = GeneratorLengths();
  Recording day1;
  ASSERT_TRUE(Recording::Open(s.data + "/day1", &day1).ok());
  std::vector<fusion::Joints3> poses;
  ASSERT_TRUE(mvrefine::CollectPoses3D(ann, day1, 0, &poses).ok());
  EXPECT_GT(poses.size(), 10u);
  mvrefine::PartLengths median;
  ASSERT_TRUE(mvrefine::MedianPartLengths(poses, &median).ok());
  for (int j = 0; j < kNumJoints; ++j) {
    if (mvrefine::kTreeParent[j] < 0) continue;
    EXPECT_NEAR(lengths.to_parent[j], gen[j], 0.12 * gen[j]) << kJointNames[j];
    EXPECT_NEAR(lengths.to_parent[j], median.to_parent[j], 1e-9) << kJointNames[j];
  }
  EXPECT_NE(lengths.source.find("median"), std::string::npos);

  // The same data and seed: the same bytes (the pipeline is cached now).
  std::string first, second;
  ASSERT_TRUE(ReadFileToString(s.root + "/out/platt.json", &first).ok());
  r = Cli({"train", "calibration", s.config, "--threads", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(ReadFileToString(s.root + "/out/platt.json", &second).ok());
  EXPECT_EQ(first, second);
}

TEST(MvRefineTrainCalibration, RunsOnTheRealPartScoringOfTheShippedModel) {
  const CalibSetup s = MakeSetup("real", true);
  Result r = Cli({"train", "calibration", s.config});
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = ReadJson(s.root + "/out/platt.report.json");
  EXPECT_EQ(rep["train"]["view_frames"], 3) << rep["train"].dump();
  EXPECT_EQ(rep["train"]["persons"], 4);
  EXPECT_EQ(rep["heldout"]["persons"], 3);
  EXPECT_EQ(rep["heldout"]["view_frames"], 3);
  EXPECT_GT(rep["train"]["positives"].get<int>(), 15);
  EXPECT_EQ(rep["train"]["cells_not_evaluated"], 0) << "the full pyramid evaluates every cell";
  mvrefine::PlattCalibration cal;
  ASSERT_TRUE(mvrefine::ReadPlattFile(s.root + "/out/platt.json", &cal).ok());
  EXPECT_TRUE(std::isfinite(cal.global.A) && std::isfinite(cal.global.B));
  mvrefine::PartLengths lengths;
  ASSERT_TRUE(mvrefine::ReadPartLengthsFile(s.root + "/out/lengths.json", &lengths).ok());
  std::printf("real chain: global A %.3f B %.3f, train AUC %s, held-out AUC %s\n", cal.global.A, cal.global.B,
              rep["train_auc"].dump().c_str(), rep["heldout"]["auc"].dump().c_str());
}

TEST(MvRefineTrainCalibration, BadConfigsAreErrorsNamingFileAndField) {
  const CalibSetup s = MakeSetup("bad", false);
  // A recording that does not exist: the field, the name and the folder.
  Result r = Cli({"train", "calibration", s.config, "--set", "heldout=[day9]"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("field 'heldout[0]'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.data + "/day9"), std::string::npos) << r.err;
  // Missing annotations: the file.
  r = Cli({"train", "calibration", s.config, "--set", "annotations=" + s.root + "/none.json"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("annotations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.root + "/none.json"), std::string::npos) << r.err;
  // No such instance: the option, the pipeline file and its field.
  r = Cli({"train", "calibration", s.config, "--set", "scores_stage=part_scoring"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("scores_stage 'part_scoring'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.pipeline), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field 'stages'"), std::string::npos) << r.err;
  // An instance that writes something else (depth maps): refused with the file and what is missing.
  r = Cli({"train", "calibration", s.config, "--set", "scores_stage=depth_decode"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_NE(r.err.find("(type depth_decode) must write score maps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame_"), std::string::npos) << r.err;
  // Config errors are usage errors with the key.
  r = Cli({"train", "calibration", s.config, "--set", "margin=2"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("margin"), std::string::npos) << r.err;
  r = Cli({"train", "calibration", s.config, "--set", "heldout=[day1]"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("also a training recording"), std::string::npos) << r.err;
  r = Cli({"train", "calibration", s.config, "--set", "class_prior=flat"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE(r.err.find("class_prior"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.root + "/out/platt.json")) << "nothing written on errors";
}

}  // namespace
}  // namespace orpose
