#include "stages/pose3dps/infer_frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// The best `n` scores seen so far, as a multiset (min-heap).
class TopScores {
 public:
  explicit TopScores(int n) : n_(n) {}
  void Add(double s) {
    if (static_cast<int>(heap_.size()) < n_) {
      heap_.push(s);
    } else if (s > heap_.top()) {
      heap_.pop();
      heap_.push(s);
    }
  }
  // A candidate scoring below this is ranked after n others: -inf until n scores are in.
  double Cutoff() const { return static_cast<int>(heap_.size()) < n_ ? -kInf : heap_.top(); }

 private:
  int n_;
  std::priority_queue<double, std::vector<double>, std::greater<double>> heap_;
};

}  // namespace

bool GatingOptions::Check(std::string* why) const {
  if (!(person_min_m > 0) || !(person_max_m >= person_min_m) || !std::isfinite(person_max_m)) {
    *why = "gating: person heights must satisfy 0 < person_min_m <= person_max_m";
    return false;
  }
  if (margin_levels < 0) {
    *why = "gating: margin_levels must be >= 0";
    return false;
  }
  return true;
}

// The levels [*lo, *hi] a state of depth Z may be on (header), margin
// included. Both ends are non-increasing in Z.
void LevelRange(const std::vector<double>& scales, double Z, double fy, double model_height_px,
                const GatingOptions& o, int* lo, int* hi) {
  const int last = static_cast<int>(scales.size()) - 1;
  // The person needs scales in [s_lo, s_hi] (s = model_height_px Z / (fy H)).
  const double s_hi = model_height_px * Z / (fy * o.person_min_m);
  const double s_lo = model_height_px * Z / (fy * o.person_max_m);
  // lo: the last level with scale >= s_hi (features: floor of the level
  // position), 0 if none; hi: the first level with scale <= s_lo (ceil),
  // the last level if none. Scales decrease with the level index.
  int a = 0;
  while (a < last && scales[a + 1] >= s_hi) ++a;
  int b = 0;
  while (b < last && scales[b] > s_lo) ++b;
  *lo = a - o.margin_levels;
  *hi = b + o.margin_levels;
}

std::vector<uint8_t> GateLevel(const StateSpace& ss, const std::vector<double>& scales, int level,
                               const PinholeCamera& cam, double model_height_px, const GatingOptions& o) {
  std::vector<uint8_t> gated;
  if (!o.enabled || !(model_height_px > 0) || scales.empty()) return gated;
  ORPOSE_CHECK(level >= 0 && level < static_cast<int>(scales.size()));
  gated.assign(ss.size(), 0);
  for (int s = 0; s < ss.size(); ++s) {
    if (!ss.valid(s)) continue;  // unknown depth: not gated (header)
    int lo, hi;
    LevelRange(scales, ss.z[s], cam.fy, model_height_px, o, &lo, &hi);
    gated[s] = level < lo || level > hi;
  }
  return gated;
}

