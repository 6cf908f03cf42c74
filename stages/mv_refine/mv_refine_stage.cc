#include "stages/mv_refine/mv_refine_stage.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <atomic>
#include <map>
#include <memory>
#include <thread>
#include <tuple>

#include "io/exr.h"
#include "io/recording.h"
#include "stages/fusion/skeletons_json.h"
#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/energy.h"
#include "stages/mv_refine/part_lengths.h"
#include "stages/mv_refine/platt.h"
#include "stages/mv_refine/refine.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string FrameFile(int group, const char* ext) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.%s", group, ext);
  return buf;
}

// The file of (view, group) among a per-view input's shard folders: the
// folders of the shards over `view` when the context names them, checked
// against the file's orpose:camera when it has one. "" when none.
std::string FindViewFile(const StageContext& ctx, const std::string& input, int view, const std::string& camera,
                         int group) {
  const std::vector<std::string> dirs = ctx.InputDirs(input);
  const std::vector<ShardId> shards = ctx.InputShards(input);
  const std::string name = FrameFile(group, "exr");
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (shards.size() == dirs.size() &&
        std::find(shards[i].views.begin(), shards[i].views.end(), view) == shards[i].views.end()) {
      continue;
    }
    const fs::path p = fs::path(dirs[i]) / name;
    if (!fs::exists(p)) continue;
    std::map<std::string, std::string> meta;
    if (!ReadExrMetadata(p.string(), &meta).ok()) return p.string();  // the real read reports it
    if (meta.count("camera") && meta["camera"] != camera) continue;
    return p.string();
  }
  return "";
}

// Depth along camera `cam`'s axis of the skeleton's neck (else head, else the
// mean of its joints); NaN when none is in front of the camera.
double PersonDepth(const CameraCalibration& cam, const fusion::Joints3& j) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (fusion::Has(j, kNeck)) {
    p = j[kNeck];
  } else if (fusion::Has(j, kHead)) {
    p = j[kHead];
  } else {
    int n = 0;
    for (int k = 0; k < kNumJoints; ++k)
      if (fusion::Has(j, k)) p += j[k], ++n;
    if (!n) return std::nan("");
    p /= n;
  }
  const double z = cam.RoomToCamera(p).z();
  return z > 0 ? z : std::nan("");
}

struct ViewData {
  int view = -1;
  const CameraCalibration* cam = nullptr;
  cv::Mat depth;
  std::unique_ptr<ScoreMaps> maps;
  std::array<int, kNumJoints> part{};  // MVOR joint -> part index in maps (-1 absent)
  std::map<std::pair<int, int>, std::shared_ptr<const mvrefine::ConfidenceMap>> cache;  // (level, joint)
};

json JointEnergyJson(const mvrefine::JointEnergy& e) {
  if (!e.present) return nullptr;
  return {{"conf", e.unary.conf},       {"depth", e.unary.depth},   {"length", e.length},
          {"conf_views", e.unary.conf_views}, {"depth_views", e.unary.depth_views},
          {"fixed", e.fixed},           {"moved_m", e.moved_m}};
}

json PointsJson(const fusion::Joints3& j) {
  json a = json::array();
  for (int k = 0; k < kNumJoints; ++k)
    a.push_back(fusion::Has(j, k) ? json::array({j[k].x(), j[k].y(), j[k].z()}) : json(nullptr));
  return a;
}

}  // namespace

bool MvRefineOptions::Check(std::string* why) const {
  if (label_counts.empty() || label_counts.size() != label_steps_m.size()) {
    *why = "label_counts and label_steps_m must be non-empty lists of the same length (one entry per round)";
    return false;
  }
  for (size_t k = 0; k < label_counts.size(); ++k) {
    if (label_counts[k] < 1 || label_counts[k] > 15 || label_counts[k] % 2 == 0) {
      *why = "label_counts[" + std::to_string(k) + "]: " + std::to_string(label_counts[k]) +
             " must be odd in [1, 15] (the displacement 0 must be a label)";
      return false;
    }
    if (!(label_steps_m[k] > 0 && label_steps_m[k] <= 2)) {
      *why = "label_steps_m[" + std::to_string(k) + "]: must be in (0, 2] metres";
      return false;
    }
  }
  for (const std::string& j : fixed_joints) {
    if (JointIndex(j) < 0) {
      *why = "fixed_joints: '" + j + "' is not an MVOR joint name (io/joints.h)";
      return false;
    }
  }
  if (lambda_conf > 0 && platt_file.empty() && without_platt == "fail") {
    *why = "lambda_conf > 0 needs platt_file: Φconf expects calibrated part probabilities in [0, 1] and the "
           "template scores are not (stages/mv_refine/platt.h; fitted by training). Set platt_file, or "
           "without_platt: no_conf to run with lambda_conf = 0";
    return false;
  }
  if (fusion_input.empty() || depth_input.empty() || (UsesConf() && scores_input.empty())) {
    *why = "fusion_input, depth_input and (with Φconf) scores_input name upstream instances and may not be empty";
    return false;
  }
  return true;
}

