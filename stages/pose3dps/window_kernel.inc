// The window-scan kernels of window_messages.cc, compiled once per
// instruction set: the includer defines, in its own namespace, W (lanes),
// VD (W doubles as a GCC vector type), VM (its lane mask), Sqrt(VD),
// LoadD / StoreD (unaligned), Any(VM) (some lane set) and MaxOf(a, b)
// (a > b ? a : b lane by lane, NaN a giving b: x86's max), and wraps this
// file in the matching target pragma. Not a header: no include guard on
// purpose.
//
// The kernel runs W consecutive parents of one row in the lanes and loops
// over child offsets (dr, dc), rows centre-out from the mean row offset and
// columns left to right: consecutive parents have consecutive children
// (contiguous loads, no reductions); each row's maximum is its own (a strict
// > left to right keeps the smallest index of the row) and is merged into
// the best keeping the smaller state index among equal values (the
// reference's tie rule, explicit since rows come out of order); the
// per-offset work (the 3D distance) is shared by the W parents and the K
// mixtures.

inline VD Splat(double v) { return VD{} + v; }
inline VD Iota() {
  VD r = {};
  for (int j = 0; j < W; ++j) r[j] = j;
  return r;
}
inline double HMax(VD v) {
  double m = v[0];
  for (int j = 1; j < W; ++j) m = v[j] > m ? v[j] : m;
  return m;
}
inline VD MinV(VD a, VD b) { return a < b ? a : b; }
inline VD SlackV(VD t) { return Splat(kSlack) * (Splat(1.0) + AbsValue(t)); }  // window_messages.cc

// ---- the kernel: parents in lanes ------------------------------------------

// VM, a lane mask (decltype(VD{} < VD{})), and Any(VM) come from the includer.
inline double HMin(VD v) {
  double m = v[0];
  for (int j = 1; j < W; ++j) m = v[j] < m ? v[j] : m;
  return m;
}

// The offsets [*lo, *hi] within [d_min, d_max] where a concave quadratic
// w1 u + w2 u^2 (u = d - centre) reaches `need` in some lane of `on`: the
// union over those lanes of the intervals between the roots, widened by one
// cell for rounding. False when no lane can.
inline bool QuadRange(double w1, double w2, double centre, VD need, VM on, int d_min, int d_max, int* lo, int* hi) {
  const VD D = Splat(w1 * w1) + Splat(4 * w2) * need;
  const VD zero = Splat(0.0);
  const VM ok = on & (D >= zero);  // D < 0 (or NaN): no offset reaches `need`
  if (!Any(ok)) return false;
  const VD sq = Sqrt(ok ? D : zero);
  const double inv = 1 / (2 * w2);
  const VD u1 = (sq - w1) * inv, u2 = (zero - w1 - sq) * inv;  // (-w1 +- sqrt(D)) / (2 w2)
  const double fa = HMin(ok ? MinV(u1, u2) : Splat(kInf)) + (centre - 1);
  const double fb = HMax(ok ? MaxOf(u1, u2) : Splat(-kInf)) + (centre + 1);
  *lo = fa <= d_min ? d_min : (fa > d_max ? d_max + 1 : static_cast<int>(std::floor(fa)));
  *hi = fb >= d_max ? d_max : (fb < d_min ? d_min - 1 : static_cast<int>(std::ceil(fb)));
  return *lo <= *hi;
}

