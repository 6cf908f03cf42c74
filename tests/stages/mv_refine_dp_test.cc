// The refinement's pieces: the tree DP equals brute force (random problems,
// and a real round of eq. 6.2 on a small label set); the round problem's
// energy equals the skeleton energy; every energy term's gradient against
// central differences (STYLE.md, Ceres's gradient_checker habit); Platt
// fitting (Lin et al. 2007); confidence maps; part lengths.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "io/mvor_annotations.h"
#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/energy.h"
#include "stages/mv_refine/part_lengths.h"
#include "stages/mv_refine/platt.h"
#include "stages/mv_refine/refine.h"
#include "stages/mv_refine/tree_dp.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/score_maps.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::mvrefine {
namespace {

using fusion::Joints3;

TEST(MvRefineDp, TreeIsThe3dpsTree) {
  const std::vector<int> parents = MvorTreeParents();
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(kTreeParent[j], parents[j]) << kJointNames[j];
}

TreeMinSumProblem RandomProblem(std::mt19937* rng, int labels, const std::array<bool, kNumJoints>& active) {
  std::uniform_real_distribution<double> u(0, 1);
  TreeMinSumProblem p;
  p.active = active;
  for (int j = 0; j < kNumJoints; ++j) {
    p.parent[j] = -1;
    if (!active[j]) continue;
    p.num_labels[j] = labels + (j % 2);  // unequal label counts per joint
    for (int l = 0; l < p.num_labels[j]; ++l) p.unary[j].push_back(u(*rng));
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const int q = kTreeParent[j];
    if (!active[j] || q < 0 || !active[q]) continue;
    p.parent[j] = q;
    for (int k = 0; k < p.num_labels[j] * p.num_labels[q]; ++k) p.edge[j].push_back(u(*rng));
  }
  return p;
}

TEST(MvRefineDp, TreeDpEqualsBruteForceOnRandomProblems) {
  std::mt19937 rng(5);
  std::array<bool, kNumJoints> thesis{}, all{}, broken{};
  for (int j = 0; j < kNumJoints; ++j) {
    thesis[j] = j >= 2;  // head and neck fixed: two trees
    all[j] = true;       // one tree
    broken[j] = j >= 2 && j != kLeftShoulder;  // a missing shoulder: its children root their own trees
  }
  for (const auto& active : {thesis, all, broken}) {
    for (int trial = 0; trial < 10; ++trial) {
      const TreeMinSumProblem p = RandomProblem(&rng, 2, active);
      std::array<int, kNumJoints> dp, bf;
      const double e_dp = SolveTreeMinSum(p, &dp);
      const double e_bf = BruteForceMinSum(p, &bf);
      EXPECT_NEAR(e_dp, e_bf, 1e-12);
      EXPECT_NEAR(EvaluateLabels(p, dp), e_dp, 1e-12);
      EXPECT_EQ(dp, bf);  // continuous random costs: the minimiser is unique
    }
  }
}

// A small world: two cameras facing a person, a flat wall as depth, Gaussian
// confidence at points near the joints.
struct World {
  std::vector<CameraCalibration> cams;
  Joints3 truth;
  MultiViewEnergy* energy = nullptr;
};

CameraCalibration Cam(const std::string& name, const Eigen::Vector3d& pos, const Eigen::Vector3d& look_at) {
  CameraCalibration c;
  c.name = name;
  c.width = 320;
  c.height = 240;
  c.K << 300, 0, 159.5, 0, 300, 119.5, 0, 0, 1;
  const Eigen::Vector3d z = (look_at - pos).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  c.cam_to_room.linear() = R;
  c.cam_to_room.translation() = pos;
  return c;
}

Joints3 TruePose() {
  Joints3 j;
  j[kHead] = {0, 0, 1.65};
  j[kNeck] = {0, 0, 1.50};
  j[kLeftShoulder] = {0.19, 0, 1.45};
  j[kRightShoulder] = {-0.19, 0, 1.45};
  j[kLeftHip] = {0.15, 0, 1.05};
  j[kRightHip] = {-0.15, 0, 1.05};
  j[kLeftElbow] = {0.25, 0.05, 1.22};
  j[kRightElbow] = {-0.25, 0.05, 1.22};
  j[kLeftWrist] = {0.22, 0.20, 1.10};
  j[kRightWrist] = {-0.22, 0.20, 1.10};
  return j;
}

// Depth of a plane z_cam = a + b u + c v (smooth, so gradients are checkable)
// with a hole; conf a Gaussian around each joint's true projection.
std::vector<ViewInput> MakeViews(const std::vector<CameraCalibration>& cams, const Joints3& truth) {
  std::vector<ViewInput> views;
  for (const CameraCalibration& c : cams) {
    ViewInput v;
    v.camera = &c;
    v.depth = cv::Mat(c.height, c.width, CV_32FC1);
    for (int r = 0; r < c.height; ++r)
      for (int col = 0; col < c.width; ++col) v.depth.at<float>(r, col) = 2.8f + 0.002f * col + 0.001f * r;
    v.depth(cv::Rect(10, 10, 20, 20)).setTo(std::nanf(""));
    const double stride = 8;
    for (int j = 0; j < kNumJoints; ++j) {
      const Eigen::Vector2d uv = c.Project(truth[j]);
      cv::Mat m(30, 40, CV_32FC1);
      for (int r = 0; r < m.rows; ++r)
        for (int col = 0; col < m.cols; ++col) {
          const double du = (col + 0.5) * stride - 0.5 - uv.x(), dv = (r + 0.5) * stride - 0.5 - uv.y();
          m.at<float>(r, col) = static_cast<float>(std::exp(-(du * du + dv * dv) / (2 * 20.0 * 20.0)));
        }
      v.conf[j] = std::make_shared<CellGridConfidence>(m, stride);
    }
    views.push_back(std::move(v));
  }
  return views;
}

std::vector<CameraCalibration> TwoCams() {
  return {Cam("cam1", {0, 3, 2.6}, {0, 0, 1.3}), Cam("cam2", {2.5, 1.5, 2.6}, {0, 0, 1.3})};
}

TEST(MvRefineDp, RoundProblemEnergyIsTheSkeletonEnergy) {
  const std::vector<CameraCalibration> cams = TwoCams();
  const Joints3 truth = TruePose();
  const MultiViewEnergy energy(MakeViews(cams, truth), EnergyOptions{});
  Joints3 cur = truth;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int j = 2; j < kNumJoints; ++j) cur[j] += Eigen::Vector3d(u(rng), u(rng), u(rng));
  std::array<bool, kNumJoints> fixed{};
  fixed[kHead] = fixed[kNeck] = true;
  const int n = 3;
  const double s = 0.05;
  const TreeMinSumProblem p = BuildRoundProblem(cur, fixed, energy, n, s);
  const std::vector<Eigen::Vector3d> offsets = CubeLabels(n, s);
  // E(labels) of the round = Total(displaced skeleton) - the terms among fixed joints.
  const double fixed_terms = energy.Unary(kHead, cur[kHead]) + energy.Unary(kNeck, cur[kNeck]) +
                             energy.Pairwise(kNeck, cur[kNeck], cur[kHead]);
  std::uniform_int_distribution<int> ul(0, n * n * n - 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::array<int, kNumJoints> labels;
    labels.fill(-1);
    Joints3 moved = cur;
    for (int j = 2; j < kNumJoints; ++j) {
      labels[j] = ul(rng);
      moved[j] += offsets[labels[j]];
    }
    EXPECT_NEAR(EvaluateLabels(p, labels) + fixed_terms, energy.Total(moved), 1e-9);
  }
}

