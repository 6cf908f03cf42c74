// Shared by the RF prior's tests (tests/stages/rf_prior_*_test.cc): a test
// upstream `tcands` that writes constructed skeleton candidates
// (stages/rf_prior/constructed_skeletons.h) per view-frame with pose3dps's own
// writer, tiny recordings named <name>_day<D> (so their frames have MVOR image
// ids), and the MVOR-style ground truth of those candidates: in every image,
// the valid (upright) candidates are the annotated persons.
//
// The candidates' image points are a stand-in projection, u = 320 + 100 x,
// v = 240 + 100 y of the room point (no camera is involved: PCK labels need
// only that the ground truth and the candidates agree).
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "pipeline/stage.h"
#include "stages/pose3dps/candidates_json.h"
#include "stages/rf_prior/constructed_skeletons.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::rfprior_test {
namespace fs = std::filesystem;

inline Eigen::Vector2d StandInProjection(const Eigen::Vector3d& p) { return {320 + 100 * p.x(), 240 + 100 * p.y()}; }

// The constructed candidates of one view-frame of recording `name`.
inline std::vector<rfprior::ConstructedSample> FrameSamples(const std::string& name, int view, int group, int per_frame) {
  const uint64_t seed = std::hash<std::string>()(name) ^ (uint64_t(view) << 40) ^ (uint64_t(group) << 20);
  return rfprior::ConstructedSkeletons(per_frame, seed, 0.5);
}

// A recording at `dir` named `name` (e.g. "tiny_day3"): cameras cam1.., frames 000000...
inline void MakeRecording(const std::string& dir, const std::string& name, int cameras, int frames) {
  testing_stages::MakeTinyRecording(dir, cameras, frames);
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir + "/recording.yaml", &text).ok());
  const size_t at = text.find("name: tiny");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("name: tiny").size(), "name: " + name);
  ASSERT_TRUE(WriteFileAtomic(dir + "/recording.yaml", text).ok());
}

// The stand-in joint points of a candidate: every joint, also those without depth.
inline std::array<Eigen::Vector2d, kNumJoints> ImagePoints(const rfprior::ConstructedSample& c, int view) {
  std::array<Eigen::Vector2d, kNumJoints> uv;
  // A missing joint still has a (made-up) image point, as pose3dps gives every joint a cell.
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d p = fusion::Has(c.skeleton.room, j) ? c.skeleton.room[j] : Eigen::Vector3d(0.1 * j, 0, 0);
    uv[j] = StandInProjection(p) + Eigen::Vector2d(7 * view, 0);
  }
  return uv;
}

struct TcandsOptions {
  int per_frame = 8;        // candidates per view-frame
  int corrupt_group = -1;   // this group of view 0 gets a corrupt file
  void Describe(OptionsDescriber& d) {
    d.Field("per_frame", &per_frame, "candidates per view-frame").Min(1);
    d.Field("corrupt_group", &corrupt_group, "write a corrupt candidates file for this group of view 0");
  }
};

