// Benchmark: view-frames rendered per second on one core and bytes per
// view-frame, for a config (default configs/synth/mv-ct.yaml), before and
// after the static-layer cache and the restructured sensor model:
//   before: every view-frame (and projector view) draws the static mesh, and
//           the reference depth model (SimulateDepthReference);
//   after:  RenderFrame's defaults (GroupPlan::static_layers, SimulateDepth).
// Both run on the same frames, interleaved frame by frame so they see the
// same machine load, on one thread. Prints per-phase ms per view-frame
// (RenderFrame's own timers, RenderFrameOptions::timings), view-frames/s with
// and without JPEG + PNG encoding, bytes per view-frame and a digest of every
// output byte (colour, depth, render buffers, ground truth) of each path: they
// must agree (exit status 1 otherwise), and two builds that print the same
// digest for the same config and frames render the same bytes.
//   synth_benchmark [CONFIG] [FRAMES] [STRIDE] [--group=G] [--repeat=R] [--reference]
// FRAMES frames (default 20) of group G (default 1): with STRIDE, frames 0,
// STRIDE, 2 STRIDE, ...; without (or 0), spread evenly over the group.
// --repeat=R: R passes over the frames, counting per frame the least time of
// its R renders (per phase and in total; on a busy machine R = 3 gives
// steadier figures). Encoding is timed in the first pass.
// --reference: the full-image ground-truth path
// (RenderFrameOptions::full_image_truth) in both.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "datasets/generator.h"
#include "datasets/sensor_model.h"
#include "datasets/synth_config.h"

using namespace orpose::synth;

