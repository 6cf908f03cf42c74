// Features of the random-forest prior (§6.2.3): one single-view skeleton
// candidate in the room frame (origin on the floor under the operating-table
// centre, z up, metres) becomes a fixed-length float vector.
//
// Layout (kFeatureLayout; the model file records it and a reader refuses
// another):
//   [0, 30)     the 3D joint positions, joint-major: x, y, z of head, neck,
//               ..., right_wrist (MVOR order, io/joints.h) — "the positions of
//               the 3D body parts ... spatial occupancy probability"
//   [30, 165)   all pairwise 3D displacements p_b - p_a for a < b, pairs in
//               lexicographic order (0,1), (0,2), ..., (8,9), x, y, z each —
//               "the relative 3D displacements between all pairs of body joints"
//   165         the candidate's detection score (eq. 5.2)
//   [166, 176)  per joint: 1 when it has a room point, 0 when it is missing
//   176         layers >= 2 only: the previous auto-context layer's P(valid)
//
// Missing joints (pose3dps found no depth for them: "room": null): every
// feature that involves the joint (its 3 coordinates and the 27 displacement
// coordinates it takes part in) holds kMissingFeature, a value far below any
// real coordinate or displacement in a room (|x| < 20 m), and its present
// flag is 0. An axis-aligned split then sends all missing values to one side
// by construction, and the flags let a tree split on presence itself, so the
// forest learns what a missing joint means instead of seeing an imputed
// position it cannot tell from a measured one. (OpenCV's own missing-value
// handling needs surrogate splits, which RTrees does not build.)
#pragma once

#include <string>
#include <vector>

#include "stages/fusion/fusion.h"

namespace orpose::rfprior {

inline constexpr int kNumJointPairs = kNumJoints * (kNumJoints - 1) / 2;  // 45
inline constexpr int kPositionOffset = 0;
inline constexpr int kDisplacementOffset = 3 * kNumJoints;                      // 30
inline constexpr int kScoreIndex = kDisplacementOffset + 3 * kNumJointPairs;    // 165
inline constexpr int kPresentOffset = kScoreIndex + 1;                          // 166
inline constexpr int kNumBaseFeatures = kPresentOffset + kNumJoints;            // 176
inline constexpr int kContextIndex = kNumBaseFeatures;                          // 176
inline constexpr float kMissingFeature = -100.0f;
// The name of this layout, written into model files.
inline constexpr const char* kFeatureLayout = "orpose.rf_prior.features.v1";

// The number of features of auto-context layer `layer` (1-based).
inline int NumFeatures(int layer) { return layer <= 1 ? kNumBaseFeatures : kNumBaseFeatures + 1; }

// One candidate as the prior sees it.
struct PriorSkeleton {
  fusion::Joints3 room = fusion::MissingJoints();  // room frame, metres; NaN = missing
  double score = 0;
};

// Index of the pair (a, b), a < b, in the displacement block.
int PairIndex(int a, int b);

// Feature names in layout order ("head.x", "disp.head-neck.x", "score",
// "present.head", ..., and "context" for layers >= 2).
std::vector<std::string> FeatureNames(int layer);

// The kNumBaseFeatures base features of `s` into `out`.
void BaseFeatures(const PriorSkeleton& s, float* out);

// The mirror axis of the flip augmentation.
enum class MirrorAxis { kNone, kX, kY };
const char* MirrorAxisName(MirrorAxis a);  // "none", "x", "y"
bool ParseMirrorAxis(const std::string& name, MirrorAxis* out);

// Left/right flip (§6.3.2 "flipping the skeletons to exchange the left-right
// body parts"): the skeleton mirrored in the room frame across the plane
// `axis` = 0 (kY: y -> -y, the plane through the table's long axis, which maps
// the table and its two sides onto each other; kNone: no geometric mirror)
// with every left/right joint label swapped (io/joints.h MirrorJoint). A
// mirrored person is a plausible person: positions mirror, the person's own
// left becomes its right. Score unchanged.
PriorSkeleton FlipSkeleton(const PriorSkeleton& s, MirrorAxis axis);

}  // namespace orpose::rfprior
