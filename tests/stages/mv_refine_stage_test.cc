// The fusion and mv_refine stage classes end to end on the synthetic demo
// (3 views, 3 annotated frames): depth_decode's real output, per-view
// candidates written by pose3dps's own writer (ground-truth skeletons with
// per-view errors of 10-15 cm and one view's side labels swapped), synthetic
// score maps (mv_refine_test_util.h: the stand-in for a trained model),
// fusion -> mv_refine -> `orpose eval 3d`'s reader and metrics. Also: the
// options refuse Φconf without a Platt file, no_conf runs without score
// maps, and a missing view or depth drops out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "io/atomic_file.h"
#include "io/exr.h"
#include "stages/depth_decode/depth_decode.h"
#include "stages/eval/eval3d.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/skeletons3d_io.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/fusion/skeletons_json.h"
#include "stages/mv_refine/mv_refine_stage.h"
#include "stages/mv_refine/platt.h"
#include "stages/pose3dps/candidates_json.h"
#include "tests/pipeline/fixtures.h"
#include "tests/stages/mv_refine_test_util.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

class FakeContext : public StageContext {
 public:
  FakeContext(const Recording& rec, std::string out, std::map<std::string, std::vector<std::string>> inputs,
              int threads = 1)
      : rec_(rec), out_(std::move(out)), inputs_(std::move(inputs)), threads_(threads) {
    fs::create_directories(out_);
  }
  const Recording& recording() const override { return rec_; }
  int threads() const override { return threads_; }
  const std::string& output_dir() const override { return out_; }
  std::vector<std::string> InputDirs(const std::string& input) const override {
    auto it = inputs_.find(input);
    return it == inputs_.end() ? std::vector<std::string>{} : it->second;
  }
  // Per-view inputs: folder k is view k's shard.
  std::vector<ShardId> InputShards(const std::string& input) const override {
    std::vector<ShardId> ids;
    const std::vector<std::string> dirs = InputDirs(input);
    if (dirs.size() == 1) return {ShardId{{0, 1, 2}, 0, rec_.num_groups()}};
    for (size_t k = 0; k < dirs.size(); ++k) ids.push_back(ShardId{{static_cast<int>(k)}, 0, rec_.num_groups()});
    return ids;
  }
  void Progress(int64_t) override {}
  bool cancelled() const override { return false; }

 private:
  const Recording& rec_;
  std::string out_;
  std::map<std::string, std::vector<std::string>> inputs_;
  int threads_;
};

ConfigNode Node(const std::map<std::string, std::string>& kv, const std::map<std::string, std::string>& lists = {}) {
  ConfigNode n = ConfigNode::Map();
  for (const auto& [k, v] : kv) n.Set(k, ConfigNode::Scalar(v));
  for (const auto& [k, v] : lists) {
    ConfigNode l = ConfigNode::Sequence();
    std::istringstream is(v);
    for (std::string x; is >> x;) l.Append(ConfigNode::Scalar(x));
    n.Set(k, l);
  }
  return n;
}

// Writes everything upstream of fusion under `dir`; returns the per-view folders.
struct Upstream {
  std::vector<std::string> depth, candidates, scores;
};