TEST(MvRefineDp, RoundDpEqualsBruteForceOnASmallLabelSet) {
  // Eq. 6.2 on the real energy; brute force over 27^3 labellings of one arm
  // (shoulder, elbow, wrist free; the rest fixed), and 3^8 of all free joints.
  const std::vector<CameraCalibration> cams = TwoCams();
  const Joints3 truth = TruePose();
  const MultiViewEnergy energy(MakeViews(cams, truth), EnergyOptions{});
  Joints3 cur = truth;
  cur[kLeftShoulder] += Eigen::Vector3d(0.04, -0.03, 0.02);
  cur[kLeftElbow] += Eigen::Vector3d(-0.05, 0.04, 0.03);
  cur[kLeftWrist] += Eigen::Vector3d(0.06, 0.02, -0.05);
  std::array<bool, kNumJoints> fixed;
  fixed.fill(true);
  fixed[kLeftShoulder] = fixed[kLeftElbow] = fixed[kLeftWrist] = false;
  TreeMinSumProblem p = BuildRoundProblem(cur, fixed, energy, 3, 0.04);
  std::array<int, kNumJoints> dp, bf;
  EXPECT_NEAR(SolveTreeMinSum(p, &dp), BruteForceMinSum(p, &bf), 1e-12);
  EXPECT_EQ(dp, bf);
  EXPECT_NE(dp[kLeftWrist], 13);  // it moved (13 = no displacement)

  // All 8 free joints, 3 labels each: a 1D label set along x.
  fixed.fill(false);
  fixed[kHead] = fixed[kNeck] = true;
  p = BuildRoundProblem(cur, fixed, energy, 3, 0.04);
  for (int j = 2; j < kNumJoints; ++j) {
    // Keep labels 12, 13, 14: (ix, iy, iz) = (1, 1, 0..2), z-offsets -s, 0, +s.
    std::vector<double> u(p.unary[j].begin() + 12, p.unary[j].begin() + 15);
    p.unary[j] = u;
    p.num_labels[j] = 3;
  }
  for (int j = 2; j < kNumJoints; ++j) {
    const int q = p.parent[j];
    if (q < 0) continue;
    std::vector<double> e;
    for (int lc = 12; lc < 15; ++lc)
      for (int lq = 12; lq < 15; ++lq) e.push_back(p.edge[j][static_cast<size_t>(lc) * 27 + lq]);
    p.edge[j] = e;
  }
  EXPECT_NEAR(SolveTreeMinSum(p, &dp), BruteForceMinSum(p, &bf), 1e-12);
  EXPECT_EQ(dp, bf);
}

