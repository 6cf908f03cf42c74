// The fast exact 3DPS path (window_messages.h, tree_dp.h kWindowScan), the
// per-edge max lengths (PartModel::max_length_m), depth gating and the
// candidate cut of InferFrame (infer_frame.h):
//  - every message method gives the same values and maximisers bit for bit,
//    on levels large enough that the search boxes and the pruning matter,
//    with and without pruning, whatever the thread count, with ties;
//  - no pair beyond its edge's length is ever used;
//  - a gated state is in no configuration, gating equals setting its
//    scores to -inf, and without gating the result is unchanged;
//  - back-tracking only what can survive the max_candidates cut changes
//    nothing.
// Exactness against exhaustive enumeration (eq. 5.2) for every type and
// method, including per-edge lengths: pose3dps_exactness_test.cc.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stages/pose3dps/edge_messages.h"
#include "stages/pose3dps/infer_frame.h"
#include "stages/pose3dps/synthetic_model.h"
#include "stages/pose3dps/tree_dp.h"
#include "stages/pose3dps/window_messages.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

const PairwiseType k3DTypes[] = {PairwiseType::kPsi3D1, PairwiseType::kPsi3D2, PairwiseType::kPsi3D3,
                                 PairwiseType::kPsi3D4};

// A level of 24 x 32 cells of 12 pixels: a floor-to-wall surface 1.5-4 m
// away, a person-like slab 0.8 m in front of it (depth discontinuities),
// noise and 10 % holes. The 0.9 m boxes hold ~100-400 cells.
StateSpace Level(uint32_t seed, const PinholeCamera& cam, int rows = 24, int cols = 32) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<double> depth(rows * cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      double z = 4.0 - 2.5 * (r + 0.5) / rows + 0.03 * (u01(rng) - 0.5);
      if (c > cols / 3 && c < cols / 2 && r > rows / 4) z -= 0.8;
      depth[r * cols + c] = u01(rng) < 0.1 ? std::nan("") : z;
    }
  }
  return StateSpaceFromCellDepth(depth, cam, rows, cols, 0.5, 6);
}

// Per-edge lengths in [0.25, 0.9] m, every third edge left at 0 (= maxDist3D).
void SetEdgeLengths(Pose3dpsModel* m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(0.25, 0.9);
  for (size_t i = 0; i < m->parts.size(); ++i) {
    if (m->parts[i].parent >= 0 && i % 3 != 0) m->parts[i].max_length_m = len(rng);
  }
}

Pose3dpsModel Model(PairwiseType type, uint32_t seed, int mixtures = 3, int parts = 10) {
  SyntheticModelSpec spec;
  spec.pairwise = type;
  spec.mixtures = mixtures;
  spec.parts = parts;
  spec.seed = seed;
  Pose3dpsModel m = MakeSyntheticModel(spec);
  SetEdgeLengths(&m, seed + 7);
  return m;
}