Upstream WriteUpstream(const mvtest::SynthScene& s, const std::string& dir) {
  Upstream u;
  const Recording& rec = s.rec;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> mag(0.10, 0.15);
  std::normal_distribution<double> nd(0, 1);
  for (int v = 0; v < rec.num_cameras(); ++v) {
    const CameraCalibration& cam = rec.calibration().cameras[v];
    // depth_decode itself.
    DepthDecodeStage dd;
    EXPECT_TRUE(dd.Configure(ConfigNode::Map(), "stages.depth_decode").ok());
    u.depth.push_back(dir + "/depth/v" + std::to_string(v));
    FakeContext dctx(rec, u.depth.back(), {});
    const ShardSummary ds = dd.Run(dctx, ShardId{{v}, 0, rec.num_groups()});
    EXPECT_TRUE(ds.ok()) << ds.message;
    EXPECT_EQ(ds.items_ok, rec.num_groups());
    u.candidates.push_back(dir + "/pose3dps/v" + std::to_string(v));
    u.scores.push_back(dir + "/scores/v" + std::to_string(v));
    fs::create_directories(u.candidates.back());
    fs::create_directories(u.scores.back());
    for (int g = 0; g < rec.num_groups(); ++g) {
      std::vector<SkeletonCandidate> cands;
      for (const mvtest::GtPerson& p : s.persons) {
        if (p.group != g) continue;
        int seen = 0;
        for (int j = 0; j < kNumJoints; ++j) seen += p.visibility[v][j] == 2;
        if (seen < 5) continue;  // this view would not detect the person
        SkeletonCandidate c;
        c.score = 1 + 0.1 * seen;
        c.level = 0;
        c.scale = 0.75;
        const bool mirror = v == 1;  // view 2 confuses the sides of everyone
        for (int j = 0; j < kNumJoints; ++j) {
          const int src = mirror ? MirrorJoint(j) : j;
          JointCandidate jc;
          jc.part = j;
          jc.joint = kJointNames[j];
          jc.mixture = 0;
          const double m = j <= kNeck ? 0.03 : mag(rng);
          jc.p_room = p.room[src] + Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized() * m;
          jc.p_cam = cam.RoomToCamera(jc.p_room);
          const Eigen::Vector2d uv = cam.Project(jc.p_room);
          jc.u = uv.x();
          jc.v = uv.y();
          jc.depth = DepthKind::kMeasured;
          c.joints.push_back(jc);
        }
        cands.push_back(c);
      }
      EXPECT_TRUE(WriteCandidatesJson(u.candidates.back() + "/" + FusionFileName(g),
                                      {cam.name, g, rec.Frame(g, v)->stem, "synthetic", "psi3d_4"}, cands)
                      .ok());
      EXPECT_TRUE(WriteScoreMapsExr(u.scores.back() + "/" + ViewFrameFileName(g), mvtest::SyntheticScoreMaps(s, g, v),
                                    {{"stage", "synthetic"}, {"camera", cam.name}})
                      .ok());
    }
  }
  mvrefine::PlattCalibration platt;
  platt.global = {-1, 0};
  platt.source = "the synthetic maps' own scale (no trained model)";
  EXPECT_TRUE(mvrefine::WritePlattFile(dir + "/platt.json", platt).ok());
  return u;
}

// Joint error "avg" (all but head and neck) and AP of a stage's frames against the ground truth.
struct Scores {
  double avg = 0, ap = 0;
  int tp = 0;
};
Scores Evaluate(const std::string& gt_path, const std::string& frames_dir, const std::string& jsonl) {
  std::string all;
  for (const auto& e : fs::directory_iterator(frames_dir)) {
    std::string text;
    EXPECT_TRUE(ReadFileToString(e.path().string(), &text).ok());
    all += text;
  }
  EXPECT_TRUE(WriteFileAtomic(jsonl, all).ok());
  eval::EvalGroundTruth gt;
  Status st = eval::ReadEvalGroundTruth(gt_path, &gt);
  EXPECT_TRUE(st.ok()) << st.message();
  std::vector<eval::Detection3D> dt;
  st = eval::ReadDetections3D(jsonl, gt, &dt);
  EXPECT_TRUE(st.ok()) << st.message();
  const eval::Detection3DResult det = eval::EvaluateDetection3D(gt.persons3d, dt, {});
  const eval::JointErrors3D err = eval::EvaluateJointErrors3D(gt.persons3d, dt, det);
  Scores sc;
  sc.ap = det.ap;
  sc.tp = det.tp;
  sc.avg = err.rows.at(eval::kAllViews)[eval::kNumErrorRows - 1].mean;
  return sc;
}