TEST(MvRefineDp, RefinementNeverRaisesTheEnergy) {
  const std::vector<CameraCalibration> cams = TwoCams();
  const Joints3 truth = TruePose();
  const MultiViewEnergy energy(MakeViews(cams, truth), EnergyOptions{});
  Joints3 cur = truth;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (int j = 2; j < kNumJoints; ++j) cur[j] += Eigen::Vector3d(u(rng), u(rng), u(rng));
  RefineOptions o;
  o.polish = true;
  const RefineResult r = RefineSkeleton(cur, energy, o);
  double prev = r.energy_before;
  for (double e : r.round_energy) {
    EXPECT_LE(e, prev + 1e-12);
    prev = e;
  }
  EXPECT_LE(r.energy_after, r.round_energy.back() + 1e-12);
  EXPECT_EQ(r.joints[kHead], cur[kHead]);  // fixed
  EXPECT_EQ(r.joints[kNeck], cur[kNeck]);
  double before = 0, after = 0;
  for (int j = 2; j < kNumJoints; ++j) {
    before += (cur[j] - truth[j]).norm();
    after += (r.joints[j] - truth[j]).norm();
  }
  EXPECT_LT(after, 0.5 * before);
}

// Central differences of f at x, step h.
template <class F>
Eigen::Vector3d NumericGradient(F f, const Eigen::Vector3d& x, double h = 1e-6) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    g[a] = (f(x + e) - f(x - e)) / (2 * h);
  }
  return g;
}

TEST(MvRefineDp, GradientsMatchCentralDifferences) {
  std::vector<CameraCalibration> cams = TwoCams();
  cams.push_back(cams[1]);
  cams[2].name = "cam3";
  cams[2].distortion = {0.05, -0.01, 0.001, 0.0005, 0};  // the numeric-Jacobian path
  cams[2].apply_distortion = true;
  const Joints3 truth = TruePose();
  for (double lambda_conf : {0.0, 2.0}) {
    for (double lambda_depth : {0.0, 0.5}) {
      EnergyOptions eo;
      eo.lambda_conf = lambda_conf;
      eo.lambda_depth = lambda_depth;
      eo.depth_truncation_m = 10;  // no cap: the smooth branch everywhere
      const MultiViewEnergy energy(MakeViews(cams, truth), eo);
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-0.12, 0.12);
      int informative = 0;  // trials with a non-zero gradient: the check is not vacuous
      for (int trial = 0; trial < 20; ++trial) {
        const int j = 2 + trial % 8;
        const Eigen::Vector3d P = truth[j] + Eigen::Vector3d(u(rng), u(rng), u(rng));
        Eigen::Vector3d g;
        energy.Unary(j, P, 0.005, nullptr, &g);
        const Eigen::Vector3d num = NumericGradient([&](const Eigen::Vector3d& x) { return energy.Unary(j, x, 0.005); }, P);
        informative += num.norm() > 1e-2;
        // Bilinear maps have kinks on cell and pixel edges: allow a small miss there.
        EXPECT_LT((g - num).norm(), 1e-3 * std::max(1.0, num.norm()))
            << "joint " << kJointNames[j] << " l1 " << lambda_conf << " l2 " << lambda_depth << " g " << g.transpose()
            << " num " << num.transpose();
        const int q = kTreeParent[j];
        Eigen::Vector3d gc, gp;
        energy.Pairwise(j, P, truth[q], 0.005, &gc, &gp);
        EXPECT_LT((gc - NumericGradient([&](const Eigen::Vector3d& x) { return energy.Pairwise(j, x, truth[q], 0.005); }, P)).norm(), 1e-6);
        EXPECT_LT((gp - NumericGradient([&](const Eigen::Vector3d& x) { return energy.Pairwise(j, P, x, 0.005); }, truth[q])).norm(), 1e-6);
      }
      if (lambda_conf > 0 || lambda_depth > 0) {
        EXPECT_GE(informative, 15) << lambda_conf << " " << lambda_depth;
      }
    }
  }
}

