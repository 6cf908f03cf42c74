// Part "blobs" of the temporal stage from 3DPS skeleton candidates (the
// analogue of thesis §4.2.1). The thesis clusters the pixels a random-forest
// body part detector [Buys 2013] labels with one part into blobs and gives a
// blob the number of pixels voting for it, normalised by the largest blob of
// the same part in the same frame. Here a frame's observations are the 3DPS
// candidates of every view (all in the room frame); a candidate's joint is a
// vote for its part with weight w = σ(score_scale · score + score_offset)
// (a logistic of the eq. 5.2 score, so a strong candidate counts more), and
// the votes of one part are clustered greedily:
//   heaviest vote first (ties: input order) seeds a blob; every remaining
//   vote within cluster_radius_m of the blob's weighted centroid joins it
//   (the centroid is updated after each join, votes taken by weight); repeat.
// A blob's vote is its summed weight; Conf = vote / largest vote of the same
// part in the same frame, so the most supported blob has Conf exactly 1
// and Conf ∈ (0, 1] (eq. 4.4 needs γ > 1 for that reason).
// Deterministic: no hashing, ties broken by input order.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/joints.h"
#include "io/options.h"
#include "stages/temporal/sequence_mrf.h"

namespace orpose::temporal {

using Pose3 = std::array<Eigen::Vector3d, kNumJoints>;  // room frame metres, NaN = missing
Pose3 MissingPose();                                    // every joint NaN
inline bool HasJoint(const Pose3& p, int joint) { return p[joint].allFinite(); }

struct SkeletonObservation {  // one 3DPS candidate, any view
  double score = 0;           // eq. 5.2
  Pose3 room = MissingPose();
};

struct BlobOptions {
  double cluster_radius_m = 0.10;  // joints of candidates closer than this to a blob's centroid join it
  double score_scale = 2.0;        // vote weight w = 1 / (1 + exp(-(score_scale * score + score_offset)))
  double score_offset = 0.0;
  double min_score = -1e9;         // candidates below are ignored

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
};

// The vote weight of a candidate's joints (the logistic above).
double VoteWeight(double score, const BlobOptions& o);

// blobs[frame * kNumJoints + part]; frames[f] = the observations of frame f
// (empty: no blobs, the part's data term is β, eq. 4.2).
std::vector<std::vector<Blob>> MakeBlobs(const std::vector<std::vector<SkeletonObservation>>& frames,
                                         const BlobOptions& o);

}  // namespace orpose::temporal