TEST(MvRefineStage, FusionThenRefinementOnTheSyntheticDemo) {
  const mvtest::SynthScene& s = mvtest::Demo();
  const std::string dir = testing_stages::FreshDir("e2e");
  const Upstream up = WriteUpstream(s, dir);
  const Recording& rec = s.rec;
  const ShardId all{{0, 1, 2}, 0, rec.num_groups()};

  FusionStage fusion;
  ASSERT_TRUE(fusion.Configure(ConfigNode::Map(), "stages.fusion").ok());
  FakeContext fctx(rec, dir + "/fusion", {{"pose3dps", up.candidates}});
  ShardSummary fs_ = fusion.Run(fctx, all);
  ASSERT_TRUE(fs_.ok()) << fs_.message;
  EXPECT_EQ(fs_.items_ok, rec.num_groups());
  EXPECT_GT(fs_.counts["merges"], 3);
  EXPECT_GT(fs_.counts["flips"], 0);  // view 2's sides were swapped back...
  fusion::SkeletonsFrame f0;
  ASSERT_TRUE(fusion::ReadSkeletonsFrame(dir + "/fusion/" + FusionFileName(0), &f0).ok());
  EXPECT_EQ(f0.frame, MultiviewFrameId(rec, 0, 0));
  bool known = false;  // an MVOR multi-view id of the ground truth
  for (const MvorMultiviewFrame& m : s.ann.multiview) known = known || m.id == f0.frame;
  EXPECT_TRUE(known) << f0.frame;

  MvRefineStage refine;
  Status st = refine.Configure(Node({{"platt_file", dir + "/platt.json"}}, {{"label_counts", "5 7 7"},
                                                                           {"label_steps_m", "0.1 0.02 0.01"}}),
                               "stages.mv_refine");
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(refine.KeyFiles(), std::vector<std::string>{dir + "/platt.json"});
  FakeContext rctx(rec, dir + "/refine",
                   {{"fusion", {dir + "/fusion"}}, {"part_scoring", up.scores}, {"depth_decode", up.depth}});
  ShardSummary rs = refine.Run(rctx, all);
  ASSERT_TRUE(rs.ok()) << rs.message;
  EXPECT_EQ(rs.items_ok, rec.num_groups()) << (rs.item_errors.empty() ? "" : rs.item_errors[0]);
  EXPECT_EQ(rs.counts["views_without_depth"], 0);
  EXPECT_EQ(rs.counts["views_without_scores"], 0);
  EXPECT_EQ(rs.counts["skeletons"], fs_.counts["skeletons"]);

  // The same bytes on 3 threads.
  FakeContext rctx3(rec, dir + "/refine3",
                    {{"fusion", {dir + "/fusion"}}, {"part_scoring", up.scores}, {"depth_decode", up.depth}}, 3);
  ASSERT_TRUE(refine.Run(rctx3, all).ok());
  for (int g = 0; g < rec.num_groups(); ++g) {
    std::string a, b;
    ASSERT_TRUE(ReadFileToString(dir + "/refine/" + MvRefineFileName(g), &a).ok());
    ASSERT_TRUE(ReadFileToString(dir + "/refine3/" + MvRefineFileName(g), &b).ok());
    EXPECT_EQ(a, b) << g;
  }

  // The refined file: energies per joint, the fused input kept.
  std::ifstream in(dir + "/refine/" + MvRefineFileName(0));
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_FALSE(j["skeletons"].empty());
  const nlohmann::json& e = j["skeletons"][0]["energy"];
  EXPECT_LT(e["after"].get<double>(), e["before"].get<double>());
  EXPECT_EQ(e["lambda_conf"], 2.0);
  EXPECT_EQ(e["joints"].size(), 10u);
  EXPECT_TRUE(e["joints"][kHead]["fixed"].get<bool>());
  EXPECT_EQ(j["skeletons"][0]["fused_room_keypoints"].size(), 10u);
  EXPECT_EQ(j["stage"], "mv_refine");

  // Both evaluate with `orpose eval 3d`'s reader; refinement lowers the error.
  const Scores fused = Evaluate(s.root + "/annotations.json", dir + "/fusion", dir + "/fusion.jsonl");
  const Scores refined = Evaluate(s.root + "/annotations.json", dir + "/refine", dir + "/refine.jsonl");
  std::printf("avg joint error (no head/neck): fused %.2f cm (%d TP, AP %.3f) -> refined %.2f cm (%d TP, AP %.3f)\n",
              100 * fused.avg, fused.tp, fused.ap, 100 * refined.avg, refined.tp, refined.ap);
  EXPECT_GT(fused.tp, 6);
  EXPECT_EQ(refined.tp, fused.tp);  // head and neck are fixed: the same detections
  EXPECT_LT(refined.avg, 0.7 * fused.avg);
}

