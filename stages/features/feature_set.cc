#include "stages/features/feature_set.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>

#include "stages/features/hdd.h"
#include "stages/features/hog.h"
#include "stages/features/honv.h"
#include "stages/features/worker_pool.h"

namespace orpose::features {
namespace {

// This thread's CPU time: per-part timings summed over threads, undisturbed
// by other work on the machine.
double Now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double WallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Zeroes the padding cells and the interior cells outside the spans.
void ZeroOutsideSpans(const CellSpans& spans, FeatureLevel* lv) {
  const LevelGeometry& g = lv->geometry;
  const size_t row = static_cast<size_t>(g.cols()) * lv->dims;
  float* d = lv->data.data();
  auto zero = [&](int r, int c0, int c1) {
    if (c1 > c0) std::fill(d + r * row + static_cast<size_t>(c0) * lv->dims, d + r * row + static_cast<size_t>(c1) * lv->dims, 0.0f);
  };
  for (int r = 0; r < g.rows(); ++r) {
    const int oy = r - g.pad;
    if (oy < 0 || oy >= g.out_y || spans[oy].empty()) {
      zero(r, 0, g.cols());
    } else {
      zero(r, 0, g.pad + spans[oy].begin);
      zero(r, g.pad + spans[oy].end, g.cols());
    }
  }
}

struct LevelPlan {
  bool needed = true;
  CellSpans spans;
};

// All descriptors of one level, into its feature array.
void ComputeLevel(const LevelPlanes& planes, const FeatureOptions& o, const FeatureLayout& layout, const Intrinsics& K,
                  const LevelPlan& plan, FeatureLevel* level, std::map<std::string, double>* secs) {
  const LevelGeometry& g = level->geometry;
  thread_local std::vector<float> mm_store;
  for (const DescriptorBlock& b : layout.blocks) {
    if (b.name == "trunc") continue;
    const double t0 = Now();
    const FeatureTarget target{level->data.data(), g.cols(), layout.dims, b.offset, g.pad};
    if (b.name == "ihog") {
      ComputeHog(planes.color, g, plan.spans, target);
    } else if (b.name == "dhog") {
      cv::Mat mm = ScratchImage(&mm_store, planes.depth_m.size());  // millimetres (hog.h)
      for (int y = 0; y < mm.rows; ++y) {
        const float* z = planes.depth_m.ptr<float>(y);
        float* d = mm.ptr<float>(y);
        for (int x = 0; x < mm.cols; ++x) d[x] = 1000.0f * z[x];
      }
      ComputeHog({mm}, g, plan.spans, target);
    } else if (b.name == "honv") {
      ComputeHonv(planes.depth_m, g, ScaleIntrinsics(K, g.scale_x, g.scale_y),
                  {o.honv_azimuth_bins, o.honv_zenith_bins, o.l2hys_clip}, plan.spans, target);
    } else if (b.name == "hdd") {
      ComputeHdd(planes.depth_m, g, {o.hdd_steps, o.hdd_edges, o.l2hys_clip}, plan.spans, target);
    }
    (*secs)[b.name] += Now() - t0;
  }
}

}  // namespace

Status ComputeFeaturePyramid(const FeatureInput& in, const FeatureOptions& o, int threads, FeaturePyramid* out,
                             FeatureTimings* timings) {
  std::string why;
  if (!o.Check(&why)) return Status::Error("feature options: " + why);
  const bool color = o.UsesColor(), depth = o.UsesDepth();
  if (color && (in.bgr.empty() || in.bgr.type() != CV_8UC3))
    return Status::Error("features: " + std::string(in.bgr.empty() ? "no colour image" : "colour is not 8-bit BGR") +
                         " (needed by ihog)");
  if (depth && (in.depth_m.empty() || in.depth_m.type() != CV_32FC1))
    return Status::Error("features: " + std::string(in.depth_m.empty() ? "no depth image" : "depth is not float") +
                         " (needed by the depth descriptors and the depth-guided pyramid)");
  if (color && depth && in.bgr.size() != in.depth_m.size())
    return Status::Error("features: colour is " + std::to_string(in.bgr.cols) + "x" + std::to_string(in.bgr.rows) +
                         " but depth is " + std::to_string(in.depth_m.cols) + "x" + std::to_string(in.depth_m.rows) +
                         " (depth must be registered to colour)");
  bool honv = false;
  for (const auto& n : o.descriptors) honv |= n == "honv";
  if ((honv || o.pyramid == "depth_guided") && !in.K.valid())
    return Status::Error("features: honv and the depth-guided pyramid need the camera intrinsics");
  const cv::Size size = color ? in.bgr.size() : in.depth_m.size();
  if (size.width < 3 || size.height < 3) return Status::Error("features: image too small");

  const double t_start = WallNow();
  std::map<std::string, double> secs;
  out->layout = MakeLayout(o);
  out->image_width = size.width;
  out->image_height = size.height;
  out->cell_size = o.cell_size;
  out->levels_per_octave = o.levels_per_octave;
  out->pad = o.filter_cells - 1;
  out->mode = o.pyramid;
  const std::vector<LevelGeometry> geo =
      PyramidGeometry(size.width, size.height, o.cell_size, o.levels_per_octave, o.filter_cells);
  const int n = static_cast<int>(geo.size()), L = o.levels_per_octave;
  out->levels.resize(n);
  std::vector<LevelPlan> plan(n);
  DepthGuide guide;
  const bool guided = o.pyramid == "depth_guided";
  if (guided) {
    const double t0 = Now();
    const GuideOptions go{o.person_height_m[0], o.person_height_m[1], o.model_height_px, o.margin_levels,
                          o.holes_all_levels};
    guide = MakeDepthGuide(in.depth_m, in.K.fy, L, n, go, o.cell_size);
    secs["guide"] += Now() - t0;
  }

  bool depth_descriptor = false;
  for (const auto& d : o.descriptors) depth_descriptor |= d != "ihog";
  // The frame is never packed whole: each chain's first level reads it
  // row by row (pyramid.h, ResampleFrame).
  const FrameSource frame{color ? in.bgr : cv::Mat(), o.ihog_channels == "gray",
                          depth_descriptor ? in.depth_m : cv::Mat()};
  // Chains: level c and every level an octave coarser (each halves the one
  // before), computed only as far as the last level that needs features.
  const int chains = std::min(L, n);
  std::vector<int> last(chains, -1);
  std::atomic<int> next{0};
  std::mutex mu;
  auto worker = [&]() {
    std::map<std::string, double> local;
    {
      for (int c = next++; c < chains; c = next++) {
        for (int i = c; i < n; i += L) {
          FeatureLevel& lv = out->levels[i];
          lv.geometry = geo[i];
          lv.dims = out->layout.dims;
          lv.computed = false;
          const double tg = Now();
          if (guided) {
            plan[i].needed = GuideLevel(geo[i], guide, o.filter_cells, &lv.eval, &plan[i].spans);
          } else {
            lv.eval.clear();
            plan[i].spans = FullSpans(geo[i]);
            plan[i].needed = geo[i].out_x > 0 && geo[i].out_y > 0;
          }
          if (guided) local["guide"] += Now() - tg;
          if (plan[i].needed) last[c] = i;
        }
        // Level k of the chain resamples level k - 1 into the other buffer;
        // the first level (and any level as large as the frame) reads the frame.
        thread_local std::vector<float> store[2][2];
        LevelImages prev, cur;
        LevelPlanes planes;
        bool at_frame = true;
        int slot = 0;
        for (int i = c; i <= last[c]; i += L, slot ^= 1) {
          const LevelGeometry& g = geo[i];
          const cv::Size gs(g.width, g.height);
          const double ti = Now();
          LevelPlanes* want = plan[i].needed ? &planes : nullptr;
          if (at_frame && gs == size) {
            if (want) FramePlanes(frame, want);
          } else if (at_frame) {
            ResampleFrame(frame, gs, store[slot], &cur, want);
            at_frame = false;
          } else {
            ResampleLevel(prev, gs, store[slot], &cur, want);
          }
          local["images"] += Now() - ti;
          FeatureLevel& lv = out->levels[i];
          lv.computed = plan[i].needed;
          lv.computed_cells = 0;
          for (const CellSpan& s : plan[i].spans) lv.computed_cells += s.empty() ? 0 : s.end - s.begin;
          if (plan[i].needed) {
            // Descriptors write every channel of the cells in the spans;
            // only the rest is zeroed (the array is reused across frames).
            lv.data.resize(static_cast<size_t>(g.rows()) * g.cols() * lv.dims);
            ZeroOutsideSpans(plan[i].spans, &lv);
            ComputeLevel(planes, o, out->layout, in.K, plan[i], &lv, &local);
          }
          if (!at_frame) std::swap(prev, cur);
        }
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    for (const auto& [k, v] : local) secs[k] += v;
  };
  ParallelRun(std::max(1, std::min(threads, chains)), worker);

  // Levels without features, and the truncation feature of every level.
  const int trunc = out->layout.Find("trunc")->offset;
  for (FeatureLevel& lv : out->levels) {
    const LevelGeometry& g = lv.geometry;
    if (!lv.computed) {
      lv.data.assign(static_cast<size_t>(g.rows()) * g.cols() * lv.dims, 0.0f);
      lv.computed_cells = 0;
    }
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c) {
        const bool padding = r < g.pad || r >= g.rows() - g.pad || c < g.pad || c >= g.cols() - g.pad;
        lv.data[(static_cast<size_t>(r) * g.cols() + c) * lv.dims + trunc] = padding ? 1.0f : 0.0f;
      }
  }
  if (timings) {
    timings->seconds = secs;
    timings->seconds["total_wall"] = WallNow() - t_start;
  }
  return Status::Ok();
}

}  // namespace orpose::features
