// orpose_bench_detect: the whole per-view detection of issue #5's target —
// features + part scoring + psi3D^4 inference + NMS — on rendered ceiling-
// camera frames (the sv-ct preset's geometry, thesis App. A.2) with a real
// model, one row per configuration, one thread:
//
//   GEMM scorer, full pyramid (the implementation before FFT scoring: the
//     baseline), FFT scorer full pyramid, FFT scorer depth-guided pyramid
//     (the features stage's default guide [1.4, 2.0] m, margin 2; [1.7, 1.7]
//     m, margin 1; and [1.7, 1.7] m, margin 0: the scale training took every
//     positive at, a 1.7 m reference person model_height_px tall
//     (training_data.h), what configs/demo.yaml runs), at 5 and 10 levels
//     per octave.
//
// Detection runs exactly as the held-out evaluation and the pipeline do it
// (stages/train/mining.h DetectFrame: the same steps, in memory, no EXR).
// Times are the mean over the frames (after one untimed warm-up detection
// per configuration; per frame the least of --repeat runs) of each step's process CPU seconds
// (one thread: CPU = wall on an idle machine, steadier on a shared one) and
// the wall total; "states" are the 3DPS states with a score (summed over
// levels) and "M evals" the window scan's (cell, mixture) evaluations in
// millions (InferStats). The thesis's MATLAB implementation took 12 s per
// view-frame on 6 cores (§5.3.4); the target of issue #5 is 150 ms on one.
//
//   orpose_bench_detect [--model M] [--dataset ROOT --recording R] [--frames N]
//                       [--lpo 5|10] [--only SUBSTRING-OF-A-ROW-LABEL] (for profiling one row)
//                       [--repeat R] (per frame and step the least of R runs; default 3)
//                       [--isa avx512|avx2|sse2|eigen|generic] (the FFT's per-bin product and the
//                         window scan run this kernel where they have it; default the best)
//
// Without --dataset it renders a small sv-ct-like recording (configs/synth/
// sv-ct.yaml's camera, 1-4 people) into a temporary folder.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "datasets/generator.h"
#include "datasets/synth_config.h"
#include "stages/part_scoring/bin_product.h"
#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/window_messages.h"
#include "stages/train/mining.h"
#include "stages/train/training_data.h"

