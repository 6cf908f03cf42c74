#include "stages/temporal/temporal_stage.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "stages/fusion/candidates_reader.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/fusion/skeletons_json.h"
#include "stages/pose3dps/parallel.h"
#include "stages/temporal/sequence_truth.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using temporal::Pose3;
using temporal::SkeletonObservation;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json PointJson(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return nullptr;
  return json::array({p.x(), p.y(), p.z()});
}

json PosesJson(const std::vector<Pose3>& poses) {
  json out = json::array();
  for (const Pose3& x : poses) {
    json f = json::array();
    for (const Eigen::Vector3d& v : x) f.push_back(PointJson(v));
    out.push_back(std::move(f));
  }
  return out;
}

// What the candidates of one frame gave: observations and the views that had a file.
struct FrameObservations {
  std::vector<SkeletonObservation> obs;
  std::vector<int> views;  // sorted
};

// Every view's candidates file of group g. A file an upstream shard should
// have written but did not, or one that does not parse, is an item error
// naming it; that view adds nothing to the frame.
FrameObservations ReadFrame(const Recording& rec, const ShardId& shard, const std::vector<std::string>& dirs,
                            const std::vector<ShardId>& shards, int g, std::vector<std::string>* errors) {
  const RigCalibration& rig = rec.calibration();
  const bool know_shards = shards.size() == dirs.size();
  FrameObservations out;
  std::vector<bool> seen(rec.num_cameras(), false);
  for (size_t k = 0; k < dirs.size(); ++k) {
    if (know_shards) {
      const ShardId& up = shards[k];
      bool wanted = g >= up.begin && g < up.end;
      bool any_view = false;
      for (int v : up.views) any_view = any_view || std::count(shard.views.begin(), shard.views.end(), v) > 0;
      if (!wanted || !any_view) continue;
    }
    const std::string path = (fs::path(dirs[k]) / FusionFileName(g)).string();
    if (!fs::exists(path)) {
      // A view without a frame in this group has nothing to write.
      bool has_frame = false;
      if (know_shards) {
        for (int v : shards[k].views) has_frame = has_frame || rec.Frame(g, v) != nullptr;
      }
      if (has_frame) errors->push_back("group " + std::to_string(g) + ": '" + path + "': missing (the candidates stage wrote no file for this view-frame)");
      continue;
    }
    fusion::CandidatesFile f;
    int view = -1;
    const Status st = fusion::ReadGroupCandidates(path, rig, g, seen, &f, &view);
    if (!st.ok()) {
      errors->push_back("group " + std::to_string(g) + ": " + st.message());
      continue;
    }
    if (std::count(shard.views.begin(), shard.views.end(), view) == 0) continue;
    seen[view] = true;
    for (const fusion::ViewSkeleton& v : f.skeletons) out.obs.push_back({v.score, v.room});
  }
  for (int v = 0; v < rec.num_cameras(); ++v) {
    if (seen[v]) out.views.push_back(v);
  }
  return out;
}

// §4.2: the poses of the first and last frames from MVOR-style annotations
// (sequence_truth.h reads them; ids are the annotations' person_id).
Status EndpointsFromAnnotations(const std::string& path, const Recording& rec, int first_group, int last_group,
                                int day, std::vector<temporal::PersonEndpoints>* out) {
  temporal::SequenceTruth truth;
  ORPOSE_RETURN_IF_ERROR(temporal::ReadSequenceTruth(path, rec, day, &truth));
  *out = temporal::EndpointsFromTruth(truth, first_group, last_group);
  if (out->empty()) {
    return Status::Error("annotations '" + path + "': no annotated 3D person in the first frame '" +
                         MultiviewFrameId(rec, first_group, day) + "' (group " + std::to_string(first_group) + ")");
  }
  return Status::Ok();
}

}  // namespace

