#include "stages/fusion/fusion_stage.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "stages/fusion/candidates_reader.h"
#include "stages/fusion/fusion.h"
#include "stages/fusion/skeletons_json.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// "cam3" -> 3; 0 when the name is not of that form.
int CameraNumber(const std::string& name) {
  std::smatch m;
  static const std::regex re("cam([0-9]{1,2})");
  return std::regex_match(name, m, re) ? std::stoi(m[1]) : 0;
}

int DayFromName(const std::string& name) {
  std::smatch m;
  static const std::regex re(".*day([0-9]{1,3})");
  return std::regex_match(name, m, re) ? std::stoi(m[1]) : 0;
}

}  // namespace

bool FusionStageOptions::Check(std::string* why) const {
  if (candidates_input.empty()) {
    *why = "candidates_input: the name of the candidates stage is required";
    return false;
  }
  return true;
}

std::string FusionFileName(int group) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.json", group);
  return buf;
}

std::string MultiviewFrameId(const Recording& rec, int group, int day) {
  char fallback[300];
  std::snprintf(fallback, sizeof fallback, "%s_g%06d", rec.info().name.c_str(), group);
  if (day <= 0) day = DayFromName(rec.info().name);
  if (day <= 0) day = DayFromName(fs::path(rec.dir()).filename().string());
  if (day <= 0) return fallback;
  // The frame number: every present view's stem (they agree in MVOR and the generator).
  int frame = -1;
  for (int c = 0; c < rec.num_cameras(); ++c) {
    const FrameRef* f = rec.Frame(group, c);
    if (!f) continue;
    if (f->stem.empty() || f->stem.find_first_not_of("0123456789") != std::string::npos) return fallback;
    const int n = std::stoi(f->stem);
    if (frame >= 0 && n != frame) return fallback;
    frame = n;
  }
  if (frame < 0) return fallback;
  std::vector<std::pair<int, int64_t>> ids;
  for (const CameraCalibration& cam : rec.calibration().cameras) {
    const int number = CameraNumber(cam.name);
    if (number <= 0) return fallback;
    ids.push_back({number, EncodeMvorImageId({day, number, frame})});
  }
  std::sort(ids.begin(), ids.end());
  std::string id;
  for (const auto& [n, v] : ids) id += (id.empty() ? "" : "_") + std::to_string(v);
  return id;
}

ShardSummary FusionStage::Run(StageContext& ctx, const ShardId& shard) {
  const Recording& rec = ctx.recording();
  const RigCalibration& rig = rec.calibration();
  const CameraCalibration* ref = rig.Find(options_.reference_camera);
  if (!ref) return ShardSummary::Failed("fusion: reference_camera '" + options_.reference_camera + "' is not in the calibration");
  const std::vector<std::string> dirs = ctx.InputDirs(options_.candidates_input);
  fusion::FusionOptions fo;
  fo.merge_distance_m = options_.merge_distance_m;
  fo.score = options_.score;
  fo.min_score = options_.min_score;
  fo.max_per_view = options_.max_per_view;

  ShardSummary s;
  double t_read = 0, t_fuse = 0, t_write = 0;
  for (int g = shard.begin; g < shard.end; ++g) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    const std::string where = "group " + std::to_string(g);
    auto t0 = std::chrono::steady_clock::now();
    std::vector<fusion::ViewSkeleton> all;
    std::vector<bool> seen(rec.num_cameras(), false);
    std::string error;
    for (const std::string& dir : dirs) {
      const std::string path = (fs::path(dir) / FusionFileName(g)).string();
      if (!fs::exists(path)) continue;
      fusion::CandidatesFile f;
      int view = -1;
      const Status st = fusion::ReadGroupCandidates(path, rig, g, seen, &f, &view);
      if (!st.ok()) {
        error = st.message();
        break;
      }
      if (std::find(shard.views.begin(), shard.views.end(), view) == shard.views.end()) continue;
      seen[view] = true;
      for (fusion::ViewSkeleton& v : f.skeletons) all.push_back(std::move(v));
    }
    t_read += Since(t0);
    int present = 0;
    for (int v : shard.views) present += seen[v];
    if (error.empty() && present == 0) error = "no candidates from any view (pose3dps reported why)";
    if (!error.empty()) {
      s.item_errors.push_back(where + ": " + error);
      ctx.Progress(1);
      continue;
    }
    s.counts["views_missing"] += static_cast<int64_t>(shard.views.size()) - present;
    t0 = std::chrono::steady_clock::now();
    fusion::FusionStats stats;
    fusion::SkeletonsFrame out;
    out.skeletons = fusion::FuseSkeletons(std::move(all), fo, &stats);
    t_fuse += Since(t0);
    s.counts["candidates"] += stats.candidates;
    s.counts["merges"] += stats.merges;
    s.counts["flips"] += stats.flips;
    s.counts["side_ties"] += stats.ties;
    s.counts["skeletons"] += static_cast<int64_t>(out.skeletons.size());
    for (const fusion::FusedSkeleton& f : out.skeletons) s.counts["skeletons_" + std::to_string(f.num_views()) + "_views"]++;
    out.stage = type();
    out.recording = rec.info().name;
    out.group = g;
    out.frame = MultiviewFrameId(rec, g, options_.mvor_day);
    out.reference_camera = ref->name;
    out.reference_to_room = ref->cam_to_room;
    t0 = std::chrono::steady_clock::now();
    Status st = fusion::WriteSkeletonsFrame(ctx.output_dir() + "/" + FusionFileName(g), out);
    t_write += Since(t0);
    if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.timings_s["read"] = t_read;
  s.timings_s["fuse"] = t_fuse;
  s.timings_s["write"] = t_write;
  s.message = std::to_string(s.items_ok) + " frames, " + std::to_string(s.counts["skeletons"]) + " skeletons, " +
              std::to_string(s.item_errors.size()) + " frame errors";
  return s;
}

}  // namespace orpose
