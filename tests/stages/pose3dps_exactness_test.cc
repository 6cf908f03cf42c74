// 3DPS exactness: the generalised distance transform against brute force;
// the neighbourhood map (Alg. 5.1) against all pairs; and the tree DP's best
// score and argmax for every root state against exhaustive enumeration of
// every configuration (eq. 5.2 evaluated directly), for psi2d and each of
// psi3d_1..4 (eq. 5.4-5.7), on small random models and state spaces, with
// every message method (the stored map, all pairs, the window scan with and
// without pruning), with the model's single maxDist3D and with per-edge max
// lengths (PartModel::max_length_m).
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "stages/pose3dps/distance_transform.h"
#include "stages/pose3dps/neighbourhood_map.h"
#include "stages/pose3dps/synthetic_model.h"
#include "stages/pose3dps/tree_dp.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Pose3dpsGdt, OneDimensionalEqualsBruteForce) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0, 1);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + trial % 40;
    std::vector<double> f(n);
    for (double& x : f) x = u01(rng) < 0.15 ? -kInf : 3 * n01(rng);
    const double lin = n01(rng), quad = -0.01 - 2 * u01(rng), shift = 6 * (u01(rng) - 0.5);
    std::vector<double> out(n), ref(n), z(n + 1);
    std::vector<int> arg(n), ref_arg(n), v(n);
    Gdt1D(f.data(), n, lin, quad, shift, out.data(), arg.data(), v.data(), z.data());
    Gdt1DBrute(f.data(), n, lin, quad, shift, ref.data(), ref_arg.data());
    for (int p = 0; p < n; ++p) {
      ASSERT_EQ(arg[p], ref_arg[p]) << "trial " << trial << " p " << p;
      if (ref[p] == -kInf) {
        ASSERT_EQ(out[p], -kInf);
      } else {
        ASSERT_EQ(out[p], ref[p]) << "trial " << trial << " p " << p;  // same expression at the same q
      }
    }
  }
}

TEST(Pose3dpsGdt, TwoDimensionalEqualsBruteForce) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0, 1);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + trial % 9, cols = 1 + (trial * 7) % 11;
    std::vector<double> f(rows * cols);
    for (double& x : f) x = u01(rng) < 0.1 ? -kInf : 3 * n01(rng);
    Gdt2DParams g;
    g.wc1 = n01(rng);
    g.wc2 = -0.01 - u01(rng);
    g.wr1 = n01(rng);
    g.wr2 = -0.01 - u01(rng);
    g.ac = 4 * (u01(rng) - 0.5);
    g.ar = 4 * (u01(rng) - 0.5);
    std::vector<double> out(f.size()), ref(f.size());
    std::vector<int> arg(f.size()), ref_arg(f.size());
    Gdt2D(f.data(), rows, cols, g, out.data(), arg.data());
    Gdt2DBrute(f.data(), rows, cols, g, ref.data(), ref_arg.data());
    for (size_t p = 0; p < f.size(); ++p) {
      ASSERT_EQ(arg[p], ref_arg[p]) << "trial " << trial << " p " << p;
      if (ref[p] == -kInf) {
        ASSERT_EQ(out[p], -kInf);
      } else {
        ASSERT_NEAR(out[p], ref[p], 1e-10 * (1 + std::fabs(ref[p])));
      }
    }
  }
}

// A coarse level (120-pixel cells) so that cells are ~0.2-0.5 m apart and
// the 0.9 m cut-off matters; ~15 % of the cells without depth.
StateSpace RandomStates(int rows, int cols, uint32_t seed, double invalid_fraction = 0.15) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<double> depth(rows * cols);
  for (double& d : depth) d = u01(rng) < invalid_fraction ? std::nan("") : 1.2 + 2.5 * u01(rng);
  PinholeCamera cam;
  cam.cx = cols * 60 - 0.5;  // principal point mid-grid
  cam.cy = rows * 60 - 0.5;
  return StateSpaceFromCellDepth(depth, cam, rows, cols, /*scale=*/0.05, /*cell_size=*/6);
}