std::vector<std::string> MvRefineStage::KeyFiles() const {
  std::vector<std::string> f;
  if (options_.UsesConf()) f.push_back(options_.platt_file);
  if (!options_.lengths_file.empty()) f.push_back(options_.lengths_file);
  return f;
}

std::string MvRefineFileName(int group) { return FrameFile(group, "json"); }

ShardSummary MvRefineStage::Run(StageContext& ctx, const ShardId& shard) {
  const MvRefineOptions& o = options_;
  const bool use_conf = o.UsesConf();
  mvrefine::PlattCalibration platt;
  if (use_conf) {
    Status st = mvrefine::ReadPlattFile(o.platt_file, &platt);
    if (!st.ok()) return ShardSummary::Failed("mv_refine: platt_file: " + st.message());
  }
  mvrefine::EnergyOptions eo;
  eo.lambda_conf = use_conf ? o.lambda_conf : 0;
  eo.lambda_depth = o.lambda_depth;
  eo.depth_truncation_m = o.depth_truncation_m;
  eo.depth_offset_m = o.depth_offset_m;
  eo.lambda_length = o.lambda_length;
  eo.distance_unit_m = o.distance_unit_m;
  if (!o.lengths_file.empty()) {
    Status st = mvrefine::ReadPartLengthsFile(o.lengths_file, &eo.lengths);
    if (!st.ok()) return ShardSummary::Failed("mv_refine: lengths_file: " + st.message());
  }
  mvrefine::RefineOptions ro;
  ro.label_counts = o.label_counts;
  ro.label_steps_m = o.label_steps_m;
  ro.fixed.fill(false);
  for (const std::string& j : o.fixed_joints) ro.fixed[JointIndex(j)] = true;
  ro.polish = o.polish;
  ro.polish_iterations = o.polish_iterations;
  ro.polish_soft_abs_m = o.polish_soft_abs_m;

  const Recording& rec = ctx.recording();
  const std::vector<std::string> fusion_dirs = ctx.InputDirs(o.fusion_input);
  ShardSummary s;
  double t_read = 0, t_maps = 0, t_polish = 0, t_write = 0;
  std::vector<double> t_round(o.label_counts.size(), 0.0);
  for (int g = shard.begin; g < shard.end; ++g) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    const std::string where = "group " + std::to_string(g);
    auto t0 = Clock::now();
    std::string fusion_path;
    for (const std::string& d : fusion_dirs)
      if (fs::exists(fs::path(d) / MvRefineFileName(g))) fusion_path = (fs::path(d) / MvRefineFileName(g)).string();
    if (fusion_path.empty()) {
      s.item_errors.push_back(where + ": fusion wrote no " + MvRefineFileName(g) + " (it reported why)");
      ctx.Progress(1);
      continue;
    }
    fusion::SkeletonsFrame frame;
    Status st = fusion::ReadSkeletonsFrame(fusion_path, &frame);
    std::vector<ViewData> views;
    for (int v : shard.views) {
      if (!st.ok()) break;
      const CameraCalibration& cam = rec.calibration().cameras.at(v);
      if (!rec.Frame(g, v)) {
        s.counts["views_missing"]++;
        continue;
      }
      ViewData vd;
      vd.view = v;
      vd.cam = &cam;
      vd.part.fill(-1);
      if (o.lambda_depth > 0) {
        const std::string path = FindViewFile(ctx, o.depth_input, v, cam.name, g);
        if (path.empty()) {
          s.counts["views_without_depth"]++;
        } else {
          ExrImage img;
          st = ReadExr(path, &img, {"depth.Z"});
          if (!st.ok()) break;
          if (img.width != cam.width || img.height != cam.height) {
            st = Status::Error("'" + path + "': " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                               " depth, the calibration of " + cam.name + " says " + std::to_string(cam.width) +
                               "x" + std::to_string(cam.height));
            break;
          }
          vd.depth = img.channels[0].data;
        }
      }
      if (use_conf) {
        const std::string path = FindViewFile(ctx, o.scores_input, v, cam.name, g);
        if (path.empty()) {
          s.counts["views_without_scores"]++;
        } else {
          vd.maps = std::make_unique<ScoreMaps>();
          st = ReadScoreMapsExr(path, vd.maps.get());
          if (!st.ok()) break;
          for (size_t p = 0; p < vd.maps->joints.size(); ++p) {
            const int j = JointIndex(vd.maps->joints[p]);
            if (j >= 0) vd.part[j] = static_cast<int>(p);
          }
        }
      }
      views.push_back(std::move(vd));
    }
    t_read += Since(t0);
    if (!st.ok()) {
      s.item_errors.push_back(where + ": " + st.message());
      ctx.Progress(1);
      continue;
    }

    fusion::SkeletonsFrame out = frame;
    out.stage = type();
    out.extra.assign(frame.skeletons.size(), json::object());
    // Per skeleton, its views with the confidence maps of its level (serial:
    // the maps are cached per view, level and joint).
    t0 = Clock::now();
    std::vector<std::vector<mvrefine::ViewInput>> inputs(frame.skeletons.size());
    for (size_t i = 0; i < frame.skeletons.size(); ++i) {
      const fusion::FusedSkeleton& sk = frame.skeletons[i];
      // The reference support for the level of views that did not detect the person.
      const fusion::Support* ref = nullptr;
      for (const fusion::Support& m : sk.support)
        for (const ViewData& vd : views)
          if (!ref && vd.view == m.view) ref = &m;
      for (ViewData& vd : views) {
        mvrefine::ViewInput in;
        in.camera = vd.cam;
        in.depth = vd.depth;
        if (vd.maps && ref) {
          double scale = -1;
          for (const fusion::Support& m : sk.support)
            if (m.view == vd.view) scale = m.scale;
          if (scale <= 0) {
            const CameraCalibration& rc = rec.calibration().cameras.at(ref->view);
            const double z_ref = PersonDepth(rc, sk.room), z_v = PersonDepth(*vd.cam, sk.room);
            if (std::isfinite(z_ref) && std::isfinite(z_v))
              scale = ref->scale * (z_v / vd.cam->K(0, 0)) / (z_ref / rc.K(0, 0));
          }
          if (scale > 0) {
            const int level = mvrefine::NearestLevel(*vd.maps, scale);
            const ScoreLevel& lv = vd.maps->levels[level];
            for (int j = 0; j < kNumJoints; ++j) {
              if (vd.part[j] < 0 || ro.fixed[j]) continue;
              auto& slot = vd.cache[{level, j}];
              if (!slot) {
                std::vector<cv::Mat> mixtures;
                for (int k = 0; k < vd.maps->mixtures[vd.part[j]]; ++k)
                  mixtures.push_back(lv.maps[vd.maps->Index(vd.part[j], k)]);
                slot = mvrefine::ScoreMapConfidence(mixtures, vd.maps->cell_size / lv.scale, platt.For(j), o.dt_quad);
              }
              in.conf[j] = slot;
            }
          } else {
            s.counts["skeleton_views_without_level"]++;
          }
        }
        inputs[i].push_back(std::move(in));
      }
    }
    t_maps += Since(t0);
    // Skeletons are independent: refined in parallel, results in file order.
    std::vector<mvrefine::RefineResult> results(frame.skeletons.size());
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t i; (i = next++) < results.size();) {
        const mvrefine::MultiViewEnergy energy(inputs[i], eo);
        results[i] = mvrefine::RefineSkeleton(frame.skeletons[i].room, energy, ro);
      }
    };
    const int workers = std::max(1, std::min<int>(ctx.threads(), static_cast<int>(results.size())));
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    for (size_t i = 0; i < results.size(); ++i) {
      const mvrefine::RefineResult& r = results[i];
      for (size_t k = 0; k < r.round_seconds.size(); ++k) t_round[k] += r.round_seconds[k];
      t_polish += r.polish_seconds;
      s.counts["polish_accepted"] += r.polish_accepted;
      out.skeletons[i].room = r.joints;
      json e = {{"lambda_conf", eo.lambda_conf}, {"lambda_depth", eo.lambda_depth},
                {"before", r.energy_before},     {"after", r.energy_after},
                {"rounds", r.round_energy}};
      if (r.polished) {
        e["polish"] = {{"accepted", r.polish_accepted}, {"energy", r.energy_polished},
                       {"iterations", r.polish_iterations}};
      }
      json joints = json::array();
      for (const mvrefine::JointEnergy& je : r.per_joint) joints.push_back(JointEnergyJson(je));
      e["joints"] = joints;
      out.extra[i]["energy"] = e;
      out.extra[i]["fused_room_keypoints"] = PointsJson(frame.skeletons[i].room);
    }
    s.counts["skeletons"] += static_cast<int64_t>(out.skeletons.size());
    t0 = Clock::now();
    st = fusion::WriteSkeletonsFrame(ctx.output_dir() + "/" + MvRefineFileName(g), out);
    t_write += Since(t0);
    if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.timings_s["read"] = t_read;
  s.timings_s["maps"] = t_maps;
  for (size_t k = 0; k < t_round.size(); ++k) s.timings_s["round_" + std::to_string(k)] = t_round[k];
  if (o.polish) s.timings_s["polish"] = t_polish;
  s.timings_s["write"] = t_write;
  s.message = std::to_string(s.items_ok) + " frames, " + std::to_string(s.counts["skeletons"]) + " skeletons, " +
              std::to_string(s.item_errors.size()) + " frame errors";
  return s;
}

}  // namespace orpose