namespace {

struct Digest {
  uint64_t h = 0xcbf29ce484222325ULL;
  void Add(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  }
  template <typename T>
  void Add(const std::vector<T>& v) { Add(v.data(), v.size() * sizeof(T)); }
  void Add(const cv::Mat& m) {
    for (int y = 0; y < m.rows; ++y) Add(m.ptr(y), m.cols * m.elemSize());
  }
};

void AddFrame(const FrameResult& fr, Digest* d) {
  for (const ViewFrame& v : fr.views) {
    d->Add(v.colour);
    d->Add(v.depth);
    d->Add(v.render.depth);
    d->Add(v.render.label);
    d->Add(v.render.colour);
    for (const PersonView& pv : v.truth) {
      d->Add(&pv.person, sizeof pv.person);
      for (const JointView& j : pv.joints) {
        d->Add(j.uv.data(), 2 * sizeof(double));
        d->Add(&j.z, sizeof j.z);
        d->Add(&j.state, sizeof j.state);
      }
      d->Add(pv.bbox.data(), sizeof pv.bbox);
      const int counts[4] = {pv.upper_pixels, pv.upper_visible, pv.head_pixels, pv.head_visible};
      d->Add(counts, sizeof counts);
      const uint8_t flags[2] = {pv.annotated, pv.difficult};
      d->Add(flags, 2);
    }
  }
}

struct Path {
  const char* name;
  RenderFrameOptions options;
  RenderTimings timings;
  double render_s = 0, render_cpu_s = 0;
  Digest digest;
  FrameResult fr;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  bool full_image_truth = false;
  int group = 1, repeat = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--reference") == 0) {
      full_image_truth = true;
    } else if (std::strncmp(argv[a], "--group=", 8) == 0) {
      group = std::atoi(argv[a] + 8);
    } else if (std::strncmp(argv[a], "--repeat=", 9) == 0) {
      repeat = std::max(1, std::atoi(argv[a] + 9));
    } else if (argv[a][0] == '-' && argv[a][1] == '-') {
      std::fprintf(stderr, "usage: synth_benchmark [CONFIG] [FRAMES] [STRIDE] [--group=G] [--repeat=R] [--reference]\n");
      return 2;
    } else {
      pos.push_back(argv[a]);
    }
  }
  const std::string config = pos.size() > 0 ? pos[0] : "configs/synth/mv-ct.yaml";
  const int frames = std::max(1, pos.size() > 1 ? std::atoi(pos[1].c_str()) : 20);
  const int stride = pos.size() > 2 ? std::max(0, std::atoi(pos[2].c_str())) : 0;
  SynthOptions o;
  orpose::Status st = LoadSynthConfig(config, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 2;
  }
  if (group < 1 || group > NumGroups(o, nullptr)) {
    std::fprintf(stderr, "error: --group=%d: the config has groups 1..%d\n", group, NumGroups(o, nullptr));
    return 2;
  }
  GroupPlan plan;
  st = PlanGroup(o, group - 1, nullptr, &plan);
  if (!st.ok() || plan.frames.empty()) {
    std::fprintf(stderr, "error: %s\n", st.ok() ? "no frames" : st.message().c_str());
    return 1;
  }
  const int n = static_cast<int>(plan.frames.size());
  Path before{"before"}, after{"after"};
  before.options.static_cache = false;
  before.options.reference_sensor = true;
  for (Path* p : {&before, &after}) p->options.full_image_truth = full_image_truth;
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  double encode_s = 0, encode_cpu_s = 0;
  int64_t jpg_bytes = 0, png_bytes = 0;
  int view_frames = 0, people = 0;
  // Per frame and path: the least time over `repeat` passes through all the
  // frames (a pass renders the frames in order, as the generator does, so
  // caches are as cold as in a real run; the fastest pass is the one least
  // disturbed by other processes).
  struct Sample {
    double phase[RenderTimings::kNumPhases];
    double cpu, wall;
  };
  std::vector<Sample> best[2];
  Path* paths[2] = {&before, &after};
  for (int r = 0; r < repeat; ++r) {
    for (int k = 0; k < frames; ++k) {
      const int i = stride > 0 ? (k * stride) % n : static_cast<int>((static_cast<int64_t>(k) * n) / frames);
      for (int q = 0; q < 2; ++q) {
        Path* p = paths[q];
        RenderTimings t;
        RenderFrameOptions ro = p->options;
        ro.timings = &t;
        const auto t0 = clock::now();
        const double c0 = ThreadCpuSeconds();
        RenderFrame(o, plan, i, &p->fr, ro);
        Sample smp;
        smp.cpu = ThreadCpuSeconds() - c0;
        smp.wall = secs(t0, clock::now());
        for (int ph = 0; ph < RenderTimings::kNumPhases; ++ph) smp.phase[ph] = t.seconds[ph];
        if (r == 0) {
          best[q].push_back(smp);
          AddFrame(p->fr, &p->digest);
        } else {
          Sample& m = best[q][k];
          m.cpu = std::min(m.cpu, smp.cpu);
          m.wall = std::min(m.wall, smp.wall);
          for (int ph = 0; ph < RenderTimings::kNumPhases; ++ph) m.phase[ph] = std::min(m.phase[ph], smp.phase[ph]);
        }
      }
      if (r > 0) continue;
      const auto t1 = clock::now();
      const double c1 = ThreadCpuSeconds();
      for (const ViewFrame& v : after.fr.views) {
        std::vector<uchar> buf;
        cv::imencode(".jpg", v.colour, buf, {cv::IMWRITE_JPEG_QUALITY, o.sensor.jpeg_quality});
        jpg_bytes += buf.size();
        cv::imencode(".png", v.depth, buf, {cv::IMWRITE_PNG_COMPRESSION, o.png_compression});
        png_bytes += buf.size();
      }
      encode_s += secs(t1, clock::now());
      encode_cpu_s += ThreadCpuSeconds() - c1;
      view_frames += static_cast<int>(after.fr.views.size());
      people += static_cast<int>(after.fr.people.size());
    }
  }
  for (int q = 0; q < 2; ++q)
    for (const Sample& m : best[q]) {
      for (int ph = 0; ph < RenderTimings::kNumPhases; ++ph) paths[q]->timings.seconds[ph] += m.phase[ph];
      paths[q]->render_cpu_s += m.cpu;
      paths[q]->render_s += m.wall;
    }
  const double vf = view_frames;
  std::printf("synth_benchmark: %s, group %d, %d frames (%s), %d view-frames, %dx%d, one thread, %.1f people/frame%s\n",
              config.c_str(), group, frames, stride > 0 ? ("stride " + std::to_string(stride)).c_str() : "spread evenly",
              view_frames, o.cameras.width, o.cameras.height, double(people) / frames,
              full_image_truth ? ", reference (full-image) truth" : "");
  std::printf("before: static mesh drawn per view-frame, reference sensor model; after: static-layer cache "
              "(%lld renders, %lld hits), SimulateDepth\n",
              (long long)plan.static_layers->misses(), (long long)plan.static_layers->hits());
  std::printf("CPU time of this thread, ms per view-frame%s (wall time is inflated when the machine is shared)\n\n",
              repeat > 1 ? (", per frame the least of " + std::to_string(repeat) + " passes").c_str() : "");
  std::printf("| phase, CPU ms per view-frame                 | before    | after     | speed-up |\n");
  std::printf("|----------------------------------------------|-----------|-----------|----------|\n");
  for (int s = 0; s < RenderTimings::kNumPhases; ++s) {
    const double b = 1e3 * before.timings.seconds[s] / vf, a = 1e3 * after.timings.seconds[s] / vf;
    std::printf("| %-44s | %9.2f | %9.2f | %7.1fx |\n", RenderTimings::Name(s), b, a, a > 0 ? b / a : 0.0);
  }
  const double rb = 1e3 * before.render_cpu_s / vf, ra = 1e3 * after.render_cpu_s / vf, enc = 1e3 * encode_cpu_s / vf;
  std::printf("| %-44s | %9.2f | %9.2f | %7.1fx |\n", "render + sensor + GT (RenderFrame)", rb, ra, rb / ra);
  std::printf("| %-44s | %9.2f | %9.2f |          |\n", "JPEG + PNG encoding (same bytes)", enc, enc);
  std::printf("| %-44s | %9.1f | %9.1f | %7.1fx |\n", "view-frames/s, render + sensor + GT", 1e3 / rb, 1e3 / ra,
              rb / ra);
  std::printf("| %-44s | %9.1f | %9.1f | %7.1fx |\n", "view-frames/s, incl. JPEG + PNG encoding", 1e3 / (rb + enc),
              1e3 / (ra + enc), (rb + enc) / (ra + enc));
  const double wb = 1e3 * before.render_s / vf, wa = 1e3 * after.render_s / vf, we = 1e3 * encode_s / vf;
  std::printf("| %-44s | %9.1f | %9.1f | %7.1fx |\n", "(wall) view-frames/s, render + sensor + GT", 1e3 / wb,
              1e3 / wa, wb / wa);
  std::printf("| %-44s | %9.1f | %9.1f | %7.1fx |\n", "(wall) view-frames/s, incl. encoding", 1e3 / (wb + we),
              1e3 / (wa + we), (wb + we) / (wa + we));
  std::printf("\n| disk, bytes per view-frame                   | value     |\n");
  std::printf("|----------------------------------------------|-----------|\n");
  std::printf("| colour JPEG (quality %3d)                    | %9lld |\n", o.sensor.jpeg_quality,
              (long long)(jpg_bytes / view_frames));
  std::printf("| depth PNG (zlib level %d)                     | %9lld |\n", o.png_compression,
              (long long)(png_bytes / view_frames));
  std::printf("| total                                        | %9lld |\n",
              (long long)((jpg_bytes + png_bytes) / view_frames));
  const bool same = before.digest.h == after.digest.h;
  std::printf("\noutput digest (colour, depth, buffers, truth): before %016llx, after %016llx: %s\n",
              (unsigned long long)before.digest.h, (unsigned long long)after.digest.h,
              same ? "identical" : "DIFFERENT");
  return same ? 0 : 1;
}
