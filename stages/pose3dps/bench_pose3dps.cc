// orpose_bench_pose3dps: 3DPS inference time per view-frame (InferFrame:
// state spaces, messages, back-tracking, NMS) on a 640x480 pyramid (6-pixel
// cells, 5 and 10 levels per octave down to 5 cells, FMP-like) with random
// N(0, 1) score maps and a synthetic depth map (a tilted floor-to-wall
// surface 2-4.5 m away, small noise, 5 % holes in 12-pixel blobs), for the
// 10-joint MVOR tree with K mixtures.
//
// Per pairwise type, the variants:
//   before   the stored neighbourhood map of Alg. 5.1 with the scalar scan
//            (the path this stage had; kNeighbourhoodMap), one maxDist3D
//   now      the window scan (window_messages.h), same model: the result is
//            compared with `before` (column "same")
//   +edges   per-edge max lengths of a person (kEdgeLengths below)
//   +gating  and depth gating (infer_frame.h) for model_height_px = 200 (the
//            features stage's default) and people 1.4-2.0 m tall
//   all-pairs  kBruteForce, the thesis's "without Alg. 5.1" (--brute; slow)
// psi2d has no 3D messages: its before/now are the generalised distance
// transform (the old code is not kept; run the previous binary for it).
// Times are wall and CPU milliseconds per view-frame on this machine, the
// fastest of --frames frames (random score maps each; detections and
// counts are the first frame's).
// The thesis (MATLAB, 6-core i7 3.2 GHz): 5 s (2D model) and 12 s (3D
// model) per image, 15x longer without Alg. 5.1 (§5.3.2).
//
// usage: orpose_bench_pose3dps [--threads N] [--mixtures K] [--frames F]
//          [--lpo 5|10|0 (both)] [--types psi2d,psi3d_1,...] [--no-before] [--brute]
//          [--gating] (only the +gating variant) [--verbose] (time per step)
//          [--no-brute] (accepted, the default)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <string>

#include "io/joints.h"
#include "stages/pose3dps/infer_frame.h"
#include "stages/pose3dps/synthetic_model.h"
#include "stages/pose3dps/window_messages.h"

namespace orpose {
namespace {

double Wall() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double Cpu() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// The longest plausible length of each MVOR edge (child joint to parent),
// metres: adult segment lengths (head-neck ~0.25, neck-shoulder ~0.2,
// upper arm ~0.3, forearm ~0.27, shoulder-hip ~0.5) plus ~40 % for joint
// placement and depth noise.
double EdgeLength(const std::string& joint) {
  if (joint == "neck") return 0.35;
  if (joint == "left_shoulder" || joint == "right_shoulder") return 0.35;
  if (joint == "left_elbow" || joint == "right_elbow") return 0.45;
  if (joint == "left_wrist" || joint == "right_wrist") return 0.45;
  if (joint == "left_hip" || joint == "right_hip") return 0.7;
  return 0;
}

cv::Mat MakeDepth(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  cv::Mat d(480, 640, CV_32FC1);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) d.at<float>(y, x) = static_cast<float>(4.5 - 2.5 * (y + 0.5) / 480 + 0.02 * (u01(rng) - 0.5));
  }
  for (int by = 0; by < 40; ++by) {
    for (int bx = 0; bx < 54; ++bx) {
      if (u01(rng) < 0.05) d(cv::Rect(bx * 12, by * 12, std::min(12, 640 - bx * 12), 12)).setTo(0.0f);
    }
  }
  return d;
}

