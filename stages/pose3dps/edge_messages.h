// Child-to-parent messages of the tree dynamic programme (eq. 5.9), for one
// edge and every child mixture k:
//
//   M_k(p) = max_q  B_k(q) + w_ij^k . psi(q, p)        (A_k(p) = the maximiser)
//
// where B_k is the child's belief (its unary f_i, eq. 5.8, plus the messages
// of its own children) and psi the model's pairwise type (pairwise.h). The
// co-occurrence biases and the maximisation over k are applied by the caller
// (tree_dp.cc). Arrays are K_child blocks of L = rows*cols entries.
//
//  - psi2d: the generalised distance transform over the whole regular grid
//    (distance_transform.h), linear in L.
//  - psi3d_*: maximisation over the neighbourhood map (Alg. 5.1) on the
//    irregular 3D state space; pairs not in the map (>= maxDist3D apart, or
//    an invalid state) are not allowed, nor pairs at or beyond the edge's
//    own max length (Pose3dpsModel::EdgeMaxLength), tested per pair.
//    This is the scalar reference path (and the benchmark's "before"); the
//    fast path is MessageWindow3D (window_messages.h), same results.
//  - MessageBrute3D: the same maximisation over all L^2 pairs, testing the
//    cut-off per pair: the thesis's "without Alg. 5.1" baseline (benchmark).
//
// All three evaluate w . psi in the one DeformationTerms form (pairwise.h)
// and keep, per (parent state, child mixture), the maximiser with the
// smallest state index among equal values, so they agree bit for bit.
#pragma once

#include <vector>

#include "stages/pose3dps/distance_transform.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/neighbourhood_map.h"
#include "stages/pose3dps/state_space.h"

namespace orpose {

struct EdgeMessages {
  std::vector<double> value;  // M_k(p), [k * L + p]
  std::vector<int> arg;       // A_k(p), -1 when M_k(p) = -inf
};

// `scratch` (may be null) is reused across calls.
void MessageGdt(const Pose3dpsModel& model, int child, int rows, int cols, const std::vector<double>& belief,
                EdgeMessages* out, Gdt2DScratch* scratch = nullptr);
void MessageNeighbourhood(const Pose3dpsModel& model, int child, const StateSpace& ss, const NeighbourhoodMap& map,
                          const std::vector<double>& belief, int threads, EdgeMessages* out);
void MessageBrute3D(const Pose3dpsModel& model, int child, const StateSpace& ss, const std::vector<double>& belief,
                    int threads, EdgeMessages* out);

}  // namespace orpose
