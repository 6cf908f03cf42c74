// The 3DPS model file: JSON (nlohmann), versioned, read strictly.
//
//   {
//     "format": "orpose.pose3dps_model",   // required, exactly this
//     "version": 2,                         // 1 or 2 (kModelFormatVersion); others are refused
//     "name": "ihog+hdd psi3d_4 fold 1",    // free text, optional
//     "descriptors": ["ihog", "hdd"],       // the feature set, concatenation order
//     "feature_dims": 152,                  // D, per-cell feature length
//     "cell_size": 6,                       // pixels per cell side
//     "pairwise": "psi3d_4",                // psi2d | psi3d_1 | psi3d_2 | psi3d_3 | psi3d_4
//     "max_dist_3d_m": 0.9,                 // optional (default 0.9): maxDist3D, Alg. 5.1
//     "model_height_px": 200,               // optional, version 2 (default 0 = unknown): depth gating
//     "parts": [                            // one per joint, any order
//       {"joint": "head", "parent": null, "filter_size": [5, 5],   // [rows, cols] in cells
//        "mixtures": [{"bias": 0.1, "filter": [rows*cols*D floats, [r][c][d] row-major]}, ...]},
//       {"joint": "neck", "parent": "head", "filter_size": [5, 5],
//        "mixtures": [{"bias": 0.0, "filter": [...],
//                      "deformation": [w ...],          // PsiDims(pairwise) weights, eq. 5.4-5.7
//                      "mean": {"ac_cells": 0, "ar_cells": 3,          // psi2d, psi3d_4
//                               "ax_m": 0, "ay_m": 0.2, "az_m": 0,     // psi3d_1..3
//                               "length_m": 0.22}}, ...],              // psi3d_2..4
//        "cooccurrence": [[b per parent mixture] per mixture of this part],
//        "max_length_m": 0.45}             // optional, version 2 (default 0 = max_dist_3d_m)
//     ]
//   }
//
// Versions. Version 1 has neither `model_height_px` nor `max_length_m`;
// version 2 adds them, both optional. A reader of this build reads both
// (a version-1 file with a version-2 key is refused). The writer writes
// version 1 when the model uses neither field (0), so a model without them
// has the same file and the same ModelHash as before version 2 existed
// (score maps already on disk stay valid), and older builds still read it;
// a model that uses them is written as version 2, which older builds refuse
// by its version rather than misreading it.
//
// The `mean` keys a pairwise type uses are required, the others optional
// (0). Unknown keys, wrong types and shapes are refused with "model '<file>':
// <field path>: <why>". The model hash (ModelHash) is a digest of the
// canonical JSON (keys sorted, shortest round-trip numbers), so it names the
// content, not the formatting; score maps carry it and 3DPS refuses maps
// scored by another model.
#pragma once

#include <string>
#include <vector>

#include "io/status.h"
#include "stages/pose3dps/model.h"

namespace orpose {

inline constexpr int kModelFormatVersion = 2;     // the newest version this build reads and writes
inline constexpr int kModelFormatMinVersion = 1;  // the oldest version this build reads
inline constexpr const char* kModelFormatName = "orpose.pose3dps_model";

Status ReadModelJson(const std::string& path, Pose3dpsModel* model);
Status ParseModelJson(const std::string& text, const std::string& source, Pose3dpsModel* model);
// Atomic write (io/atomic_file.h). Refuses a model that fails Validate().
Status WriteModelJson(const std::string& path, const Pose3dpsModel& model);
std::string ModelToJsonText(const Pose3dpsModel& model);

// 32 hex characters (io/digest.h) over the canonical JSON.
std::string ModelHash(const Pose3dpsModel& model);

// The features a model is applied to must be the ones it was trained on:
// same descriptor list (and order), same per-cell dimension, same cell size.
// `model_source` names the model file in the message.
Status CheckFeatureContract(const Pose3dpsModel& model, const std::string& model_source,
                            const std::vector<std::string>& descriptors, int feature_dims, int cell_size);

}  // namespace orpose