TEST(MvRefineStage, OptionsAndMissingInputs) {
  MvRefineStage refine;
  // Φconf without Platt parameters is refused, saying what to do.
  Status st = refine.Configure(ConfigNode::Map(), "stages.mv_refine");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("platt_file"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("without_platt: no_conf"), std::string::npos) << st.message();
  EXPECT_FALSE(refine.Configure(Node({{"without_platt", "no_conf"}}, {{"label_counts", "4"}, {"label_steps_m", "0.1"}}),
                                "s").ok());
  EXPECT_FALSE(refine.Configure(Node({{"without_platt", "no_conf"}}, {{"fixed_joints", "nose"}}), "s").ok());

  // no_conf: λ1 = 0, no score maps read (part_scoring need not be an input).
  const mvtest::SynthScene& s = mvtest::Demo();
  const std::string dir = testing_stages::FreshDir("noconf");
  const Upstream up = WriteUpstream(s, dir);
  const Recording& rec = s.rec;
  const ShardId all{{0, 1, 2}, 0, rec.num_groups()};
  // View 3 has no candidates for frame 0 and no depth for frame 1.
  fs::remove(up.candidates[2] + "/" + FusionFileName(0));
  fs::remove(up.depth[2] + "/" + DepthDecodeFileName(1));
  FusionStage fusion;
  ASSERT_TRUE(fusion.Configure(ConfigNode::Map(), "stages.fusion").ok());
  FakeContext fctx(rec, dir + "/fusion", {{"pose3dps", up.candidates}});
  ShardSummary fsum = fusion.Run(fctx, all);
  ASSERT_TRUE(fsum.ok());
  EXPECT_EQ(fsum.items_ok, rec.num_groups());
  EXPECT_EQ(fsum.counts["views_missing"], 1);
  ASSERT_TRUE(refine.Configure(Node({{"without_platt", "no_conf"}, {"polish", "true"}}), "stages.mv_refine").ok());
  EXPECT_TRUE(refine.KeyFiles().empty());
  FakeContext rctx(rec, dir + "/refine", {{"fusion", {dir + "/fusion"}}, {"depth_decode", up.depth}});
  ShardSummary rs = refine.Run(rctx, all);
  ASSERT_TRUE(rs.ok()) << rs.message;
  EXPECT_EQ(rs.items_ok, rec.num_groups());
  EXPECT_EQ(rs.counts["views_without_depth"], 1);
  EXPECT_GT(rs.timings_s.count("polish"), 0u);
  std::ifstream in(dir + "/refine/" + MvRefineFileName(1));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["skeletons"][0]["energy"]["lambda_conf"], 0.0);
  EXPECT_TRUE(j["skeletons"][0]["energy"].contains("polish"));

  // A frame fusion did not write is an item error; the rest goes on.
  fs::remove(dir + "/fusion/" + FusionFileName(2));
  FakeContext rctx2(rec, dir + "/refine2", {{"fusion", {dir + "/fusion"}}, {"depth_decode", up.depth}});
  rs = refine.Run(rctx2, all);
  ASSERT_TRUE(rs.ok());
  EXPECT_EQ(rs.items_ok, rec.num_groups() - 1);
  ASSERT_EQ(rs.item_errors.size(), 1u);
  EXPECT_NE(rs.item_errors[0].find("fusion wrote no frame_000002.json"), std::string::npos) << rs.item_errors[0];
  // Fusion without any candidates for a frame: an item error, no file.
  for (const std::string& d : up.candidates) fs::remove(d + "/" + FusionFileName(1));
  FakeContext fctx2(rec, dir + "/fusion2", {{"pose3dps", up.candidates}});
  fsum = fusion.Run(fctx2, all);
  EXPECT_EQ(fsum.items_ok, rec.num_groups() - 1);
  ASSERT_EQ(fsum.item_errors.size(), 1u);
  EXPECT_FALSE(fs::exists(dir + "/fusion2/" + FusionFileName(1)));
}

}  // namespace
}  // namespace orpose