class TcandsStage : public StageWithOptions<TcandsOptions> {
 public:
  const char* type() const override { return "tcands"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  std::vector<std::string> default_inputs() const override { return {kRawDepth}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override {
    const Recording& rec = ctx.recording();
    int view = -1;
    Status st = SingleViewOf(rec, shard, type(), &view);
    if (!st.ok()) return ShardSummary::Failed(st.message());
    const std::string& cam = rec.calibration().cameras[view].name;
    ShardSummary out;
    for (int g = shard.begin; g < shard.end; ++g) {
      char name[40];
      std::snprintf(name, sizeof name, "frame_%06d.json", g);
      const std::string path = ctx.output_dir() + "/" + name;
      if (view == 0 && g == options_.corrupt_group) {
        st = WriteFileAtomic(path, "{\"format\": \"orpose.skeleton_candidates\", \"version\": 1, \"camera\": ");
      } else {
        std::vector<SkeletonCandidate> cands;
        for (const rfprior::ConstructedSample& c : FrameSamples(rec.info().name, view, g, options_.per_frame)) {
          SkeletonCandidate sc;
          sc.score = c.skeleton.score;
          sc.level = 0;
          const auto uv = ImagePoints(c, view);
          for (int j = 0; j < kNumJoints; ++j) {
            JointCandidate jc;
            jc.part = j;
            jc.joint = kJointNames[j];
            jc.mixture = 0;
            jc.u = uv[j].x();
            jc.v = uv[j].y();
            if (fusion::Has(c.skeleton.room, j)) {
              jc.depth = DepthKind::kMeasured;
              jc.p_room = c.skeleton.room[j];
              jc.p_cam = c.skeleton.room[j];
            }
            sc.joints.push_back(jc);
          }
          cands.push_back(sc);
        }
        st = WriteCandidatesJson(path, {cam, g, rec.Frame(g, view)->stem, "constructed", "psi3d_4"}, cands);
      }
      if (!st.ok()) return ShardSummary::Failed(st.message());
      ++out.items_ok;
    }
    return out;
  }
};

struct TestRecording {
  std::string dir, name;
  int day = 1, cameras = 2, frames = 6;
};

// MVOR-style ground truth for `recordings` (tcands with `per_frame`): every
// image of every recording, its valid candidates as the annotated persons.
inline void WriteAnnotations(const std::string& path, const std::vector<TestRecording>& recordings, int per_frame) {
  using nlohmann::json;
  json images = json::array(), anns = json::array();
  int64_t ann_id = 1;
  for (const TestRecording& r : recordings) {
    for (int c = 0; c < r.cameras; ++c) {
      for (int f = 0; f < r.frames; ++f) {
        const int64_t id = EncodeMvorImageId({r.day, c + 1, f});
        char file[80];
        std::snprintf(file, sizeof file, "day%d/cam%d/color/%06d.png", r.day, c + 1, f);
        images.push_back({{"id", id}, {"file_name", file}, {"width", 640}, {"height", 480},
                          {"day_id", r.day}, {"cam_id", c + 1}});
        int person = 0;
        for (const rfprior::ConstructedSample& s : FrameSamples(r.name, c, f, per_frame)) {
          if (!s.valid) continue;
          const auto uv = ImagePoints(s, c);
          json kp = json::array();
          double x1 = 1e9, y1 = 1e9, x2 = -1e9, y2 = -1e9;
          for (int j = 0; j < kNumJoints; ++j) {
            kp.push_back(uv[j].x());
            kp.push_back(uv[j].y());
            kp.push_back(2);
            x1 = std::min(x1, uv[j].x()), y1 = std::min(y1, uv[j].y());
            x2 = std::max(x2, uv[j].x()), y2 = std::max(y2, uv[j].y());
          }
          anns.push_back({{"id", ann_id++}, {"image_id", id}, {"person_id", person++},
                          {"bbox", {x1, y1, x2 - x1, y2 - y1}}, {"keypoints", kp}});
        }
      }
    }
  }
  json root = {{"images", images}, {"annotations", anns}, {"annotations3D", json::array()},
               {"multiview_images", json::array()}};
  ASSERT_TRUE(WriteFileAtomic(path, root.dump(1)).ok());
}

// A StageContext over `rec` whose "pose3dps" input is the folders `dirs`
// (the rf_prior stage run without the engine).
class UpstreamDirsContext : public StageContext {
 public:
  UpstreamDirsContext(const Recording& rec, std::string out, std::vector<std::string> dirs)
      : rec_(rec), out_(std::move(out)), dirs_(std::move(dirs)) {
    fs::create_directories(out_);
  }
  const Recording& recording() const override { return rec_; }
  int threads() const override { return 1; }
  const std::string& output_dir() const override { return out_; }
  std::vector<std::string> InputDirs(const std::string& input) const override {
    return input == "pose3dps" ? dirs_ : std::vector<std::string>{};
  }
  std::vector<ShardId> InputShards(const std::string&) const override { return {}; }
  void Progress(int64_t) override {}
  bool cancelled() const override { return false; }

 private:
  const Recording& rec_;
  std::string out_;
  std::vector<std::string> dirs_;
};

}  // namespace orpose::rfprior_test