TEST(MvRefineDp, MissingViewsAndDepthDropOut) {
  const std::vector<CameraCalibration> cams = TwoCams();
  const Joints3 truth = TruePose();
  std::vector<ViewInput> views = MakeViews(cams, truth);
  const MultiViewEnergy both(views, EnergyOptions{});
  UnaryTerms t;
  both.Unary(kLeftElbow, truth[kLeftElbow], 0, &t);
  EXPECT_EQ(t.conf_views, 2);
  EXPECT_EQ(t.depth_views, 2);
  views[1].depth = cv::Mat();  // no depth from view 2
  views[0].conf[kLeftElbow] = nullptr;  // no map for the elbow in view 1
  const MultiViewEnergy some(views, EnergyOptions{});
  some.Unary(kLeftElbow, truth[kLeftElbow], 0, &t);
  EXPECT_EQ(t.conf_views, 1);
  EXPECT_EQ(t.depth_views, 1);
  const MultiViewEnergy one({views[0]}, EnergyOptions{});  // view 2 missing from the frame
  one.Unary(kLeftWrist, truth[kLeftWrist], 0, &t);
  EXPECT_EQ(t.conf_views, 1);
  EXPECT_EQ(t.depth_views, 1);
  // A pixel without depth costs tau, as does a point behind the camera.
  EXPECT_NEAR(one.Unary(kLeftWrist, Eigen::Vector3d(0, 10, 1), 0, &t), 2 * 1 + 0.5 * 0.5, 1e-12);
}

TEST(MvRefineDp, DepthSamplingIsBilinearAndSkipsHoles) {
  cv::Mat d(4, 4, CV_32FC1, cv::Scalar(2.0f));
  d.at<float>(1, 2) = 3.0f;
  double z, du, dv;
  ASSERT_TRUE(SampleDepth(d, 1.5, 1.0, &z, &du, &dv));
  EXPECT_NEAR(z, 2.5, 1e-12);
  EXPECT_NEAR(du, 1.0, 1e-12);
  d.at<float>(1, 1) = std::nanf("");
  ASSERT_TRUE(SampleDepth(d, 1.4, 1.0, &z, &du, &dv));  // (1, 1) invalid: the nearest valid is (1, 2)
  EXPECT_EQ(z, 3.0);
  EXPECT_EQ(du, 0);
  EXPECT_FALSE(SampleDepth(d, -0.1, 1, &z, &du, &dv));
  EXPECT_FALSE(SampleDepth(d, 3.5, 1, &z, &du, &dv));
}

TEST(MvRefinePlatt, RecoversAKnownSigmoid) {
  std::mt19937 rng(1);
  std::normal_distribution<double> score(0, 2);
  std::uniform_real_distribution<double> u(0, 1);
  const PlattParams truth{-1.5, 0.7};
  std::vector<double> s;
  std::vector<int> y;
  for (int i = 0; i < 20000; ++i) {
    s.push_back(score(rng));
    y.push_back(u(rng) < truth.Probability(s.back()) ? 1 : 0);
  }
  PlattFitResult r;
  Status st = FitPlatt(s, y, {}, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.params.A, truth.A, 0.08);
  EXPECT_NEAR(r.params.B, truth.B, 0.08);
  // Separable data: Lin et al.'s prior-smoothed targets keep A finite.
  ASSERT_TRUE(FitPlatt({-3, -2, -1, 1, 2, 3}, {0, 0, 0, 1, 1, 1}, {}, &r).ok());
  EXPECT_TRUE(std::isfinite(r.params.A) && r.params.A < 0);
  EXPECT_GT(r.params.Probability(3), 0.7);
  EXPECT_LT(r.params.Probability(-3), 0.3);
  EXPECT_FALSE(FitPlatt({1, 2}, {1, 1}, {}, &r).ok());
  EXPECT_FALSE(FitPlatt({}, {}, {}, &r).ok());
  // Extreme scores do not overflow.
  EXPECT_EQ(PlattParams({-1, 0}).Probability(1e6), 1.0);
  EXPECT_EQ(PlattParams({-1, 0}).Probability(-1e6), 0.0);
  // The file.
  const std::string dir = testing_stages::FreshDir("platt");
  PlattCalibration c;
  c.global = r.params;
  c.joints[kLeftWrist] = {-2, 1};
  c.has_joint[kLeftWrist] = true;
  ASSERT_TRUE(WritePlattFile(dir + "/p.json", c).ok());
  PlattCalibration back;
  ASSERT_TRUE(ReadPlattFile(dir + "/p.json", &back).ok());
  EXPECT_DOUBLE_EQ(back.global.A, c.global.A);
  EXPECT_DOUBLE_EQ(back.For(kLeftWrist).A, -2);
  EXPECT_DOUBLE_EQ(back.For(kHead).B, c.global.B);
  Status bad = ReadPlattFile(dir + "/missing.json", &back);
  EXPECT_FALSE(bad.ok());
}

