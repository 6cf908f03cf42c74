// The stage `temporal` (stages/temporal/temporal_stage.h, thesis §4.2) on a
// rendered 8-frame, 2-view sequence of the synthetic generator (its MVOR-style
// annotations give the first and last poses). The candidates upstream is a
// test stage, `tcands`: the annotated skeletons of each view with noise and
// dropped joints, written by pose3dps's own writer (no trained 3DPS model
// exists in the tests). Through the engine: tracks.json and the per-frame
// skeletons, read back by `orpose eval 3d`'s reader, then fully cached on the
// second run. Directly: a corrupt and a missing candidates file are item
// errors naming the file while the rest runs; detections as endpoints; the
// output is deterministic; failures say why.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/recording.h"
#include "pipeline/runner.h"
#include "pipeline/session.h"
#include "stages/eval/eval3d.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/skeletons3d_io.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/fusion/skeletons_json.h"
#include "stages/mv_refine/synthetic_scene.h"
#include "stages/pose3dps/candidates_json.h"
#include "stages/register_stages.h"
#include "stages/temporal/temporal_stage.h"
#include "tests/pipeline/fixtures.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// An 8-frame sequence at 15 fps, 2 ceiling views at 160x120, 2 people.
const char* kSequenceYaml = R"(name: tseq
seed: 5
png_compression: 1
threads: 1
min_visible_pixels: 20
scene: { kind: ct, jitter: 0.15 }
cameras: { layout: ceiling, num_cameras: 2, width: 160, height: 120, focal_px: 143, mount_height_m: 2.65, look_at: [0.0, 0.0, 0.9] }
timeline: { groups: 1, sampling: sequence, fps: 15, frames_min: 8, frames_max: 8 }
people: { min_people: 2, max_people: 2, apron_fraction: 0.3, empty_start_s: 0, empty_end_s: 0, dwell_min_s: 3, dwell_max_s: 8 }
)";

const mvrefine::SyntheticScene& Sequence() {
  struct Holder {
    mvrefine::SyntheticScene scene;
    ~Holder() { fs::remove_all(scene.root); }
  };
  static std::unique_ptr<Holder> h;
  if (!h) {
    h = std::make_unique<Holder>();
    const std::string dir = testing_stages::FreshDir("temporal_sequence");
    std::ofstream(dir + "/tseq.yaml") << kSequenceYaml;
    const Status st = mvrefine::MakeSyntheticScene(dir + "/tseq.yaml", dir + "/data", &h->scene);
    EXPECT_TRUE(st.ok()) << st.message();
  }
  return h->scene;
}

// tcands: per view-frame, every annotated person the view sees (>= 4 visible
// joints) as a candidate with 3 cm noise and 20 % of the joints without
// depth, plus one low-scoring clutter candidate. Deterministic per view-frame.
struct TcandsOptions {
  double noise_m = 0.03;
  double drop = 0.2;
  void Describe(OptionsDescriber& d) {
    d.Field("noise_m", &noise_m, "joint noise, metres");
    d.Field("drop", &drop, "fraction of joints without depth");
  }
};