TEST(Pose3dpsWindowScan, EveryEdgeEqualsTheMapAndAllPairsBitForBit) {
  PinholeCamera cam;
  int64_t evaluated = 0, full = 0;
  for (PairwiseType type : k3DTypes) {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
      const Pose3dpsModel model = Model(type, seed);
      const StateSpace ss = Level(seed, cam);
      const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m);
      const WindowLevel level = WindowLevel::Make(ss, cam, SearchWindow::kExact, model.max_dist_3d_m);
      std::mt19937 rng(seed + 50);
      std::normal_distribution<double> n01(0, 3);
      for (int child = 1; child < model.num_parts(); ++child) {
        const int K = model.parts[child].num_mixtures();
        std::vector<double> belief(static_cast<size_t>(K) * ss.size());
        for (double& b : belief) b = n01(rng);
        for (int s = 0; s < ss.size(); ++s) {  // as SolveTree: no depth, -inf
          if (!ss.valid(s)) {
            for (int k = 0; k < K; ++k) belief[static_cast<size_t>(k) * ss.size() + s] = -kInf;
          }
        }
        const std::vector<double>& padded = belief;
        EdgeMessages brute, viamap;
        MessageBrute3D(model, child, ss, belief, 1, &brute);
        MessageNeighbourhood(model, child, ss, map, belief, 2, &viamap);
        const std::string at = std::string(PairwiseTypeName(type)) + " seed " + std::to_string(seed) + " child " +
                               std::to_string(child);
        ASSERT_EQ(viamap.value, brute.value) << at;
        ASSERT_EQ(viamap.arg, brute.arg) << at;
        for (const std::string& isa : WindowKernelIsas()) {
          for (bool prune : {true, false}) {
            for (int threads : {1, 3}) {
              WindowScanOptions o;
              o.prune = prune;
              o.isa = isa;
              WindowScanStats st;
              EdgeMessages w;
              MessageWindow3D(model, child, level, padded.data(), nullptr, o, threads, &w, &st);
              const std::string how = at + " " + isa + " prune " + std::to_string(prune) + " threads " +
                                      std::to_string(threads);
              ASSERT_EQ(w.value, brute.value) << how;
              ASSERT_EQ(w.arg, brute.arg) << how;
              if (prune && threads == 1 && isa == WindowKernelIsa()) evaluated += st.cells, full += st.box_cells;
            }
          }
        }
      }
    }
  }
  std::printf("kernels tested:");
  for (const std::string& isa : WindowKernelIsas()) std::printf(" %s", isa.c_str());
  std::printf("; with pruning the %s kernel evaluated %.1f %% of the box cells\n", WindowKernelIsa(),
              100.0 * evaluated / full);
  EXPECT_LT(evaluated, full);  // the bounds did prune
}

TEST(Pose3dpsWindowScan, ThesisWindowEqualsTheThesisMap) {
  // eq. 5.10's box (which misses pairs off the optical axis) is kept as a
  // comparison mode: both paths allow exactly the same pairs.
  PinholeCamera cam;
  for (PairwiseType type : k3DTypes) {
    const Pose3dpsModel model = Model(type, 11);
    const StateSpace ss = Level(11, cam);
    const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m, SearchWindow::kThesis);
    const WindowLevel level = WindowLevel::Make(ss, cam, SearchWindow::kThesis, model.max_dist_3d_m);
    std::mt19937 rng(3);
    std::normal_distribution<double> n01(0, 3);
    for (int child = 1; child < model.num_parts(); ++child) {
      std::vector<double> belief(static_cast<size_t>(model.parts[child].num_mixtures()) * ss.size());
      for (double& b : belief) b = n01(rng);
      EdgeMessages viamap, w;
      MessageNeighbourhood(model, child, ss, map, belief, 1, &viamap);
      MessageWindow3D(model, child, level, belief.data(), nullptr, WindowScanOptions{}, 1, &w);
      ASSERT_EQ(w.value, viamap.value) << PairwiseTypeName(type) << " child " << child;
      ASSERT_EQ(w.arg, viamap.arg) << PairwiseTypeName(type) << " child " << child;
    }
  }
}

// B_k(q) + w . psi(q, p) as every message path evaluates it.
double PairValue(const Pose3dpsModel& model, int child, int k, const StateSpace& ss, int p, int q,
                 const std::vector<double>& belief) {
  const MixtureModel& m = model.parts[child].mixtures[k];
  const DeformationTerms t = DeformationTerms::Make(model.pairwise, m.deformation.data(), m.mean);
  const double dx = ss.x[q] - ss.x[p], dy = ss.y[q] - ss.y[p], dz = ss.z[q] - ss.z[p];
  const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double cr = t.Column(q % ss.cols - p % ss.cols) + t.Row(q / ss.cols - p / ss.cols);
  const double b = belief[static_cast<size_t>(k) * ss.size() + q];
  switch (model.pairwise) {
    case PairwiseType::kPsi3D1: return b + PairDeformation<1>(t, dx, dy, dz, dist, 0.0);
    case PairwiseType::kPsi3D2: return b + PairDeformation<2>(t, dx, dy, dz, dist, 0.0);
    case PairwiseType::kPsi3D3: return b + PairDeformation<3>(t, dx, dy, dz, dist, 0.0);
    default: return b + PairDeformation<4>(t, dx, dy, dz, dist, cr);
  }
}

