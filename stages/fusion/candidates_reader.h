// Reads the per-view skeleton candidates JSON that pose3dps writes
// (stages/pose3dps/candidates_json.h documents the format; this reader is
// independent of that library, so fusion needs only the file):
//   {"format": "orpose.skeleton_candidates", "version": 1, "camera": "cam1",
//    "group": 12, "joint_names": [...],
//    "candidates": [{"score", "level", "scale", "joints": [null |
//        {"name", "uv": [u, v], "room": [x, y, z] | null, ...}]}]}
// Joints are matched by `joint_names` (MVOR names); unknown names are
// errors. A joint without a room point (no depth) is missing in 3D.
#pragma once

#include <string>
#include <vector>

#include "io/status.h"
#include "stages/fusion/fusion.h"

namespace orpose::fusion {

struct CandidatesFile {
  std::string camera;
  int group = -1;
  std::vector<ViewSkeleton> skeletons;  // file order; `view` set by the caller's argument
};

// Errors name the file and the field ("'x.json': field 'candidates[2].score': expected a number").
Status ParseCandidatesJson(const std::string& text, const std::string& path, int view, CandidatesFile* out);
Status ReadCandidatesJson(const std::string& path, int view, CandidatesFile* out);

}  // namespace orpose::fusion