class TcandsStage : public StageWithOptions<TcandsOptions> {
 public:
  const char* type() const override { return "tcands"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  std::vector<std::string> default_inputs() const override { return {kRawDepth}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override {
    const mvrefine::SyntheticScene& s = Sequence();
    const Recording& rec = ctx.recording();
    int view = -1;
    Status st = SingleViewOf(rec, shard, type(), &view);
    if (!st.ok()) return ShardSummary::Failed(st.message());
    const CameraCalibration& cam = rec.calibration().cameras[view];
    ShardSummary out;
    for (int g = shard.begin; g < shard.end; ++g) {
      std::mt19937 rng(1000 * view + g);
      std::normal_distribution<double> nd(0, 1);
      std::uniform_real_distribution<double> u(0, 1);
      std::vector<SkeletonCandidate> cands;
      auto joint = [&](int j, const Eigen::Vector3d& p, bool depth) {
        JointCandidate jc;
        jc.part = j;
        jc.joint = kJointNames[j];
        jc.mixture = 0;
        const Eigen::Vector2d uv = cam.Project(p);
        jc.u = uv.x();
        jc.v = uv.y();
        if (depth) {
          jc.depth = DepthKind::kMeasured;
          jc.p_room = p;
          jc.p_cam = cam.RoomToCamera(p);
        }
        return jc;
      };
      for (const mvrefine::SceneSkeleton& p : s.persons) {
        if (p.group != g) continue;
        int seen = 0;
        for (int j = 0; j < kNumJoints; ++j) seen += p.visibility[view][j] == 2;
        if (seen < 4) continue;
        SkeletonCandidate c;
        c.score = 1 + 0.1 * seen;
        c.level = 0;
        for (int j = 0; j < kNumJoints; ++j) {
          const Eigen::Vector3d e(nd(rng), nd(rng), nd(rng));
          c.joints.push_back(joint(j, p.room[j] + options_.noise_m * e, u(rng) >= options_.drop));
        }
        cands.push_back(c);
      }
      SkeletonCandidate clutter;
      clutter.score = -1.5;
      clutter.level = 0;
      const Eigen::Vector3d at(2 * u(rng) - 1, 2 * u(rng) - 1, 1.2);
      for (int j = 0; j < kNumJoints; ++j) clutter.joints.push_back(joint(j, at + 0.1 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng)), true));
      cands.push_back(clutter);
      st = WriteCandidatesJson(ctx.output_dir() + "/" + FusionFileName(g),
                               {cam.name, g, rec.Frame(g, view)->stem, "synthetic", "psi3d_4"}, cands);
      if (!st.ok()) return ShardSummary::Failed(st.message());
      ++out.items_ok;
    }
    return out;
  }
};

class FakeContext : public StageContext {
 public:
  FakeContext(const Recording& rec, std::string out, std::vector<std::string> dirs, std::vector<ShardId> shards,
              int threads = 1)
      : rec_(rec), out_(std::move(out)), dirs_(std::move(dirs)), shards_(std::move(shards)), threads_(threads) {
    fs::create_directories(out_);
  }
  const Recording& recording() const override { return rec_; }
  int threads() const override { return threads_; }
  const std::string& output_dir() const override { return out_; }
  std::vector<std::string> InputDirs(const std::string& input) const override {
    return input == "pose3dps" ? dirs_ : std::vector<std::string>{};
  }
  std::vector<ShardId> InputShards(const std::string& input) const override {
    return input == "pose3dps" ? shards_ : std::vector<ShardId>{};
  }
  void Progress(int64_t) override {}
  bool cancelled() const override { return false; }

 private:
  const Recording& rec_;
  std::string out_;
  std::vector<std::string> dirs_;
  std::vector<ShardId> shards_;
  int threads_;
};

ConfigNode Node(const std::map<std::string, std::string>& kv) {
  ConfigNode n = ConfigNode::Map();
  for (const auto& [k, v] : kv) n.Set(k, ConfigNode::Scalar(v));
  return n;
}

// The candidates of every view, written by tcands itself: (dirs, shards).
std::pair<std::vector<std::string>, std::vector<ShardId>> WriteCandidates(const std::string& dir) {
  const Recording& rec = Sequence().rec;
  std::vector<std::string> dirs;
  std::vector<ShardId> shards;
  for (int v = 0; v < rec.num_cameras(); ++v) {
    TcandsStage t;
    EXPECT_TRUE(t.Configure(ConfigNode::Map(), "stages.tcands").ok());
    dirs.push_back(dir + "/v" + std::to_string(v));
    shards.push_back(ShardId{{v}, 0, rec.num_groups()});
    FakeContext ctx(rec, dirs.back(), {}, {});
    EXPECT_TRUE(t.Run(ctx, shards.back()).ok());
  }
  return {dirs, shards};
}

