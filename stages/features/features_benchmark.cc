// orpose_bench_features: milliseconds per 640x480 RGB-D view-frame for depth
// decode and for each descriptor, full pyramid vs depth-guided, 1 vs N
// threads, against the naive HOG reference, the default set against its
// implementation before issue #4 ("pre-#4" row), and the bytes a cached
// view-frame takes on disk. Prints a table (STYLE.md: a benchmark is a
// program that prints a table).
//
//   orpose_bench_features [--repeats N] [--threads N] [--out DIR] [--only SET]
// (--only ihog+hdd: that descriptor set's rows alone, nothing else)
//
// Input: the real Kinect v1 frame of datasets/pcl_people (640x480, five
// people in a corridor), decoded as the depth_decode stage does (7x7 median);
// for the depth-guided savings also a synthetic ceiling-camera depth map
// (no far background), since what the guide saves depends on the depth range.
// Times are the best of N runs (the least disturbed by other work), on one
// frame, with OpenCV's own thread pool off (cv::setNumThreads(0)) so that
// "1 thread" means one core.
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <thread>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/depth_image.h"
#include "stages/depth_decode/depth_convert.h"
#include "stages/depth_decode/median_filter.h"
#include "stages/features/feature_io.h"
#include "stages/features/feature_set.h"
#include "stages/features/hog.h"

