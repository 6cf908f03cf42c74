// Benchmark: ms per multi-view frame for fusion and for the multi-view
// refinement (each coarse-to-fine round, the Ceres polish), on the rendered
// synthetic demo (stages/mv_refine/synthetic_scene.h; its score maps are the
// stand-in for a trained part model), with the baselines measured in the
// same run: the unrefined fused skeletons, and brute-force label search vs
// the tree DP on one arm.
//
//   orpose_bench_mv_refine [SYNTH_CONFIG] [REPETITIONS]
//
// Candidates per view: every person the view sees (>= 5 visible joints),
// each joint off by 10-15 cm, view 2 with swapped sides, plus 3 spurious
// skeletons per view; fusion merges them; refinement uses the thesis's
// schedule and parameters (λ1 = 2, λ2 = 0.5) unless the row says otherwise.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <unistd.h>

#include "stages/fusion/fusion.h"
#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/energy.h"
#include "stages/mv_refine/refine.h"
#include "stages/mv_refine/synthetic_scene.h"
#include "stages/mv_refine/tree_dp.h"

using namespace orpose;
using namespace orpose::mvrefine;
using Clock = std::chrono::steady_clock;

namespace {

double Ms(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::vector<fusion::ViewSkeleton> Candidates(const SyntheticScene& s, int g, std::mt19937* rng) {
  std::uniform_real_distribution<double> mag(0.10, 0.15), pos(-2, 2);
  std::normal_distribution<double> nd(0, 1);
  auto offset = [&](double m) { return Eigen::Vector3d(Eigen::Vector3d(nd(*rng), nd(*rng), nd(*rng)).normalized() * m); };
  std::vector<fusion::ViewSkeleton> out;
  for (int v = 0; v < s.rec.num_cameras(); ++v) {
    int k = 0;
    for (const SceneSkeleton& p : s.persons) {
      if (p.group != g) continue;
      int seen = 0;
      for (int j = 0; j < kNumJoints; ++j) seen += p.visibility[v][j] == 2;
      if (seen < 5) continue;
      fusion::ViewSkeleton c;
      c.view = v;
      c.camera = s.rec.calibration().cameras[v].name;
      c.candidate = k++;
      c.score = 1 + 0.1 * seen;
      c.level = 0;
      c.scale = 0.75;
      for (int j = 0; j < kNumJoints; ++j) c.room[j] = p.room[v == 1 ? MirrorJoint(j) : j] + offset(j <= kNeck ? 0.03 : mag(*rng));
      out.push_back(c);
    }
    for (int n = 0; n < 3; ++n) {  // spurious detections somewhere in the room
      fusion::ViewSkeleton c;
      c.view = v;
      c.candidate = k++;
      c.score = 0.2;
      const Eigen::Vector3d base(pos(*rng), pos(*rng), 1.2);
      for (int j = 0; j < kNumJoints; ++j) c.room[j] = base + offset(0.3);
      out.push_back(c);
    }
  }
  return out;
}

// The ground-truth person nearest (head and neck) to a fused skeleton, or null.
const SceneSkeleton* Match(const SyntheticScene& s, int g, const fusion::Joints3& j) {
  const SceneSkeleton* best = nullptr;
  double bd = 0.3;
  for (const SceneSkeleton& p : s.persons) {
    if (p.group != g || !fusion::Has(j, kHead) || !fusion::Has(j, kNeck)) continue;
    const double d = std::max((p.room[kHead] - j[kHead]).norm(), (p.room[kNeck] - j[kNeck]).norm());
    if (d < bd) bd = d, best = &p;
  }
  return best;
}

struct RefineRun {
  std::vector<double> round_ms;
  double polish_ms = 0, total_ms = 0, err_before = 0, err_after = 0;
  int joints = 0, polish_accepted = 0, persons = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string config = argc > 1 ? argv[1] : "configs/synth/demo.yaml";
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const std::string root =
      (std::filesystem::temp_directory_path() / ("orpose_bench_mv_refine_" + std::to_string(::getpid()))).string();
  SyntheticScene s;
  Status st = MakeSyntheticScene(config, root, &s);
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  const int groups = s.rec.num_groups(), views = s.rec.num_cameras();
  std::vector<int> annotated;
  for (int g = 0; g < groups; ++g)
    for (const SceneSkeleton& p : s.persons)
      if (p.group == g) {
        annotated.push_back(g);
        break;
      }
  std::vector<fusion::Joints3> poses;
  for (const SceneSkeleton& p : s.persons) poses.push_back(p.room);
  PartLengths lengths;
  if (!MeanPartLengths(poses, &lengths).ok()) lengths = DefaultPartLengths();

  // Fusion.
  std::mt19937 rng(3);
  std::map<int, std::vector<fusion::ViewSkeleton>> cands;
  int n_cands = 0;
  for (int g : annotated) n_cands += (cands[g] = Candidates(s, g, &rng)).size();
  std::map<int, std::vector<fusion::FusedSkeleton>> fused;
  const int fusion_reps = 2000;
  auto t0 = Clock::now();
  for (int r = 0; r < fusion_reps; ++r)
    for (int g : annotated) fused[g] = fusion::FuseSkeletons(cands[g], {});
  const double fusion_ms = Ms(t0) / (fusion_reps * annotated.size());

  // Confidence maps (Platt + DT per view and joint), per frame.
  std::map<int, std::vector<std::array<std::shared_ptr<const ConfidenceMap>, kNumJoints>>> conf;
  t0 = Clock::now();
  for (int g : annotated) {
    for (int v = 0; v < views; ++v) {
      const ScoreMaps maps = SyntheticScoreMaps(s, g, v);
      const ScoreLevel& l = maps.levels[0];
      std::array<std::shared_ptr<const ConfidenceMap>, kNumJoints> a;
      for (int j = 0; j < kNumJoints; ++j) a[j] = ScoreMapConfidence({l.maps[j]}, maps.cell_size / l.scale, {-1, 0}, 0.05);
      conf[g].push_back(a);
    }
  }
  const double maps_ms = Ms(t0) / annotated.size();  // includes drawing the synthetic maps

  auto run = [&](RefineOptions ro, double lambda_depth) {
    RefineRun out;
    out.round_ms.assign(ro.label_counts.size(), 0);
    EnergyOptions eo;
    eo.lengths = lengths;
    eo.lambda_depth = lambda_depth;
    for (int rep = 0; rep < reps; ++rep) {
      for (int g : annotated) {
        std::vector<ViewInput> in;
        for (int v = 0; v < views; ++v) {
          ViewInput vi;
          vi.camera = &s.rec.calibration().cameras[v];
          vi.depth = s.depth.at(g)[v];
          vi.conf = conf[g][v];
          in.push_back(vi);
        }
        const MultiViewEnergy energy(in, eo);
        for (const fusion::FusedSkeleton& f : fused[g]) {
          const auto t = Clock::now();
          const RefineResult r = RefineSkeleton(f.room, energy, ro);
          out.total_ms += Ms(t);
          for (size_t k = 0; k < r.round_seconds.size(); ++k) out.round_ms[k] += 1e3 * r.round_seconds[k];
          out.polish_ms += 1e3 * r.polish_seconds;
          if (rep) continue;
          out.polish_accepted += r.polish_accepted;
          ++out.persons;
          const SceneSkeleton* gt = Match(s, g, f.room);
          if (!gt) continue;
          for (int j = 2; j < kNumJoints; ++j) {
            if (!fusion::Has(f.room, j)) continue;
            out.err_before += (f.room[j] - gt->room[j]).norm();
            out.err_after += (r.joints[j] - gt->room[j]).norm();
            ++out.joints;
          }
        }
      }
    }
    const double frames = static_cast<double>(reps) * annotated.size();
    for (double& m : out.round_ms) m /= frames;
    out.polish_ms /= frames;
    out.total_ms /= frames;
    out.err_before /= std::max(1, out.joints);
    out.err_after /= std::max(1, out.joints);
    return out;
  };
  RefineOptions thesis;
  RefineOptions polish = thesis;
  polish.polish = true;
  RefineOptions fine;
  fine.label_counts = {5, 7, 7};
  fine.label_steps_m = {0.10, 0.02, 0.01};
  const RefineRun a = run(thesis, 0.5), b = run(polish, 0.5), c = run(fine, 0.5), d = run(thesis, 0.0);
  RefineOptions fine_polish = fine;
  fine_polish.polish = true;
  const RefineRun e = run(fine_polish, 0.5);

  // Baseline: brute force vs DP on one arm (shoulder, elbow, wrist free), n = 3.
  double bf_ms = 0, dp_ms = 0, worst = 0;
  int arms = 0;
  {
    const int g = annotated[0];
    std::vector<ViewInput> in;
    for (int v = 0; v < views; ++v) {
      ViewInput vi;
      vi.camera = &s.rec.calibration().cameras[v];
      vi.depth = s.depth.at(g)[v];
      vi.conf = conf[g][v];
      in.push_back(vi);
    }
    EnergyOptions eo;
    eo.lengths = lengths;
    const MultiViewEnergy energy(in, eo);
    for (const fusion::FusedSkeleton& f : fused[g]) {
      std::array<bool, kNumJoints> fixed;
      fixed.fill(true);
      fixed[kLeftShoulder] = fixed[kLeftElbow] = fixed[kLeftWrist] = false;
      const TreeMinSumProblem p = BuildRoundProblem(f.room, fixed, energy, 3, 0.10);
      std::array<int, kNumJoints> l1, l2;
      auto t = Clock::now();
      const double e1 = BruteForceMinSum(p, &l1);
      bf_ms += Ms(t);
      t = Clock::now();
      double e2 = 0;
      for (int r = 0; r < 100; ++r) e2 = SolveTreeMinSum(p, &l2);
      dp_ms += Ms(t) / 100;
      worst = std::max(worst, std::abs(e1 - e2));
      ++arms;
    }
    bf_ms /= arms;
    dp_ms /= arms;
  }

  std::printf("orpose_bench_mv_refine: %s, %d annotated multi-view frames x %d views, %d candidates, %zu repetitions\n",
              config.c_str(), static_cast<int>(annotated.size()), views, n_cands, static_cast<size_t>(reps));
  int persons = 0;
  for (int g : annotated) persons += fused[g].size();
  std::printf("fused skeletons per frame: %.2f (incl. spurious)\n\n", persons / double(annotated.size()));
  std::printf("%-52s %10s %10s %10s\n", "step", "ms/frame", "err0 cm", "err cm");
  std::printf("%-52s %10.3f %10.2f %10s\n", "baseline: unrefined fused skeletons", 0.0, 100 * a.err_before, "-");
  std::printf("%-52s %10.4f %10s %10s\n", "fusion (FuseSkeletons)", fusion_ms, "-", "-");
  std::printf("%-52s %10.3f %10s %10s\n", "confidence maps: draw + Platt + DT, 3 views x 10", maps_ms, "-", "-");
  const char* names[] = {"round 1 (3, 50 cm)", "round 2 (5, 10 cm)", "round 3 (7, 2 cm)", "round 4 (7, 1 cm)"};
  for (size_t k = 0; k < a.round_ms.size(); ++k) std::printf("  %-50s %10.3f\n", names[k], a.round_ms[k]);
  std::printf("%-52s %10.3f %10.2f %10.2f\n", "refinement, thesis schedule, no polish", a.total_ms, 100 * a.err_before,
              100 * a.err_after);
  std::printf("  %-50s %10.3f %10s %10s\n", "Ceres polish (L-BFGS)", b.polish_ms, "-", "-");
  std::printf("%-52s %10.3f %10.2f %10.2f\n", "refinement, thesis schedule, with polish", b.total_ms, 100 * b.err_before,
              100 * b.err_after);
  std::printf("%-52s %10.3f %10.2f %10.2f\n", "refinement, thesis schedule, lambda_depth = 0", d.total_ms,
              100 * d.err_before, 100 * d.err_after);
  std::printf("%-52s %10.3f %10.2f %10.2f\n", "refinement, (5,10) (7,2) (7,1), no polish", c.total_ms,
              100 * c.err_before, 100 * c.err_after);
  std::printf("%-52s %10.3f %10.2f %10.2f\n", "refinement, (5,10) (7,2) (7,1), with polish", e.total_ms,
              100 * e.err_before, 100 * e.err_after);
  std::printf("\npolish accepted (lowered the exact energy): %d of %d skeletons (thesis schedule)\n", b.polish_accepted,
              b.persons);
  std::printf("one arm, n = 3 (27^3 labellings): brute force %.3f ms, tree DP %.4f ms (x%.0f), max |dE| %.2g\n", bf_ms,
              dp_ms, bf_ms / dp_ms, worst);
  std::filesystem::remove_all(root);
  return 0;
}