void TemporalStageOptions::Describe(OptionsDescriber& d) {
  d.Field("endpoints", &endpoints,
          "first/last poses (§4.2): annotations (the annotations file) or detections (most confident candidates)")
      .OneOf({"annotations", "detections"});
  // The file's content is in the cache key (KeyFiles), its path is not.
  d.Field("annotations", &annotations, "MVOR-style annotations JSON with 3D keypoints (endpoints: annotations)")
      .Path()
      .NotInKey();
  d.Field("mvor_day", &mvor_day, "day number in the MVOR frame ids; 0 = from the recording name (_day<D>)").Min(0);
  d.Field("reference_camera", &reference_camera, "camera whose frame the output keypoints use (MVOR keypoints3D: cam1)");
  d.Field("min_score", &min_score, "endpoints: detections: candidates scoring below this are not people");
  d.Field("max_people", &max_people, "endpoints: detections: track at most this many people; 0 = no limit").Min(0);
  d.Field("cluster_radius_m", &cluster_radius_m,
          "blobs: a candidate joint closer than this to a blob's centroid joins it, metres (§4.2.1)")
      .Range(1e-4, 10);
  d.Field("score_scale", &score_scale, "blobs: vote weight 1 / (1 + exp(-(score_scale * score + score_offset)))")
      .Range(0, 1e6);
  d.Field("score_offset", &score_offset, "blobs: offset of the vote weight's logistic");
  d.Field("blob_min_score", &blob_min_score, "blobs: candidates scoring below this cast no votes");
  d.Field("theta_m", &theta_m, "theta: trajectory sphere radius, metres (§4.2.1, thesis: 0.4)").Range(1e-3, 10);
  d.Field("part_lengths", &part_lengths,
          "mu of eq. 4.5: endpoints (mean over the given first/last poses of all persons) or default (MVOR's means)")
      .OneOf({"endpoints", "default"});
  d.Field("part_neighbourhood", &part_neighbourhood,
          "a part's blob must lie within this times the mean part length of its parent (§4.2.2 \"average part "
          "size\"; 1 would cut off about half of the correct detections)")
      .Range(0.1, 10);
  d.Field("lambda_k", &lambda_k, "kinematic weight lambda^k, eq. 4.1 (thesis: 3)").Min(0);
  d.Field("lambda_t", &lambda_t, "temporal weight lambda^t, eq. 4.1 (thesis: 3)").Min(0);
  d.Field("beta", &beta, "data cost of an undetected part, eq. 4.2 (thesis: 5)").Min(0);
  d.Field("alpha", &alpha, "robust error scale, metres, eq. 4.3 (thesis: 0.1)").Min(0);
  d.Field("gamma", &gamma, "blob confidence offset, eq. 4.4, > 1 (thesis: 1.01)").Min(1);
  d.Field("robust_error", &robust_error, "data term M(C) (eq. 4.3); false: C itself (Fig. 4.6 without ROEF)");
  d.Field("sampling", &sampling, "label set: dense L(n,s) cube or sparse, 7 directions (§4.2.3, thesis: dense)")
      .OneOf({"dense", "sparse"});
  d.Field("samples", &samples, "n: label samples per direction (thesis: 1, L(1, 0.6))").Range(1, 10);
  d.Field("initial_radius_m", &initial_radius_m, "n * s of the first iteration, metres (§4.3.1: 0.6)").Range(1e-3, 10);
  d.Field("shrink", &shrink, "the step s shrinks by this fraction per iteration (§4.3.1: 0.2)").Range(0.01, 0.99);
  d.Field("min_radius_m", &min_radius_m, "stop once n * s is below this, metres (§4.3.1: 0.05)").Range(1e-4, 10);
  d.Field("max_iterations", &max_iterations, "TRW-S forward+backward passes per iteration at most").Range(1, 100000);
  d.Field("candidates_input", &candidates_input,
          "name of the upstream instance with per-view candidates, when the pipeline's inputs: rename it")
      .NotInKey();
}