// Mean joint error (all but head and neck, eval 3d's "avg") of a folder of frames.
double EvalError(const std::string& frames_dir, const std::string& jsonl, int* tp) {
  std::string all;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(frames_dir)) {
    if (e.path().filename().string().rfind("frame_", 0) == 0) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::string text;
    EXPECT_TRUE(ReadFileToString(f.string(), &text).ok());
    all += text;
  }
  EXPECT_TRUE(WriteFileAtomic(jsonl, all).ok());
  eval::EvalGroundTruth gt;
  Status st = eval::ReadEvalGroundTruth(Sequence().root + "/annotations.json", &gt);
  EXPECT_TRUE(st.ok()) << st.message();
  std::vector<eval::Detection3D> dt;
  st = eval::ReadDetections3D(jsonl, gt, &dt);
  EXPECT_TRUE(st.ok()) << st.message();
  const eval::Detection3DResult det = eval::EvaluateDetection3D(gt.persons3d, dt, {});
  *tp = det.tp;
  return eval::EvaluateJointErrors3D(gt.persons3d, dt, det).rows.at(eval::kAllViews)[eval::kNumErrorRows - 1].mean;
}

int PersonsInGroup(int g) {
  std::set<int> ids;
  for (const auto& p : Sequence().persons) {
    if (p.group == g) ids.insert(p.person_id);
  }
  return static_cast<int>(ids.size());
}

TEST(TemporalStage, ThroughTheEngineFromAnnotationsThenCached) {
  const mvrefine::SyntheticScene& s = Sequence();
  ASSERT_EQ(s.rec.num_groups(), 8);
  ASSERT_EQ(s.rec.num_cameras(), 2);
  const std::string root = testing_stages::FreshDir("temporal_engine");
  {
    std::ofstream out(root + "/pipeline.yaml");
    out << "workspace: " << root << "/ws\n"
        << "recording: " << s.rec.dir() << "\n"
        << "shards: { frames_per_shard: 4 }\n"
        << "executor: { threads: 2, progress_interval_s: 1000 }\n"
        << "stages:\n"
        << "  pose3dps: { type: tcands }\n"
        << "  temporal: { endpoints: annotations, annotations: " << s.root << "/annotations.json, max_iterations: 20 }\n";
  }
  StageRegistry registry;
  RegisterStages(&registry);
  registry.Register<TcandsStage>("test candidates");
  ASSERT_TRUE(registry.Has("temporal"));
  EXPECT_NE(registry.Summary("temporal").find("§4.2"), std::string::npos);
  const size_t shards = 2 * 2 + 1;  // tcands: 2 views x 2 chunks; temporal: the whole selection
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<Session> session;
    Status st = Session::Open(root + "/pipeline.yaml", {}, registry, &session);
    ASSERT_TRUE(st.ok()) << st.message();
    RunReport report;
    st = RunPipeline(*session, {}, &report);
    ASSERT_TRUE(st.ok()) << st.message();
    for (const ShardResult& r : report.results) {
      EXPECT_TRUE(r.summary.ok()) << r.summary.message;
      EXPECT_TRUE(r.summary.item_errors.empty()) << r.summary.item_errors[0];
    }
    EXPECT_TRUE(report.ok());
    EXPECT_EQ(report.results.size(), shards);
    EXPECT_EQ(report.Count(pass == 0 ? ShardOutcome::kRan : ShardOutcome::kCached), static_cast<int>(shards))
        << (pass == 0 ? "first run" : "second run");
  }
  // The one temporal shard's folder.
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root + "/ws/cache/temporal")) {
    if (e.path().filename() == kTemporalTracksFile) found.push_back(e.path());
  }
  ASSERT_EQ(found.size(), 1u);
  const std::string out = found[0].parent_path().string();
  std::ifstream in(found[0]);
  const json j = json::parse(in);
  EXPECT_EQ(j["format"], "orpose.temporal_tracks");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["recording"], s.rec.info().name);
  EXPECT_EQ(j["joints"].size(), 10u);
  ASSERT_EQ(j["frames"].size(), 8u);
  EXPECT_EQ(j["frames"][3]["group"], 3);
  EXPECT_EQ(j["frames"][3]["frame"], MultiviewFrameId(s.rec, 3, 0));
  EXPECT_EQ(j["frames"][3]["views"].size(), 2u);
  ASSERT_EQ(j["blobs"].size(), 8u);
  ASSERT_EQ(j["blobs"][0].size(), 10u);
  EXPECT_FALSE(j["blobs"][0][kNeck].empty());
  EXPECT_EQ(j["blobs"][0][kNeck][0]["confidence"], 1.0);
  EXPECT_EQ(j["blob_options"]["cluster_radius_m"], 0.1);
  const int people = PersonsInGroup(0);
  ASSERT_GE(people, 1);
  ASSERT_EQ(j["persons"].size(), static_cast<size_t>(people));
  for (const json& p : j["persons"]) {
    EXPECT_EQ(p["source"], "annotation");
    ASSERT_EQ(p["initial"].size(), 8u);
    ASSERT_EQ(p["optimized"].size(), 8u);
    for (const json& f : p["optimized"]) {
      ASSERT_EQ(f.size(), 10u);
      for (const json& x : f) EXPECT_TRUE(x.is_array() && x.size() == 3u);
    }
    ASSERT_EQ(p["iterations"].size(), 12u);  // 0.6 m down to 5 cm by 20 %
    for (const json& r : p["iterations"]) {
      EXPECT_LE(r["energy"].get<double>(), r["energy_zero"].get<double>());
      EXPECT_FALSE(r.contains("seconds"));  // same inputs, same bytes
    }
    // The annotated first pose is kept: frame 0 is the ground truth (room frame).
    for (const mvrefine::SceneSkeleton& gt : s.persons) {
      if (gt.group != 0 || gt.person_id != p["id"].get<int>()) continue;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(p["optimized"][0][kNeck][k].get<double>(), gt.room[kNeck][k], 1e-9);
    }
  }
  // One skeletons3d file per frame, `orpose eval 3d`'s input.
  for (int g = 0; g < 8; ++g) {
    fusion::SkeletonsFrame f;
    Status st = fusion::ReadSkeletonsFrame(out + "/" + TemporalFrameFileName(g), &f);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(f.stage, "temporal");
    EXPECT_EQ(f.frame, MultiviewFrameId(s.rec, g, 0));
    ASSERT_EQ(f.skeletons.size(), static_cast<size_t>(people));
    EXPECT_EQ(f.skeletons[0].score, 1.0);
    EXPECT_EQ(f.skeletons[0].num_views(), 2);
    EXPECT_TRUE(f.extra[0].contains("person_id"));
    EXPECT_EQ(f.extra[0]["source"], "annotation");
  }
  int tp = 0;
  const double err = EvalError(out, root + "/dt.jsonl", &tp);
  std::printf("temporal, 8 frames, %d people: %d true positives, avg joint error %.1f cm\n", people, tp, 100 * err);
  EXPECT_GE(tp, 8 * people - 2);
  EXPECT_LT(err, 0.10);
}