ScoreMaps MakeMaps(const Pose3dpsModel& model, int lpo, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n01(0, 1);
  ScoreMaps m;
  for (const PartModel& p : model.parts) {
    m.joints.push_back(p.joint);
    m.mixtures.push_back(p.num_mixtures());
  }
  m.cell_size = 6;
  for (int l = 0;; ++l) {
    const double scale = std::pow(2.0, -double(l) / lpo);
    const int rows = static_cast<int>(480 * scale / 6), cols = static_cast<int>(640 * scale / 6);
    if (rows < 5 || cols < 5) break;
    ScoreLevel lv;
    lv.rows = rows;
    lv.cols = cols;
    lv.scale = scale;
    for (int i = 0; i < m.num_maps(); ++i) {
      cv::Mat s(rows, cols, CV_32FC1);
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) s.at<float>(r, c) = n01(rng);
      }
      lv.maps.push_back(s);
    }
    m.levels.push_back(std::move(lv));
  }
  return m;
}

struct Result {
  double wall_ms = 0, cpu_ms = 0;
  InferStats stats;
  std::vector<SkeletonCandidate> people;
};

bool SamePeople(const std::vector<SkeletonCandidate>& a, const std::vector<SkeletonCandidate>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].level != b[i].level || std::fabs(a[i].score - b[i].score) > 1e-9 * (1 + std::fabs(a[i].score))) return false;
    for (size_t j = 0; j < a[i].joints.size(); ++j) {
      if (a[i].joints[j].cell_row != b[i].joints[j].cell_row || a[i].joints[j].cell_col != b[i].joints[j].cell_col ||
          a[i].joints[j].mixture != b[i].joints[j].mixture) {
        return false;
      }
    }
  }
  return true;
}

// The fastest of the frames (wall and CPU separately): on a shared machine
// the minimum is the figure least disturbed by other processes.
Result Run(const Pose3dpsModel& model, const std::vector<ScoreMaps>& frames, const cv::Mat& depth,
           const PinholeCamera& cam, const InferOptions& opt) {
  Result r;
  r.wall_ms = r.cpu_ms = 1e300;
  for (const ScoreMaps& maps : frames) {
    InferStats st;
    std::vector<SkeletonCandidate> people;
    const double w0 = Wall(), c0 = Cpu();
    const Status s = InferFrame(model, maps, depth, cam, Eigen::Isometry3d::Identity(), opt, &people, &st);
    r.wall_ms = std::min(r.wall_ms, (Wall() - w0) * 1000);
    r.cpu_ms = std::min(r.cpu_ms, (Cpu() - c0) * 1000);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      std::exit(1);
    }
    if (&maps == &frames.front()) r.people = people, r.stats = st;  // the first frame's
  }
  return r;
}

}  // namespace
}  // namespace orpose