TEST(MvRefineConfidence, BilinearOnCellCentresAndZeroOutside) {
  cv::Mat v = (cv::Mat_<float>(2, 3) << 0, 1, 0, 0, 0.5, 0);
  const CellGridConfidence c(v, 8);  // cell (r, c) centred on ((c + 0.5) 8 - 0.5, ...)
  double du, dv;
  EXPECT_NEAR(c.At(11.5, 3.5, &du, &dv), 1.0, 1e-12);
  EXPECT_NEAR(c.At(11.5, 7.5, &du, &dv), 0.75, 1e-12);
  EXPECT_NEAR(dv, -0.5 / 8, 1e-12);
  EXPECT_NEAR(c.At(7.5, 3.5, &du, &dv), 0.5, 1e-12);
  EXPECT_NEAR(du, 1.0 / 8, 1e-12);
  EXPECT_EQ(c.At(-10, 3.5, &du, &dv), 0.0);
  EXPECT_EQ(c.At(100, 3.5, &du, &dv), 0.0);
  // Score maps -> Platt -> DT: the peak stays, the basin widens, values in [0, 1].
  cv::Mat s(9, 9, CV_32FC1, cv::Scalar(-10.0f));
  s.at<float>(4, 4) = 10;
  const auto conf = ScoreMapConfidence({s, s * 0.5}, 8, {-1, 0}, 0.01);
  const double peak = PlattParams{-1, 0}.Probability(10);
  EXPECT_NEAR(conf->values().at<double>(4, 4), peak, 1e-12);
  EXPECT_NEAR(conf->values().at<double>(4, 7), peak - 0.09, 1e-9);
  double lo = 1, hi = 0;
  cv::minMaxLoc(conf->values(), &lo, &hi);
  EXPECT_GE(lo, 0);
  EXPECT_LE(hi, 1);
  ScoreMaps maps;
  for (double sc : {1.0, 0.79, 0.63, 0.5}) {
    ScoreLevel l;
    l.scale = sc;
    maps.levels.push_back(l);
  }
  EXPECT_EQ(NearestLevel(maps, 0.6), 2);
  EXPECT_EQ(NearestLevel(maps, 2.0), 0);
  EXPECT_EQ(NearestLevel(maps, 0.1), 3);
}

TEST(MvRefineLengths, DefaultsAreTheMvorMeans) {
  const std::string path = std::string(ORPOSE_SOURCE_DIR) + "/../shared/data/mvor/camma_mvor_2018.json";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  MvorAnnotations ann;
  ASSERT_TRUE(ReadMvorAnnotations(path, &ann).ok());
  std::vector<Joints3> poses;
  for (const MvorPerson3D& p : ann.persons3d) {
    Joints3 j = fusion::MissingJoints();
    for (int k = 0; k < kNumJoints; ++k)
      if (p.joints[k].v > 0) j[k] = p.joints[k].position;
    poses.push_back(j);
  }
  PartLengths mean;
  ASSERT_TRUE(MeanPartLengths(poses, &mean).ok());
  const PartLengths def = DefaultPartLengths();
  for (int j = 1; j < kNumJoints; ++j) EXPECT_NEAR(def.to_parent[j], mean.to_parent[j], 5e-6) << kJointNames[j];
  // File round trip and refusals.
  const std::string dir = testing_stages::FreshDir("lengths");
  ASSERT_TRUE(WritePartLengthsFile(dir + "/l.json", mean).ok());
  PartLengths back;
  ASSERT_TRUE(ReadPartLengthsFile(dir + "/l.json", &back).ok());
  EXPECT_NEAR(back.to_parent[kLeftElbow], mean.to_parent[kLeftElbow], 1e-12);
  std::vector<Joints3> none(1, fusion::MissingJoints());
  EXPECT_FALSE(MeanPartLengths(none, &mean).ok());
}

}  // namespace
}  // namespace orpose::mvrefine
