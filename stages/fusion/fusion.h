// Multi-view fusion (§6.2.4.1): the single-view 3D skeletons of one
// multi-view frame (every view's candidates in one set) become persons.
//
// The thesis's procedure, and the choices it leaves open:
//  - Repeatedly merge the two closest skeletons that do not originate from
//    the same view, while the distance between their heads and the distance
//    between their necks are both below T_s (30 cm, §6.3.3; strictly below,
//    as the evaluation's "below 30 cm"). "Closest" is the mean of the head
//    and neck distances (the thesis does not say; the max gives the same
//    merges except in near ties). A merged skeleton is a cluster: its joints
//    are the mean of its members' joints, it "originates" from every view of
//    its members, and two clusters sharing a view never merge (two
//    detections of one view are two people, or one of them is spurious).
//    A skeleton without a head or neck in 3D can never be verified this way
//    and stays alone.
//  - Left/right association from the 3D shoulders: before two clusters
//    merge, the pairing of B's shoulders with A's that has the smaller summed
//    distance decides whether B's side labels are read swapped; when a
//    shoulder is missing, the first left/right pair present in both (hips,
//    elbows, wrists) decides; with none, the labels are kept.
//  - Side labels by majority vote: each member votes for its own labelling;
//    the labelling most members agree with wins; on a tie (two members that
//    disagree, or two against two) the most confident member (highest score,
//    then lowest view) decides.
//  - Missing joints (no depth) are left out of the means; a joint no member
//    has stays missing (NaN).
//  - The fused score is the maximum member score (option "sum" / "mean").
// Deterministic: the input order, never a hash, breaks ties.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "io/joints.h"

namespace orpose::fusion {

inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
using Joints3 = std::array<Eigen::Vector3d, kNumJoints>;  // room frame, metres; NaN = missing
Joints3 MissingJoints();
std::array<Eigen::Vector2d, kNumJoints> MissingPixels();  // every pixel NaN
inline bool Has(const Joints3& j, int joint) { return j[joint].allFinite(); }

// One single-view candidate (a pose3dps "candidates" entry).
struct ViewSkeleton {
  int view = -1;        // camera index in the recording
  std::string camera;   // "cam1"
  int candidate = 0;    // position in its view's file
  double score = 0;     // eq. 5.2
  int level = -1;       // pyramid level it was found on
  double scale = 1;     // level pixels per image pixel
  Joints3 room = MissingJoints();
  // Image pixels of each joint (the file's "uv"); NaN = not given.
  std::array<Eigen::Vector2d, kNumJoints> uv = MissingPixels();
};

// A member of a fused skeleton.
struct Support {
  int view = -1;
  std::string camera;
  int candidate = 0;
  double score = 0;
  int level = -1;
  double scale = 1;
  bool flipped = false;  // its side labels were swapped to join the fused skeleton
};

struct FusedSkeleton {
  Joints3 room = MissingJoints();
  double score = 0;
  std::vector<Support> support;  // sorted by view
  int num_views() const { return static_cast<int>(support.size()); }
};

struct FusionOptions {
  double merge_distance_m = 0.30;     // T_s: head and neck both strictly closer (§6.3.3)
  std::string score = "max";          // max | sum | mean of the member scores
  double min_score = -1e300;          // candidates below are dropped before fusion
  int max_per_view = 0;               // keep the best N candidates of each view; 0 = all
};

struct FusionStats {
  int candidates = 0;  // after min_score / max_per_view
  int merges = 0;
  int flips = 0;       // members read with swapped side labels
  int ties = 0;        // side votes decided by the most confident member
};

// Left/right swapped copy (io/joints.h kLeftRightPairs).
Joints3 MirrorLabels(const Joints3& j);

// True when B's side labels should be swapped to match A (shoulders first).
bool SidesSwapped(const Joints3& a, const Joints3& b);

std::vector<FusedSkeleton> FuseSkeletons(std::vector<ViewSkeleton> skeletons, const FusionOptions& options,
                                         FusionStats* stats = nullptr);

}  // namespace orpose::fusion