TEST(Pose3dpsWindowScan, TiesGoToTheSmallestStateIndex) {
  // Integer beliefs and integer-valued deformations: many exact ties. The
  // maximiser of every method is the first one in state order.
  PinholeCamera cam;
  const StateSpace ss = Level(5, cam);
  for (PairwiseType type : k3DTypes) {
    Pose3dpsModel model = Model(type, 5, 2);
    for (PartModel& p : model.parts) {
      for (MixtureModel& m : p.mixtures) {
        if (p.parent < 0) continue;
        std::fill(m.deformation.begin(), m.deformation.end(), 0.0);
        m.mean = DisplacementMean{};
        if (type == PairwiseType::kPsi3D4) m.deformation = {0, 0, -1, 0, -1};  // -dc^2 - dr^2: concave, integer
      }
    }
    const WindowLevel level = WindowLevel::Make(ss, cam, SearchWindow::kExact, model.max_dist_3d_m);
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> small(0, 2);
    for (int child = 1; child < model.num_parts(); ++child) {
      std::vector<double> belief(static_cast<size_t>(model.parts[child].num_mixtures()) * ss.size());
      for (double& b : belief) b = small(rng);
      EdgeMessages brute, w, w0;
      MessageBrute3D(model, child, ss, belief, 1, &brute);
      const std::vector<double>& padded = belief;
      for (const std::string& isa : WindowKernelIsas()) {
        WindowScanOptions on, off;
        on.isa = off.isa = isa;
        off.prune = false;
        MessageWindow3D(model, child, level, padded.data(), nullptr, on, 1, &w);
        MessageWindow3D(model, child, level, padded.data(), nullptr, off, 2, &w0);
        ASSERT_EQ(w.value, brute.value) << PairwiseTypeName(type) << " " << isa;
        ASSERT_EQ(w.arg, brute.arg) << PairwiseTypeName(type) << " " << isa;
        ASSERT_EQ(w0.arg, brute.arg) << PairwiseTypeName(type) << " " << isa;
      }
      // The reference's rule, checked directly: no smaller state index
      // reaches the maximum (values in the one DeformationTerms form).
      const int L = ss.size();
      int tied = 0;
      for (int p = 0; p < L; p += 7) {
        for (int k = 0; k < model.parts[child].num_mixtures(); ++k) {
          const int q = brute.arg[static_cast<size_t>(k) * L + p];
          if (q < 0) continue;
          const double best = brute.value[static_cast<size_t>(k) * L + p];
          for (int q2 = 0; q2 < L; ++q2) {
            if (!ss.valid(q2) || !(StateDistance(ss, p, q2) < model.EdgeMaxLength(child))) continue;
            const double v = PairValue(model, child, k, ss, p, q2, belief);
            ASSERT_LE(v, best);
            if (q2 < q) {
              ASSERT_LT(v, best) << "a smaller index ties";
            }
            tied += q2 > q && v == best;
          }
        }
      }
      EXPECT_GT(tied, 0);  // the case has ties
    }
  }
}

