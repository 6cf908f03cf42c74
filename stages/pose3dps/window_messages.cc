// The vector instances of PairDeformation (pairwise.h) are always inlined
// into the target-specific kernels below: no vector crosses a call, the ABI
// note does not apply (the warning points into pairwise.h, hence here).
#pragma GCC diagnostic ignored "-Wpsabi"

#include "stages/pose3dps/window_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>

#include "io/status.h"
#include "stages/pose3dps/distance_transform.h"
#include "stages/pose3dps/parallel.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define ORPOSE_WINDOW_X86 1
#endif

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kNoIndex = 4e9;  // larger than any state index
constexpr int kMaxMixtures = 64;
constexpr int kMaxLanes = 8;

// Everything the kernels read for one edge.
struct EdgeSetup {
  PairwiseType type = PairwiseType::kPsi3D4;
  int K = 0, L = 0, rows = 0, cols = 0;
  double R = 0;           // the edge's max length: the 3D cut
  double box_radius = 0;  // kExact: R; kThesis: maxDist3D (the map's box)
  SearchWindow window = SearchWindow::kExact;
  const StateSpace* ss = nullptr;
  const PinholeCamera* cam = nullptr;
  const double *x = nullptr, *y = nullptr, *z = nullptr;  // padded on both sides (WindowLevel)
  const double* belief = nullptr;                          // K x L
  const uint8_t* parent_alive = nullptr;
  const DeformationTerms* terms = nullptr;
  bool prune = false;
  int KP = 0;  // K rounded up to kMaxLanes (row_max's stride)
  const double* row_max = nullptr;  // [r * KP + k]: the largest belief of row r (-inf: none; padding lanes -inf)
  const double* len_max = nullptr;  // [k]: sup of w_len |d3D - a| over d3D in [0, R]
  const double* def_max = nullptr;  // [k]: sup of w . psi over the ball of radius R (psi3d_1..3)
  const double* bpad = nullptr;  // B_k(q) at bpad[k * bpad_stride + q], readable for q in [-kPad, L + kPad)
  size_t bpad_stride = 0;
  // psi3d_4 only from here.
  const double* column = nullptr;  // Column_k(dc) at column[k * column_stride + dc], dc in (-cols, cols)
  size_t column_stride = 0;
  const double* row = nullptr;  // Row_k(dr) at row[k * row_stride + dr], dr in (-rows, rows)
  size_t row_stride = 0;
  // max_c' B_k(r, c') + Column_k(c' - c) at gdt[k * gdt_stride + r * cols + c] (+inf: no bound for k;
  // -inf: no finite belief in the row); its maximum over the rows at gdt_col[k * gdt_col_stride + c].
  const double* gdt = nullptr;
  size_t gdt_stride = 0;
  const double* gdt_col = nullptr;
  size_t gdt_col_stride = 0;
  std::mutex* stats_mutex = nullptr;
};

constexpr int kPad = 2 * kMaxLanes;  // cells read before and after a padded array

// The rounding slack of a bound comparison, kSlack (1 + |best|): bounds and
// values are sums of a few terms each rounded once, so they can differ from
// the exact reals by a few ulps of the largest term; 1e-6 (1 + |best|)
// covers terms up to ~1e9 and prunes nothing that a looser bound would keep
// in practice.
constexpr double kSlack = 1e-6;

// sup over u in [lo, hi] of w1 u + w2 u^2.
double QuadMax(double w1, double w2, double lo, double hi) {
  double m = std::max(w1 * lo + w2 * lo * lo, w1 * hi + w2 * hi * hi);
  if (w2 < 0) {
    const double u = -w1 / (2 * w2);
    if (u > lo && u < hi) m = std::max(m, w1 * u + w2 * u * u);
  }
  return m;
}

// sup over d in [0, R] of w |d - a|.
double LengthMax(double w, double a, double R) {
  double m = std::max(w * std::fabs(a), w * std::fabs(R - a));
  if (a > 0 && a < R) m = std::max(m, 0.0);
  return m;
}

}  // namespace