TEST(TemporalStage, BadFilesAreItemErrorsAndTheRestRuns) {
  const mvrefine::SyntheticScene& s = Sequence();
  const std::string dir = testing_stages::FreshDir("temporal_bad_files");
  auto [dirs, shards] = WriteCandidates(dir + "/cands");
  const std::string corrupt = dirs[1] + "/" + FusionFileName(3);
  const std::string missing = dirs[0] + "/" + FusionFileName(5);
  ASSERT_TRUE(WriteFileAtomic(corrupt, "{\"format\": \"orpose.skeleton_candidates\", \"version\": 1, ").ok());
  fs::remove(missing);

  TemporalStage t;
  ASSERT_TRUE(t.Configure(Node({{"endpoints", "detections"}, {"max_iterations", "20"}}), "stages.temporal").ok());
  EXPECT_TRUE(t.KeyFiles().empty());
  const ShardId all{{0, 1}, 0, s.rec.num_groups()};
  FakeContext ctx(s.rec, dir + "/out", dirs, shards);
  const ShardSummary sum = t.Run(ctx, all);
  ASSERT_TRUE(sum.ok()) << sum.message;
  EXPECT_EQ(sum.items_ok, 8);
  ASSERT_EQ(sum.item_errors.size(), 2u);
  EXPECT_NE(sum.item_errors[0].find(corrupt), std::string::npos) << sum.item_errors[0];
  EXPECT_NE(sum.item_errors[0].find("group 3"), std::string::npos) << sum.item_errors[0];
  EXPECT_NE(sum.item_errors[1].find(missing), std::string::npos) << sum.item_errors[1];
  EXPECT_EQ(sum.counts.at("views_missing"), 2);
  EXPECT_EQ(sum.counts.at("frames"), 8);
  EXPECT_GE(sum.counts.at("persons"), 1);
  EXPECT_GT(sum.counts.at("blobs"), 0);
  for (const char* k : {"read", "init", "optimize", "write"}) EXPECT_EQ(sum.timings_s.count(k), 1u) << k;
  std::ifstream in(dir + "/out/" + kTemporalTracksFile);
  const json j = json::parse(in);
  EXPECT_EQ(j["frames"][3]["views"], json::array({"cam1"}));
  EXPECT_EQ(j["frames"][5]["views"], json::array({"cam2"}));
  for (const json& p : j["persons"]) EXPECT_EQ(p["source"], "detection");
  for (int g = 0; g < 8; ++g) EXPECT_TRUE(fs::exists(dir + "/out/" + TemporalFrameFileName(g))) << g;

  // Deterministic: the same inputs give the same bytes, on 2 threads too.
  FakeContext again(s.rec, dir + "/again", dirs, shards, 2);
  ASSERT_TRUE(t.Run(again, all).ok());
  for (const std::string& name : {std::string(kTemporalTracksFile), TemporalFrameFileName(4)}) {
    std::string a, b;
    ASSERT_TRUE(ReadFileToString(dir + "/out/" + name, &a).ok());
    ASSERT_TRUE(ReadFileToString(dir + "/again/" + name, &b).ok());
    EXPECT_EQ(a, b) << name;
  }
}

