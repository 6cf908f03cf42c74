// 3DPS on one view-frame: for every pyramid level of the score maps, the
// state space from the depth (state_space.h), the neighbourhood map for 3D
// models (Alg. 5.1, built once per level and shared by every edge), the
// unaries f_i = score map + b_i^{t_i} (eq. 5.8), the tree DP (tree_dp.h) and
// the candidates above the threshold; then FMP-style NMS over all levels
// (detection.h).
//
// Only the candidates that can survive SuppressNonMaxima's cut to the best
// `max_candidates` are back-tracked: a running multiset of the best scores
// over the levels so far gives a score below which a candidate is ranked
// after max_candidates others (scores first, detection.h) and is cut anyway.
// The result is the same; with threshold -1 (hard-negative mining) every
// state of every level used to be back-tracked and ranked.
//
// Depth gating (GatingOptions, off by default; thesis §5.2.5, the features
// stage's depth-guided pyramid, stages/features/pyramid.h): a person of
// height H at depth Z is fy H / Z pixels tall and the model's templates
// match a person model_height_px tall in level pixels (Pose3dpsModel), so
// that person needs the level of scale s = model_height_px Z / (fy H). For
// a state of depth Z, over H in [person_min_m, person_max_m], the levels it
// can be part of a correctly sized person on are those from the last level
// at least as fine as the finest scale needed to the first level at least
// as coarse as the coarsest one (clamped to the pyramid: people too far for
// the finest level use it), widened by margin_levels either side: the
// features stage's rule (pyramid.h), per state with the state's own depth,
// in level indices of the maps (no levels-per-octave needed). A state on
// another level gets the unary -inf for every part and mixture, so it is in
// no configuration; states without depth are not gated (unknown), which
// matters for psi2d only (3D types exclude them anyway). A model with
// model_height_px 0 (unknown) is not gated.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <opencv2/core.hpp>
#include <vector>

#include "io/status.h"
#include "stages/pose3dps/detection.h"
#include "stages/pose3dps/neighbourhood_map.h"
#include "stages/pose3dps/score_maps.h"
#include "stages/pose3dps/state_space.h"
#include "stages/pose3dps/tree_dp.h"

namespace orpose {

struct GatingOptions {
  bool enabled = false;        // off: every state of every level is a candidate (the thesis's inference)
  double person_min_m = 1.4;   // shortest person height to find (metres), as features' guide
  double person_max_m = 2.0;   // tallest
  int margin_levels = 2;       // levels allowed either side of a state's range

  bool Check(std::string* why) const;
};

struct InferOptions {
  DetectionOptions detection;
  StateSpaceOptions states;
  SearchWindow window = SearchWindow::kExact;
  int threads = 1;  // results do not depend on it
  // 3D messages (tree_dp.h): every method gives the same result;
  // kWindowScan is the fast one, kNeighbourhoodMap the stored map of
  // Alg. 5.1 (the reference), kBruteForce all pairs.
  Message3DMethod messages = Message3DMethod::kWindowScan;
  GatingOptions gating;
  // kWindowScan's kernel (WindowScanOptions::isa): "" = the best this CPU
  // has; benchmarks force another to compare them. No effect on results.
  std::string window_isa;
};

struct InferStats {
  // invalid_states counts cells left without a state: no depth, or (3D
  // types) no finite score for any part there, so not built (infer_frame.cc).
  int64_t states = 0, invalid_states = 0, filled_states = 0;
  int64_t candidates_before_nms = 0;  // root states above the threshold, all levels
  int64_t backtracked = 0;            // of which back-tracked (those that can survive the max_candidates cut)
  int64_t map_pairs = 0;      // kNeighbourhoodMap: pairs in the maps (kWindowScan stores no map: 0)
  int64_t gated_states = 0;   // states made invalid by depth gating (3D types: with or without depth)
  int64_t skipped_levels = 0; // levels with no ungated state (no DP; 3D types: no state space either,
                              // their states are counted in `states` and `gated_states` only)
  WindowScanStats scan;       // kWindowScan: work done
  double states_s = 0;      // BuildStateSpace and gating
  double unary_s = 0;       // score maps to unaries (eq. 5.8)
  double map_s = 0;         // kNeighbourhoodMap: building the maps
  double dp_s = 0;          // SolveTree and back-tracking
  double nms_s = 0;         // SuppressNonMaxima
};

// Depth gating of one level (header): per state of `ss` (level `level` of
// a pyramid with the given level scales, finest first), 1 = gated. Empty
// when nothing is gated (options off or model_height_px 0).
std::vector<uint8_t> GateLevel(const StateSpace& ss, const std::vector<double>& level_scales, int level,
                               const PinholeCamera& cam, double model_height_px, const GatingOptions& options);

// `maps` must come from `model` (same joints, mixtures; the caller checks
// the hash). `depth` may be empty for psi2d (3D outputs are then null).
Status InferFrame(const Pose3dpsModel& model, const ScoreMaps& maps, const cv::Mat& depth, const PinholeCamera& cam,
                  const Eigen::Isometry3d& cam_to_room, const InferOptions& options,
                  std::vector<SkeletonCandidate>* people, InferStats* stats = nullptr);

}  // namespace orpose
