#include "stages/part_scoring/fft_scorer.h"

#include <fftw3.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "io/status.h"
#include "stages/part_scoring/bin_product.h"
#include "stages/pose3dps/parallel.h"

namespace orpose {
namespace {

// FFTW's planner (plan creation and destruction) is not thread-safe, its
// execute functions are: scorers are built concurrently (training mines
// frames in parallel, each with its own scorer). Never destroyed: a
// correlator kept in a static cache is destroyed at exit, after function
// statics constructed later than it.
std::mutex& PlannerMutex() {
  static std::mutex* m = new std::mutex;
  return *m;
}

// Planes of a batch: the GEMM per bin is P x 2D by 2D x 2T, large enough
// for Eigen's kernels at 32 rows, while a batch's spectra (32 planes x 152
// values x 544 bins x 8 bytes: 21 MB) stay under glibc's largest mmap
// threshold (32 MB), so they come from the heap again on the next call
// rather than as fresh pages (page faults cost 10 % of a frame otherwise);
// the template spectra are read once per batch (three times a pyramid).
constexpr int kPlanesPerBatch = 32;

struct FloatBuffer {
  explicit FloatBuffer(size_t n) : p(static_cast<float*>(fftwf_malloc(sizeof(float) * std::max<size_t>(n, 1)))) {
    ORPOSE_CHECK(p != nullptr);
  }
  ~FloatBuffer() { fftwf_free(p); }
  FloatBuffer(const FloatBuffer&) = delete;
  FloatBuffer& operator=(const FloatBuffer&) = delete;
  float* p;
};

}  // namespace

struct FftCorrelator::Plans {
  fftwf_plan forward = nullptr;  // dims real n x m planes -> dims n x (m/2+1) spectra
  fftwf_plan inverse = nullptr;  // maps spectra -> maps real planes
};

FftCorrelator::FftCorrelator(const std::vector<FftTemplate>& templates, int dims, int plane)
    : dims_(dims), maps_(static_cast<int>(templates.size())), plans_(std::make_unique<Plans>()) {
  ORPOSE_CHECK(dims > 0 && maps_ > 0);
  std::vector<const FftTemplate*> by_map(maps_, nullptr);
  for (const FftTemplate& t : templates) {
    ORPOSE_CHECK(0 <= t.map_index && t.map_index < maps_ && !by_map[t.map_index]);
    ORPOSE_CHECK(t.rows > 0 && t.cols > 0 && t.weights);
    by_map[t.map_index] = &t;
    top_ = std::max(top_, t.rows / 2);
    bottom_ = std::max(bottom_, t.rows - 1 - t.rows / 2);
    left_ = std::max(left_, t.cols / 2);
    right_ = std::max(right_, t.cols - 1 - t.cols / 2);
  }
  const int support = std::max(top_ + bottom_, left_ + right_);
  if (plane <= 0) {
    plane = 32;
    while (plane - support < plane / 2) plane *= 2;
  }
  ORPOSE_CHECK(plane > support);
  n_ = m_ = plane;
  bins_ = n_ * (m_ / 2 + 1);
  const int nm = n_ * m_, D = dims_, T = maps_;
  {
    // Cell-major planes, as the levels store them: plane cell (y, x), value
    // d at [(y m + x) D + d]; spectra bin-major, bin b of value d at [b D + d]
    // (interleaved complex). So a box is filled with row copies, and a
    // bin's row of the GEMM is contiguous; FFTW loops over the D (or T)
    // transforms innermost, across which its codelets vectorise.
    FloatBuffer in(static_cast<size_t>(nm) * std::max(D, T)), out(static_cast<size_t>(2) * bins_ * std::max(D, T));
    const int size[2] = {n_, m_};
    std::lock_guard<std::mutex> lock(PlannerMutex());
    plans_->forward = fftwf_plan_many_dft_r2c(2, size, D, in.p, nullptr, D, 1,
                                              reinterpret_cast<fftwf_complex*>(out.p), nullptr, D, 1, FFTW_ESTIMATE);
    plans_->inverse = fftwf_plan_many_dft_c2r(2, size, T, reinterpret_cast<fftwf_complex*>(out.p), nullptr, T, 1,
                                              in.p, nullptr, T, 1, FFTW_ESTIMATE);
    ORPOSE_CHECK(plans_->forward && plans_->inverse);
  }
  // Template spectra: W = conj(FFT(w')) / (n m) (FFTW's transforms are
  // unnormalised; the inverse's factor n m is folded in here). Per bin, the
  // GEMM's right-hand side on interleaved complex rows and columns:
  //   rows 2d, 2d + 1 (Re F_d, Im F_d) x columns 2t, 2t + 1 (Re S_t, Im S_t)
  //   = [[Re W, Im W], [-Im W, Re W]]   (S = sum_d F_d W_d).
  std::vector<float> all(static_cast<size_t>(T) * bins_ * 2 * D);  // per template: bins x D complex
  FloatBuffer in(static_cast<size_t>(nm) * D), out(static_cast<size_t>(2) * bins_ * D);
  for (int t = 0; t < T; ++t) {
    const FftTemplate& tp = *by_map[t];
    std::fill(in.p, in.p + static_cast<size_t>(nm) * D, 0.f);
    for (int dr = 0; dr < tp.rows; ++dr) {
      const int y = ((dr - tp.rows / 2) % n_ + n_) % n_;
      for (int dc = 0; dc < tp.cols; ++dc) {
        const int x = ((dc - tp.cols / 2) % m_ + m_) % m_;
        std::memcpy(in.p + (static_cast<size_t>(y) * m_ + x) * D, tp.weights + (static_cast<size_t>(dr) * tp.cols + dc) * D,
                    sizeof(float) * D);
      }
    }
    fftwf_execute_dft_r2c(plans_->forward, in.p, reinterpret_cast<fftwf_complex*>(out.p));
    std::memcpy(all.data() + static_cast<size_t>(t) * bins_ * 2 * D, out.p, sizeof(float) * bins_ * 2 * D);
  }
  const float norm = 1.f / nm;
  spectra_.assign(static_cast<size_t>(bins_) * 4 * D * T, 0.f);
  // Bin by bin, template by template: each read is a contiguous row and
  // each write lands in the bin's block (146 KB at D = 152, T = 60), which
  // stays in cache.
  for (int b = 0; b < bins_; ++b) {
    float* s = spectra_.data() + static_cast<size_t>(b) * 4 * D * T;
    for (int t = 0; t < T; ++t) {
      const float* w = all.data() + (static_cast<size_t>(t) * bins_ + b) * 2 * D;
      for (int d = 0; d < D; ++d) {
        float* r0 = s + static_cast<size_t>(2 * d) * 2 * T + 2 * t;
        float* r1 = r0 + 2 * T;
        const float re = w[2 * d] * norm, im = -w[2 * d + 1] * norm;  // conj
        r0[0] = re, r0[1] = im;
        r1[0] = -im, r1[1] = re;
      }
    }
  }
}

FftCorrelator::~FftCorrelator() {
  std::lock_guard<std::mutex> lock(PlannerMutex());
  if (plans_->forward) fftwf_destroy_plan(plans_->forward);
  if (plans_->inverse) fftwf_destroy_plan(plans_->inverse);
}

void FftCorrelator::Tile(int level, int H, int W, const std::vector<CellRect>* rects, std::vector<Box>* boxes) const {
  const int th = n_ - top_ - bottom_, tw = m_ - left_ - right_;
  // Per row, the columns [lo, hi) holding a rectangle cell (the union's
  // extent; every column without rectangles).
  std::vector<int> lo(H, rects ? W : 0), hi(H, rects ? 0 : W);
  if (rects) {
    for (const CellRect& b : *rects) {
      const int r0 = std::max(0, b.row_begin), r1 = std::min(H, b.row_end);
      const int c0 = std::max(0, b.col_begin), c1 = std::min(W, b.col_end);
      if (c0 >= c1) continue;
      for (int r = r0; r < r1; ++r) lo[r] = std::min(lo[r], c0), hi[r] = std::max(hi[r], c1);
    }
  }
  for (int r = 0; r < H;) {
    if (lo[r] >= hi[r]) {
      ++r;
      continue;
    }
    const int end = std::min(H, r + th);
    int cl = W, ch = 0;
    for (int y = r; y < end; ++y) {
      if (lo[y] < hi[y]) cl = std::min(cl, lo[y]), ch = std::max(ch, hi[y]);
    }
    for (int c = cl; c < ch; c += tw) {
      const int ce = std::min(ch, c + tw);
      // The chunk's rows and columns that hold a rectangle cell.
      int y0 = end, y1 = r, x0 = ce, x1 = c;
      for (int y = r; y < end; ++y) {
        const int a = std::max(c, lo[y]), e = std::min(ce, hi[y]);
        if (a >= e) continue;
        y0 = std::min(y0, y), y1 = y + 1, x0 = std::min(x0, a), x1 = std::max(x1, e);
      }
      if (y0 >= y1) continue;
      Box b;
      b.level = level, b.r0 = y0, b.c0 = x0, b.h = y1 - y0, b.w = x1 - x0;
      boxes->push_back(b);
    }
    r = end;
  }
}

std::vector<FftCorrelator::Box> FftCorrelator::Pack(const FeaturePyramid& pyramid, const std::vector<int>& levels,
                                                    const std::vector<std::vector<CellRect>>* rects,
                                                    int* planes) const {
  const int hr = top_ + bottom_, hc = left_ + right_;
  std::vector<Box> boxes;
  for (int l : levels) Tile(l, pyramid.levels[l].rows(), pyramid.levels[l].cols(), rects ? &(*rects)[l] : nullptr, &boxes);
  // First fit over shelves, tallest boxes first (then widest; ties in
  // pyramid order, so the packing is a function of the level sizes).
  std::stable_sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
    return a.h != b.h ? a.h > b.h : a.w > b.w;
  });
  struct Shelf {
    int y, h, used;
  };
  struct Plane {
    int used = 0;
    std::vector<Shelf> shelves;
  };
  std::vector<Plane> ps;
  for (Box& b : boxes) {
    const int bh = b.h + hr, bw = b.w + hc;
    bool placed = false;
    for (size_t p = 0; p < ps.size() && !placed; ++p) {
      for (Shelf& s : ps[p].shelves) {
        if (s.h >= bh && m_ - s.used >= bw) {
          b.plane = static_cast<int>(p), b.y = s.y, b.x = s.used;
          s.used += bw;
          placed = true;
          break;
        }
      }
      if (!placed && n_ - ps[p].used >= bh) {
        ps[p].shelves.push_back({ps[p].used, bh, bw});
        b.plane = static_cast<int>(p), b.y = ps[p].used, b.x = 0;
        ps[p].used += bh;
        placed = true;
      }
    }
    if (!placed) {
      ps.emplace_back();
      ps.back().shelves.push_back({0, bh, bw});
      ps.back().used = bh;
      b.plane = static_cast<int>(ps.size()) - 1, b.y = 0, b.x = 0;
    }
  }
  *planes = static_cast<int>(ps.size());
  return boxes;
}