TEST(TemporalStage, OptionsAndFailures) {
  const mvrefine::SyntheticScene& s = Sequence();
  TemporalStage t;
  Status st = t.Configure(Node({{"endpoints", "annotations"}}), "stages.temporal");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("annotations"), std::string::npos) << st.message();
  EXPECT_FALSE(t.Configure(Node({{"sampling", "grid"}}), "stages.temporal").ok());
  EXPECT_FALSE(t.Configure(Node({{"gamma", "1"}}), "stages.temporal").ok());
  EXPECT_FALSE(t.Configure(Node({{"shrink", "1.5"}}), "stages.temporal").ok());
  EXPECT_FALSE(t.Configure(Node({{"theta", "0.4"}}), "stages.temporal").ok());  // strict: unknown key
  const std::string doc = t.DocumentOptions();
  for (const char* k : {"theta_m", "lambda_k", "lambda_t", "beta", "alpha", "gamma", "robust_error", "sampling",
                        "samples", "initial_radius_m", "shrink", "min_radius_m", "max_iterations", "endpoints",
                        "annotations", "min_score", "max_people", "candidates_input", "cluster_radius_m"}) {
    EXPECT_NE(doc.find(k), std::string::npos) << k;
  }
  ASSERT_TRUE(t.Configure(Node({{"endpoints", "annotations"}, {"annotations", s.root + "/annotations.json"}}),
                          "stages.temporal").ok());
  EXPECT_EQ(t.KeyFiles(), std::vector<std::string>{s.root + "/annotations.json"});
  // The path is not in the key, its content is.
  EXPECT_EQ(t.CanonicalOptions().find("annotations.json"), std::string::npos);

  // No candidates at all: a failure that says so.
  const std::string dir = testing_stages::FreshDir("temporal_failures");
  ASSERT_TRUE(t.Configure(Node({{"endpoints", "detections"}}), "stages.temporal").ok());
  FakeContext none(s.rec, dir + "/none", {}, {});
  ShardSummary sum = t.Run(none, ShardId{{0, 1}, 0, s.rec.num_groups()});
  ASSERT_FALSE(sum.ok());
  EXPECT_NE(sum.message.find("no skeleton candidates"), std::string::npos) << sum.message;
  // Candidates, but nobody passes min_score: no persons.
  auto [dirs, shards] = WriteCandidates(dir + "/cands");
  ASSERT_TRUE(t.Configure(Node({{"endpoints", "detections"}, {"min_score", "100"}}), "stages.temporal").ok());
  FakeContext nobody(s.rec, dir + "/nobody", dirs, shards);
  sum = t.Run(nobody, ShardId{{0, 1}, 0, s.rec.num_groups()});
  ASSERT_FALSE(sum.ok());
  EXPECT_NE(sum.message.find("min_score"), std::string::npos) << sum.message;
}

}  // namespace
}  // namespace orpose