// ---- the kernel, once per instruction set --------------------------------
// -Wmaybe-uninitialized: GCC 12 flags _mm512_undefined_pd in its own
// _mm512_sqrt_pd.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#if ORPOSE_WINDOW_X86
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
namespace isa_avx512 {
namespace {
constexpr int W = 8;
typedef double VD __attribute__((vector_size(64)));
inline VD Sqrt(VD v) { return (VD)_mm512_sqrt_pd((__m512d)v); }
inline VD LoadD(const double* p) { return (VD)_mm512_loadu_pd(p); }
inline void StoreD(double* p, VD v) { _mm512_storeu_pd(p, (__m512d)v); }
using VM = decltype(VD{} < VD{});
inline bool Any(VM m) { return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0; }
inline VD MaxOf(VD a, VD b) { return (VD)_mm512_max_pd((__m512d)a, (__m512d)b); }
#include "stages/pose3dps/window_kernel.inc"
}  // namespace
}  // namespace isa_avx512
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx2")
namespace isa_avx2 {
namespace {
constexpr int W = 4;
typedef double VD __attribute__((vector_size(32)));
inline VD Sqrt(VD v) { return (VD)_mm256_sqrt_pd((__m256d)v); }
inline VD LoadD(const double* p) { return (VD)_mm256_loadu_pd(p); }
inline void StoreD(double* p, VD v) { _mm256_storeu_pd(p, (__m256d)v); }
using VM = decltype(VD{} < VD{});
inline bool Any(VM m) { return _mm256_movemask_pd((__m256d)m) != 0; }
inline VD MaxOf(VD a, VD b) { return (VD)_mm256_max_pd((__m256d)a, (__m256d)b); }
#include "stages/pose3dps/window_kernel.inc"
}  // namespace
}  // namespace isa_avx2
#pragma GCC pop_options

namespace isa_sse2 {
namespace {
constexpr int W = 2;
typedef double VD __attribute__((vector_size(16)));
inline VD Sqrt(VD v) { return (VD)_mm_sqrt_pd((__m128d)v); }
inline VD LoadD(const double* p) { return (VD)_mm_loadu_pd(p); }
inline void StoreD(double* p, VD v) { _mm_storeu_pd(p, (__m128d)v); }
using VM = decltype(VD{} < VD{});
inline bool Any(VM m) { return _mm_movemask_pd((__m128d)m) != 0; }
inline VD MaxOf(VD a, VD b) { return (VD)_mm_max_pd((__m128d)a, (__m128d)b); }
#include "stages/pose3dps/window_kernel.inc"
}  // namespace
}  // namespace isa_sse2
#endif

namespace isa_generic {
namespace {
constexpr int W = 2;
typedef double VD __attribute__((vector_size(16)));
inline VD Sqrt(VD v) {
  for (int j = 0; j < W; ++j) v[j] = std::sqrt(v[j]);
  return v;
}
inline VD LoadD(const double* p) {
  VD v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreD(double* p, VD v) { std::memcpy(p, &v, sizeof v); }
using VM = decltype(VD{} < VD{});
inline bool Any(VM m) { return m[0] || m[1]; }
inline VD MaxOf(VD a, VD b) { return a > b ? a : b; }
#include "stages/pose3dps/window_kernel.inc"
}  // namespace
}  // namespace isa_generic
#pragma GCC diagnostic pop

namespace {
enum class Isa { kAvx512, kAvx2, kSse2, kGeneric };

Isa DetectIsa() {
#if ORPOSE_WINDOW_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return Isa::kAvx512;
  if (__builtin_cpu_supports("avx2")) return Isa::kAvx2;
  return Isa::kSse2;
#else
  return Isa::kGeneric;
#endif
}

Isa TheIsa() {
  static const Isa isa = DetectIsa();
  return isa;
}

const char* IsaName(Isa isa) {
  switch (isa) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    case Isa::kSse2: return "sse2";
    case Isa::kGeneric: return "generic";
  }
  return "?";
}

bool Supported(Isa isa) {
  switch (isa) {
    case Isa::kGeneric: return true;
#if ORPOSE_WINDOW_X86
    case Isa::kSse2: return true;
    case Isa::kAvx2: return TheIsa() == Isa::kAvx2 || TheIsa() == Isa::kAvx512;
    case Isa::kAvx512: return TheIsa() == Isa::kAvx512;
#endif
    default: return false;
  }
}

bool ParseIsa(const std::string& name, Isa* isa) {
  for (Isa i : {Isa::kAvx512, Isa::kAvx2, Isa::kSse2, Isa::kGeneric}) {
    if (name == IsaName(i)) {
      *isa = i;
      return true;
    }
  }
  return false;
}

void Scan(Isa isa, const EdgeSetup& e, int p0, int p1, EdgeMessages* out, WindowScanStats* stats) {
  switch (isa) {
#if ORPOSE_WINDOW_X86
    case Isa::kAvx512: return isa_avx512::Scan(e, p0, p1, out, stats);
    case Isa::kAvx2: return isa_avx2::Scan(e, p0, p1, out, stats);
    case Isa::kSse2: return isa_sse2::Scan(e, p0, p1, out, stats);
#endif
    default: return isa_generic::Scan(e, p0, p1, out, stats);
  }
}
}  // namespace