namespace orpose::features {
namespace {
namespace fs = std::filesystem;

double ProcessCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Best wall and best CPU (all threads) milliseconds of `repeats` runs; CPU
// time is what a shared machine disturbs least.
struct Ms {
  double wall = 1e30, cpu = 1e30;
};

Ms Best(int repeats, const std::function<void()>& fn) {
  fn();  // warm-up: caches, allocations
  Ms best;
  for (int i = 0; i < repeats; ++i) {
    const double c0 = ProcessCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best.wall = std::min(best.wall, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    best.cpu = std::min(best.cpu, ProcessCpuMs() - c0);
  }
  return best;
}

struct Frame {
  cv::Mat bgr, raw, depth_m;
  Intrinsics K{525, 525, 319.5, 239.5};
};

bool LoadFrame(Frame* f) {
  const std::string dir = std::string(ORPOSE_SOURCE_DIR) + "/datasets/pcl_people/cam1";
  if (!ReadColorImage(dir + "/color/000000.jpg", &f->bgr).ok()) return false;
  if (!ReadDepthImage(dir + "/depth/000000.png", &f->raw).ok()) return false;
  return true;
}

cv::Mat DecodeDepth(const cv::Mat& raw) {
  cv::Mat r = raw.clone(), filtered;
  InvalidateOutOfRange(ValidRawRange(0.001, 0.4, 8.0), &r);
  MedianFilterDepth(r, 7, 1, &filtered);
  return RawToMetres(filtered, 0.001);
}

int64_t InteriorCells(const FeaturePyramid& p) {
  int64_t n = 0;
  for (const auto& l : p.levels) n += static_cast<int64_t>(l.geometry.out_x) * l.geometry.out_y;
  return n;
}

int64_t ComputedCells(const FeaturePyramid& p) {
  int64_t n = 0;
  for (const auto& l : p.levels) n += l.computed_cells;
  return n;
}

// A ceiling camera's view of an OR, synthetic: 2.6 m above the floor,
// pitched 50 degrees down (floor from ~2.4 m at the bottom to ~5.5 m at the
// top), with five person-sized blocks at 2.5-3.5 m.
cv::Mat CeilingViewDepth(int w, int h, const Intrinsics& K) {
  const double pitch = 50 * M_PI / 180, height = 2.6;
  cv::Mat d(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) d.at<float>(v, u) = static_cast<float>(height / (std::cos(pitch) * (v - K.cy) / K.fy + std::sin(pitch)));
  const cv::Rect people[] = {{80, 200, 60, 160}, {210, 150, 50, 140}, {330, 230, 70, 190}, {450, 120, 45, 130},
                             {540, 260, 60, 170}};
  const float depth[] = {2.9f, 3.4f, 2.5f, 3.5f, 2.7f};
  for (int i = 0; i < 5; ++i) d(people[i]).setTo(depth[i]);
  return d;
}

}  // namespace
}  // namespace orpose::features

void Row(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void Row(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vprintf(fmt, ap);
  va_end(ap);
  std::printf("\n");
}

int main(int argc, char** argv) {
  using namespace orpose;
  using namespace orpose::features;
  int repeats = 5, threads = 2;
  std::string out_dir = (fs::temp_directory_path() / "orpose_bench_features").string(), only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--out")) out_dir = argv[i + 1];
    if (!std::strcmp(argv[i], "--only")) only = argv[i + 1];
  }
  cv::setNumThreads(0);
  Frame f;
  if (!LoadFrame(&f)) {
    std::fprintf(stderr, "cannot read datasets/pcl_people/cam1 (run from a checkout)\n");
    return 1;
  }
  Row("input: datasets/pcl_people cam1/000000 (real Kinect v1, %dx%d, fx = fy = 525); best of %d runs; "
      "OpenCV's thread pool off; %u hardware threads",
      f.bgr.cols, f.bgr.rows, repeats, std::thread::hardware_concurrency());
  const Ms decode = Best(repeats, [&] { f.depth_m = DecodeDepth(f.raw); });
  Row("%s", "");
  Row("| %-40s | %7s | %9s | %9s |", "step", "threads", "wall ms", "CPU ms");
  Row("|------------------------------------------|---------|-----------|-----------|");
  Row("| %-40s | %7d | %9.2f | %9.2f |", "depth decode (range check, 7x7 median)", 1, decode.wall, decode.cpu);

  const std::vector<std::vector<std::string>> sets = {
      {"ihog"}, {"dhog"}, {"honv"}, {"hdd"}, {"ihog", "hdd"}, {"ihog", "dhog", "honv", "hdd"}};
  Row("%s", "");
  Row("| %-18s | %-12s | %7s | %9s | %9s | %7s | %-52s |", "descriptors", "pyramid", "threads", "wall ms",
      "CPU ms", "cells %", "CPU ms per part (all threads)");
  Row("|--------------------|--------------|---------|-----------|-----------|---------|%s|",
      std::string(54, '-').c_str());
  FeaturePyramid pyr;
  for (const auto& names : sets) {
    std::string label;
    for (const auto& d : names) label += (label.empty() ? "" : "+") + d;
    if (!only.empty() && label != only) continue;
    for (const std::string mode : {"full", "depth_guided"}) {
      for (const int t : {1, threads}) {
        FeatureOptions o;
        o.descriptors = names;
        o.pyramid = mode;
        FeatureTimings tm;
        const Ms ms = Best(repeats, [&] {
          const Status st = ComputeFeaturePyramid({f.bgr, f.depth_m, f.K}, o, t, &pyr, &tm);
          if (!st.ok()) std::fprintf(stderr, "%s\n", st.message().c_str()), std::exit(1);
        });
        std::string parts;
        char buf[64];
        for (const auto& [k, v] : tm.seconds) {
          if (k == "total_wall") continue;
          std::snprintf(buf, sizeof buf, "%s%s %.1f", parts.empty() ? "" : ", ", k.c_str(), v * 1000);
          parts += buf;
        }
        Row("| %-18s | %-12s | %7d | %9.2f | %9.2f | %7.1f | %-52s |", label.c_str(), mode.c_str(), t, ms.wall,
            ms.cpu, 100.0 * ComputedCells(pyr) / InteriorCells(pyr), parts.c_str());
        // The pre-#4 implementation of the same set on the same frame, in the
        // same run (pyramid_reference.cc), so the comparison sees the same load.
        if (mode == "full" && t == 1 && names == std::vector<std::string>{"ihog", "hdd"}) {
          FeaturePyramid ref;
          const Ms rms = Best(repeats, [&] { ComputeFeaturePyramidReference({f.bgr, f.depth_m, f.K}, o, &ref); });
          double worst = 0;
          for (size_t l = 0; l < ref.levels.size(); ++l)
            for (size_t i = 0; i < ref.levels[l].data.size(); ++i)
              worst = std::max(worst, static_cast<double>(std::abs(ref.levels[l].data[i] - pyr.levels[l].data[i])));
          std::snprintf(buf, sizeof buf, "max |new - ref| %.1e", worst);
          Row("| %-18s | %-12s | %7d | %9.2f | %9.2f | %7.1f | %-52s |", "ihog+hdd pre-#4", mode.c_str(), t,
              rms.wall, rms.cpu, 100.0, buf);
        }
      }
    }
  }

  if (!only.empty()) return 0;

  // What the depth-guided pyramid saves depends on the depth range: the
  // default set on a ceiling camera's view (no far background).
  {
    const cv::Mat ceiling = CeilingViewDepth(f.bgr.cols, f.bgr.rows, f.K);
    Row("%s", "");
    Row("| %-34s | %-12s | %7s | %9s | %9s | %7s |", "ihog+hdd, synthetic ceiling view", "pyramid", "threads",
        "wall ms", "CPU ms", "cells %");
    Row("|------------------------------------|--------------|---------|-----------|-----------|---------|");
    for (const std::string mode : {"full", "depth_guided"}) {
      for (const int t : {1, threads}) {
        FeatureOptions o;
        o.pyramid = mode;
        const Ms ms = Best(repeats, [&] { ComputeFeaturePyramid({f.bgr, ceiling, f.K}, o, t, &pyr); });
        Row("| %-34s | %-12s | %7d | %9.2f | %9.2f | %7.1f |", "depth 2.4-5.5 m, 5 people at 2.5-3.5 m",
            mode.c_str(), t, ms.wall, ms.cpu, 100.0 * ComputedCells(pyr) / InteriorCells(pyr));
      }
    }
  }

  // The naive HOG reference over the same level images (I-HOG, full pyramid, 1 thread).
  {
    FeatureOptions o;
    o.descriptors = {"ihog"};
    FeatureTimings tm;
    const Ms fast = Best(repeats, [&] { ComputeFeaturePyramid({f.bgr, f.depth_m, f.K}, o, 1, &pyr, &tm); });
    LevelImages base, cur, prev;
    std::vector<float> base_store[2], store[2][2];
    PackFrame(f.bgr, true, false, cv::Mat(), base_store, &base);
    double worst = 0;
    const Ms ref = Best(1, [&] {
      const int L = o.levels_per_octave, n = static_cast<int>(pyr.levels.size());
      for (int c = 0; c < std::min(L, n); ++c) {
        int slot = 0;
        for (int i = c; i < n; i += L, slot ^= 1) {
          const LevelGeometry& g = pyr.levels[i].geometry;
          if (i == 0) {
            cur = base;
          } else {
            ResampleLevel(i == c ? base : prev, cv::Size(g.width, g.height), store[slot], &cur);
          }
          LevelPlanes planes;
          UnpackLevel(cur, &planes);
          const std::vector<double> r = HogReference(planes.color, g);
          for (int y = 0; y < g.out_y; ++y)
            for (int x = 0; x < g.out_x; ++x)
              for (int d = 0; d < kHogDims; ++d)
                worst = std::max(worst, std::abs(r[(static_cast<size_t>(y) * g.out_x + x) * kHogDims + d] -
                                                 pyr.levels[i].Cell(y + g.pad, x + g.pad)[d]));
          std::swap(prev, cur);
        }
      }
    });
    Row("%s", "");
    Row("| %-44s | %9s | %9s |", "I-HOG, full pyramid, 1 thread", "wall ms", "CPU ms");
    Row("|----------------------------------------------|-----------|-----------|");
    Row("| %-44s | %9.2f | %9.2f |", "ComputeHog (pyramid images included)", fast.wall, fast.cpu);
    Row("| %-44s | %9.2f | %9.2f |", "HogReference, naive double (images included)", ref.wall, ref.cpu);
    Row("max |difference| over all levels and cells: %.2e", worst);
  }

  // Bytes per cached view-frame (default set, full pyramid) and write/read times.
  {
    FeatureOptions o;
    ComputeFeaturePyramid({f.bgr, f.depth_m, f.K}, o, 1, &pyr);
    fs::create_directories(out_dir);
    Row("%s", "");
    Row("| %-26s | %-11s | %12s | %9s | %9s |", "cache (ihog+hdd, full)", "compression", "bytes/frame", "write ms",
        "read ms");
    Row("|----------------------------|-------------|--------------|-----------|-----------|");
    for (const PixelType type : {PixelType::kHalf, PixelType::kFloat}) {
      for (const std::string comp : {"zip", "piz", "none"}) {
        const std::string path = out_dir + "/frame.exr";
        const Ms w = Best(1, [&] {
          const Status st = WriteFeaturePyramid(path, pyr, {{"stage", "features"}}, type, comp);
          if (!st.ok()) std::fprintf(stderr, "%s\n", st.message().c_str()), std::exit(1);
        });
        FeaturePyramid back;
        const Ms r = Best(1, [&] { ReadFeaturePyramid(path, &back); });
        Row("| %-26s | %-11s | %12ju | %9.1f | %9.1f |", type == PixelType::kHalf ? "HALF" : "FLOAT", comp.c_str(),
            static_cast<uintmax_t>(fs::file_size(path)), w.wall, r.wall);
      }
    }
    int64_t cells = 0;
    for (const auto& l : pyr.levels) cells += static_cast<int64_t>(l.geometry.rows()) * l.geometry.cols();
    Row("%zu levels, %jd cells (with padding) x %d dims = %.1f MB as float in memory", pyr.levels.size(),
        static_cast<intmax_t>(cells), pyr.layout.dims, cells * pyr.layout.dims * 4 / 1e6);
  }
  return 0;
}
