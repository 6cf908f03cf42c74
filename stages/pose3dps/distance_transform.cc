#include "stages/pose3dps/distance_transform.h"

#include <cmath>
#include <limits>

#include "io/status.h"

namespace orpose {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

inline double Term(double f, double lin, double quad, double u) { return f + lin * u + quad * u * u; }
}  // namespace

void Gdt1D(const double* f, int n, double lin, double quad, double shift, double* out, int* arg, int* v,
           double* z) {
  std::vector<double> key(n);
  Gdt1D(f, n, lin, quad, shift, out, arg, v, z, key.data());
}

void Gdt1D(const double* f, int n, double lin, double quad, double shift, double* out, int* arg, int* v,
           double* z, double* key) {
  ORPOSE_CHECK(quad < 0);
  const double c = -quad;
  // h(q) + c q^2 with h(q) = -f(q) - lin q: the parabola "height" term,
  // key[k] for the parabola v[k] of the envelope.
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == -kInf) continue;
    const double kq = -f[q] - lin * q + c * double(q) * q;
    if (k < 0) {
      k = 0;
      v[0] = q;
      key[0] = kq;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = 0;
    while (true) {
      s = (kq - key[k]) / (2 * c * (q - v[k]));
      if (s <= z[k]) {
        --k;  // never below 0: z[0] = -inf
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    key[k] = kq;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    for (int p = 0; p < n; ++p) {
      out[p] = -kInf;
      if (arg) arg[p] = -1;
    }
    return;
  }
  int j = 0;
  for (int p = 0; p < n; ++p) {
    const double sp = p + shift;
    while (z[j + 1] < sp) ++j;
    const int q = v[j];
    out[p] = Term(f[q], lin, quad, q - p - shift);
    if (arg) arg[p] = q;
  }
}

void Gdt2D(const double* f, int rows, int cols, const Gdt2DParams& w, double* out, int* arg) {
  Gdt2DScratch scratch;
  Gdt2D(f, rows, cols, w, out, arg, &scratch);
}

void Gdt2D(const double* f, int rows, int cols, const Gdt2DParams& w, double* out, int* arg, Gdt2DScratch* sc) {
  const int n = rows > cols ? rows : cols;
  const size_t L = static_cast<size_t>(rows) * cols;
  if (sc->v.size() < size_t(n)) {
    sc->v.resize(n);
    sc->line_arg.resize(n);
    sc->z.resize(n + 1);
    sc->key.resize(n);
    sc->line.resize(n);
    sc->line_out.resize(n);
  }
  if (sc->tmp.size() < L) {
    sc->tmp.resize(L);
    sc->col_arg.resize(L);
  }
  int* v = sc->v.data();
  int* line_arg = sc->line_arg.data();
  double* z = sc->z.data();
  double* key = sc->key.data();
  double* line_out = sc->line_out.data();
  // Pass 1 along each row (the column displacement dc), stored transposed
  // (tmp[c * rows + r]) so that pass 2 reads each column contiguously.
  double* tmp = sc->tmp.data();
  int* col_arg = sc->col_arg.data();  // transposed like tmp
  for (int r = 0; r < rows; ++r) {
    Gdt1D(f + static_cast<size_t>(r) * cols, cols, w.wc1, w.wc2, w.ac, line_out, line_arg, v, z, key);
    for (int c = 0; c < cols; ++c) {
      tmp[static_cast<size_t>(c) * rows + r] = line_out[c];
      col_arg[static_cast<size_t>(c) * rows + r] = line_arg[c];
    }
  }
  // Pass 2 along each column (the row displacement dr).
  for (int c = 0; c < cols; ++c) {
    const double* col = tmp + static_cast<size_t>(c) * rows;
    const int* carg = col_arg + static_cast<size_t>(c) * rows;
    Gdt1D(col, rows, w.wr1, w.wr2, w.ar, line_out, line_arg, v, z, key);
    for (int r = 0; r < rows; ++r) {
      out[static_cast<size_t>(r) * cols + c] = line_out[r];
      if (arg) {
        const int rq = line_arg[r];
        arg[static_cast<size_t>(r) * cols + c] = rq < 0 ? -1 : rq * cols + carg[rq];
      }
    }
  }
}

void Gdt1DBrute(const double* f, int n, double lin, double quad, double shift, double* out, int* arg) {
  for (int p = 0; p < n; ++p) {
    double best = -kInf;
    int best_q = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] == -kInf) continue;
      const double val = Term(f[q], lin, quad, q - p - shift);
      if (val > best) {
        best = val;
        best_q = q;
      }
    }
    out[p] = best;
    if (arg) arg[p] = best_q;
  }
}

void Gdt2DBrute(const double* f, int rows, int cols, const Gdt2DParams& w, double* out, int* arg) {
  for (int rp = 0; rp < rows; ++rp) {
    for (int cp = 0; cp < cols; ++cp) {
      double best = -kInf;
      int best_q = -1;
      for (int rq = 0; rq < rows; ++rq) {
        for (int cq = 0; cq < cols; ++cq) {
          const double fq = f[rq * cols + cq];
          if (fq == -kInf) continue;
          const double uc = (cq - cp) - w.ac, ur = (rq - rp) - w.ar;
          const double val = fq + w.wc1 * uc + w.wc2 * uc * uc + w.wr1 * ur + w.wr2 * ur * ur;
          if (val > best) {
            best = val;
            best_q = rq * cols + cq;
          }
        }
      }
      out[rp * cols + cp] = best;
      if (arg) arg[rp * cols + cp] = best_q;
    }
  }
}

}  // namespace orpose
