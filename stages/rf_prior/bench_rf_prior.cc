// Benchmark of the RF prior (stage rf_prior, §6.2.3): milliseconds per
// multi-view frame (3 views x 10 candidates each, the seq preset's typical
// count) for the features and every auto-context depth, as the stage runs
// them (one PredictLayers call per view-frame). Prints a table.
//
//   orpose_bench_rf_prior [MODEL] [--views N] [--candidates K] [--frames F]
// Without MODEL a model of 100 trees of depth 10 and 4 layers is trained on
// 4000 constructed skeletons first (constructed_skeletons.h).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "stages/rf_prior/constructed_skeletons.h"
#include "stages/rf_prior/prior_forest.h"
#include "stages/rf_prior/prior_model.h"

using namespace orpose;
using namespace orpose::rfprior;

volatile double g_sink = 0;  // keeps the timed work from being optimised away

int main(int argc, char** argv) {
  std::string model_path;
  int views = 3, candidates = 10, frames = 200;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--views" && i + 1 < argc) views = std::atoi(argv[++i]);
    else if (a == "--candidates" && i + 1 < argc) candidates = std::atoi(argv[++i]);
    else if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
    else model_path = a;
  }
  PriorModel model;
  if (!model_path.empty()) {
    Status st = ReadPriorModel(model_path, &model);
    if (!st.ok()) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      return 1;
    }
  } else {
    PriorTrainingData data;
    int block = 0;
    for (const ConstructedSample& c : ConstructedSkeletons(4000, 11)) AppendSample(c.skeleton, c.valid, block++, &data);
    const auto t0 = std::chrono::steady_clock::now();
    Status st = TrainAutoContext(data, model.forest, model.auto_context, &model.layers);
    if (!st.ok()) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      return 1;
    }
    std::printf("trained %d layers x %d trees (depth <= %d) on %d constructed skeletons in %.2f s\n",
                model.num_layers(), model.forest.trees, model.forest.max_depth, data.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const std::vector<ConstructedSample> samples = ConstructedSkeletons(views * candidates * 16, 99);
  std::vector<cv::Mat> view_frames;  // 16 distinct multi-view frames, cycled
  for (int f = 0; f < 16 * views; ++f) {
    cv::Mat base(candidates, kNumBaseFeatures, CV_32F);
    for (int c = 0; c < candidates; ++c) BaseFeatures(samples[f * candidates + c].skeleton, base.ptr<float>(c));
    view_frames.push_back(base);
  }
  std::printf("\n%d views x %d candidates per multi-view frame, %d frames per row\n", views, candidates, frames);
  std::printf("| layers used | ms / multi-view frame | us / candidate |\n|---|---|---|\n");
  {
    const auto t0 = std::chrono::steady_clock::now();
    float sink = 0;
    cv::Mat base(candidates, kNumBaseFeatures, CV_32F);
    for (int f = 0; f < frames; ++f) {
      for (int v = 0; v < views; ++v) {
        for (int c = 0; c < candidates; ++c) BaseFeatures(samples[((f * views + v) * candidates + c) % samples.size()].skeleton, base.ptr<float>(c));
        sink += base.at<float>(0, 0);
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    g_sink = sink;
    std::printf("| features only | %.4f | %.3f |\n", 1e3 * s / frames, 1e6 * s / (frames * views * candidates));
  }
  for (int L = 1; L <= model.num_layers(); ++L) {
    const std::vector<Forest> layers(model.layers.begin(), model.layers.begin() + L);
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      for (int v = 0; v < views; ++v) sink += PredictLayers(layers, view_frames[(f * views + v) % view_frames.size()])[0][L - 1];
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    g_sink = sink;
    std::printf("| %d | %.3f | %.2f |\n", L, 1e3 * s / frames, 1e6 * s / (frames * views * candidates));
  }
  return 0;
}
