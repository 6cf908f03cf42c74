// Constructed skeletons for the RF prior's tests and benchmark: plausible
// upright people standing around the operating table (room frame of
// prior_features.h; the synthetic scene's table: long axis x, centre at the
// origin) against the kinds of spurious candidates §6.2.3 names — skeletons
// floating in the air or sunk into the floor, with wrong part lengths, upside
// down, or scattered over the room. Detection scores of both overlap, so the
// score alone cannot tell them apart.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stages/rf_prior/prior_features.h"

namespace orpose::rfprior {

// An upright person of height scale `scale` (1 = 1.75 m) standing at `xy`
// facing direction `yaw` (radians, 0 = +x); joints exact, score 1.
PriorSkeleton UprightSkeleton(const Eigen::Vector2d& xy, double yaw, double scale = 1.0);

struct ConstructedSample {
  PriorSkeleton skeleton;
  bool valid = false;
  const char* kind = "";  // "upright", "floating", "sunk", "wrong_lengths", "inverted", "scattered"
};

// `n` samples, about `valid_fraction` of them upright; 3 cm joint noise and
// 10 % of the joints missing in both classes. Deterministic in `seed`.
std::vector<ConstructedSample> ConstructedSkeletons(int n, uint64_t seed, double valid_fraction = 0.5);

}  // namespace orpose::rfprior
