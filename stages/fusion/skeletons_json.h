// The 3D skeletons file of one multi-view frame, written by fusion and by
// mv_refine (ARCHITECTURE.md "Skeletons"), one JSON object on ONE line so
// that the frames of a run concatenate into JSON Lines:
//
//   cat <cache>/mv_refine/<key>/*/frame_*.json > dt.jsonl
//   orpose eval 3d --gt annotations.json --dt dt.jsonl
//
// It is a superset of what `orpose eval 3d` reads (stages/eval/skeletons3d_io.h:
// frame, units, joints, skeletons[].score, .views, .keypoints in camera 1's
// frame, MVOR's keypoints3D convention):
//
//   {"format": "orpose.skeletons3d", "version": 1, "stage": "fusion",
//    "recording": "demo_day1", "group": 3,
//    "frame": "10010000017_10020000017_10030000017",   // MVOR multi-view id
//    "units": "m", "joints": ["head", ...],             // order of every keypoint list
//    "reference_camera": "cam1",                        // the frame of "keypoints"
//    "reference_to_room": [16 numbers, row-major 4x4],  // that camera's cam_to_room
//    "skeletons": [                                     // score descending
//      {"score": 1.2, "views": 2,                       // views = supporting views (§6.2.4.1)
//       "supporting_views": ["cam1", "cam3"],
//       "support": [{"camera": "cam1", "view": 0, "candidate": 4, "score": 1.2,
//                    "level": 3, "scale": 0.57, "flipped": false}, ...],
//       "keypoints": [[X, Y, Z] | null, ...],           // reference camera frame
//       "room_keypoints": [[x, y, z] | null, ...],      // room frame (what stages read)
//       ... stage-specific keys (mv_refine: "energy")}]}
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/status.h"
#include "stages/fusion/fusion.h"

namespace orpose::fusion {

inline constexpr const char* kSkeletonsFormat = "orpose.skeletons3d";

struct SkeletonsFrame {
  std::string stage;
  std::string recording;
  int group = 0;
  std::string frame;
  std::string reference_camera;
  Eigen::Isometry3d reference_to_room = Eigen::Isometry3d::Identity();
  std::vector<FusedSkeleton> skeletons;
  std::vector<nlohmann::json> extra;  // per skeleton (or empty): keys merged into its object
};

// One line, "\n"-terminated.
std::string SkeletonsFrameToJson(const SkeletonsFrame& frame);
Status WriteSkeletonsFrame(const std::string& path, const SkeletonsFrame& frame);  // atomic
// Reads room_keypoints and support (keypoints are derived data); `extra`
// gets each skeleton's object whole. Errors name the file and the field.
Status ParseSkeletonsFrame(const std::string& text, const std::string& path, SkeletonsFrame* out);
Status ReadSkeletonsFrame(const std::string& path, SkeletonsFrame* out);

}  // namespace orpose::fusion