bool TemporalStageOptions::Check(std::string* why) const {
  if (endpoints == "annotations" && annotations.empty()) {
    *why = "annotations: a file is required with endpoints: annotations (or use endpoints: detections)";
    return false;
  }
  if (candidates_input.empty()) {
    *why = "candidates_input: the name of the candidates stage is required";
    return false;
  }
  std::string sub;
  if (!Blobs().Check(&sub)) return *why = sub, false;
  if (!Tracker().Check(&sub)) return *why = sub, false;
  return true;
}

temporal::BlobOptions TemporalStageOptions::Blobs() const {
  temporal::BlobOptions b;
  b.cluster_radius_m = cluster_radius_m;
  b.score_scale = score_scale;
  b.score_offset = score_offset;
  b.min_score = blob_min_score;
  return b;
}

temporal::TrackerOptions TemporalStageOptions::Tracker() const {
  temporal::TrackerOptions t;
  t.theta_m = theta_m;
  t.part_neighbourhood = part_neighbourhood;
  t.robust_error = robust_error;
  t.energy.lambda_k = lambda_k;
  t.energy.lambda_t = lambda_t;
  t.energy.beta = beta;
  t.energy.alpha = alpha;
  t.energy.gamma = gamma;
  t.energy.robust_error = robust_error;
  t.schedule.sampling = sampling;
  t.schedule.samples = samples;
  t.schedule.initial_radius_m = initial_radius_m;
  t.schedule.shrink = shrink;
  t.schedule.min_radius_m = min_radius_m;
  t.trws.max_iterations = max_iterations;
  t.trws.record_history = false;
  return t;
}

std::vector<std::string> TemporalStage::KeyFiles() const {
  if (options_.endpoints == "annotations") return {options_.annotations};
  return {};
}

std::string TemporalFrameFileName(int group) { return FusionFileName(group); }

int64_t TemporalStage::WorkItems(const ShardId& shard) const { return 2 * static_cast<int64_t>(shard.end - shard.begin); }