TEST(Pose3dpsWindowScan, SolveTreeEqualsTheReferenceWithDeadStates) {
  // Unaries -inf on a random fifth of the states (as gating does): the
  // window scan skips dead parents; root scores and every back-tracked
  // configuration equal the map's and all-pairs'.
  PinholeCamera cam;
  for (PairwiseType type : k3DTypes) {
    const Pose3dpsModel model = Model(type, 21);
    const StateSpace ss = Level(21, cam, 20, 26);
    const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m);
    LevelProblem pb;
    pb.rows = ss.rows;
    pb.cols = ss.cols;
    pb.unary = MakeRandomUnary(model, ss.rows, ss.cols, 22);
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u01(0, 1);
    for (int s = 0; s < ss.size(); ++s) {
      if (u01(rng) > 0.2) continue;
      for (auto& u : pb.unary) {
        for (size_t k = 0; k < u.size() / ss.size(); ++k) u[k * ss.size() + s] = -kInf;
      }
    }
    pb.states = &ss;
    pb.map = &map;
    pb.camera = &cam;
    DpOptions ref_opt;
    ref_opt.method = Message3DMethod::kNeighbourhoodMap;
    const LevelSolution ref = SolveTree(model, pb, ref_opt);
    DpOptions brute_opt;
    brute_opt.method = Message3DMethod::kBruteForce;
    EXPECT_EQ(SolveTree(model, pb, brute_opt).root_score, ref.root_score);
    DpWorkspace ws;  // reused across the calls below
    for (int threads : {1, 4}) {
      for (bool prune : {true, false}) {
        DpOptions o;
        o.method = Message3DMethod::kWindowScan;
        o.threads = threads;
        o.prune = prune;
        o.workspace = &ws;
        LevelSolution sol = SolveTree(model, pb, o);
        ASSERT_EQ(sol.root_score, ref.root_score) << PairwiseTypeName(type);
        ASSERT_EQ(sol.root_mixture, ref.root_mixture) << PairwiseTypeName(type);
        int found = 0;
        for (int s = 0; s < ss.size(); ++s) {
          if (ref.root_score[s] == -kInf) continue;
          ++found;
          const PartConfiguration a = Backtrack(model, sol, s), b = Backtrack(model, ref, s);
          ASSERT_EQ(a.state, b.state) << PairwiseTypeName(type) << " root " << s;
          ASSERT_EQ(a.mixture, b.mixture) << PairwiseTypeName(type) << " root " << s;
          // Every edge within its own length (Alg. 5.1 line 8, per edge).
          for (int i = 0; i < model.num_parts(); ++i) {
            const int j = model.parts[i].parent;
            if (j >= 0) {
              ASSERT_LT(StateDistance(ss, a.state[i], a.state[j]), model.EdgeMaxLength(i));
            }
          }
          ASSERT_NEAR(ScoreConfiguration(model, pb, a), sol.root_score[s], 1e-9 * (1 + std::fabs(sol.root_score[s])));
        }
        EXPECT_GT(found, 0);
        ws.Recycle(std::move(sol));
      }
    }
  }
}

TEST(Pose3dpsEdgeLength, PairsBeyondAnEdgesLengthAreNotAllowed) {
  // Two states 0.5 m apart: allowed by maxDist3D (0.9), not by an edge of
  // 0.4 m; the score is -inf and the DP does not use the pair.
  PinholeCamera cam;
  SyntheticModelSpec spec;
  spec.parts = 2;
  spec.mixtures = 1;
  spec.pairwise = PairwiseType::kPsi3D4;
  Pose3dpsModel model = MakeSyntheticModel(spec);
  const int rows = 1, cols = 3;
  // Cells 0 and 2 with the same depth, 0.5 m apart along x; cell 1 invalid.
  std::vector<double> depth = {2.0, std::nan(""), 2.0};
  StateSpace ss = StateSpaceFromCellDepth(depth, cam, rows, cols, 1.0, 6);
  ss.x[2] = ss.x[0] + 0.5;
  ss.y[2] = ss.y[0];
  const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m);
  LevelProblem pb;
  pb.rows = rows;
  pb.cols = cols;
  pb.unary = {{0, 0, 0}, {-5, 0, 100}};  // the neck's best state is 0.5 m from the head's cell 0
  pb.states = &ss;
  pb.map = &map;
  pb.camera = &cam;
  PartConfiguration far{{0, 2}, {0, 0}};
  EXPECT_GT(ScoreConfiguration(model, pb, far), -kInf);
  model.parts[1].max_length_m = 0.4;
  EXPECT_EQ(ScoreConfiguration(model, pb, far), -kInf);
  for (Message3DMethod method :
       {Message3DMethod::kNeighbourhoodMap, Message3DMethod::kBruteForce, Message3DMethod::kWindowScan}) {
    DpOptions o;
    o.method = method;
    const LevelSolution sol = SolveTree(model, pb, o);
    const PartConfiguration c = Backtrack(model, sol, 0);
    EXPECT_EQ(c.state[1], 0);  // not the 100 at 0.5 m
    EXPECT_EQ(Backtrack(model, sol, 2).state[1], 2);
  }
}

// ---- InferFrame: gating and the candidate cut -----------------------------

struct Frame {
  ScoreMaps maps;
  cv::Mat depth;
};

