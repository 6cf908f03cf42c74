// fusion: multi-view fusion of the per-view skeleton candidates
// (MISSION.md stage 6, §6.2.4.1; the algorithm is in fusion.h).
//
// Per multi-view frame of a shard (ShardScope::kAllViews; input: the
// per-view candidates stage, "pose3dps" unless `candidates_input` renames
// it): every view's `frame_<group %06d>.json` (candidates_reader.h; the file's
// "camera" says which view it is) -> FuseSkeletons -> `<output>/frame_<group
// %06d>.json` (skeletons_json.h: the format `orpose eval 3d` reads, plus the
// supporting views and room-frame joints).
//
// A view that has no candidates file for a frame (missing from the group, or
// pose3dps reported an error for it) drops out: the frame is fused from the
// others and counted in "views_missing". A frame with no file from any view
// is an item error and writes nothing ("file exists" == "frame ok"). A
// corrupt candidates file is an item error for its frame.
//
// The "frame" id is MVOR's multi-view id "<id cam1>_<id cam2>_<id cam3>"
// (id = day*10^10 + cam*10^7 + frame, io/mvor_annotations.h), so the output
// evaluates against MVOR-style ground truth (the synthetic generator's
// annotations.json): cameras named cam<N>, numeric frame stems, and the day
// from `mvor_day` or the recording name's "_day<D>" suffix (the generator
// names recordings <name>_day<D>). Otherwise the id is
// "<recording>_g<group %06d>".
//
// Summary: items_ok (frames written); counts "candidates", "skeletons",
// "merges", "flips", "side_ties", "views_missing", "skeletons_<n>_views";
// timings_s "read", "fuse", "write".
#pragma once

#include <string>
#include <vector>

#include "pipeline/stage.h"

namespace orpose {

class Recording;

struct FusionStageOptions {
  double merge_distance_m = 0.30;      // T_s (§6.3.3)
  std::string score = "max";           // fused score: max | sum | mean of the members'
  double min_score = -1e9;             // candidates scoring below are ignored
  int max_per_view = 0;                // best N candidates per view; 0 = all
  int mvor_day = 0;                    // day of the MVOR frame ids; 0 = from the recording name
  std::string reference_camera = "cam1";  // frame of "keypoints" (MVOR: camera 1)
  std::string candidates_input = "pose3dps";  // the upstream instance with per-view candidates

  void Describe(OptionsDescriber& d) {
    d.Field("merge_distance_m", &merge_distance_m,
            "T_s: merge only when heads and necks are both closer than this, metres (§6.2.4.1, 30 cm)")
        .Range(0, 10);
    d.Field("score", &score, "score of a fused skeleton from its members' scores").OneOf({"max", "sum", "mean"});
    d.Field("min_score", &min_score, "candidates scoring below this are ignored");
    d.Field("max_per_view", &max_per_view, "keep the N best candidates of each view; 0 = all").Min(0);
    d.Field("mvor_day", &mvor_day, "day number in the MVOR frame ids; 0 = from the recording name (_day<D>)")
        .Min(0);
    d.Field("reference_camera", &reference_camera,
            "camera whose frame the output keypoints use (MVOR keypoints3D: cam1)");
    d.Field("candidates_input", &candidates_input,
            "name of the upstream instance with per-view candidates, when the pipeline's inputs: rename it")
        .NotInKey();
  }
  bool Check(std::string* why) const;
};

class FusionStage : public StageWithOptions<FusionStageOptions> {
 public:
  const char* type() const override { return "fusion"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kAllViews; }
  std::vector<std::string> default_inputs() const override { return {"pose3dps"}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;
};

// "frame_000012.json"
std::string FusionFileName(int group);

// The multi-view frame id of `group` (see the header); `day` 0 = from the name.
std::string MultiviewFrameId(const Recording& recording, int group, int day);

}  // namespace orpose