template <int kT>
void ScanParents(const EdgeSetup& e, int p0, int p1, EdgeMessages* out, WindowScanStats* stats) {
  const int K = e.K, L = e.L, cols = e.cols, rows = e.rows;
  const StateSpace& ss = *e.ss;
  const VD iota = Iota(), nan = Splat(kNaN), R = Splat(e.R), ninf = Splat(-kInf), one = Splat(1.0);
  VD best[kMaxMixtures], arg[kMaxMixtures], thr[kMaxMixtures];
  int klo[kMaxMixtures], khi[kMaxMixtures], kr0[kMaxMixtures], kr1[kMaxMixtures];
  double row_term[kMaxMixtures];
  // One row's distances (and, psi3d_1..3, displacements) per offset dc, W
  // lanes each (plain doubles, unaligned vector access: std::vector does not
  // honour a vector type's alignment everywhere).
  const size_t row_len = (2 * static_cast<size_t>(cols) + 1) * W;
  std::vector<double> row_buf((kT == 4 ? 1 : 4) * row_len);
  double* dist_row = row_buf.data();
  double* dx_row = kT == 4 ? nullptr : dist_row + row_len;
  double* dy_row = kT == 4 ? nullptr : dx_row + row_len;
  double* dz_row = kT == 4 ? nullptr : dy_row + row_len;
  WindowScanStats st;
  for (int rp = p0 / cols; rp * cols < p1; ++rp) {
    const int ca = std::max(p0 - rp * cols, 0), cb = std::min(p1 - rp * cols, cols);
    for (int cg = ca; cg < cb; cg += W) {
      // The lanes' parents and search boxes as offsets; a dead lane's box is
      // empty (+inf, -inf), which masks it everywhere below.
      double box[4][W];  // dr_lo, dr_hi, dc_lo, dc_hi
      int DR0 = rows, DR1 = -rows, DC0 = cols, DC1 = -cols;
      bool any = false;
      for (int j = 0; j < W; ++j) {
        const int c = cg + j, p = rp * cols + c;
        box[0][j] = box[2][j] = kInf;
        box[1][j] = box[3][j] = -kInf;
        if (c >= cb || !ss.valid(p) || (e.parent_alive && !e.parent_alive[p])) continue;
        int r0, r1, c0, c1;
        SearchBox(ss, *e.cam, e.box_radius, e.window, p, &r0, &r1, &c0, &c1);
        box[0][j] = r0 - rp;
        box[1][j] = r1 - rp;
        box[2][j] = c0 - c;
        box[3][j] = c1 - c;
        DR0 = std::min(DR0, r0 - rp);
        DR1 = std::max(DR1, r1 - rp);
        DC0 = std::min(DC0, c0 - c);
        DC1 = std::max(DC1, c1 - c);
        any = true;
        ++st.parents;
        st.box_cells += int64_t(r1 - r0 + 1) * (c1 - c0 + 1) * K;
      }
      if (!any) continue;
      const VD dr_lo = LoadD(box[0]), dr_hi = LoadD(box[1]), dc_lo = LoadD(box[2]), dc_hi = LoadD(box[3]);
      const VM live = dr_lo <= dr_hi;
      const size_t pbase = static_cast<size_t>(rp) * cols + cg;
      const VD xp = LoadD(e.x + pbase), yp = LoadD(e.y + pbase), zp = LoadD(e.z + pbase);
      // The displacement to offset (dr, dc) and the cut with the lanes'
      // boxes: dist and dx NaN where the pair is not allowed, which every
      // comparison below rejects (the lane mask of Alg. 5.1 line 8).
      auto distance = [&](int dr, int dc, VM row_in, VD* dx_out, VD* dy_out, VD* dz_out) {
        const ptrdiff_t q = static_cast<ptrdiff_t>(pbase) + static_cast<ptrdiff_t>(dr) * cols + dc;
        const VD dx = LoadD(e.x + q) - xp, dy = LoadD(e.y + q) - yp, dz = LoadD(e.z + q) - zp;
        const VD dist = Sqrt(dx * dx + dy * dy + dz * dz);  // StateDistance's expression
        const VD vdc = Splat(dc);
        const VM ok = row_in & (dc_lo <= vdc) & (vdc <= dc_hi) & (dist < R);
        *dx_out = ok ? dx : nan;
        *dy_out = dy;
        *dz_out = dz;
        return ok ? dist : nan;
      };
      for (int k = 0; k < K; ++k) {
        best[k] = ninf;
        arg[k] = Splat(kNoIndex);
        thr[k] = ninf;
        kr0[k] = DR0;
        kr1[k] = DR1;
      }
      if (e.prune) {
        // First lower bounds: each parent's own cell and the cell of the mean
        // displacement, evaluated directly (thresholds only, no argmax).
        const VD zero = Splat(0.0);
        VD dx0, dy0, dz0;
        const VD d0 = distance(0, 0, (dr_lo <= zero) & (zero <= dr_hi), &dx0, &dy0, &dz0);
        for (int k = 0; k < K; ++k) {
          const DeformationTerms& t = e.terms[k];
          const double* B = e.bpad + k * e.bpad_stride + pbase;
          const double cr0 = kT == 4 ? e.column[k * e.column_stride] + e.row[k * e.row_stride] : 0.0;
          VD v = LoadD(B) + PairDeformation<kT>(t, dx0, dy0, dz0, d0, Splat(cr0));
          thr[k] = v > thr[k] ? v : thr[k];
          if (kT != 4) continue;
          const long dr = std::lround(t.ar), dc = std::lround(t.ac);
          if (dr >= DR0 && dr <= DR1 && dc >= DC0 && dc <= DC1) {
            const VD vdr = Splat(dr);
            VD dxm, dym, dzm;
            const VD dm = distance(dr, dc, (dr_lo <= vdr) & (vdr <= dr_hi), &dxm, &dym, &dzm);
            const double cr = e.column[k * e.column_stride + dc] + e.row[k * e.row_stride + dr];
            v = LoadD(B + dr * cols + dc) + PairDeformation<kT>(t, dxm, dym, dzm, dm, Splat(cr));
            thr[k] = v > thr[k] ? v : thr[k];
          }
          // Rows: gdt_col + Row(dr) + len_max >= thr (window_messages.h, 3).
          if (e.gdt && t.wr2 < 0) {
            const VD gcol = LoadD(e.gdt_col + k * e.gdt_col_stride + cg);
            const VD need = (thr[k] - SlackV(thr[k])) - (gcol + e.len_max[k]);
            if (!QuadRange(t.wr1, t.wr2, t.ar, need, live & (gcol > ninf), DR0, DR1, &kr0[k], &kr1[k])) {
              kr0[k] = DR1 + 1;
              kr1[k] = DR0 - 1;
            }
          }
        }
      }
      int RA = DR1 + 1, RB = DR0 - 1;
      for (int k = 0; k < K; ++k) {
        RA = std::min(RA, kr0[k]);
        RB = std::max(RB, kr1[k]);
      }
      st.rows += std::max(0, RB - RA + 1);
      // Rows centre-out from the mixtures' mean row offset (clamped to the
      // range): the maximiser usually lies near it, so the best values, and
      // with them the thresholds that prune the rows and columns scanned
      // after, are found first. Candidates then come in no index order: the
      // updates below keep the smallest index among equal values explicitly.
      double mean_dr = 0;
      for (int k = 0; k < K; ++k) mean_dr += e.terms[k].ar;
      const int centre = std::clamp(static_cast<int>(std::lround(mean_dr / std::max(K, 1))), std::min(RA, RB),
                                    std::max(RA, RB));
      for (int step = 0, span = RB - RA + 1; step < span + std::abs(2 * centre - RA - RB) + 1; ++step) {
        // centre, centre + 1, centre - 1, centre + 2, ... (those inside [RA, RB])
        const int dr = centre + ((step & 1) ? (step + 1) / 2 : -(step / 2));
        if (dr < RA || dr > RB) continue;
        const int r = rp + dr;
        const VD vdr = Splat(dr);
        const VM row_in = (dr_lo <= vdr) & (vdr <= dr_hi);  // lanes whose box has the row (live ones)
        if (!Any(row_in)) continue;
        int LO = DC1 + 1, HI = DC0 - 1;
        for (int k = 0; k < K; ++k) {
          klo[k] = 1;
          khi[k] = 0;
          if (dr < kr0[k] || dr > kr1[k]) continue;
          const double bm = e.row_max[static_cast<size_t>(r) * e.KP + k];
          if (bm == -kInf) continue;  // nothing finite in the row
          const DeformationTerms& t = e.terms[k];
          row_term[k] = kT == 4 ? e.row[k * e.row_stride + dr] : 0.0;
          klo[k] = DC0;
          khi[k] = DC1;
          if (e.prune && kT != 4) {
            // The row's largest belief + the sup of w . psi over the ball.
            const VM on = row_in & ((thr[k] == ninf) | (Splat(bm + e.def_max[k]) >= thr[k] - SlackV(thr[k])));
            if (!Any(on)) {
              khi[k] = klo[k] - 1;
              continue;
            }
          } else if (e.prune) {
            // The row's bound gdt(r, c_p) + Row + len_max, then the columns
            // where its largest belief + Column + Row + len_max reach thr.
            const VD floor_v = thr[k] - SlackV(thr[k]);
            const VD ub = (LoadD(e.gdt + k * e.gdt_stride + static_cast<size_t>(r) * cols + cg) + row_term[k]) +
                          e.len_max[k];
            const VM on = row_in & ((thr[k] == ninf) | (ub >= floor_v));
            if (!Any(on)) {
              khi[k] = klo[k] - 1;
              continue;
            }
            if (t.wc2 < 0 &&
                !QuadRange(t.wc1, t.wc2, t.ac, floor_v - ((bm + row_term[k]) + e.len_max[k]), on, DC0, DC1, &klo[k],
                           &khi[k])) {
              khi[k] = klo[k] - 1;
              continue;
            }
          }
          LO = std::min(LO, klo[k]);
          HI = std::max(HI, khi[k]);
        }
        if (LO > HI) continue;
        for (int dc = LO; dc <= HI; ++dc) {
          VD dx, dy, dz;
          const size_t o = static_cast<size_t>(dc - LO) * W;
          StoreD(dist_row + o, distance(dr, dc, row_in, &dx, &dy, &dz));
          if constexpr (kT != 4) {
            StoreD(dx_row + o, dx);
            StoreD(dy_row + o, dy);
            StoreD(dz_row + o, dz);
          }
        }
        const ptrdiff_t qrow = static_cast<ptrdiff_t>(pbase) + static_cast<ptrdiff_t>(dr) * cols;
        for (int k = 0; k < K; ++k) {
          if (klo[k] > khi[k]) continue;
          ++st.row_scans;
          st.cells += int64_t(khi[k] - klo[k] + 1) * W;
          const DeformationTerms& t = e.terms[k];
          const double* B = e.bpad + k * e.bpad_stride + qrow;
          const double* col = kT == 4 ? e.column + k * e.column_stride : nullptr;
          const double rt = row_term[k];
          // The row's own maximum, left to right: with indices increasing,
          // a strict > keeps the first (smallest) index among equal values,
          // and the running maximum is a max (one short dependency chain;
          // the index select hangs off it). Then merged into the best with
          // the explicit tie rule, once per row.
          VD rb = ninf, ra = Splat(kNoIndex);
          VD q = Splat(static_cast<double>(qrow + klo[k])) + iota;
          for (int dc = klo[k]; dc <= khi[k]; ++dc, q += one) {
            const size_t o = static_cast<size_t>(dc - LO) * W;
            const VD dist = LoadD(dist_row + o);
            VD v;
            if constexpr (kT == 4) {
              v = LoadD(B + dc) + PairDeformation<kT>(t, dist, dist, dist, dist, Splat(col[dc] + rt));
            } else {
              v = LoadD(B + dc) +
                  PairDeformation<kT>(t, LoadD(dx_row + o), LoadD(dy_row + o), LoadD(dz_row + o), dist, Splat(0.0));
            }
            const VM up = v > rb;  // false for NaN: not allowed
            ra = up ? q : ra;
            rb = MaxOf(v, rb);     // v > rb ? v : rb, NaN v included
          }
          const VD bv = best[k], av = arg[k];
          const VM up = (rb > bv) | ((rb == bv) & (ra < av));
          best[k] = up ? rb : bv;
          arg[k] = up ? ra : av;
          thr[k] = best[k] > thr[k] ? best[k] : thr[k];
        }
      }
      for (int j = 0; j < W; ++j) {
        if (!(box[0][j] <= box[1][j])) continue;  // dead lane
        const size_t p = pbase + j;
        for (int k = 0; k < K; ++k) {
          out->value[static_cast<size_t>(k) * L + p] = best[k][j];
          out->arg[static_cast<size_t>(k) * L + p] = best[k][j] == -kInf ? -1 : static_cast<int>(arg[k][j]);
        }
      }
    }
  }
  if (stats) {
    std::lock_guard<std::mutex> lock(*e.stats_mutex);
    stats->Add(st);
  }
}

void Scan(const EdgeSetup& e, int p0, int p1, EdgeMessages* out, WindowScanStats* stats) {
  switch (e.type) {
    case PairwiseType::kPsi3D1: return ScanParents<1>(e, p0, p1, out, stats);
    case PairwiseType::kPsi3D2: return ScanParents<2>(e, p0, p1, out, stats);
    case PairwiseType::kPsi3D3: return ScanParents<3>(e, p0, p1, out, stats);
    case PairwiseType::kPsi3D4: return ScanParents<4>(e, p0, p1, out, stats);
    case PairwiseType::kPsi2D: break;
  }
}