TEST(Pose3dpsNeighbourhoodMap, ExactWindowFindsEveryPairThesisWindowMayMiss) {
  PinholeCamera cam;
  int64_t thesis_missed = 0, pairs = 0;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    // A 640x480 image on a level with 24-pixel cells, depths 0.8-4 m.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u01(0, 1);
    const int rows = 20, cols = 27;
    std::vector<double> depth(rows * cols);
    for (double& d : depth) d = u01(rng) < 0.1 ? std::nan("") : 0.8 + 3.2 * u01(rng);
    const StateSpace ss = StateSpaceFromCellDepth(depth, cam, rows, cols, 0.25, 6);
    const NeighbourhoodMap brute = BuildNeighbourhoodMapBrute(ss, 0.9);
    const NeighbourhoodMap exact = BuildNeighbourhoodMap(ss, cam, 0.9, SearchWindow::kExact, 1 + seed % 3);
    const NeighbourhoodMap thesis = BuildNeighbourhoodMap(ss, cam, 0.9, SearchWindow::kThesis);
    ASSERT_EQ(exact.offsets, brute.offsets) << "seed " << seed;
    ASSERT_EQ(exact.neighbours, brute.neighbours) << "seed " << seed;
    ASSERT_LE(thesis.size(), brute.size());
    thesis_missed += brute.size() - thesis.size();
    pairs += brute.size();
  }
  std::printf("eq. 5.10 window: %lld of %lld neighbour pairs (%.2f %%) missed; exact window: none\n",
              static_cast<long long>(thesis_missed), static_cast<long long>(pairs), 100.0 * thesis_missed / pairs);
  EXPECT_GT(thesis_missed, 0);  // the off-axis case of neighbourhood_map.h
}

// Every configuration of the model on the level; the best per root state.
void Enumerate(const Pose3dpsModel& model, const LevelProblem& pb, std::vector<double>* best,
               std::vector<PartConfiguration>* argbest) {
  const int P = model.num_parts(), L = pb.rows * pb.cols, r = model.root();
  best->assign(L, -kInf);
  argbest->assign(L, PartConfiguration{});
  PartConfiguration c;
  c.state.assign(P, 0);
  c.mixture.assign(P, 0);
  while (true) {
    const double s = ScoreConfiguration(model, pb, c);
    if (s > (*best)[c.state[r]]) (*best)[c.state[r]] = s, (*argbest)[c.state[r]] = c;
    int i = 0;  // odometer over (state, mixture) of every part
    for (; i < P; ++i) {
      if (++c.mixture[i] < model.parts[i].num_mixtures()) break;
      c.mixture[i] = 0;
      if (++c.state[i] < L) break;
      c.state[i] = 0;
    }
    if (i == P) break;
  }
}

// Per-edge lengths: each edge gets a random max length in [0.25, 0.9] m
// (about half of the pairs within 0.9 m are then beyond their edge's length).
void SetEdgeLengths(Pose3dpsModel* model, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(0.25, 0.9);
  for (PartModel& p : model->parts) {
    if (p.parent >= 0) p.max_length_m = len(rng);
  }
}

void CheckAgainstEnumeration(PairwiseType type, int parts, int mixtures, int rows, int cols, uint32_t seed,
                             bool edge_lengths = false) {
  SyntheticModelSpec spec;
  spec.parts = parts;
  spec.mixtures = mixtures;
  spec.pairwise = type;
  spec.seed = seed;
  Pose3dpsModel model = MakeSyntheticModel(spec);
  if (edge_lengths && IsPsi3D(type)) SetEdgeLengths(&model, seed + 300);
  ASSERT_TRUE(model.Validate().ok()) << model.Validate().message();
  LevelProblem pb;
  pb.rows = rows;
  pb.cols = cols;
  pb.unary = MakeRandomUnary(model, rows, cols, seed + 100);
  const StateSpace ss = RandomStates(rows, cols, seed + 200);
  PinholeCamera cam;
  cam.cx = cols * 60 - 0.5;
  cam.cy = rows * 60 - 0.5;
  const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m);
  pb.states = &ss;
  pb.map = &map;
  pb.camera = &cam;
  std::vector<double> best;
  std::vector<PartConfiguration> argbest;
  Enumerate(model, pb, &best, &argbest);
  const char* names[] = {"map", "brute", "window", "window, unpruned"};
  for (int m = 0; m < 4; ++m) {
    const Message3DMethod method = m == 0 ? Message3DMethod::kNeighbourhoodMap
                                   : m == 1 ? Message3DMethod::kBruteForce
                                            : Message3DMethod::kWindowScan;
    if (!IsPsi3D(type) && m > 0) continue;
    DpOptions opt;
    opt.method = method;
    opt.prune = m != 3;
    opt.threads = 1 + seed % 3;
    const LevelSolution sol = SolveTree(model, pb, opt);
    int allowed = 0;
    for (int s = 0; s < rows * cols; ++s) {
      const std::string at = std::string(PairwiseTypeName(type)) + " seed " + std::to_string(seed) + " root " +
                             std::to_string(s) + " (" + names[m] + ")";
      if (best[s] == -kInf) {
        ASSERT_EQ(sol.root_score[s], -kInf) << at;
        continue;
      }
      ++allowed;
      ASSERT_NEAR(sol.root_score[s], best[s], 1e-9 * (1 + std::fabs(best[s]))) << at;
      const PartConfiguration c = Backtrack(model, sol, s);
      ASSERT_EQ(c.state, argbest[s].state) << at;
      ASSERT_EQ(c.mixture, argbest[s].mixture) << at;
      ASSERT_NEAR(ScoreConfiguration(model, pb, c), sol.root_score[s], 1e-9 * (1 + std::fabs(best[s]))) << at;
    }
    ASSERT_GT(allowed, 0);
  }
}

