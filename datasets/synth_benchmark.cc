// Benchmark: view-frames rendered per second on one core and bytes per
// view-frame, for a config (default configs/synth/mv-ct.yaml). Prints a table,
// a per-stage profile of the view render (timers around the same calls
// RenderFrame makes) and a digest of every output byte (colour, depth, render
// buffers, ground truth): two builds that print the same digest for the same
// config and frames render the same bytes.
//   synth_benchmark [CONFIG] [FRAMES] [STRIDE] [--reference]
// (frames 0, STRIDE, 2 STRIDE, ... of group 1; --reference: the full-image
// ground-truth path, RenderFrameOptions::full_image_truth, for comparison)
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

}  // namespace

int main(int argc, char** argv) {
  const std::string config = argc > 1 ? argv[1] : "configs/synth/mv-ct.yaml";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 20;
  const int stride = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
  RenderFrameOptions ro;
  ro.full_image_truth = argc > 4 && std::strcmp(argv[4], "--reference") == 0;
  SynthOptions o;
  orpose::Status st = LoadSynthConfig(config, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 2;
  }
  GroupPlan plan;
  st = PlanGroup(o, 0, nullptr, &plan);
  if (!st.ok() || plan.frames.empty()) {
    std::fprintf(stderr, "error: %s\n", st.ok() ? "no frames" : st.message().c_str());
    return 1;
  }
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  double render_s = 0, encode_s = 0;
  int64_t jpg_bytes = 0, png_bytes = 0;
  int view_frames = 0, people = 0;
  Digest digest;
  FrameResult fr;
  for (int k = 0; k < frames; ++k) {
    const int i = (k * stride) % static_cast<int>(plan.frames.size());
    const auto t0 = clock::now();
    RenderFrame(o, plan, i, &fr, ro);
    const auto t1 = clock::now();
    for (const ViewFrame& v : fr.views) {
      std::vector<uchar> buf;
      cv::imencode(".jpg", v.colour, buf, {cv::IMWRITE_JPEG_QUALITY, o.sensor.jpeg_quality});
      jpg_bytes += buf.size();
      cv::imencode(".png", v.depth, buf, {cv::IMWRITE_PNG_COMPRESSION, o.png_compression});
      png_bytes += buf.size();
    }
    const auto t2 = clock::now();
    render_s += secs(t0, t1);
    encode_s += secs(t1, t2);
    view_frames += static_cast<int>(fr.views.size());
    people += static_cast<int>(fr.people.size());
    AddFrame(fr, &digest);
  }

  // Per-stage profile: the same calls as RenderFrame's view loop, timed.
  enum { kScene, kPeople, kProj, kDepth, kColour, kTruth, kSoloReset, kSoloRaster, kStages };
  static const char* kNames[kStages] = {"reset + rasterise static mesh", "rasterise people",
                                        "projector render (shadows)", "SimulateDepth", "SimulateColour",
                                        "ComputeViewTruth (all people)", "  of which solo Reset (per person)",
                                        "  of which solo rasterise"};
  double stage[kStages] = {};
  int prof_views = 0;
  for (int k = 0; k < frames; ++k) {
    const int i = (k * stride) % static_cast<int>(plan.frames.size());
    RenderFrame(o, plan, i, &fr);  // people, mesh, labels
    RenderBuffers render, proj, scratch;
    for (size_t c = 0; c < plan.rig.cameras.size(); ++c, ++prof_views) {
      const PinholeView view = PinholeView::FromCalibration(plan.rig.cameras[c]);
      auto t = clock::now();
      auto lap = [&](int s) {
        const auto now = clock::now();
        stage[s] += secs(t, now);
        t = now;
      };
      render.Reset(view.width, view.height, true);
      Rasterize(plan.static_mesh, view, &render);
      lap(kScene);
      Rasterize(fr.mesh, view, &render);
      lap(kPeople);
      if (o.sensor.projector_shadows) {
        const PinholeView pv = view.Shifted(Eigen::Vector3f(static_cast<float>(o.sensor.baseline_m), 0, 0));
        proj.Reset(view.width, view.height, false);
        Rasterize(plan.static_mesh, pv, &proj);
        Rasterize(fr.mesh, pv, &proj);
      }
      lap(kProj);
      cv::Mat depth = SimulateDepth(render, proj, view, fr.labels, o.sensor, 1);
      lap(kDepth);
      cv::Mat colour = SimulateColour(render, o.sensor, 1);
      lap(kColour);
      auto truth = ComputeViewTruth(fr.mesh, fr.labels, fr.people, view, render, o.min_visible_pixels, &scratch,
                                    ro.full_image_truth);
      lap(kTruth);
      for (const PlacedPerson& p : fr.people) {
        scratch.Reset(view.width, view.height, false);
        lap(kSoloReset);
        Rasterize(fr.mesh, view, &scratch, p.tri_first, p.tri_last);
        lap(kSoloRaster);
      }
    }
  }

  std::printf("synth_benchmark: %s, %d frames, %dx%d, one thread, %.1f people/frame%s\n", config.c_str(), frames,
              o.cameras.width, o.cameras.height, double(people) / frames,
              ro.full_image_truth ? ", reference (full-image) truth" : "");
  std::printf("| measure                                      | value     |\n");
  std::printf("|----------------------------------------------|-----------|\n");
  std::printf("| view-frames/s, render + sensor + GT          | %9.1f |\n", view_frames / render_s);
  std::printf("| view-frames/s, incl. JPEG + PNG encoding     | %9.1f |\n", view_frames / (render_s + encode_s));
  std::printf("| ms per view-frame, render + sensor + GT      | %9.2f |\n", 1e3 * render_s / view_frames);
  std::printf("| ms per view-frame, encoding                  | %9.2f |\n", 1e3 * encode_s / view_frames);
  std::printf("| bytes per view-frame, colour JPEG            | %9lld |\n", (long long)(jpg_bytes / view_frames));
  std::printf("| bytes per view-frame, depth PNG              | %9lld |\n", (long long)(png_bytes / view_frames));
  std::printf("| bytes per view-frame, total                  | %9lld |\n",
              (long long)((jpg_bytes + png_bytes) / view_frames));
  std::printf("\nprofile, ms per view-frame (separate pass, %d view-frames):\n", prof_views);
  for (int s = 0; s < kStages; ++s) std::printf("| %-44s | %9.2f |\n", kNames[s], 1e3 * stage[s] / prof_views);
  std::printf("\noutput digest (colour, depth, buffers, truth): %016llx\n", (unsigned long long)digest.h);
  return 0;
}
