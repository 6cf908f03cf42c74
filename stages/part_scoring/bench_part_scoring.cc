// orpose_bench_part_scoring: part scoring time per view-frame on a 640x480
// pyramid (6-pixel cells, down to 5 cells) with I-HOG+HDD-sized cells
// (32 + 120 = 152 values), 10 joints x 6 mixtures of 5x5-cell templates:
// the GEMM scorer against the FFT scorer (template_scorer.h, fft_scorer.h)
// in the same run, at 10 levels per octave (the features stage's default)
// and 5, for each thread count; the FFT's largest difference to the GEMM
// relative to the level's largest |score|; optionally the direct
// correlation (level 0 only, then scaled by the pyramid's cell count, since
// it takes minutes).
//
// usage: orpose_bench_part_scoring [--threads N[,N...]] [--dims D] [--plane P] [--reps R] [--naive]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "stages/part_scoring/bin_product.h"
#include "stages/part_scoring/fft_scorer.h"
#include "stages/part_scoring/template_scorer.h"
#include "stages/pose3dps/synthetic_model.h"

namespace {

using namespace orpose;

FeaturePyramid Pyramid(const Pose3dpsModel& model, int dims, int per_octave, int64_t* cells) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u01(0, 0.4f);
  FeaturePyramid pyr;
  pyr.descriptors = model.descriptors;
  pyr.feature_dims = dims;
  *cells = 0;
  for (int l = 0;; ++l) {
    const double scale = std::pow(2.0, -double(l) / per_octave);
    const int rows = static_cast<int>(480 * scale / 6), cols = static_cast<int>(640 * scale / 6);
    if (rows < 5 || cols < 5) break;
    FeatureLevel lv = MakeFeatureLevel(rows, cols, dims, scale);
    float* f = reinterpret_cast<float*>(lv.cells.data);
    for (size_t i = 0; i < lv.cells.total(); ++i) f[i] = u01(rng);
    pyr.levels.push_back(lv);
    *cells += rows * cols;
  }
  return pyr;
}

double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Best of `reps` (after a warm-up), wall ms; *cpu: the process CPU time of
// that run (all threads; on a shared machine the less disturbed number).
template <class Fn>
double BestMs(int reps, Fn fn, double* cpu) {
  fn();
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuMs();
    fn();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms < best) best = ms, *cpu = CpuMs() - c0;
  }
  return best;
}

// The FFT scorer's per-bin product (bin_product.h), each kernel this CPU
// runs on one batch: 32 planes x 2 D x 2 T for every bin of a plane x plane
// r2c transform, Eigen the baseline.
void BenchBinProducts(int plane, int dims, int maps, int reps) {
  const int P = 32, K = 2 * dims, N = 2 * maps, bins = plane * (plane / 2 + 1);
  std::mt19937 rng(2);
  std::normal_distribution<float> g(0, 1);
  std::vector<float> F(size_t(bins) * P * K), W(size_t(bins) * K * N), S(size_t(bins) * P * N);
  for (float& x : F) x = g(rng);
  for (float& x : W) x = g(rng);
  std::printf("\nper-bin product, one batch (%d planes x %d x %d, %d bins), 1 thread\n", P, K, N, bins);
  std::printf("%-8s %10s %10s %8s\n", "kernel", "ms/batch", "GMAC/s", "speedup");
  double eigen = 0;
  std::vector<std::string> isas = BinProductIsas();
  std::reverse(isas.begin(), isas.end());  // eigen (the baseline) first
  for (const std::string& isa : isas) {
    SetBinProductIsa(isa);
    double cpu = 0;
    const double ms = BestMs(reps, [&] {
      for (int b = 0; b < bins; ++b)
        BinProduct(F.data() + size_t(b) * P * K, W.data() + size_t(b) * K * N, S.data() + size_t(b) * P * N, P, K, N);
    }, &cpu);
    if (isa == "eigen") eigen = ms;
    std::printf("%-8s %10.1f %10.1f %8.2f\n", isa.c_str(), ms, double(bins) * P * K * N / 1e6 / ms, eigen / ms);
  }
  SetBinProductIsa("");
}

