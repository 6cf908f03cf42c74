#include "stages/temporal/blobs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace orpose::temporal {

Pose3 MissingPose() {
  Pose3 p;
  p.fill(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  return p;
}

void BlobOptions::Describe(OptionsDescriber& d) {
  d.Field("cluster_radius_m", &cluster_radius_m,
          "a candidate joint closer than this to a blob's centroid joins the blob, metres (§4.2.1 clustering)")
      .Range(1e-4, 10);
  d.Field("score_scale", &score_scale, "vote weight w = 1 / (1 + exp(-(score_scale * score + score_offset)))")
      .Range(0, 1e6);
  d.Field("score_offset", &score_offset, "offset of the vote weight's logistic");
  d.Field("min_score", &min_score, "candidates scoring below this cast no votes");
}

bool BlobOptions::Check(std::string* why) const {
  for (double v : {cluster_radius_m, score_scale, score_offset, min_score}) {
    if (!std::isfinite(v)) return *why = "blob options must be finite", false;
  }
  if (!(cluster_radius_m > 0)) return *why = "cluster_radius_m must be > 0", false;
  if (score_scale < 0) return *why = "score_scale must be >= 0 (a higher score must not weigh less)", false;
  return true;
}

double VoteWeight(double score, const BlobOptions& o) {
  const double x = o.score_scale * score + o.score_offset;
  // Stable on both tails: never exp of a large positive number.
  return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x));
}

namespace {

struct Vote {
  Eigen::Vector3d at;
  double w;
};

// Greedy clustering of one part's votes of one frame (see the header).
std::vector<Blob> ClusterVotes(std::vector<Vote> votes, double radius) {
  std::stable_sort(votes.begin(), votes.end(), [](const Vote& a, const Vote& b) { return a.w > b.w; });
  std::vector<bool> taken(votes.size(), false);
  std::vector<Blob> blobs;
  std::vector<double> mass;
  for (size_t seed = 0; seed < votes.size(); ++seed) {
    if (taken[seed]) continue;
    taken[seed] = true;
    Eigen::Vector3d sum = votes[seed].w * votes[seed].at;
    double w = votes[seed].w;
    Eigen::Vector3d centroid = votes[seed].at;
    for (size_t k = seed + 1; k < votes.size(); ++k) {
      if (taken[k] || (votes[k].at - centroid).norm() >= radius) continue;
      taken[k] = true;
      sum += votes[k].w * votes[k].at;
      w += votes[k].w;
      // Weights can underflow to 0 (a hopeless score): the plain mean then.
      centroid = w > 0 ? Eigen::Vector3d(sum / w) : centroid;
    }
    blobs.push_back({centroid, w});
    mass.push_back(w);
  }
  // Conf = vote / largest vote (§4.2.1: pixels voting, normalised by the largest blob).
  const double top = mass.empty() ? 0 : *std::max_element(mass.begin(), mass.end());
  for (Blob& b : blobs) b.confidence = top > 0 ? b.confidence / top : 1.0;
  std::stable_sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) { return a.confidence > b.confidence; });
  return blobs;
}

}  // namespace

std::vector<std::vector<Blob>> MakeBlobs(const std::vector<std::vector<SkeletonObservation>>& frames,
                                         const BlobOptions& o) {
  std::vector<std::vector<Blob>> out(frames.size() * kNumJoints);
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int part = 0; part < kNumJoints; ++part) {
      std::vector<Vote> votes;
      for (const SkeletonObservation& s : frames[f]) {
        if (!(s.score >= o.min_score) || !HasJoint(s.room, part)) continue;
        votes.push_back({s.room[part], VoteWeight(s.score, o)});
      }
      out[f * kNumJoints + part] = ClusterVotes(std::move(votes), o.cluster_radius_m);
    }
  }
  return out;
}

}  // namespace orpose::temporal
