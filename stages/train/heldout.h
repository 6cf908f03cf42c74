// Held-out evaluation of a trained model (the numbers of Table 5.1 and
// Table 5.3 per fold): detection on every frame of the held-out recordings
// as the pipeline runs it (features, part scoring, 3DPS, NMS), the
// candidates written as COCO result JSON (MVOR-order `keypoints`, no bbox:
// the evaluator fits the tight box around each pose, §5.3.4), then
// stages/eval's PCK (thesis protocol, §5.3.3, and MVOR's) and VOC AP at
// 50 % IoU for normal and normal + difficult (Table 5.3).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/status.h"
#include "stages/pose3dps/model.h"
#include "stages/train/train_options.h"

namespace orpose::train {

// `out` gets {"frames", "persons", "pck_thesis": {"mean", "Head", ...,
// "joints": {...}}, "pck_mvor": {...}, "ap_voc_normal", "ap_voc_difficult",
// "seconds_per_frame" (wall, loading included), "timing_s_per_frame":
// {"load", "features", "scoring", "pose3dps", "detect"}, "cells_per_frame":
// {levels, cells of each step and the fractions of the full pyramid's, see
// DetectStats in mining.h}, "threads"}. Feature options come from
// `options.features` (a depth-guided pyramid masks part scoring to its eval
// cells, mining.h DetectFrame).
Status EvaluateHeldOut(const Pose3dpsModel& model, const TrainPartsOptions& options, const std::string& results_path,
                       nlohmann::json* out);

}  // namespace orpose::train
