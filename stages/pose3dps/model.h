// The 3D pictorial structures model (§5.2, eq. 5.2 and 5.8): a tree over the
// MVOR joints, K mixtures per joint (the thesis and FMP use 6), each mixture a
// linear template over the per-cell descriptor plus a bias b_i^{t_i}; each
// non-root part carries, per child mixture t_i, the deformation weights
// w_ij^{t_i} of the model's pairwise type (pairwise.h) and the mean
// displacement / part length the type needs; co-occurrence biases
// b_ij^{t_i,t_j} per (child mixture, parent mixture) pair (Yang & Ramanan 2013).
//
// The model file format is in model_io.h.
#pragma once

#include <string>
#include <vector>

#include "io/status.h"
#include "stages/pose3dps/pairwise.h"

namespace orpose {

struct MixtureModel {
  double bias = 0;            // b_i^{t_i} (eq. 5.1)
  std::vector<float> filter;  // w_i^{t_i}: filter_rows x filter_cols x feature_dims, row-major [r][c][d]
  // Edge to the parent (non-root parts only), for this child mixture:
  std::vector<double> deformation;  // w_ij^{t_i}, PsiDims(pairwise) values
  DisplacementMean mean;            // ac/ar (cells), ax/ay/az and length (metres)
};

struct PartModel {
  std::string joint;       // an MVOR joint name (io/joints.h)
  int parent = -1;         // index into Pose3dpsModel::parts; -1 for the root
  int filter_rows = 5;     // template size in cells (FMP: 5x5)
  int filter_cols = 5;
  std::vector<MixtureModel> mixtures;
  // b_ij^{t_i,t_j}: cooccurrence[t_child][t_parent] (non-root parts only).
  std::vector<std::vector<double>> cooccurrence;
  // The longest allowed length of the edge to the parent (metres, 3D types):
  // a child state farther than this from the parent state is not allowed,
  // exactly as maxDist3D cuts every edge in Alg. 5.1 line 8 (strictly less).
  // 0 = the model's max_dist_3d_m. At most max_dist_3d_m (the neighbourhood
  // map of Alg. 5.1 is built once for the longest part). A forearm is not
  // 0.9 m long: a per-edge bound keeps the model exact as defined and lets
  // the messages (eq. 5.9) scan only the ball of that edge.
  double max_length_m = 0;

  int num_mixtures() const { return static_cast<int>(mixtures.size()); }
};

struct Pose3dpsModel {
  std::string name;                      // free text
  std::vector<std::string> descriptors;  // concatenation order, e.g. {"ihog", "hdd"}
  int feature_dims = 0;                  // D: length of one cell's feature vector
  int cell_size = 6;                     // pixels per cell side (§5.3.2)
  PairwiseType pairwise = PairwiseType::kPsi2D;
  double max_dist_3d_m = 0.9;            // maxDist3D of Alg. 5.1: the longest allowed part (metres)
  // Height in level pixels of the person the part templates match (the
  // features stage's depth-guided pyramid, pyramid.h); 0 = unknown. Used
  // only by InferOptions::gating (infer_frame.h).
  double model_height_px = 0;
  std::vector<PartModel> parts;

  // The longest allowed 3D length of the edge from `part` to its parent:
  // parts[part].max_length_m, or max_dist_3d_m when that is 0.
  double EdgeMaxLength(int part) const {
    const double l = parts[part].max_length_m;
    return l > 0 ? l : max_dist_3d_m;
  }

  int num_parts() const { return static_cast<int>(parts.size()); }
  // The part whose parent is -1 (Validate ensures exactly one).
  int root() const;
  // Parts with every child before its parent, root last (for eq. 5.9).
  std::vector<int> PostOrder() const;
  std::vector<int> Children(int part) const;

  // Structural checks: joint names known and unique, one root, a connected
  // tree, at least one mixture per part, filter sizes, per-mixture
  // deformation sizes, co-occurrence shapes, finite numbers, and for psi2d
  // negative quadratic weights (w[1], w[3] < 0: the generalised distance
  // transform needs a concave deformation, as FMP's learning enforces);
  // max_length_m in [0, max_dist_3d_m], 0 for the root and for psi2d (no
  // 3D length); model_height_px finite and >= 0.
  // Messages name the field ("parts[3].mixtures[2].deformation").
  Status Validate() const;
};

// The MVOR 10-joint tree with the head as root (FMP's convention): head-neck,
// neck-shoulders, shoulder-elbow-wrist, shoulder-hip (9 edges; the hip-hip and
// neck-shoulder-hip loop of the drawing skeleton is cut). parents[j] for joint j.
std::vector<int> MvorTreeParents();

}  // namespace orpose
