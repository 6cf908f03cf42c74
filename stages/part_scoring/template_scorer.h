// Part scoring (MISSION.md stage 3): every linear template w_i^{t_i} of the
// model correlated with every pyramid level, the appearance term of eq. 5.2:
//
//   score_{i,k}(r, c) = sum_{dr, dc, d} w_{i,k}[dr][dc][d] * F(r - fr/2 + dr, c - fc/2 + dc, d)
//
// (the template centred on the cell, integer division; features outside
// the level are zero). The mixture bias is not included (score_maps.h).
//
// Fast path: one GEMM per template offset. With the level zero-padded to
// Hp x Wp cells (Wp = W + fc - 1) and stored row-major as (Hp*Wp) x D, the
// features under offset (dr, dc) for all output cells (r, c'), c' in [0, Wp),
// are the contiguous block of H*Wp rows starting at row dr*Wp + dc, so
//   Out[(H*Wp) x T] += Fpad[block] (H*Wp x D) * W_{dr,dc} (D x T)
// for all T templates of one size at once (Eigen GEMM; the columns c' >= W
// are discarded). No im2col copy: fr*fc GEMMs over a view of the padded level.
// Levels run in parallel; each level's result does not depend on threads.
//
// FFT path (method kFft, fft_scorer.h): FFLD's frequency-domain correlation,
// the same scores up to float rounding (about 1e-6 of the map's magnitude)
// at about a fifth of the GEMMs' time on the bench (bench_part_scoring.cc:
// a 5 x 5 template costs 25 D multiply-adds per cell in the GEMMs, about
// 4 D per frequency bin, about 0.8 bins per cell, plus the FFTs). The
// template spectra are computed once per model and plane size and shared
// by every scorer of that model in the process (template_scorer.cc).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stages/part_scoring/feature_pyramid.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {


// How TemplateScorer correlates (part_scoring option `method`).
enum class ScoringMethod { kGemm, kFft };
const char* ScoringMethodName(ScoringMethod method);                // "gemm", "fft"
bool ParseScoringMethod(const std::string& name, ScoringMethod* method);
// The faster on the bench (bench_part_scoring.cc), used wherever nothing
// else is asked for: the part_scoring stage's default, training's held-out
// and mining detection (stages/train/mining.cc).
inline constexpr ScoringMethod kDefaultScoringMethod = ScoringMethod::kFft;

class FftCorrelator;

class TemplateScorer {
 public:
  // `fft_plane`: the FFT plane side (fft_scorer.h), 0 = its default; the
  // bench and the tests vary it, it changes results only by rounding.
  explicit TemplateScorer(const Pose3dpsModel& model, ScoringMethod method = kDefaultScoringMethod,
                          int fft_plane = 0);
  ~TemplateScorer();
  ScoringMethod method() const { return method_; }
  const FftCorrelator* fft() const { return fft_.get(); }  // null for kGemm
  // The pyramid must match the model (CheckFeatureContract, model_io.h).
  // `rects` (optional, one list per level, disjoint): score only the cells
  // of those rectangles, each as without the list up to float rounding;
  // every other cell is -inf, "not evaluated". A rectangle is scored as a
  // level of its own: the cells it reads (the rectangle grown by the
  // template support, zero outside the level) copied into a padded block,
  // then the GEMMs above over that block (Eigen sums a different-sized
  // block in another order: hence the rounding; the whole level as one
  // rectangle is exactly the GEMM without the list). For a depth-guided
  // pyramid, whose features exist only around its eval cells
  // (stages/part_scoring/eval_mask.h, ScoreEvaluated).
  // kFft with `rects`: per level, whichever is cheaper by the cost models
  // (FftCorrelator::Cost against GemmCost below) — the FFT of the tiles
  // that cover the rectangles (fft_scorer.h), cells outside the rectangles
  // then set to -inf, or the rectangles' GEMMs. Sparse masks (a few small
  // rectangles) go to the GEMMs, whose cost follows the rectangles' area;
  // dense ones to the FFT, whose cost follows the tiles they touch. The
  // choice depends only on the level's size and rectangles, never on the
  // thread count.
  ScoreMaps Score(const FeaturePyramid& pyramid, int threads = 1,
                  const std::vector<std::vector<CellRect>>* rects = nullptr) const;
  // Whether Score correlates `level` in the frequency domain given its
  // rectangles (null: the whole level), the choice above.
  bool ScoresByFft(const FeatureLevel& level, const std::vector<CellRect>* rects) const;

 private:
  struct Group {  // the templates of one filter size
    int rows = 0, cols = 0;
    std::vector<int> map_index;      // ScoreMaps::Index of each template
    std::vector<float> weights;      // [(dr*cols + dc) * D * T + d * T + t]: D x T row-major per offset
  };
  ScoreLevel ScoreLevelFast(const FeatureLevel& level, const std::vector<CellRect>* rects) const;
  // Real multiply-adds of ScoreLevelFast over `rects` (the padded blocks' rows).
  double GemmCost(const std::vector<CellRect>& rects) const;

  ScoreMaps layout_;  // joints, mixtures, cell size, hash (no levels)
  int dims_ = 0;
  std::vector<Group> groups_;
  ScoringMethod method_ = kDefaultScoringMethod;
  std::shared_ptr<const FftCorrelator> fft_;  // kFft: the template spectra (shared by copies)
};

// Direct 5-loop correlation in double, for the tests.
ScoreMaps ScoreNaive(const Pose3dpsModel& model, const FeaturePyramid& pyramid);

}  // namespace orpose