class Pose3dpsDpExactness : public testing::TestWithParam<PairwiseType> {};

TEST_P(Pose3dpsDpExactness, ChainOfThreeEqualsEnumeration) {
  for (uint32_t seed = 1; seed <= 4; ++seed) CheckAgainstEnumeration(GetParam(), 3, 2, 4, 5, seed);
}

TEST_P(Pose3dpsDpExactness, BranchingTreeOfFourEqualsEnumeration) {
  // head - neck - {left_shoulder, right_shoulder}: neck has two children.
  for (uint32_t seed = 10; seed <= 12; ++seed) CheckAgainstEnumeration(GetParam(), 4, 2, 3, 4, seed);
}

TEST_P(Pose3dpsDpExactness, ThreeMixturesEqualsEnumeration) {
  CheckAgainstEnumeration(GetParam(), 3, 3, 3, 4, 21);
}

TEST_P(Pose3dpsDpExactness, PerEdgeMaxLengthsEqualEnumeration) {
  // Pairs beyond an edge's own length are not allowed (ScoreConfiguration:
  // -inf), whatever maxDist3D allows.
  for (uint32_t seed = 31; seed <= 34; ++seed) CheckAgainstEnumeration(GetParam(), 3, 2, 4, 5, seed, true);
  for (uint32_t seed = 41; seed <= 42; ++seed) CheckAgainstEnumeration(GetParam(), 4, 2, 3, 4, seed, true);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, Pose3dpsDpExactness,
                         testing::Values(PairwiseType::kPsi2D, PairwiseType::kPsi3D1, PairwiseType::kPsi3D2,
                                         PairwiseType::kPsi3D3, PairwiseType::kPsi3D4),
                         [](const testing::TestParamInfo<PairwiseType>& i) {
                           return std::string(PairwiseTypeName(i.param));
                         });

TEST(Pose3dpsDp, ThreadCountDoesNotChangeResults) {
  SyntheticModelSpec spec;
  spec.parts = 10;
  spec.mixtures = 3;
  spec.pairwise = PairwiseType::kPsi3D4;
  const Pose3dpsModel model = MakeSyntheticModel(spec);
  PinholeCamera cam;
  std::vector<double> depth(30 * 40, 2.5);
  const StateSpace ss = StateSpaceFromCellDepth(depth, cam, 30, 40, 0.5, 6);
  const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, 0.9);
  LevelProblem pb;
  pb.rows = 30;
  pb.cols = 40;
  pb.unary = MakeRandomUnary(model, 30, 40, 5);
  pb.states = &ss;
  pb.map = &map;
  pb.camera = &cam;
  for (Message3DMethod method : {Message3DMethod::kNeighbourhoodMap, Message3DMethod::kWindowScan}) {
    DpOptions one, four;
    one.method = four.method = method;
    four.threads = 4;
    const LevelSolution a = SolveTree(model, pb, one), b = SolveTree(model, pb, four);
    EXPECT_EQ(a.root_score, b.root_score);
    EXPECT_EQ(a.root_mixture, b.root_mixture);
    for (int i = 0; i < model.num_parts(); ++i) EXPECT_EQ(a.edges[i].child_state, b.edges[i].child_state);
  }
}

}  // namespace
}  // namespace orpose