// max |a - b| / max |b| over the levels (the worst level).
double RelDiff(const ScoreMaps& a, const ScoreMaps& b) {
  double worst = 0;
  for (size_t l = 0; l < b.levels.size(); ++l) {
    double diff = 0, mag = 0;
    for (size_t m = 0; m < b.levels[l].maps.size(); ++m) {
      diff = std::max(diff, cv::norm(a.levels[l].maps[m], b.levels[l].maps[m], cv::NORM_INF));
      mag = std::max(mag, cv::norm(b.levels[l].maps[m], cv::NORM_INF));
    }
    worst = std::max(worst, diff / std::max(mag, 1e-30));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> threads = {1, 2};
  int dims = 152, plane = 0, reps = 3;
  bool naive = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads.clear();
      std::stringstream ss(argv[++i]);
      for (std::string t; std::getline(ss, t, ',');) threads.push_back(std::max(1, std::atoi(t.c_str())));
    } else if (!std::strcmp(argv[i], "--dims") && i + 1 < argc) {
      dims = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--plane") && i + 1 < argc) {
      plane = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--naive")) {
      naive = true;
    } else {
      std::fprintf(stderr, "usage: %s [--threads N[,N...]] [--dims D] [--plane P] [--reps R] [--naive]\n", argv[0]);
      return 2;
    }
  }
  SyntheticModelSpec spec;
  spec.feature_dims = dims;
  const Pose3dpsModel model = MakeSyntheticModel(spec);
  const TemplateScorer gemm(model, ScoringMethod::kGemm);
  const auto t0 = std::chrono::steady_clock::now();
  const TemplateScorer fft(model, ScoringMethod::kFft, plane);
  const double setup = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  int maps = 0;
  for (const PartModel& p : model.parts) maps += p.num_mixtures();
  std::printf("640x480, D = %d, %d templates 5x5; FFT plane %dx%d, template spectra %.0f MB, %.0f ms to compute\n",
              dims, maps, fft.fft()->plane(), fft.fft()->plane(),
              fft.fft()->spectra_bytes() / 1e6, setup);
  std::printf("%-11s %6s %7s %7s %-6s %8s %14s %8s %10s %10s\n", "levels", "cells", "planes", "threads", "scorer",
              "speedup", "ms/view-frame", "cpu ms", "GFLOP/s*", "rel.diff");
  for (int per_octave : {10, 5}) {
    int64_t cells = 0;
    const FeaturePyramid pyr = Pyramid(model, dims, per_octave, &cells);
    std::vector<int> all(pyr.levels.size());
    for (size_t l = 0; l < all.size(); ++l) all[l] = static_cast<int>(l);
    const int planes = fft.fft()->PlaneCount(pyr, all);
    // GFLOP/s*: the GEMM's flops (direct correlation) over the time, for both.
    const double gflop = 2.0 * cells * 25 * dims * maps / 1e9;
    const double diff = RelDiff(fft.Score(pyr, 1), gemm.Score(pyr, 1));
    char lv[32];
    std::snprintf(lv, sizeof lv, "%zu (%d/oct)", pyr.levels.size(), per_octave);
    // The cost model that picks FFT or GEMM for a level's eval rectangles
    // (template_scorer.h): predicted against measured, single thread.
    double fft_cost = 0, gemm_macs = 0;
    for (const FeatureLevel& l : pyr.levels) {
      fft_cost += fft.fft()->Cost(l.rows(), l.cols());
      gemm_macs += double(l.rows()) * (l.cols() + 4) * 25 * dims * maps;
    }
    double measured = 0;
    for (int th : threads) {
      double gc = 0, fc = 0;
      const double g = BestMs(reps, [&] { gemm.Score(pyr, th); }, &gc);
      const double f = BestMs(reps, [&] { fft.Score(pyr, th); }, &fc);
      std::printf("%-11s %6lld %7d %7d %-6s %8s %14.1f %8.0f %10.1f %10s\n", lv, static_cast<long long>(cells), planes,
                  th, "gemm", "1.00", g, gc, gflop / (g / 1000), "");
      char sp[16], rd[16];
      std::snprintf(sp, sizeof sp, "%.2f", g / f);
      std::snprintf(rd, sizeof rd, "%.1e", diff);
      std::printf("%-11s %6lld %7d %7d %-6s %8s %14.1f %8.0f %10.1f %10s\n", lv, static_cast<long long>(cells), planes,
                  th, "fft", sp, f, fc, gflop / (f / 1000), rd);
      std::fflush(stdout);
      if (th == 1) measured = f / g;
    }
    if (measured > 0)
      std::printf("%-11s cost model fft/gemm: predicted %.2f, measured %.2f (1 thread)\n", lv, fft_cost / gemm_macs,
                  measured);
    if (naive && per_octave == 10) {
      FeaturePyramid level0 = pyr;
      level0.levels.resize(1);
      const auto n_t0 = std::chrono::steady_clock::now();
      ScoreNaive(model, level0);
      const double n0 = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - n_t0).count();
      const double n = n0 * cells / (pyr.levels[0].rows() * pyr.levels[0].cols());
      std::printf("%-11s %6lld %7s %7d %-6s %8s %14.1f %8s %10.1f %10s\n", lv, static_cast<long long>(cells), "", 1,
                  "direct", "", n, "", gflop / (n / 1000), "(extrap.)");
    }
  }
  BenchBinProducts(fft.fft()->plane(), dims, maps, reps);
  return 0;
}
