// Hard-negative mining (FMP train.m, Yang & Ramanan 2013): the current model
// runs over a frame exactly as the pose3dps stage does (part scoring, 3DPS,
// NMS) with the mining threshold (-1: only configurations inside the margin
// can become support vectors); in a frame without people every candidate is
// a negative, in a frame with people only those away from every annotated
// person (covering less than `away_overlap` of each person's box).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stages/pose3dps/infer_frame.h"
#include "stages/train/training_data.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {

struct MinedNegative {
  uint64_t key = 0;  // identity of the configuration (frame, level, cells, mixtures): no duplicates in the cache
  double score = 0;  // S under the model that found it
  SparseVector features;
};

struct MiningOptions {
  InferOptions infer;        // threshold = mining threshold; threads 1 (frames run in parallel)
  int keep = 10;             // per frame, best first
  double away_overlap = 0.1;
};

// Runs `model` over one loaded frame (pyramid from `features`).
Status MineFrame(const Pose3dpsModel& model, const WeightLayout& layout, const LoadedFrame& frame,
                 const features::FeatureOptions& features, uint64_t frame_key, const MiningOptions& options,
                 std::vector<MinedNegative>* out);

// Detection on one frame as the pipeline runs it (held-out evaluation).
Status DetectFrame(const Pose3dpsModel& model, const LoadedFrame& frame, const features::FeatureOptions& features,
                   const InferOptions& options, std::vector<SkeletonCandidate>* out);

}  // namespace orpose::train