ShardSummary TemporalStage::Run(StageContext& ctx, const ShardId& shard) {
  const Recording& rec = ctx.recording();
  const CameraCalibration* ref = rec.calibration().Find(options_.reference_camera);
  if (!ref) {
    return ShardSummary::Failed("temporal: reference_camera '" + options_.reference_camera +
                                "' is not in the calibration");
  }
  const int nf = shard.end - shard.begin;
  if (nf < 1) return ShardSummary::Failed("temporal: the selection has no frames");
  const std::vector<std::string> dirs = ctx.InputDirs(options_.candidates_input);
  const std::vector<ShardId> shards = ctx.InputShards(options_.candidates_input);
  const temporal::BlobOptions bo = options_.Blobs();
  const temporal::TrackerOptions to = options_.Tracker();
  ShardSummary s;

  // 1. Every view's candidates of every frame (§4.2.1's detections, multi-view).
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<SkeletonObservation>> frames(nf);
  std::vector<std::vector<int>> views(nf);
  int64_t observations = 0;
  for (int t = 0; t < nf; ++t) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    FrameObservations fo = ReadFrame(rec, shard, dirs, shards, shard.begin + t, &s.item_errors);
    observations += static_cast<int64_t>(fo.obs.size());
    s.counts["views_missing"] += static_cast<int64_t>(shard.views.size()) - static_cast<int64_t>(fo.views.size());
    frames[t] = std::move(fo.obs);
    views[t] = std::move(fo.views);
    ctx.Progress(1);
  }
  s.timings_s["read"] = Since(t0);
  if (observations == 0) {
    return ShardSummary::Failed("temporal: no skeleton candidates in any of the " + std::to_string(nf) +
                                " frames from '" + options_.candidates_input + "' (" +
                                std::to_string(s.item_errors.size()) + " file errors" +
                                (s.item_errors.empty() ? "" : ", first: " + s.item_errors[0]) + ")");
  }

  // 2. Blobs, endpoints, initial tracks (§4.2.1-4.2.2).
  t0 = std::chrono::steady_clock::now();
  const std::vector<std::vector<temporal::Blob>> blobs = temporal::MakeBlobs(frames, bo);
  std::vector<temporal::PersonEndpoints> people;
  if (options_.endpoints == "annotations") {
    Status st = EndpointsFromAnnotations(options_.annotations, rec, shard.begin, shard.end - 1, options_.mvor_day, &people);
    if (!st.ok()) return ShardSummary::Failed("temporal: " + st.message());
  } else {
    people = temporal::EndpointsFromDetections(frames, options_.min_score, options_.max_people, to, bo);
    if (people.empty()) {
      return ShardSummary::Failed("temporal: endpoints: detections: no candidate of the first frame (group " +
                                  std::to_string(shard.begin) + ") has a neck and a score >= min_score " +
                                  std::to_string(options_.min_score));
    }
  }
  temporal::TrackerOptions tracker = to;
  if (options_.part_lengths == "endpoints") tracker.mean_length_m = temporal::MeanLengthsFromEndpoints(people, to.root);
  std::vector<std::vector<Pose3>> initial;
  for (const temporal::PersonEndpoints& p : people) initial.push_back(temporal::InitialTrack(p, blobs, nf, tracker));
  s.timings_s["init"] = Since(t0);

  // 3. The MRF over the sequence, per person (§4.2.3.4).
  t0 = std::chrono::steady_clock::now();
  // Persons are independent MRFs: one per thread, results by index, so the
  // output does not depend on the thread count.
  std::vector<temporal::PersonTrack> tracks(people.size());
  ParallelFor(static_cast<int>(people.size()), ctx.threads(), [&](int b, int e) {
    for (int i = b; i < e; ++i) tracks[i] = temporal::TrackPerson(people[i], blobs, nf, tracker, &initial[i]);
  });
  if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
  s.timings_s["optimize"] = Since(t0);

  // 4. tracks.json and the per-frame skeletons.
  t0 = std::chrono::steady_clock::now();
  json j;
  j["format"] = "orpose.temporal_tracks";
  j["version"] = 1;
  j["stage"] = type();
  j["recording"] = rec.info().name;
  j["units"] = "m";
  j["frame_of_reference"] = "room";
  j["joints"] = json::array();
  for (const char* n : kJointNames) j["joints"].push_back(n);
  j["frames"] = json::array();
  for (int t = 0; t < nf; ++t) {
    const int g = shard.begin + t;
    json views_j = json::array();
    for (int v : views[t]) views_j.push_back(rec.calibration().cameras[v].name);
    j["frames"].push_back({{"group", g}, {"frame", MultiviewFrameId(rec, g, options_.mvor_day)}, {"views", views_j}});
  }
  j["blob_options"] = {{"cluster_radius_m", bo.cluster_radius_m}, {"score_scale", bo.score_scale},
                       {"score_offset", bo.score_offset}, {"min_score", bo.min_score}};
  const std::array<int, kNumJoints> parent = temporal::TrackerParents(to.root);
  j["tracker_options"] = {
      {"endpoints", options_.endpoints}, {"theta_m", to.theta_m}, {"part_neighbourhood", to.part_neighbourhood},
      {"root", kJointNames[to.root]}, {"parent", std::vector<int>(parent.begin(), parent.end())},
      {"part_lengths", options_.part_lengths},
      {"mean_length_m", tracker.mean_length_m.empty() ? temporal::DefaultMeanLengths(to.root) : tracker.mean_length_m}, {"robust_error", to.robust_error},
      {"lambda_k", to.energy.lambda_k}, {"lambda_t", to.energy.lambda_t}, {"beta", to.energy.beta},
      {"alpha", to.energy.alpha}, {"gamma", to.energy.gamma}, {"sampling", to.schedule.sampling},
      {"samples", to.schedule.samples}, {"initial_radius_m", to.schedule.initial_radius_m},
      {"shrink", to.schedule.shrink}, {"min_radius_m", to.schedule.min_radius_m},
      {"max_iterations", to.trws.max_iterations}};
  j["persons"] = json::array();
  for (const temporal::PersonTrack& tr : tracks) {
    json its = json::array();
    // Wall seconds stay out of the file (same inputs, same bytes); they are in the summary.
    for (const temporal::IterationReport& r : tr.iterations) {
      its.push_back({{"iteration", r.iteration}, {"step_m", r.step_m}, {"radius_m", r.radius_m}, {"labels", r.labels},
                     {"energy", r.energy}, {"energy_zero", r.energy_zero}, {"lower_bound", r.lower_bound},
                     {"gap", r.gap}, {"trws_iterations", r.trws_iterations}, {"status", r.status},
                     {"accepted", r.accepted}});
    }
    j["persons"].push_back({{"id", tr.id}, {"source", tr.source}, {"fixed_last", tr.fixed_last},
                            {"initial", PosesJson(tr.initial)}, {"optimized", PosesJson(tr.optimized)},
                            {"iterations", its}});
  }
  json bj = json::array();
  int64_t num_blobs = 0;
  for (int t = 0; t < nf; ++t) {
    json f = json::array();
    for (int q = 0; q < kNumJoints; ++q) {
      json parts = json::array();
      for (const temporal::Blob& b : blobs[t * kNumJoints + q]) {
        parts.push_back({{"centroid", PointJson(b.centroid)}, {"confidence", b.confidence}});
        ++num_blobs;
      }
      f.push_back(std::move(parts));
    }
    bj.push_back(std::move(f));
  }
  j["blobs"] = std::move(bj);
  Status st = WriteFileAtomic(ctx.output_dir() + "/" + kTemporalTracksFile, j.dump() + "\n");
  if (!st.ok()) return ShardSummary::Failed("temporal: " + st.message());
  for (int t = 0; t < nf; ++t) {
    const int g = shard.begin + t;
    fusion::SkeletonsFrame out;
    out.stage = type();
    out.recording = rec.info().name;
    out.group = g;
    out.frame = MultiviewFrameId(rec, g, options_.mvor_day);
    out.reference_camera = ref->name;
    out.reference_to_room = ref->cam_to_room;
    for (const temporal::PersonTrack& tr : tracks) {
      fusion::FusedSkeleton sk;
      for (int q = 0; q < kNumJoints; ++q) sk.room[q] = tr.optimized[t][q];
      sk.score = 1;
      // "views": the views whose candidates fed this frame (no single candidate supports a track).
      for (int v : views[t]) {
        fusion::Support m;
        m.view = v;
        m.camera = rec.calibration().cameras[v].name;
        m.candidate = -1;
        sk.support.push_back(m);
      }
      out.skeletons.push_back(sk);
      out.extra.push_back({{"person_id", tr.id}, {"source", tr.source}});
    }
    st = fusion::WriteSkeletonsFrame(ctx.output_dir() + "/" + TemporalFrameFileName(g), out);
    if (!st.ok()) return ShardSummary::Failed("temporal: group " + std::to_string(g) + ": " + st.message());
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.timings_s["write"] = Since(t0);
  s.counts["persons"] = static_cast<int64_t>(tracks.size());
  s.counts["frames"] = nf;
  s.counts["blobs"] = num_blobs;
  s.counts["observations"] = observations;
  int64_t iterations = 0;
  for (const temporal::PersonTrack& tr : tracks) iterations += static_cast<int64_t>(tr.iterations.size());
  s.counts["iterations"] = iterations;
  s.message = std::to_string(tracks.size()) + " persons over " + std::to_string(nf) + " frames, " +
              std::to_string(num_blobs) + " blobs, " + std::to_string(s.item_errors.size()) + " file errors";
  return s;
}

}  // namespace orpose
