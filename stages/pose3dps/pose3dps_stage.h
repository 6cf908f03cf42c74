// pose3dps: 3D pictorial structures per view-frame (MISSION.md stage 4, §5.2,
// Alg. 5.1): score maps (part_scoring, score_maps.h) + depth (depth_decode's
// depth.Z) -> scored skeleton candidates, `<output>/frame_<group %06d>.json`
// (candidates_json.h).
//
// Per view-frame: the score maps must carry this model's hash (else the
// shard fails: the upstream stage used another model); the depth EXR is
// needed for 3D pairwise types (a frame without one is an item error) and
// optional for psi2d (3D joints are then null). The camera is the
// calibration's pinhole K (distortion not applied at the cell level,
// state_space.h) and cam_to_room gives the room frame.
#pragma once

#include <string>
#include <vector>

#include "pipeline/stage.h"

namespace orpose {

struct Pose3dpsOptions {
  std::string model;              // 3DPS model JSON (model_io.h); content in the cache key
  double threshold = 0;           // root-score threshold for a candidate
  int max_candidates = 1000;      // kept before NMS (FMP)
  double nms_overlap = 0.3;       // FMP nms.m overlap
  double min_valid_fraction = 0.25;  // of a cell's pixels with depth for a measured cell depth
  int fill_radius_cells = 2;      // invalid-depth fallback radius (state_space.h); 0 = exclude
  std::string search_window = "exact";  // exact | thesis (eq. 5.10 as written; may miss pairs)
  int overlay_people = 0;         // > 0: also write frame_<group>.jpg with the best this many drawn (overlay.h)
  bool depth_gating = false;      // states whose depth calls for another scale are left out (infer_frame.h)
  std::vector<double> person_height_m = {1.4, 2.0};  // depth gating: person heights to find

  void Describe(OptionsDescriber& d) {
    // The file's content is in the cache key (KeyFiles), its path is not.
    d.Field("model", &model, "3DPS model file (JSON, stages/pose3dps/model_io.h)").Path().NotInKey();
    d.Field("threshold", &threshold, "root-score threshold for a skeleton candidate");
    d.Field("max_candidates", &max_candidates, "candidates kept before NMS (FMP: 1000)").Min(1);
    d.Field("nms_overlap", &nms_overlap, "NMS: intersection / kept box area above which a candidate is dropped")
        .Range(0, 1);
    d.Field("min_valid_fraction", &min_valid_fraction, "fraction of a cell's pixels with depth for a measured depth")
        .Range(0, 1);
    d.Field("fill_radius_cells", &fill_radius_cells,
            "cells without depth take the median of measured cells within this radius; 0 = excluded").Range(0, 50);
    d.Field("search_window", &search_window, "Alg. 5.1 candidate window: exact (tangent cone) or thesis (eq. 5.10)")
        .OneOf({"exact", "thesis"});
    d.Field("depth_gating", &depth_gating,
            "leave out states whose depth calls for another pyramid level (needs the model's model_height_px)");
    d.Field("person_height_m", &person_height_m, "depth gating: shortest and tallest person to find (metres)");
    d.Field("overlay_people", &overlay_people,
            "also write frame_<group>.jpg: the colour frame with this many best skeletons drawn; 0 = none")
        .Range(0, 100);
  }
  bool Check(std::string* why) const;
};

class Pose3dpsStage : public StageWithOptions<Pose3dpsOptions> {
 public:
  const char* type() const override { return "pose3dps"; }
  // 2: window-scan messages (the deformation evaluated in a rearranged form:
  // scores differ from version 1 in the last bits).
  int version() const override { return 2; }
  ShardScope scope() const override { return ShardScope::kPerView; }
  // The colour frames are read for overlays only (overlay_people > 0).
  std::vector<std::string> default_inputs() const override { return {"part_scoring", "depth_decode", kRawColor}; }
  std::vector<std::string> KeyFiles() const override { return {options_.model}; }
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;
};

// "frame_000012.json"
std::string Pose3dpsFileName(int group);

}  // namespace orpose
