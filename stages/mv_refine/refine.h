// Coarse-to-fine discrete refinement of one person (§6.2.4.2 "Inference"),
// optionally polished by a continuous minimisation of the same energy.
//
// Round k samples a cube of n_k^3 displacement labels, step s_k, centred on
// every free joint's current position ((n, s) = (3, 50), (5, 10), (7, 2),
// (7, 1) cm in the thesis: ±50, ±20, ±6, ±3 cm), minimises eq. 6.2 over
// them exactly (tree_dp.h) and moves the joints; the next round is centred
// on the result. The displacement 0 is always a label (n odd), so no round
// raises the energy.
//
// Fixed joints (head and neck in the thesis: "we do not update these two
// joints", §6.3.3) and joints the fused skeleton lacks are constants: an
// edge to a fixed joint becomes a unary of the free end, an edge to a
// missing joint drops out (the free joint then roots its own tree).
//
// Pairwise tables: with both ends on cubes of the same (n, s), the part
// vector is (P_c - P_p) + s (i_c - i_p), so Ψ is tabulated once on the
// (2n - 1)^3 grid of label differences and the L x L edge table is filled
// by lookup.
//
// Polish (optional): L-BFGS (Ceres GradientProblemSolver) on the free
// joints' coordinates, the energy with sqrt(x² + ε²) - ε in place of |.|
// (energy.h); the result is kept only when it lowers the exact energy.
//
// Measured on the rendered demo (tests/stages/mv_refine_synth_test.cc,
// orpose_bench_mv_refine; synthetic score maps stand in for a trained
// model): the polish always lowers the exact energy a little but does not
// reliably lower the 3D error (±1 cm either way; the 1 cm last round already
// resolves the label grid), so it stays off by default. The thesis's
// (3, 50 cm) first round helps on fused skeletons with gross errors (side
// swaps, one-view persons: 24.3 -> 10.5 cm vs 11.9 cm without it) but hurts
// on skeletons already within 10-20 cm (14.8 -> 19.5 cm vs 4.9 cm): a 50 cm
// jump lands joints on neighbours' parts, whose confidence outweighs the
// part lengths in metres. label_counts / label_steps_m choose.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "stages/fusion/fusion.h"
#include "stages/mv_refine/energy.h"
#include "stages/mv_refine/tree_dp.h"

namespace orpose::mvrefine {

struct RefineOptions {
  std::vector<int> label_counts = {3, 5, 7, 7};              // n per round (odd)
  std::vector<double> label_steps_m = {0.50, 0.10, 0.02, 0.01};  // s per round
  std::array<bool, kNumJoints> fixed = {true, true};         // head, neck (§6.3.3)
  bool views_from_initial = true;  // each joint keeps the views that see its initial point (energy.h)
  bool polish = false;
  int polish_iterations = 100;
  double polish_soft_abs_m = 0.005;  // ε of the smooth |.|
};

struct JointEnergy {
  bool present = false, fixed = false;
  UnaryTerms unary;        // Φconf, Φdepth at the final position (unweighted)
  double length = 0;       // Ψ to the tree parent (0 at the root or when the parent is missing)
  double moved_m = 0;      // |final - initial|
};

struct RefineResult {
  fusion::Joints3 joints;
  double energy_before = 0, energy_after = 0;  // exact E
  std::vector<double> round_energy;            // after each round
  std::vector<double> round_seconds;
  bool polished = false;          // polish ran
  bool polish_accepted = false;   // and lowered the exact energy
  double energy_polished = 0;     // exact E of the polish's result (accepted or not)
  int polish_iterations = 0;
  double polish_seconds = 0;
  std::array<JointEnergy, kNumJoints> per_joint{};
};

// n^3 offsets, x slowest: label (ix, iy, iz) = (ix n + iy) n + iz, offset s (i - (n - 1)/2).
std::vector<Eigen::Vector3d> CubeLabels(int n, double step);

// The problem of one round around `current` (exposed for the tests).
TreeMinSumProblem BuildRoundProblem(const fusion::Joints3& current, const std::array<bool, kNumJoints>& fixed,
                                    const MultiViewEnergy& energy, int n, double step);

RefineResult RefineSkeleton(const fusion::Joints3& initial, const MultiViewEnergy& energy,
                            const RefineOptions& options);

// The continuous polish alone (polish.cc): minimises the ε-smoothed energy
// over the free joints from `joints`; returns the number of iterations.
int PolishSkeleton(const MultiViewEnergy& energy, const std::array<bool, kNumJoints>& free_joints, double soft_abs,
                   int max_iterations, fusion::Joints3* joints);

}  // namespace orpose::mvrefine