const char* WindowKernelIsa() { return IsaName(TheIsa()); }

std::vector<std::string> WindowKernelIsas() {
  std::vector<std::string> out;
  for (Isa i : {Isa::kAvx512, Isa::kAvx2, Isa::kSse2, Isa::kGeneric}) {
    if (Supported(i)) out.push_back(IsaName(i));
  }
  return out;
}

void WindowLevel::Reset(const StateSpace& ss, const PinholeCamera& cam, SearchWindow window_mode,
                        double max_dist) {
  static_assert(WindowLevel::kPad >= orpose::kPad, "the kernel reads kPad cells beyond a row");
  states = &ss;
  camera = cam;
  window = window_mode;
  max_dist_3d_m = max_dist;
  const size_t n = static_cast<size_t>(ss.size()) + 2 * WindowLevel::kPad;
  for (auto [dst, src] : {std::pair{&x, &ss.x}, std::pair{&y, &ss.y}, std::pair{&z, &ss.z}}) {
    dst->assign(n, kNaN);
    std::copy(src->begin(), src->end(), dst->begin() + WindowLevel::kPad);
  }
}

void MessageWindow3D(const Pose3dpsModel& model, int child, const WindowLevel& level, const double* belief,
                     const uint8_t* parent_alive, const WindowScanOptions& options, int threads, EdgeMessages* out,
                     WindowScanStats* stats, WindowScratch* scratch) {
  ORPOSE_CHECK(IsPsi3D(model.pairwise) && level.states);
  const StateSpace& ss = *level.states;
  const PartModel& part = model.parts[child];
  ORPOSE_CHECK(part.parent >= 0 && part.num_mixtures() <= kMaxMixtures);
  WindowScratch local;
  WindowScratch& sc = scratch ? *scratch : local;
  EdgeSetup e;
  e.type = model.pairwise;
  e.K = part.num_mixtures();
  e.L = ss.size();
  e.rows = ss.rows;
  e.cols = ss.cols;
  e.R = model.EdgeMaxLength(child);
  // kThesis keeps the map's eq. 5.10 box of maxDist3D (then cuts at R), so
  // that both paths allow the same pairs; kExact's box is exact for any R.
  e.box_radius = level.window == SearchWindow::kThesis ? level.max_dist_3d_m : e.R;
  e.window = level.window;
  e.ss = &ss;
  e.cam = &level.camera;
  e.x = level.x.data() + WindowLevel::kPad;
  e.y = level.y.data() + WindowLevel::kPad;
  e.z = level.z.data() + WindowLevel::kPad;
  e.belief = belief;
  e.parent_alive = parent_alive;
  e.prune = options.prune;
  const int K = e.K, L = e.L, rows = e.rows, cols = e.cols;
  std::vector<DeformationTerms> terms(K);
  for (int k = 0; k < K; ++k) {
    terms[k] = DeformationTerms::Make(e.type, part.mixtures[k].deformation.data(), part.mixtures[k].mean);
  }
  e.terms = terms.data();
  const int KP = (K + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
  e.KP = KP;
  // Row maxima (mixtures in lanes) and the sups of the deformation.
  sc.row_max.assign(static_cast<size_t>(rows) * KP, -kInf);
  for (int k = 0; k < K; ++k) {
    for (int r = 0; r < rows; ++r) {
      const double* b = belief + static_cast<size_t>(k) * L + static_cast<size_t>(r) * cols;
      double m = -kInf;
      for (int c = 0; c < cols; ++c) m = b[c] > m ? b[c] : m;
      sc.row_max[static_cast<size_t>(r) * KP + k] = m;
    }
  }
  e.row_max = sc.row_max.data();
  sc.params.assign(static_cast<size_t>(2) * KP, 0.0);
  double *len_max = sc.params.data(), *def_max = len_max + KP;
  for (int k = 0; k < K; ++k) {
    const DeformationTerms& t = terms[k];
    const double* w = part.mixtures[k].deformation.data();
    const DisplacementMean& m = part.mixtures[k].mean;
    const double R = e.R;
    len_max[k] = e.type == PairwiseType::kPsi3D1 ? 0.0 : LengthMax(t.w_len, t.len, R);
    // Each axis of the ball spans [-R, R]; u = d - a.
    switch (e.type) {
      case PairwiseType::kPsi3D1:
        def_max[k] = QuadMax(w[0], w[1], -R - m.ax, R - m.ax) + QuadMax(w[2], w[3], -R - m.ay, R - m.ay) +
                     QuadMax(w[4], w[5], -R - m.az, R - m.az);
        break;
      case PairwiseType::kPsi3D2:
        def_max[k] = len_max[k] + QuadMax(w[1], w[2], -R - m.ax, R - m.ax) + QuadMax(w[3], w[4], -R - m.ay, R - m.ay) +
                     QuadMax(w[5], w[6], -R - m.az, R - m.az);
        break;
      case PairwiseType::kPsi3D3:  // w . (d - a) <= |w| R - w . a over the ball
        def_max[k] = len_max[k] + std::sqrt(w[1] * w[1] + w[2] * w[2] + w[3] * w[3]) * R -
                     (w[1] * m.ax + w[2] * m.ay + w[3] * m.az);
        break;
      default: break;
    }
  }
  e.len_max = len_max;
  e.def_max = def_max;
  // Beliefs with padding before and after (lanes of parents near a row's
  // start or end read cells beyond it, masked).
  e.bpad_stride = static_cast<size_t>(L) + 2 * kPad;
  sc.bpad.assign(static_cast<size_t>(K) * e.bpad_stride, -kInf);
  for (int k = 0; k < K; ++k) {
    std::copy(belief + static_cast<size_t>(k) * L, belief + static_cast<size_t>(k + 1) * L,
              sc.bpad.begin() + static_cast<size_t>(k) * e.bpad_stride + kPad);
  }
  e.bpad = sc.bpad.data() + kPad;
  if (e.type == PairwiseType::kPsi3D4) {
    // Column and row terms of every offset a box can hold.
    e.column_stride = 2 * static_cast<size_t>(cols) + 1;
    e.row_stride = 2 * static_cast<size_t>(rows) + 1;
    sc.column.resize(K * e.column_stride);
    sc.row.resize(K * e.row_stride);
    for (int k = 0; k < K; ++k) {
      for (int d = -cols; d <= cols; ++d) sc.column[k * e.column_stride + cols + d] = terms[k].Column(d);
      for (int d = -rows; d <= rows; ++d) sc.row[k * e.row_stride + rows + d] = terms[k].Row(d);
    }
    e.column = sc.column.data() + cols;
    e.row = sc.row.data() + rows;
    if (e.prune) {
      // The row bound (header, 3): per mixture with a concave column term,
      // the 1D GDT of each row's beliefs under it.
      e.gdt_stride = static_cast<size_t>(L) + kPad;
      e.gdt_col_stride = static_cast<size_t>(cols) + kPad;
      sc.gdt.assign(K * e.gdt_stride, kInf);
      sc.gdt_col.assign(K * e.gdt_col_stride, -kInf);
      sc.v.resize(cols);
      sc.z.resize(cols + 1);
      sc.key.resize(cols);
      for (int k = 0; k < K; ++k) {
        const DeformationTerms& t = terms[k];
        double* gc = sc.gdt_col.data() + k * e.gdt_col_stride;
        for (int r = 0; r < rows; ++r) {
          double* g = sc.gdt.data() + k * e.gdt_stride + static_cast<size_t>(r) * cols;
          if (sc.row_max[static_cast<size_t>(r) * KP + k] == -kInf) {
            std::fill(g, g + cols, -kInf);
          } else if (t.wc2 < 0) {
            Gdt1D(belief + static_cast<size_t>(k) * L + static_cast<size_t>(r) * cols, cols, t.wc1, t.wc2, t.ac, g,
                  nullptr, sc.v.data(), sc.z.data(), sc.key.data());
          }
          for (int c = 0; c < cols; ++c) gc[c] = g[c] > gc[c] ? g[c] : gc[c];
        }
      }
      e.gdt = sc.gdt.data();
      e.gdt_col = sc.gdt_col.data();
    }
  }
  out->value.assign(static_cast<size_t>(K) * L, -kInf);
  out->arg.assign(static_cast<size_t>(K) * L, -1);
  std::mutex mutex;
  e.stats_mutex = &mutex;
  Isa isa = TheIsa();
  if (!options.isa.empty()) {
    ORPOSE_CHECK(ParseIsa(options.isa, &isa) && Supported(isa));
  }
  ParallelFor(L, threads, [&](int p0, int p1) { Scan(isa, e, p0, p1, out, stats); });
}

}  // namespace orpose
