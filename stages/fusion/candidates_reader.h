// Reads the per-view skeleton candidates JSON that pose3dps writes
// (stages/pose3dps/candidates_json.h documents the format; this reader is
// independent of that library, so fusion needs only the file):
//   {"format": "orpose.skeleton_candidates", "version": 1, "camera": "cam1",
//    "group": 12, "joint_names": [...],
//    "candidates": [{"score", "level", "scale", "joints": [null |
//        {"name", "uv": [u, v], "room": [x, y, z] | null, ...}]}]}
// Joints are matched by `joint_names` (MVOR names); unknown names are
// errors. A joint without a room point (no depth) is missing in 3D.
// A candidate the RF prior flagged ("prior_rejected": true, written by the
// stage rf_prior, stages/rf_prior/rf_prior_stage.h) is left out; the others
// keep their file position in `candidate`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/calibration.h"
#include "io/status.h"
#include "stages/fusion/fusion.h"

namespace orpose::fusion {

struct CandidatesFile {
  std::string camera;
  int group = -1;
  std::vector<ViewSkeleton> skeletons;  // file order; `view` set by the caller's argument
};

struct CandidatesReadOptions {
  // rf_prior's output flags candidates "prior_rejected": true; they are left
  // out unless this is set (the prior itself reads its input whole).
  bool keep_rejected = false;
};

// Errors name the file and the field ("'x.json': field 'candidates[2].score': expected a number").
// `doc`, when given, gets the parsed document (a stage that writes the file
// back with additions keeps everything it does not know).
Status ParseCandidatesJson(const std::string& text, const std::string& path, int view, CandidatesFile* out,
                           const CandidatesReadOptions& options = {}, nlohmann::json* doc = nullptr);
Status ReadCandidatesJson(const std::string& path, int view, CandidatesFile* out);

// One view's candidates file of multi-view frame `group`: read, its camera
// found in `rig` (`*view`, also set on every skeleton), and refused when the
// camera is not in the calibration, the file says another group, or
// `seen[*view]` (that camera already gave a file for this group).
Status ReadGroupCandidates(const std::string& path, const RigCalibration& rig, int group,
                           const std::vector<bool>& seen, CandidatesFile* out, int* view);

}  // namespace orpose::fusion