namespace {

namespace fs = std::filesystem;
using namespace orpose;
using namespace orpose::train;

struct Config {
  const char* label;
  ScoringMethod method;
  const char* pyramid;
  std::vector<double> heights;
  int margin;
};

bool RenderDataset(const std::string& dir, std::string* root) {
  synth::SynthOptions o;
  Status st = synth::LoadSynthConfig(std::string(ORPOSE_SOURCE_DIR) + "/configs/synth/sv-ct.yaml", &o);
  if (!st.ok()) return std::fprintf(stderr, "%s\n", st.message().c_str()), false;
  o.timeline.groups = 1;
  o.timeline.annotated_frames = 12;
  o.timeline.negative_frames = 0;
  o.people.min_people = 1;
  o.people.max_people = 4;
  o.preview.frames = 0;
  synth::GenerateSummary summary;
  st = synth::GenerateDataset(o, dir, &summary);
  if (!st.ok()) return std::fprintf(stderr, "%s\n", st.message().c_str()), false;
  *root = dir;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path = std::string(ORPOSE_SOURCE_DIR) + "/models/sv-ct-ihog-hdd-psi3d4.json";
  std::string root, recording = "day1";
  int max_frames = 6, only_lpo = 0, repeat = 3;
  std::string only, isa;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--model")) model_path = argv[i + 1];
    if (!std::strcmp(argv[i], "--dataset")) root = argv[i + 1];
    if (!std::strcmp(argv[i], "--recording")) recording = argv[i + 1];
    if (!std::strcmp(argv[i], "--frames")) max_frames = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--lpo")) only_lpo = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--only")) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--isa")) isa = argv[i + 1];
  }
  // A forced kernel: each of the two applies it if it has it; a name
  // neither runs here is an error.
  std::string window_isa;
  if (!isa.empty()) {
    const std::vector<std::string> bin = BinProductIsas(), window = WindowKernelIsas();
    const bool for_bin = std::find(bin.begin(), bin.end(), isa) != bin.end();
    const bool for_window = std::find(window.begin(), window.end(), isa) != window.end();
    if (!for_bin && !for_window) {
      std::fprintf(stderr, "--isa %s: not a kernel this CPU runs (per-bin product:", isa.c_str());
      for (const auto& k : bin) std::fprintf(stderr, " %s", k.c_str());
      std::fprintf(stderr, "; window scan:");
      for (const auto& k : window) std::fprintf(stderr, " %s", k.c_str());
      std::fprintf(stderr, ")\n");
      return 2;
    }
    if (for_bin) SetBinProductIsa(isa);
    if (for_window) window_isa = isa;
  }
  Pose3dpsModel model;
  if (Status st = ReadModelJson(model_path, &model); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  if (root.empty()) {
    const std::string dir = (fs::temp_directory_path() / "orpose_bench_detect").string();
    fs::remove_all(dir);
    std::fprintf(stderr, "rendering an sv-ct-like recording into %s ...\n", dir.c_str());
    if (!RenderDataset(dir, &root)) return 1;
  }
  DatasetOptions d;
  d.root = root;
  std::unique_ptr<Dataset> data;
  if (Status st = Dataset::Open(d, &data, {recording}); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::vector<LoadedFrame> frames;
  for (const FrameEntry& e : data->frames()) {
    if (e.poses.empty() || static_cast<int>(frames.size()) >= max_frames) continue;
    LoadedFrame f;
    if (LoadFrame(*data, e, false, &f).ok()) frames.push_back(std::move(f));
  }
  if (frames.empty()) {
    std::fprintf(stderr, "%s: no frame with people in %s\n", root.c_str(), recording.c_str());
    return 1;
  }
  // The guide needs the person height the templates match; a model that
  // does not record it was trained at the training config's default (200).
  const double model_height = model.model_height_px > 0 ? model.model_height_px : 200;

  const std::vector<Config> configs = {
      {"GEMM, full (baseline)", ScoringMethod::kGemm, "full", {1.4, 2.0}, 2},
      {"FFT, full", ScoringMethod::kFft, "full", {1.4, 2.0}, 2},
      {"FFT, guided [1.4, 2.0] m, margin 2", ScoringMethod::kFft, "depth_guided", {1.4, 2.0}, 2},
      {"FFT, guided [1.7, 1.7] m, margin 1", ScoringMethod::kFft, "depth_guided", {1.7, 1.7}, 1},
      {"FFT, guided [1.7, 1.7] m, margin 0", ScoringMethod::kFft, "depth_guided", {1.7, 1.7}, 0},
  };
  std::printf("model %s (%s, %d joints x %d mixtures, %d dims), %zu rendered %dx%d frames of %s/%s, 1 thread\n",
              fs::path(model_path).filename().c_str(), PairwiseTypeName(model.pairwise), model.num_parts(),
              model.parts[0].num_mixtures(), model.feature_dims, frames.size(), frames[0].bgr.cols,
              frames[0].bgr.rows, fs::path(root).filename().c_str(), recording.c_str());
  std::printf("kernels: per-bin product %s, window scan %s\n", BinProductIsa(),
              window_isa.empty() ? WindowKernelIsa() : window_isa.c_str());
  std::printf("CPU ms per view-frame (mean over the frames of the least of %d runs); thesis (MATLAB, 6 cores): 12000 ms; target 150 ms\n\n", repeat);
  std::printf("| %-36s | lpo | %8s | %8s | %8s | %8s | %8s | %6s | %7s | %8s |\n", "scorer, pyramid", "features",
              "scoring", "3DPS+NMS", "total", "wall", "cands", "states", "M evals");
  std::printf("|%s|-----|----------|----------|----------|----------|----------|--------|---------|----------|\n",
              std::string(38, '-').c_str());
  for (int lpo : {5, 10}) {
    if (only_lpo && lpo != only_lpo) continue;
    for (const Config& c : configs) {
      if (!only.empty() && std::string(c.label).find(only) == std::string::npos) continue;
      features::FeatureOptions fo;
      fo.descriptors = model.descriptors;
      fo.cell_size = model.cell_size;
      fo.levels_per_octave = lpo;
      fo.pyramid = c.pyramid;
      fo.person_height_m = c.heights;
      fo.margin_levels = c.margin;
      fo.model_height_px = model_height;
      InferOptions infer;
      infer.detection.threshold = 0;
      infer.window_isa = window_isa;
      double f_s = 0, s_s = 0, p_s = 0, wall = 0;
      size_t cands = 0;
      double used_states = 0, evals = 0;  // 3DPS work: states with a score, (cell, mixture) evaluations
      // Built once per configuration, as the part_scoring stage builds one
      // per shard. One untimed detection first: the FFT scorer's template
      // spectra are computed once per model (then shared,
      // template_scorer.cc), as a pipeline run pays them once per process.
      const TemplateScorer scorer(model, c.method);
      {
        std::vector<SkeletonCandidate> warm;
        if (Status st = DetectFrame(scorer, model, frames[0], fo, infer, &warm); !st.ok()) {
          std::fprintf(stderr, "%s\n", st.message().c_str());
          return 1;
        }
      }
      // Per frame and step, the least CPU time of `repeat` detections (the
      // shared machine's noise only ever adds time).
      for (const LoadedFrame& frame : frames) {
        double fb = 1e30, sb = 1e30, pb = 1e30, wb = 1e30;
        for (int rep = 0; rep < repeat; ++rep) {
          std::vector<SkeletonCandidate> found;
          DetectStats stats;
          const auto t0 = std::chrono::steady_clock::now();
          if (Status st = DetectFrame(scorer, model, frame, fo, infer, &found, &stats); !st.ok()) {
            std::fprintf(stderr, "%s\n", st.message().c_str());
            return 1;
          }
          wb = std::min(wb, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          fb = std::min(fb, stats.features_cpu_s), sb = std::min(sb, stats.scoring_cpu_s);
          pb = std::min(pb, stats.pose3dps_cpu_s);
          if (rep == 0) {
            cands += found.size();
            used_states += double(stats.infer.states - stats.infer.invalid_states - stats.infer.gated_states);
            evals += double(stats.infer.scan.cells);
          }
        }
        f_s += fb, s_s += sb, p_s += pb, wall += wb;
      }
      const double n = static_cast<double>(frames.size());
      std::printf("| %-36s | %3d | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %6.1f | %7.0f | %8.1f |\n", c.label, lpo,
                  1e3 * f_s / n, 1e3 * s_s / n, 1e3 * p_s / n, 1e3 * (f_s + s_s + p_s) / n, 1e3 * wall / n,
                  cands / n, used_states / n, evals / n / 1e6);
      std::fflush(stdout);
    }
  }
  return 0;
}