// A 320x240 image, 6-pixel cells, 5 levels per octave, a surface 1.5-5 m.
Frame MakeFrame(const Pose3dpsModel& model, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n01(0, 1);
  std::uniform_real_distribution<float> u01(0, 1);
  Frame f;
  f.depth.create(240, 320, CV_32FC1);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) f.depth.at<float>(y, x) = 5.0f - 3.5f * y / 240 + 0.02f * u01(rng);
  }
  f.depth(cv::Rect(100, 60, 24, 30)).setTo(0.0f);  // a hole
  for (const PartModel& p : model.parts) {
    f.maps.joints.push_back(p.joint);
    f.maps.mixtures.push_back(p.num_mixtures());
  }
  f.maps.cell_size = 6;
  for (int l = 0;; ++l) {
    ScoreLevel lv;
    lv.scale = std::pow(2.0, -l / 5.0);
    lv.rows = static_cast<int>(240 * lv.scale / 6);
    lv.cols = static_cast<int>(320 * lv.scale / 6);
    if (lv.rows < 5 || lv.cols < 5) break;
    for (int i = 0; i < f.maps.num_maps(); ++i) {
      cv::Mat m(lv.rows, lv.cols, CV_32FC1);
      for (int r = 0; r < lv.rows; ++r) {
        for (int c = 0; c < lv.cols; ++c) m.at<float>(r, c) = 2 * n01(rng);
      }
      lv.maps.push_back(m);
    }
    f.maps.levels.push_back(std::move(lv));
  }
  return f;
}

PinholeCamera SmallCamera() {
  PinholeCamera cam;
  cam.fx = cam.fy = 262.5;
  cam.cx = 159.5;
  cam.cy = 119.5;
  return cam;
}

void ExpectSamePeople(const std::vector<SkeletonCandidate>& a, const std::vector<SkeletonCandidate>& b,
                      const std::string& at) {
  ASSERT_EQ(a.size(), b.size()) << at;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].score, b[i].score) << at << " person " << i;
    EXPECT_EQ(a[i].level, b[i].level) << at << " person " << i;
    for (size_t j = 0; j < a[i].joints.size(); ++j) {
      EXPECT_EQ(a[i].joints[j].cell_row, b[i].joints[j].cell_row) << at;
      EXPECT_EQ(a[i].joints[j].cell_col, b[i].joints[j].cell_col) << at;
      EXPECT_EQ(a[i].joints[j].mixture, b[i].joints[j].mixture) << at;
    }
  }
}

TEST(Pose3dpsGating, LevelRangeFollowsTheFeaturesRule) {
  // fy = 525, templates for a person 200 px tall, people 1.4-2.0 m: at 3 m
  // they need scales 0.571-0.816, levels 1.46-4.04 at 5 per octave, so
  // levels [1, 5] (floor, ceil), widened by the margin.
  PinholeCamera cam;
  std::vector<double> scales;
  for (int l = 0; l < 12; ++l) scales.push_back(std::pow(2.0, -l / 5.0));
  auto allowed = [&](double z, int level, int margin) {
    const StateSpace ss = StateSpaceFromCellDepth({z}, cam, 1, 1, scales[level], 6);
    GatingOptions o;
    o.enabled = true;
    o.margin_levels = margin;
    const std::vector<uint8_t> g = GateLevel(ss, scales, level, cam, 200, o);
    return g.at(0) == 0;
  };
  for (int l = 0; l < 12; ++l) EXPECT_EQ(allowed(3.0, l, 0), l >= 1 && l <= 5) << l;
  for (int l = 0; l < 12; ++l) EXPECT_EQ(allowed(3.0, l, 2), l <= 7) << l;
  // 6 m: too far even for level 0 (scale 1.14-1.63): level 0 is used.
  for (int l = 0; l < 12; ++l) EXPECT_EQ(allowed(6.0, l, 0), l == 0) << l;
  // Unknown model height or gating off: nothing gated.
  GatingOptions off;
  EXPECT_TRUE(GateLevel(StateSpaceFromCellDepth({3.0}, cam, 1, 1, 1.0, 6), scales, 11, cam, 200, off).empty());
  GatingOptions on;
  on.enabled = true;
  EXPECT_TRUE(GateLevel(StateSpaceFromCellDepth({3.0}, cam, 1, 1, 1.0, 6), scales, 11, cam, 0, on).empty());
  // Without depth: not gated.
  EXPECT_EQ(GateLevel(StateSpaceFromCellDepth({std::nan("")}, cam, 1, 1, scales[11], 6), scales, 11, cam, 200, on)[0], 0);
}

