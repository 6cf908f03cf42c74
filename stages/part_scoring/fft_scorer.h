// The FFT correlator behind TemplateScorer's `fft` method (template_scorer.h):
// FFLD, C. Dubout and F. Fleuret, "Exact Acceleration of Linear Object
// Detectors", ECCV 2012, in single precision with FFTW3.
//
// Correlation theorem. On an N x M plane taken as a torus, the circular
// cross-correlation of a real template w' with a real image I is
//   C(y, x) = sum_{u,v} w'(u, v) I(y + u, x + v)   <=>   C^(k) = conj(W'^(k)) I^(k),
// so with the template embedded centred (w'((dr - fr/2) mod N, (dc - fc/2) mod M)
// = w[dr][dc]) C at an image cell is eq. 5.2's score of that cell, provided
// everything the template reads around it is the level's (or the level's
// zero outside). Summed over the D feature planes, per frequency bin k the
// scores of all planes p and templates t are one complex matrix product
//   S_k (P x T) = F_k (P x D) * conj(W_k) (D x T)        (FFLD's eq. 6)
// computed as one real matrix product (bin_product.h) on interleaved complex rows: row p is
// (Re F_p,0, Im F_p,0, Re F_p,1, ...), the right-hand side has the 2 x 2
// block [[Re W, Im W], [-Im W, Re W]] (W conj'ed) at (d, t), so the product's
// row p is (Re S_p,0, Im S_p,0, ...): 4 P D T real multiply-adds, as many as
// the complex product, at the GEMM kernels' rate. One bin at a time: the bin
// loop is FFLD's cache blocking over frequencies (a bin's F_k, W_k and S_k
// stay in cache; every template spectrum is read once per batch of planes,
// not once per plane). Against the GEMM scorer's 25 D T multiply-adds per
// cell for 5 x 5 templates: 4 D T per bin, about 0.53 bins per plane cell
// (n (m/2 + 1) / (n m)) and 1.5 plane cells per level cell (tiling, support).
//
// Patchwork (FFLD §3.2). The template spectra are precomputed once per model,
// so every plane has one size N x M (`plane`, 32 x 32 by default: the
// spectra of 60 templates x 152 dims then take 80 MB — a 64 x 64 plane would
// waste less on the support but take 310 MB — and a 5 x 5 template wastes 4
// of every 32 rows and columns). Each level is cut into
// tiles of at most (N - hr) x (M - hc) output cells (hr, hc: the largest
// template support minus one); a tile's input region, grown by the template
// support and zero outside the level, is a box that a shelf packer
// (first fit, tallest boxes first) places in the planes. A box holds all its
// cells read, so boxes need no margin between them and a tile's scores do
// not depend on where it lies, up to float rounding.
//
// Eval rectangles (a depth-guided pyramid, eval_mask.h). The tiles then
// cover only the rectangles' cells: the level is cut into bands of at most
// N - hr rows from the first row holding a rectangle cell, each band into
// column chunks of at most M - hc over the band's columns that hold one,
// and each chunk is shrunk to the rows and columns of its rectangle cells
// (chunks with none are dropped). Without rectangles (or with the whole
// level as one) these are the plain tiles above, so the FFT's work follows
// the mask's extent, not the level's: the guided pyramid's bands of
// plausible depth, from a ceiling camera often a third of a level.
//
// Per batch of planes: D forward real FFTs per plane, one GEMM per bin,
// num_maps inverse FFTs per plane, the tiles' cells copied out. FFTW plans
// use FFTW_ESTIMATE (no measurement: the same plan, hence the same
// results, in every run); all buffers come from fftwf_malloc, so each
// execution has the plan's alignment. Work is split over planes and over
// bins; each output value is computed the same way whatever the split, so
// results do not depend on the thread count.
#pragma once

#include <memory>
#include <vector>

#include "stages/part_scoring/feature_pyramid.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose {

struct FftTemplate {
  int rows = 0, cols = 0;          // cells
  int map_index = 0;               // ScoreMaps::Index of its map
  const float* weights = nullptr;  // rows x cols x dims, row-major (MixtureModel::filter)
};

class FftCorrelator {
 public:
  // One template per map (map_index 0 .. num_maps - 1, each once); `plane`:
  // the side of the square FFT planes, 0 for the default (32, doubled while
  // the template support would take more than half of it).
  FftCorrelator(const std::vector<FftTemplate>& templates, int dims, int plane = 0);
  ~FftCorrelator();
  FftCorrelator(const FftCorrelator&) = delete;
  FftCorrelator& operator=(const FftCorrelator&) = delete;

  // Scores the levels `levels` (indices into pyramid.levels) into
  // (*out)[l].maps, which the caller has allocated (num_maps CV_32FC1 maps
  // of the level's size each). `rects` (optional, indexed like
  // pyramid.levels): only the tiles that hold a cell of level l's
  // rectangles are correlated (below); every cell of those rectangles is
  // written, cells outside them may be left as they were. Null: every cell.
  void Score(const FeaturePyramid& pyramid, const std::vector<int>& levels, int threads, std::vector<ScoreLevel>* out,
             const std::vector<std::vector<CellRect>>* rects = nullptr) const;

  // The estimated cost of scoring a rows x cols level (`rects`: only the
  // tiles around them; null: the whole level), in real multiply-adds of the
  // GEMM scorer (calibrated against it on the bench, see the .cc):
  // TemplateScorer compares it with the GEMM's count for a level's eval
  // rectangles.
  double Cost(int rows, int cols, const std::vector<CellRect>* rects = nullptr) const;

  int plane() const { return n_; }
  size_t spectra_bytes() const { return spectra_.size() * sizeof(float); }  // the template spectra's memory
  // The number of planes the levels' tiles take (for the bench's table).
  int PlaneCount(const FeaturePyramid& pyramid, const std::vector<int>& levels,
                 const std::vector<std::vector<CellRect>>* rects = nullptr) const;

 private:
  struct Box {
    int level = 0, r0 = 0, c0 = 0, h = 0, w = 0;  // the tile's output cells
    int plane = 0, y = 0, x = 0;                  // where its input region lies
  };
  struct Plans;
  // The tiles of one rows x cols level (see the .cc), appended to `boxes`.
  void Tile(int level, int rows, int cols, const std::vector<CellRect>* rects, std::vector<Box>* boxes) const;
  std::vector<Box> Pack(const FeaturePyramid& pyramid, const std::vector<int>& levels,
                        const std::vector<std::vector<CellRect>>* rects, int* planes) const;

  int n_ = 0, m_ = 0, bins_ = 0;         // plane rows, columns; r2c bins n x (m/2 + 1)
  int dims_ = 0, maps_ = 0;
  int top_ = 0, bottom_ = 0, left_ = 0, right_ = 0;  // the support around a cell, over all templates
  std::vector<float> spectra_;           // per bin: [Re W, Im W; -Im W, Re W] (2D x 2T, row-major) / (n m)
  std::unique_ptr<Plans> plans_;
};

}  // namespace orpose
