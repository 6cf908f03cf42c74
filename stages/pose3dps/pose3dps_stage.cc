#include "stages/pose3dps/pose3dps_stage.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "io/atomic_file.h"
#include "io/depth_image.h"
#include "io/exr.h"
#include "io/recording.h"
#include "stages/pose3dps/candidates_json.h"
#include "stages/pose3dps/infer_frame.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/overlay.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

std::string FrameFile(int group, const char* ext) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.%s", group, ext);
  return buf;
}

// The first of `dirs` holding `name`; empty when none does.
std::string FindIn(const std::vector<std::string>& dirs, const std::string& name) {
  for (const std::string& d : dirs) {
    if (fs::exists(fs::path(d) / name)) return (fs::path(d) / name).string();
  }
  return "";
}

}  // namespace

bool Pose3dpsOptions::Check(std::string* why) const {
  if (model.empty()) {
    *why = "model: a model file is required";
    return false;
  }
  if (person_height_m.size() != 2 || !(person_height_m[0] > 0) || person_height_m[1] < person_height_m[0]) {
    *why = "person_height_m: expected [shortest, tallest] in metres, 0 < shortest <= tallest";
    return false;
  }
  return true;
}

std::string Pose3dpsFileName(int group) { return FrameFile(group, "json"); }

ShardSummary Pose3dpsStage::Run(StageContext& ctx, const ShardId& shard) {
  if (shard.views.size() != 1) return ShardSummary::Failed("pose3dps runs per view; shard " + shard.Name());
  Pose3dpsModel model;
  Status st = ReadModelJson(options_.model, &model);
  if (!st.ok()) return ShardSummary::Failed(st.message());
  const std::string hash = ModelHash(model);
  const bool is3d = IsPsi3D(model.pairwise);
  const Recording& rec = ctx.recording();
  const int view = shard.views[0];
  const CameraCalibration& cal = rec.calibration().cameras.at(view);
  PinholeCamera cam{cal.K(0, 0), cal.K(1, 1), cal.K(0, 2), cal.K(1, 2), cal.K(0, 1)};
  InferOptions opt;
  opt.detection.threshold = options_.threshold;
  opt.detection.max_candidates = options_.max_candidates;
  opt.detection.nms_overlap = options_.nms_overlap;
  opt.states.min_valid_fraction = options_.min_valid_fraction;
  opt.states.fill_radius_cells = options_.fill_radius_cells;
  opt.window = options_.search_window == "thesis" ? SearchWindow::kThesis : SearchWindow::kExact;
  opt.threads = ctx.threads();
  opt.gating.enabled = options_.depth_gating;
  opt.gating.person_min_m = options_.person_height_m[0];
  opt.gating.person_max_m = options_.person_height_m[1];
  if (options_.depth_gating && !(model.model_height_px > 0)) {
    return ShardSummary::Failed("depth_gating: the model '" + options_.model +
                                "' has no model_height_px (the person height its templates match)");
  }
  const std::vector<std::string> score_dirs = ctx.InputDirs("part_scoring");
  const std::vector<std::string> depth_dirs = ctx.InputDirs("depth_decode");
  ShardSummary s;
  InferStats stats;
  int64_t people = 0;
  for (int g = shard.begin; g < shard.end; ++g) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    const std::string where = "group " + std::to_string(g) + ", " + cal.name;
    auto item_error = [&](const std::string& why) {
      s.item_errors.push_back(where + ": " + why);
      ctx.Progress(1);
    };
    const FrameRef* f = rec.Frame(g, view);
    if (!f) {
      item_error("missing view");
      continue;
    }
    const std::string score_path = FindIn(score_dirs, FrameFile(g, "exr"));
    if (score_path.empty()) {
      item_error("no score maps (part_scoring wrote no " + FrameFile(g, "exr") + ")");
      continue;
    }
    ScoreMaps maps;
    st = ReadScoreMapsExr(score_path, &maps);
    if (!st.ok()) {
      item_error(st.message());
      continue;
    }
    if (maps.model_hash != hash) {
      return ShardSummary::Failed("score maps '" + score_path + "' were made by model " + maps.model_hash +
                                  ", this stage's model '" + options_.model + "' is " + hash);
    }
    cv::Mat depth;
    const std::string depth_path = FindIn(depth_dirs, FrameFile(g, "exr"));
    if (!depth_path.empty()) {
      ExrImage img;
      st = ReadExr(depth_path, &img, {"depth.Z"});
      if (!st.ok()) {
        item_error(st.message());
        continue;
      }
      depth = img.channels[0].data;
    } else if (is3d) {
      item_error(std::string(PairwiseTypeName(model.pairwise)) + " needs depth; depth_decode wrote no " +
                 FrameFile(g, "exr"));
      continue;
    }
    std::vector<SkeletonCandidate> found;
    st = InferFrame(model, maps, depth, cam, cal.cam_to_room, opt, &found, &stats);
    if (!st.ok()) {
      item_error(st.message());
      continue;
    }
    CandidatesHeader h{cal.name, g, f->stem, hash, PairwiseTypeName(model.pairwise)};
    st = WriteCandidatesJson(ctx.output_dir() + "/" + Pose3dpsFileName(g), h, found);
    if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    if (options_.overlay_people > 0) {
      cv::Mat bgr;
      st = ReadColorImage(f->color_path, &bgr);
      if (!st.ok()) {
        item_error("overlay: " + st.message());
        continue;
      }
      DrawSkeletons(model, found, options_.overlay_people, &bgr);
      std::vector<uchar> jpg;
      cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, 90});
      st = WriteFileAtomic(ctx.output_dir() + "/" + FrameFile(g, "jpg"), std::string(jpg.begin(), jpg.end()));
      if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    }
    people += static_cast<int64_t>(found.size());
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.counts["candidates"] = people;
  s.counts["candidates_before_nms"] = stats.candidates_before_nms;
  s.counts["states"] = stats.states;
  s.counts["invalid_depth_states"] = stats.invalid_states;
  s.counts["filled_depth_states"] = stats.filled_states;
  s.counts["map_pairs"] = stats.map_pairs;
  s.timings_s["neighbourhood_map"] = stats.map_s;
  s.timings_s["dp"] = stats.dp_s;
  s.message = std::to_string(s.items_ok) + " frames, " + std::to_string(people) + " candidates, " +
              std::to_string(s.item_errors.size()) + " frame errors";
  return s;
}

}  // namespace orpose