TEST(Pose3dpsGating, GatedStatesAreInNoConfigurationAndEqualMinusInfScores) {
  const PinholeCamera cam = SmallCamera();
  for (PairwiseType type : {PairwiseType::kPsi2D, PairwiseType::kPsi3D4, PairwiseType::kPsi3D2}) {
    SyntheticModelSpec spec;
    spec.pairwise = type;
    spec.mixtures = 2;
    Pose3dpsModel model = MakeSyntheticModel(spec);
    if (IsPsi3D(type)) SetEdgeLengths(&model, 3);
    model.model_height_px = 100;
    const Frame f = MakeFrame(model, 31);
    InferOptions opt;
    opt.detection.threshold = -1;  // hard-negative mining's setting
    opt.detection.max_candidates = 300;
    opt.gating.enabled = true;
    std::vector<SkeletonCandidate> gated;
    InferStats st;
    ASSERT_TRUE(InferFrame(model, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), opt, &gated, &st).ok());
    ASSERT_FALSE(gated.empty());
    EXPECT_GT(st.gated_states, 0);
    EXPECT_LT(st.gated_states, st.states);
    // The same with gating off on maps whose gated cells score -inf.
    std::vector<double> scales;
    for (const ScoreLevel& lv : f.maps.levels) scales.push_back(lv.scale);
    ScoreMaps masked = f.maps;
    int64_t masked_cells = 0;
    for (size_t l = 0; l < masked.levels.size(); ++l) {
      ScoreLevel& lv = masked.levels[l];
      for (cv::Mat& m : lv.maps) m = m.clone();
      const StateSpace ss = BuildStateSpace(f.depth, cam, lv.rows, lv.cols, lv.scale, 6, opt.states);
      const std::vector<uint8_t> g = GateLevel(ss, scales, static_cast<int>(l), cam, model.model_height_px, opt.gating);
      for (int s = 0; s < ss.size(); ++s) {
        if (g.empty() || !g[s]) continue;
        ++masked_cells;
        for (cv::Mat& m : lv.maps) m.at<float>(s / lv.cols, s % lv.cols) = -std::numeric_limits<float>::infinity();
      }
      // No joint of any candidate on this level sits on a gated state.
      for (const SkeletonCandidate& c : gated) {
        if (c.level != static_cast<int>(l)) continue;
        for (const JointCandidate& j : c.joints) {
          ASSERT_TRUE(g.empty() || !g[j.cell_row * lv.cols + j.cell_col]) << PairwiseTypeName(type);
        }
      }
    }
    // 3D types: levels beyond what the image's depth range calls for are
    // skipped whole (no state space built); their states count as gated.
    if (IsPsi3D(type)) {
      EXPECT_GT(st.skipped_levels, 0);
      EXPECT_GE(st.gated_states, masked_cells);
    } else {
      EXPECT_EQ(st.gated_states, masked_cells);
    }
    InferOptions plain = opt;
    plain.gating.enabled = false;
    std::vector<SkeletonCandidate> ref;
    ASSERT_TRUE(InferFrame(model, masked, f.depth, cam, Eigen::Isometry3d::Identity(), plain, &ref).ok());
    ExpectSamePeople(gated, ref, std::string(PairwiseTypeName(type)) + " gated vs masked");
    // Gating off, or a model of unknown height: the ungated result, as the
    // reference map path computes it.
    std::vector<SkeletonCandidate> off, unknown, viamap;
    ASSERT_TRUE(InferFrame(model, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), plain, &off).ok());
    Pose3dpsModel no_height = model;
    no_height.model_height_px = 0;
    ASSERT_TRUE(InferFrame(no_height, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), opt, &unknown).ok());
    ExpectSamePeople(off, unknown, std::string(PairwiseTypeName(type)) + " off vs unknown height");
    if (IsPsi3D(type)) {
      InferOptions m = plain;
      m.messages = Message3DMethod::kNeighbourhoodMap;
      ASSERT_TRUE(InferFrame(model, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), m, &viamap).ok());
      ExpectSamePeople(off, viamap, std::string(PairwiseTypeName(type)) + " window vs map");
    }
  }
}