int main(int argc, char** argv) {
  using namespace orpose;
  int threads = 1, mixtures = 6, frames = 1, lpo_arg = 0;
  bool before = true, brute = false, only_gating = false, verbose = false;
  std::string types = "psi2d,psi3d_1,psi3d_2,psi3d_3,psi3d_4";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--mixtures") && i + 1 < argc) mixtures = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--lpo") && i + 1 < argc) lpo_arg = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--types") && i + 1 < argc) types = argv[++i];
    else if (!std::strcmp(argv[i], "--no-before")) before = false;
    else if (!std::strcmp(argv[i], "--brute")) brute = true;
    else if (!std::strcmp(argv[i], "--no-brute")) brute = false;
    else if (!std::strcmp(argv[i], "--gating")) only_gating = true;
    else if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    else {
      std::fprintf(stderr,
                   "usage: %s [--threads N] [--mixtures K] [--frames F] [--lpo 5|10|0] [--types a,b] "
                   "[--no-before] [--brute] [--gating]\n",
                   argv[0]);
      return 2;
    }
  }
  PinholeCamera cam;  // Kinect v1: fx = fy = 525, (319.5, 239.5)
  const cv::Mat depth = MakeDepth(3);
  std::printf("640x480, 6-px cells, 10 joints, K = %d, %d thread(s), %d frame(s), window kernel %s\n", mixtures,
              threads, frames, WindowKernelIsa());
  std::printf("%-4s %-8s %-9s %9s %9s %7s %7s %11s %12s %6s %4s\n", "lpo", "pairwise", "variant", "wall ms", "cpu ms",
              "states", "gated", "map pairs", "pair evals", "people", "same");
  for (int lpo : {5, 10}) {
    if (lpo_arg && lpo != lpo_arg) continue;
    std::stringstream list(types);
    for (std::string name; std::getline(list, name, ',');) {
      PairwiseType type;
      if (!ParsePairwiseType(name, &type)) {
        std::fprintf(stderr, "unknown type %s\n", name.c_str());
        return 2;
      }
      SyntheticModelSpec spec;
      spec.mixtures = mixtures;
      spec.pairwise = type;
      const Pose3dpsModel model = MakeSyntheticModel(spec);
      Pose3dpsModel edges = model;
      if (IsPsi3D(type)) {
        for (PartModel& p : edges.parts) p.max_length_m = EdgeLength(p.joint);
      }
      edges.model_height_px = 200;
      std::vector<ScoreMaps> maps;
      for (int f = 0; f < frames; ++f) maps.push_back(MakeMaps(model, lpo, 100 + f));
      InferOptions opt;
      opt.threads = threads;
      opt.detection.threshold = 12.0;
      auto row = [&](const char* variant, const Result& r, const Result* ref) {
        // (pair, edge) evaluations, each for the K child mixtures: the
        // map is scanned by every edge; the window scan counts its own.
        const int64_t evals = r.stats.map_pairs ? r.stats.map_pairs * (model.num_parts() - 1)
                                                : r.stats.scan.cells / mixtures;
        std::printf("%-4d %-8s %-9s %9.1f %9.1f %7lld %7lld %11lld %12lld %6zu %4s\n", lpo, name.c_str(), variant,
                    r.wall_ms, r.cpu_ms, static_cast<long long>(r.stats.states),
                    static_cast<long long>(r.stats.gated_states), static_cast<long long>(r.stats.map_pairs),
                    static_cast<long long>(evals), r.people.size(),
                    ref ? (SamePeople(r.people, ref->people) ? "yes" : "NO") : "");
        if (verbose) {
          const InferStats& s = r.stats;
          std::printf("     (first frame, wall ms: states %.1f, unary %.1f, map %.1f, dp %.1f, nms %.1f; "
                      "backtracked %lld; scan: parents %lld, box cells/K %lld, rows %lld, row scans %lld)\n",
                      1e3 * s.states_s, 1e3 * s.unary_s, 1e3 * s.map_s, 1e3 * s.dp_s, 1e3 * s.nms_s,
                      static_cast<long long>(s.backtracked), static_cast<long long>(s.scan.parents),
                      static_cast<long long>(s.scan.box_cells / mixtures), static_cast<long long>(s.scan.rows),
                      static_cast<long long>(s.scan.row_scans));
        }
        std::fflush(stdout);
      };
      Result ref;
      const bool have_ref = before && IsPsi3D(type) && !only_gating;
      if (have_ref) {
        InferOptions o = opt;
        o.messages = Message3DMethod::kNeighbourhoodMap;
        ref = Run(model, maps, depth, cam, o);
        row("before", ref, nullptr);
      }
      if (!only_gating) {
        row("now", Run(model, maps, depth, cam, opt), have_ref ? &ref : nullptr);
        if (IsPsi3D(type)) row("+edges", Run(edges, maps, depth, cam, opt), nullptr);
      }
      InferOptions g = opt;
      g.gating.enabled = true;
      row("+gating", Run(edges, maps, depth, cam, g), nullptr);
      if (brute && IsPsi3D(type) && lpo == 5) {
        InferOptions o = opt;
        o.messages = Message3DMethod::kBruteForce;
        std::vector<ScoreMaps> one(maps.begin(), maps.begin() + 1);
        row("all-pairs", Run(model, one, depth, cam, o), nullptr);
      }
    }
  }
  std::printf("pair evals: (child state, parent state, edge) triples evaluated, each for the K child mixtures\n"
              "thesis (MATLAB, 6 cores): psi2d 5000 ms, psi3d 12000 ms, psi3d without Alg. 5.1 ~180000 ms\n");
  return 0;
}