int FftCorrelator::PlaneCount(const FeaturePyramid& pyramid, const std::vector<int>& levels,
                              const std::vector<std::vector<CellRect>>* rects) const {
  int planes = 0;
  Pack(pyramid, levels, rects, &planes);
  return planes;
}

double FftCorrelator::Cost(int rows, int cols, const std::vector<CellRect>* rects) const {
  std::vector<Box> boxes;
  Tile(0, rows, cols, rects, &boxes);
  const double tiles = static_cast<double>(boxes.size());
  // Per plane, the bin GEMMs' multiply-adds (2D x 2T per bin) and the rest
  // (FFTs, copies), which on the bench (640x480 pyramid, D = 152, 60 maps,
  // plane 32; bench_part_scoring.cc prints the model against the timings)
  // cost about 0.3 of the GEMMs at the GEMM scorer's rate. A tile counts
  // as a whole plane: small levels share planes, but their boxes carry
  // relatively more of the template support.
  constexpr double kFftOverhead = 0.3;
  return tiles * (1 + kFftOverhead) * double(bins_) * 4.0 * dims_ * maps_;
}

void FftCorrelator::Score(const FeaturePyramid& pyramid, const std::vector<int>& levels, int threads,
                          std::vector<ScoreLevel>* out, const std::vector<std::vector<CellRect>>* rects) const {
  int planes = 0;
  const std::vector<Box> boxes = Pack(pyramid, levels, rects, &planes);
  if (planes == 0) return;
  std::vector<std::vector<const Box*>> in_plane(planes);
  for (const Box& b : boxes) in_plane[b.plane].push_back(&b);
  const int D = dims_, T = maps_, nm = n_ * m_;
  const int batch = std::min(planes, kPlanesPerBatch);
  // Per bin, a row per plane: its D feature spectra (fs) and T score
  // spectra (os), interleaved complex; every value is written before read.
  FloatBuffer fs(static_cast<size_t>(bins_) * batch * 2 * D), os(static_cast<size_t>(bins_) * batch * 2 * T);
  for (int p0 = 0; p0 < planes; p0 += batch) {
    const int pb = std::min(batch, planes - p0);
    // Forward: each plane's D feature planes, then their spectra into the per-bin rows.
    ParallelFor(pb, threads, [&](int b0, int b1) {
      FloatBuffer in(static_cast<size_t>(nm) * D), spec(static_cast<size_t>(2) * bins_ * D);
      for (int i = b0; i < b1; ++i) {
        std::fill(in.p, in.p + static_cast<size_t>(nm) * D, 0.f);
        for (const Box* bx : in_plane[p0 + i]) {
          const FeatureLevel& level = pyramid.levels[bx->level];
          const int H = level.rows(), W = level.cols();
          const int c0 = std::max(0, bx->c0 - left_), c1 = std::min(W, bx->c0 + bx->w + right_);
          for (int y = 0; y < bx->h + top_ + bottom_; ++y) {
            const int r = bx->r0 - top_ + y;
            if (r < 0 || r >= H || c0 >= c1) continue;
            std::memcpy(in.p + (static_cast<size_t>(bx->y + y) * m_ + bx->x + (c0 - (bx->c0 - left_))) * D,
                        level.cell(r, c0), sizeof(float) * (c1 - c0) * D);
          }
        }
        fftwf_execute_dft_r2c(plans_->forward, in.p, reinterpret_cast<fftwf_complex*>(spec.p));
        for (int b = 0; b < bins_; ++b) {
          std::memcpy(fs.p + (static_cast<size_t>(b) * pb + i) * 2 * D, spec.p + static_cast<size_t>(b) * 2 * D,
                      sizeof(float) * 2 * D);
        }
      }
    });
    // Per bin: all planes x all templates, multiply-accumulated over D.
    ParallelFor(bins_, threads, [&](int b0, int b1) {
      for (int b = b0; b < b1; ++b) {
        BinProduct(fs.p + static_cast<size_t>(b) * pb * 2 * D, spectra_.data() + static_cast<size_t>(b) * 4 * D * T,
                   os.p + static_cast<size_t>(b) * pb * 2 * T, pb, 2 * D, 2 * T);
      }
    });
    // Inverse: each plane's maps, then the tiles' cells into the score maps.
    ParallelFor(pb, threads, [&](int b0, int b1) {
      FloatBuffer spec(static_cast<size_t>(2) * bins_ * T), real(static_cast<size_t>(nm) * T);
      for (int i = b0; i < b1; ++i) {
        for (int b = 0; b < bins_; ++b) {
          std::memcpy(spec.p + static_cast<size_t>(b) * 2 * T, os.p + (static_cast<size_t>(b) * pb + i) * 2 * T,
                      sizeof(float) * 2 * T);
        }
        fftwf_execute_dft_c2r(plans_->inverse, reinterpret_cast<fftwf_complex*>(spec.p), real.p);
        for (const Box* bx : in_plane[p0 + i]) {
          ScoreLevel& sl = (*out)[bx->level];
          for (int y = 0; y < bx->h; ++y) {
            const float* src = real.p + (static_cast<size_t>(bx->y + top_ + y) * m_ + bx->x + left_) * T;
            for (int t = 0; t < T; ++t) {
              float* dst = sl.maps[t].ptr<float>(bx->r0 + y) + bx->c0;
              for (int x = 0; x < bx->w; ++x) dst[x] = src[static_cast<size_t>(x) * T + t];
            }
          }
        }
      }
    });
  }
}

}  // namespace orpose