// The reference of InferFrame: per level the whole state space (no
// `needed` mask), the unaries, the stored neighbourhood map, SolveTree and
// every root state above `threshold` back-tracked (before ranking and NMS).
std::vector<SkeletonCandidate> ReferenceCandidates(const Pose3dpsModel& model, const Frame& f, const PinholeCamera& cam,
                                                   const InferOptions& opt, double threshold) {
  std::vector<SkeletonCandidate> all;
  for (size_t l = 0; l < f.maps.levels.size(); ++l) {
    const ScoreLevel& lv = f.maps.levels[l];
    const StateSpace ss = BuildStateSpace(f.depth, cam, lv.rows, lv.cols, lv.scale, 6, opt.states);
    LevelProblem pb;
    pb.rows = lv.rows;
    pb.cols = lv.cols;
    for (int i = 0; i < model.num_parts(); ++i) {
      std::vector<double> u;
      for (int k = 0; k < model.parts[i].num_mixtures(); ++k) {
        const cv::Mat& m = lv.maps[f.maps.Index(i, k)];
        for (int s = 0; s < lv.rows * lv.cols; ++s) {
          u.push_back(m.at<float>(s / lv.cols, s % lv.cols) + model.parts[i].mixtures[k].bias);
        }
      }
      pb.unary.push_back(std::move(u));
    }
    const NeighbourhoodMap map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m);
    pb.states = &ss;
    pb.map = &map;
    const LevelSolution sol = SolveTree(model, pb);
    std::vector<SkeletonCandidate> c =
        LevelCandidates(model, sol, ss, static_cast<int>(l), Eigen::Isometry3d::Identity(), threshold);
    all.insert(all.end(), c.begin(), c.end());
  }
  return all;
}

// The 10-joint synthetic psi3d_4 model with 2 mixtures of the InferFrame tests.
Pose3dpsModel TwoMixturePsi3D4Model() {
  SyntheticModelSpec spec;
  spec.pairwise = PairwiseType::kPsi3D4;
  spec.mixtures = 2;
  return MakeSyntheticModel(spec);
}

TEST(Pose3dpsInferFrame, BacktrackingOnlyTheBestCandidatesChangesNothing) {
  // The reference: every root state above the threshold of every level
  // back-tracked, then ranked, cut and suppressed (detection.h).
  const PinholeCamera cam = SmallCamera();
  const Pose3dpsModel model = TwoMixturePsi3D4Model();
  const Frame f = MakeFrame(model, 41);
  for (int max_candidates : {1, 7, 50, 100000}) {
    InferOptions opt;
    opt.detection.threshold = -1;
    opt.detection.max_candidates = max_candidates;
    std::vector<SkeletonCandidate> fast;
    InferStats st;
    ASSERT_TRUE(InferFrame(model, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), opt, &fast, &st).ok());
    const std::vector<SkeletonCandidate> all = ReferenceCandidates(model, f, cam, opt, -1);
    EXPECT_EQ(st.candidates_before_nms, static_cast<int64_t>(all.size()));
    if (max_candidates < 1000) {
      EXPECT_LT(st.backtracked, st.candidates_before_nms);
    }
    ExpectSamePeople(fast, SuppressNonMaxima(all, opt.detection), "max_candidates " + std::to_string(max_candidates));
  }
}