Status InferFrame(const Pose3dpsModel& model, const ScoreMaps& maps, const cv::Mat& depth, const PinholeCamera& cam,
                  const Eigen::Isometry3d& cam_to_room, const InferOptions& opt,
                  std::vector<SkeletonCandidate>* people, InferStats* stats) {
  InferStats local;
  InferStats& st = stats ? *stats : local;
  if (static_cast<int>(maps.joints.size()) != model.num_parts()) {
    return Status::Error("score maps have " + std::to_string(maps.joints.size()) + " joints, the model " +
                         std::to_string(model.num_parts()));
  }
  for (int i = 0; i < model.num_parts(); ++i) {
    if (maps.joints[i] != model.parts[i].joint || maps.mixtures[i] != model.parts[i].num_mixtures()) {
      return Status::Error("score maps joint " + std::to_string(i) + " is " + maps.joints[i] + " with " +
                           std::to_string(maps.mixtures[i]) + " mixtures, the model's is " + model.parts[i].joint +
                           " with " + std::to_string(model.parts[i].num_mixtures()));
    }
  }
  std::string why;
  if (opt.gating.enabled && !opt.gating.Check(&why)) return Status::Error(why);
  const bool is3d = IsPsi3D(model.pairwise);
  if (is3d && depth.empty()) return Status::Error(std::string(PairwiseTypeName(model.pairwise)) + " needs a depth map");
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::vector<double> scales;
  for (const ScoreLevel& lv : maps.levels) scales.push_back(lv.scale);
  // Memory kept per thread from frame to frame (hard-negative mining runs
  // InferFrame on many frames): the DP's workspace (tree_dp.h) and the
  // unaries, ~10-20 MB for a 640x480 pyramid.
  thread_local DpWorkspace workspace;
  thread_local std::vector<std::vector<double>> unary_store;
  const int max_candidates = opt.detection.max_candidates;
  TopScores top(std::max(0, max_candidates));
  // Gating: levels outside the range that the image's depths [Zmin, Zmax]
  // call for hold gated states only (a cell's depth is a median of pixel
  // depths, filled ones of cells', so it lies in [Zmin, Zmax], and the range
  // of a depth is monotone in it). Their state spaces are not even built
  // (building reads every pixel, ~2.5 ms a level at 640x480). Not for psi2d:
  // there, states without depth are not gated.
  int gate_lo = 0, gate_hi = static_cast<int>(maps.levels.size()) - 1;
  if (opt.gating.enabled && model.model_height_px > 0 && is3d && !scales.empty()) {
    float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
    for (int y = 0; y < depth.rows; ++y) {
      const float* row = depth.ptr<float>(y);
      for (int x = 0; x < depth.cols; ++x) {
        if (!(row[x] > 0) || !std::isfinite(row[x])) continue;
        zmin = std::min(zmin, row[x]);
        zmax = std::max(zmax, row[x]);
      }
    }
    if (zmin <= zmax) {
      int lo, hi;
      LevelRange(scales, zmax, cam.fy, model.model_height_px, opt.gating, &gate_lo, &hi);
      LevelRange(scales, zmin, cam.fy, model.model_height_px, opt.gating, &lo, &gate_hi);
    } else {
      gate_lo = 1, gate_hi = 0;  // no depth at all: no 3D state anywhere
    }
  }
  std::vector<SkeletonCandidate> all;
  for (size_t l = 0; l < maps.levels.size(); ++l) {
    const ScoreLevel& lv = maps.levels[l];
    if (static_cast<int>(l) < gate_lo || static_cast<int>(l) > gate_hi) {
      st.states += int64_t(lv.rows) * lv.cols;
      st.gated_states += int64_t(lv.rows) * lv.cols;  // with their depth kinds unknown (not built)
      ++st.skipped_levels;
      continue;
    }
    auto ts = now();
    // 3D types: only cells with a finite score for some part and mixture
    // need a state (a depth-guided pyramid's eval cells; the others are in
    // no configuration, their beliefs -inf), so only those and their fill
    // neighbourhoods get a median (state_space.h). psi2d keeps every state.
    cv::Mat needed;  // CV_8U, 255 = needed; empty = every cell
    if (is3d && !lv.maps.empty()) {
      const float ninf = -std::numeric_limits<float>::infinity();
      needed = lv.maps[0] > ninf;
      for (size_t m = 1; m < lv.maps.size(); ++m) needed |= lv.maps[m] > ninf;
      if (cv::countNonZero(needed) == lv.rows * lv.cols) needed.release();  // all: no mask
    }
    const StateSpace ss = BuildStateSpace(depth, cam, lv.rows, lv.cols, lv.scale, maps.cell_size, opt.states,
                                          needed.empty() ? nullptr : needed.ptr<uint8_t>());
    st.states += ss.size();
    for (DepthKind k : ss.kind) {
      st.invalid_states += k == DepthKind::kInvalid;
      st.filled_states += k == DepthKind::kFilled;
    }
    const std::vector<uint8_t> gated =
        GateLevel(ss, scales, static_cast<int>(l), cam, model.model_height_px, opt.gating);
    int64_t n_gated = 0, n_usable = 0;
    for (int s = 0; s < ss.size(); ++s) {
      const bool g = !gated.empty() && gated[s];
      n_gated += g;
      n_usable += !g && (!is3d || ss.valid(s));
    }
    st.gated_states += n_gated;
    st.states_s += secs(ts, now());
    if (n_usable == 0 || max_candidates <= 0) {  // nothing can be placed on this level
      ++st.skipped_levels;
      continue;
    }
    auto tu = now();
    LevelProblem pb;
    pb.rows = lv.rows;
    pb.cols = lv.cols;
    const int L = lv.rows * lv.cols;
    pb.unary.swap(unary_store);
    pb.unary.resize(model.num_parts());
    for (int i = 0; i < model.num_parts(); ++i) {
      const PartModel& part = model.parts[i];
      pb.unary[i].resize(static_cast<size_t>(part.num_mixtures()) * L);
      for (int k = 0; k < part.num_mixtures(); ++k) {
        const cv::Mat& m = lv.maps[maps.Index(i, k)];
        double* u = pb.unary[i].data() + static_cast<size_t>(k) * L;
        for (int r = 0; r < lv.rows; ++r) {
          const float* row = m.ptr<float>(r);
          for (int c = 0; c < lv.cols; ++c) u[r * lv.cols + c] = row[c] + part.mixtures[k].bias;  // eq. 5.8
        }
        if (n_gated == 0) continue;
        for (int s = 0; s < L; ++s) {
          if (gated[s]) u[s] = -kInf;  // a gated state is in no configuration
        }
      }
    }
    st.unary_s += secs(tu, now());
    NeighbourhoodMap map;
    DpOptions dp;
    dp.threads = opt.threads;
    dp.method = opt.messages;
    dp.stats = &st.scan;
    dp.workspace = &workspace;
    dp.window_isa = opt.window_isa;
    if (is3d) {
      pb.states = &ss;
      pb.camera = &cam;
      pb.window = opt.window;
      if (opt.messages == Message3DMethod::kNeighbourhoodMap) {
        auto t0 = now();
        map = BuildNeighbourhoodMap(ss, cam, model.max_dist_3d_m, opt.window, opt.threads);
        st.map_s += secs(t0, now());
        st.map_pairs += map.size();
        pb.map = &map;
      }
    }
    auto t0 = now();
    LevelSolution sol = SolveTree(model, pb, dp);
    // Back-track only what can survive the cut to max_candidates (header).
    for (int s = 0; s < L; ++s) {
      if (!(sol.root_score[s] > opt.detection.threshold)) continue;
      top.Add(sol.root_score[s]);
      ++st.candidates_before_nms;
    }
    const double cutoff = top.Cutoff();
    const double threshold =
        cutoff > opt.detection.threshold ? std::nextafter(cutoff, -kInf) : opt.detection.threshold;  // >= cutoff
    std::vector<SkeletonCandidate> c = LevelCandidates(model, sol, ss, static_cast<int>(l), cam_to_room, threshold);
    workspace.Recycle(std::move(sol));
    unary_store.swap(pb.unary);
    st.dp_s += secs(t0, now());
    st.backtracked += static_cast<int64_t>(c.size());
    all.insert(all.end(), std::make_move_iterator(c.begin()), std::make_move_iterator(c.end()));
  }
  auto tn = now();
  *people = SuppressNonMaxima(std::move(all), opt.detection);
  st.nms_s += secs(tn, now());
  return Status::Ok();
}

}  // namespace orpose
