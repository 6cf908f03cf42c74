// temporal: consistent tracking of every person's upper body over the whole
// selected sequence (thesis chapter 4, §4.2: blobs §4.2.1, root trajectory
// §4.2.1, part initialisation §4.2.2, the MRF of eq. 4.1-4.6 optimised
// coarse to fine, §4.2.3.4). The tracker is sequence_tracker.h; the blobs
// are blobs.h.
//
// ShardScope::kWhole; input: the per-view candidates stage ("pose3dps"
// unless `candidates_input` renames it). For every group of the selection,
// every view's `frame_<group %06d>.json` (stages/fusion/candidates_reader.h)
// of every upstream shard is read; the candidates of all views of a group
// are observations of the same frame (all in the room frame), so a
// multi-camera recording gives multi-view blobs.
//
// Options (stages.temporal):
//   endpoints         annotations | detections: where the first and last
//                     poses come from (§4.2 gives them manually)
//   annotations       MVOR-style annotations JSON (io/mvor_annotations.h,
//                     what the synthetic generator writes); content in the
//                     cache key. 3D keypoints are in camera 1's frame and are
//                     taken to the room by the calibration's cam1 pose; our
//                     frames are matched by the multi-view frame id
//                     (MultiviewFrameId, `mvor_day`). Persons: every
//                     person_id of the selection's first frame; the last
//                     pose is its annotation in the last frame (absent: the
//                     last frame is not fixed).
//   min_score, max_people   endpoints: detections (EndpointsFromDetections)
//   cluster_radius_m, score_scale, score_offset, blob_min_score   blobs.h
//   part_neighbourhood  §4.2.2 neighbourhood of a part around its parent, × μ
//   part_lengths      μ of eq. 4.5: endpoints (the mean over the given first/
//                     last poses of the sequence's persons) | default (MVOR's
//                     mean 3D part lengths, sequence_tracker.h)
//   theta_m, lambda_k, lambda_t, beta, alpha, gamma, robust_error   §4.2.1, eq. 4.1-4.4
//   sampling, samples, initial_radius_m, shrink, min_radius_m   §4.2.3.4 schedule
//   max_iterations    TRW-S iterations per schedule step
//   candidates_input  the upstream instance (not in the key)
//
// A missing or corrupt candidates file of a view is an item error naming
// the file; that view adds no observations to the frame and the sequence
// still runs ("views_missing"). No observations at all, or no persons, fail
// the shard with a message saying why.
//
// Outputs (ctx.output_dir()):
//   tracks.json  {"format": "orpose.temporal_tracks", "version": 1,
//                 "recording", "joints": [names], "frames": [{"group",
//                 "frame"}], "blob_options": {...}, "tracker_options": {...},
//                 "persons": [{"id", "source", "fixed_last",
//                   "initial": [frame][joint] [x,y,z] | null, "optimized": ...,
//                   "iterations": [{"iteration", "step_m", "radius_m",
//                     "labels", "energy", "energy_zero", "lower_bound", "gap",
//                     "trws_iterations", "status", "seconds"}]}],
//                 "blobs": [frame][part] [{"centroid": [x,y,z], "confidence"}]}
//                (room frame, metres; the blobs let experiments re-solve
//                without the upstream)
//   frame_<group %06d>.json per frame: stages/fusion/skeletons_json.h with
//                stage "temporal", one skeleton per person (score 1, views =
//                views with a candidates file, extra {"person_id", "source"}),
//                so `orpose eval 3d` reads them.
//
// Persons are tracked on ctx.threads() threads; each is independent, so the
// output does not depend on the thread count.
//
// Summary: items_ok (frames written); counts "persons", "frames", "blobs",
// "views_missing", "observations"; timings_s "read", "init", "optimize", "write".
#pragma once

#include <string>
#include <vector>

#include "pipeline/stage.h"
#include "stages/temporal/blobs.h"
#include "stages/temporal/sequence_tracker.h"

namespace orpose {

struct TemporalStageOptions {
  std::string endpoints = "detections";  // annotations | detections
  std::string annotations;               // MVOR-style JSON for endpoints: annotations; content in the key
  int mvor_day = 0;                      // day of the MVOR frame ids; 0 = from the recording name
  std::string reference_camera = "cam1"; // frame of the output "keypoints" (MVOR: camera 1)
  double min_score = -1e9;               // endpoints: detections: candidates below are not people
  int max_people = 0;                    // endpoints: detections: at most this many; 0 = no limit
  // Blobs (blobs.h).
  double cluster_radius_m = 0.10;
  double score_scale = 2.0;
  double score_offset = 0.0;
  double blob_min_score = -1e9;
  // Tracker (sequence_tracker.h); defaults are §4.3.1's.
  double theta_m = 0.4;
  double part_neighbourhood = 1.25;  // §4.2.2 neighbourhood = this × μ (sequence_tracker.h)
  std::string part_lengths = "endpoints";  // μ: endpoints | default
  double lambda_k = 3.0, lambda_t = 3.0, beta = 5.0, alpha = 0.1, gamma = 1.01;
  bool robust_error = true;
  std::string sampling = "dense";
  int samples = 1;
  double initial_radius_m = 0.6;
  double shrink = 0.2;
  double min_radius_m = 0.05;
  int max_iterations = 100;
  std::string candidates_input = "pose3dps";

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
  temporal::BlobOptions Blobs() const;
  temporal::TrackerOptions Tracker() const;
};

class TemporalStage : public StageWithOptions<TemporalStageOptions> {
 public:
  const char* type() const override { return "temporal"; }
  int version() const override { return 2; }  // 2: MVOR's part lengths, part_lengths
  ShardScope scope() const override { return ShardScope::kWhole; }
  std::vector<std::string> default_inputs() const override { return {"pose3dps"}; }
  std::vector<std::string> KeyFiles() const override;
  int64_t WorkItems(const ShardId& shard) const override;  // frames read + frames written
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;
};

// "tracks.json", "frame_000012.json"
inline constexpr const char* kTemporalTracksFile = "tracks.json";
std::string TemporalFrameFileName(int group);

}  // namespace orpose