// A depth-guided pyramid's score maps: -inf outside an eval mask (here a
// band of rows per level and a blob). InferFrame then builds states only for
// the cells with a finite score and their fill neighbourhoods
// (state_space.h `needed`); the people equal the reference's, which builds
// every state.
TEST(Pose3dpsInferFrame, StatesOnlyWhereScoresAreFiniteChangeNothing) {
  const PinholeCamera cam = SmallCamera();
  const Pose3dpsModel model = TwoMixturePsi3D4Model();
  Frame f = MakeFrame(model, 43);
  const float ninf = -std::numeric_limits<float>::infinity();
  for (size_t l = 0; l < f.maps.levels.size(); ++l) {
    ScoreLevel& lv = f.maps.levels[l];
    cv::Mat keep(lv.rows, lv.cols, CV_8U, cv::Scalar(0));
    keep(cv::Range(lv.rows / 3, std::max(lv.rows / 3 + 1, lv.rows / 2)), cv::Range::all()).setTo(1);
    cv::circle(keep, {lv.cols * 3 / 4, lv.rows * 3 / 4}, std::max(1, lv.rows / 6), cv::Scalar(1), -1);
    for (cv::Mat& m : lv.maps) m.setTo(ninf, keep == 0);
  }
  InferOptions opt;
  opt.detection.threshold = -5;
  opt.detection.max_candidates = 100000;
  std::vector<SkeletonCandidate> fast;
  InferStats st;
  ASSERT_TRUE(InferFrame(model, f.maps, f.depth, cam, Eigen::Isometry3d::Identity(), opt, &fast, &st).ok());
  const std::vector<SkeletonCandidate> all = ReferenceCandidates(model, f, cam, opt, -5);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(st.candidates_before_nms, static_cast<int64_t>(all.size()));
  const std::vector<SkeletonCandidate> ref = SuppressNonMaxima(all, opt.detection);
  ExpectSamePeople(fast, ref, "masked maps");
  // The 3D joints too: the needed cells' states are the full build's.
  ASSERT_EQ(fast.size(), ref.size());
  for (size_t i = 0; i < fast.size(); ++i) {
    for (size_t j = 0; j < fast[i].joints.size(); ++j) {
      EXPECT_EQ(fast[i].joints[j].depth, ref[i].joints[j].depth) << "person " << i << " joint " << j;
      for (int a = 0; a < 3; ++a) EXPECT_EQ(fast[i].joints[j].p_cam[a], ref[i].joints[j].p_cam[a]) << i << "," << j;
    }
  }
}

// BuildStateSpace with `needed`: every needed cell's state (kind and
// position) is the full build's bit for bit, fills included; cells far from
// any needed one are not computed.
TEST(Pose3dpsStateSpaceNeeded, NeededCellsAreTheFullBuildsBitForBit) {
  const PinholeCamera cam = SmallCamera();
  SyntheticModelSpec spec;
  const Frame f = MakeFrame(MakeSyntheticModel(spec), 44);
  StateSpaceOptions opt;
  opt.fill_radius_cells = 2;
  const int rows = 40, cols = 53;
  std::mt19937 rng(3);
  std::vector<uint8_t> needed(rows * cols, 0);
  for (int i = 0; i < 20; ++i) needed[rng() % needed.size()] = 1;
  for (int r = 8; r < 16; ++r)
    for (int c = 15; c < 22; ++c) needed[r * cols + c] = 1;  // around the hole: filled cells
  const StateSpace full = BuildStateSpace(f.depth, cam, rows, cols, 1.0, 6, opt);
  const StateSpace part = BuildStateSpace(f.depth, cam, rows, cols, 1.0, 6, opt, needed.data());
  int filled = 0, skipped = 0;
  for (int s = 0; s < rows * cols; ++s) {
    if (!needed[s]) {
      skipped += part.kind[s] == DepthKind::kInvalid && full.valid(s);
      continue;
    }
    ASSERT_EQ(part.kind[s], full.kind[s]) << s;
    filled += full.kind[s] == DepthKind::kFilled;
    if (!full.valid(s)) continue;
    ASSERT_EQ(part.x[s], full.x[s]) << s;
    ASSERT_EQ(part.y[s], full.y[s]) << s;
    ASSERT_EQ(part.z[s], full.z[s]) << s;
  }
  EXPECT_GT(filled, 0) << "the hole's cells are filled from their neighbours";
  EXPECT_GT(skipped, rows * cols / 2) << "most cells are not needed and not computed";
}

}  // namespace
}  // namespace orpose
