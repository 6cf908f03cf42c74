#include "datasets/sensor_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace orpose::synth {

void SensorOptions::Describe(OptionsDescriber& d) {
  d.Field("focal_px", &focal_px, "focal length of the disparity model, px (Kinect ~580)").Range(100, 2000);
  d.Field("baseline_m", &baseline_m, "projector-camera baseline, m (Kinect ~0.075)").Range(0.01, 0.5);
  d.Field("subpixel", &subpixel, "disparity steps per pixel (Kinect: 8)").Range(1, 64);
  d.Field("sigma_disparity_px", &sigma_disparity_px, "disparity noise sigma, px").Range(0, 2);
  d.Field("min_range_m", &min_range_m, "no depth closer than this, m").Range(0.1, 10);
  d.Field("max_range_m", &max_range_m, "no depth beyond this, m").Range(0.5, 20);
  d.Field("projector_shadows", &projector_shadows, "invalidate points the projector cannot see");
  d.Field("dark_ir_threshold", &dark_ir_threshold, "IR reflectance below which depth drops out").Range(0, 1);
  d.Field("dark_dropout", &dark_dropout, "dropout probability at IR reflectance 0").Range(0, 1);
  d.Field("specular_dropout", &specular_dropout, "dropout probability on specular materials").Range(0, 1);
  d.Field("grazing_cos", &grazing_cos, "no depth where |cos incidence| is below this").Range(0, 1);
  d.Field("flying_pixel_prob", &flying_pixel_prob, "probability of a mixed depth at a discontinuity").Range(0, 1);
  d.Field("colour_read_noise", &colour_read_noise, "colour read noise sigma, 8-bit levels").Range(0, 50);
  d.Field("colour_shot_noise", &colour_shot_noise, "colour shot noise: sigma = this * sqrt(level)").Range(0, 10);
  d.Field("vignetting", &vignetting, "relative brightness loss at the image corners").Range(0, 1);
  d.Field("jpeg_quality", &jpeg_quality, "colour JPEG quality").Range(10, 100);
}

namespace {

// Exact, inlined replacements for std::round / std::lround (glibc calls them
// out of line): round half away from zero, bit-identical results where the
// callers use them (a -0.0 from std::round becomes +0.0, which no caller
// distinguishes).
inline double RoundHalfAway(double x) {
  if (!(std::abs(x) < 4.0e15)) return std::round(x);
  const double t = static_cast<double>(static_cast<int64_t>(x));  // trunc
  const double f = x - t;                                          // exact
  if (f >= 0.5) return t + 1;
  if (f <= -0.5) return t - 1;
  return t;
}

inline long LRoundHalfAway(float x) {
  if (!(std::abs(x) < 1.0e9f)) return std::lround(x);
  const long t = static_cast<long>(x);
  const float f = x - static_cast<float>(t);  // exact
  return t + (f >= 0.5f) - (f <= -0.5f);
}

// std::min(255, std::max(0, std::round(v))) as a byte.
inline uint8_t RoundToByte(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 255.0f) return 255;
  const int t = static_cast<int>(v);
  return static_cast<uint8_t>(t + (v - static_cast<float>(t) >= 0.5f));
}

}  // namespace

double DepthStep(double z, const SensorOptions& o) { return z * z / (o.subpixel * o.focal_px * o.baseline_m); }

double DepthNoiseStdModel(double z, const SensorOptions& o) {
  const double sigma = z * z * o.sigma_disparity_px / (o.focal_px * o.baseline_m);
  const double step = DepthStep(z, o);
  return std::sqrt(sigma * sigma + step * step / 12);
}

double MeasureDepth(double z, const SensorOptions& o, Rng* rng) {
  if (!(z > 0) || !std::isfinite(z)) return 0;
  const double fb = o.focal_px * o.baseline_m;
  const double d = fb / z + o.sigma_disparity_px * rng->Normal();
  const double dq = RoundHalfAway(d * o.subpixel) / o.subpixel;
  if (dq <= 0) return 0;
  const double zm = fb / dq;
  if (zm < o.min_range_m || zm > o.max_range_m) return 0;
  return zm;
}

namespace {

// Smooth noise in [0, 1): bilinear interpolation of hashed lattice values, cell `cell` px.
float BlobField(uint64_t seed, int x, int y, int cell) {
  const int cx = x / cell, cy = y / cell;
  const float fx = static_cast<float>(x % cell) / cell, fy = static_cast<float>(y % cell) / cell;
  const float a = static_cast<float>(HashUniform(seed, cx, cy)), b = static_cast<float>(HashUniform(seed, cx + 1, cy));
  const float c = static_cast<float>(HashUniform(seed, cx, cy + 1)), d = static_cast<float>(HashUniform(seed, cx + 1, cy + 1));
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

// 4096 standard normals by Box–Muller from a fixed seed: fast per-pixel noise.
const std::array<float, 4096>& NormalTable() {
  static const std::array<float, 4096> table = [] {
    std::array<float, 4096> t{};
    Rng rng(0x5eed0f0c0101ULL);
    for (float& v : t) v = static_cast<float>(rng.Normal());
    return t;
  }();
  return table;
}

}  // namespace

cv::Mat SimulateDepthReference(const RenderBuffers& r, const RenderBuffers& proj, const PinholeView& view,
                               const std::vector<Label>& labels, const SensorOptions& o, uint64_t seed) {
  const int W = r.width, H = r.height;
  cv::Mat out(H, W, CV_16UC1, cv::Scalar(0));
  Rng rng(seed);
  const uint64_t blob_seed = Mix64(seed ^ 0xb10bULL), fly_seed = Mix64(seed ^ 0xf1ULL);
  const bool shadows = o.projector_shadows && !proj.depth.empty();
  const float b = static_cast<float>(o.baseline_m);
  auto Z = [&](int x, int y) { return r.depth[static_cast<size_t>(y) * W + x]; };
  for (int y = 0; y < H; ++y) {
    uint16_t* row = out.ptr<uint16_t>(y);
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      float z = r.depth[i];
      if (!std::isfinite(z)) continue;
      // Neighbourhood: slope for the incidence angle, discontinuities for flying pixels.
      const float zl = x > 0 ? Z(x - 1, y) : z, zr = x + 1 < W ? Z(x + 1, y) : z;
      const float zu = y > 0 ? Z(x, y - 1) : z, zd = y + 1 < H ? Z(x, y + 1) : z;
      const float jump = 0.1f;
      float far = z;
      for (float n : {zl, zr, zu, zd})
        if (std::isfinite(n) && n - z > jump && n > far) far = n;
      auto slope = [&](float a, float c) {
        const bool ga = std::isfinite(a) && std::abs(a - z) < jump, gc = std::isfinite(c) && std::abs(c - z) < jump;
        if (ga && gc) return (c - a) / 2;
        if (gc) return c - z;
        if (ga) return z - a;
        return 0.0f;
      };
      const float gx = slope(zl, zr) * view.fx / z, gy = slope(zu, zd) * view.fy / z;
      const float cos_inc = 1.0f / std::sqrt(1 + gx * gx + gy * gy);
      if (cos_inc < o.grazing_cos) continue;
      // Materials.
      const uint16_t lab = r.label[i];
      if (lab != kNoLabel && lab < labels.size()) {
        const Material& m = labels[lab].material;
        double p = 0;
        if (m.ir_reflectance < o.dark_ir_threshold)
          p = o.dark_dropout * (1 - m.ir_reflectance / o.dark_ir_threshold);
        if (m.specular) p = std::max(p, o.specular_dropout * (0.5 + 0.5 * cos_inc));
        if (p > 0 && BlobField(blob_seed, x, y, 7) < p) continue;
      }
      // Projector shadow: is the point the first surface along the projector's ray?
      if (shadows) {
        const float X = (x - view.cx) / view.fx * z, Y = (y - view.cy) / view.fy * z;
        const float Xp = X - b;
        const int u = static_cast<int>(LRoundHalfAway(view.fx * Xp / z + view.cx));
        const int v = static_cast<int>(LRoundHalfAway(view.fy * Y / z + view.cy));
        if (u >= 0 && u < W && v >= 0 && v < H) {
          const float zp = proj.depth[static_cast<size_t>(v) * W + u];
          if (zp < z - (0.01f + 0.01f * z)) continue;
        }
      }
      if (far > z && HashUniform(fly_seed, x, y) < o.flying_pixel_prob) {
        z += static_cast<float>(HashUniform(fly_seed, y + 7919, x)) * (far - z);
      }
      const double zm = MeasureDepth(z, o, &rng);
      if (zm <= 0) continue;
      row[x] = static_cast<uint16_t>(std::min(65535.0, RoundHalfAway(zm * 1000)));
    }
  }
  return out;
}

cv::Mat SimulateColour(const RenderBuffers& r, const SensorOptions& o, uint64_t seed) {
  const int W = r.width, H = r.height;
  cv::Mat out(H, W, CV_8UC3);
  static const std::array<float, 4097> gamma = [] {
    std::array<float, 4097> g{};
    for (int i = 0; i <= 4096; ++i) g[i] = 255.0f * std::pow(i / 4096.0f, 1.0f / 2.2f);
    return g;
  }();
  static const std::array<float, 4097> sqrt_gamma = [] {
    std::array<float, 4097> s{};
    for (int i = 0; i <= 4096; ++i) s[i] = std::sqrt(gamma[i]);
    return s;
  }();
  const auto& normals = NormalTable();
  Rng rng(seed);
  uint64_t bits = 0;
  int left = 0;
  const float cx = (W - 1) / 2.0f, cy = (H - 1) / 2.0f, r2max = cx * cx + cy * cy;
  const float read = static_cast<float>(o.colour_read_noise), shot = static_cast<float>(o.colour_shot_noise);
  for (int y = 0; y < H; ++y) {
    cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      const float vig = 1.0f - static_cast<float>(o.vignetting) * ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
      const bool hit = std::isfinite(r.depth[i]);
      for (int c = 0; c < 3; ++c) {
        const float lin = hit ? r.colour[3 * i + c] : 0.05f;
        const int idx = std::min(4096, std::max(0, static_cast<int>(lin * vig * 4096)));
        const float level = gamma[idx];
        if (left == 0) {
          bits = rng.Bits();
          left = 5;
        }
        const float n = normals[bits & 4095];
        bits >>= 12;
        --left;
        const float v = level + n * (read + shot * sqrt_gamma[idx]);
        row[x][2 - c] = RoundToByte(v);
      }
    }
  }
  return out;
}

namespace {

// MeasureDepth's result, and SimulateDepth's stored millimetres, depend on
// the noisy disparity only through its rounded step k = RoundHalfAway(d *
// subpixel): mm[k] is the uint16 written for step k (0: no depth), computed
// with exactly MeasureDepth's and SimulateDepthReference's expressions. The
// depth fb / (k / subpixel) never increases with k (both divisions are
// correctly rounded, hence monotonic), so every step past kmax lies below
// min_range, and k <= 0 is dq <= 0: no depth either.
struct DepthStepTable {
  std::vector<uint16_t> mm;
  double kmax = 0;
};

DepthStepTable MakeDepthStepTable(const SensorOptions& o) {
  DepthStepTable t;
  const double fb = o.focal_px * o.baseline_m;
  t.mm.push_back(0);
  for (int64_t k = 1; k < (int64_t{1} << 26); ++k) {
    const double dq = static_cast<double>(k) / o.subpixel;
    const double zm = fb / dq;
    if (zm < o.min_range_m) break;
    t.mm.push_back(zm > o.max_range_m || zm <= 0
                       ? uint16_t{0}
                       : static_cast<uint16_t>(std::min(65535.0, RoundHalfAway(zm * 1000))));
  }
  t.kmax = static_cast<double>(t.mm.size() - 1);
  return t;
}

}  // namespace

cv::Mat SimulateDepth(const RenderBuffers& r, const RenderBuffers& proj, const PinholeView& view,
                      const std::vector<Label>& labels, const SensorOptions& o, uint64_t seed) {
  // SimulateDepthReference, restructured: the same expressions per pixel (so
  // the same floats) and the same noise draws in the same order (one Normal
  // per pixel that reaches the depth model, in raster order). Per row: (a) a
  // branch-free pass (vectorised) over the neighbourhood, incidence angle and
  // projector coordinates; (b) a scalar pass for materials, shadows and
  // flying pixels that collects the surviving pixels; (c) the depth model on
  // them.
  const int W = r.width, H = r.height;
  cv::Mat out(H, W, CV_16UC1, cv::Scalar(0));
  if (W <= 0 || H <= 0) return out;
  Rng rng(seed);
  const uint64_t blob_seed = Mix64(seed ^ 0xb10bULL), fly_seed = Mix64(seed ^ 0xf1ULL);
  const bool shadows = o.projector_shadows && !proj.depth.empty();
  const float b = static_cast<float>(o.baseline_m);
  const float jump = 0.1f;
  const float kMaxFinite = std::numeric_limits<float>::max();  // |v| <= this: std::isfinite(v)
  const double fb = o.focal_px * o.baseline_m;
  const double subpixel = o.subpixel;
  const DepthStepTable steps = MakeDepthStepTable(o);
  const int64_t kmax = static_cast<int64_t>(steps.kmax);
  // For a float c, c < grazing_cos (a double) exactly when c < grazing: the
  // least float >= grazing_cos.
  float grazing = static_cast<float>(o.grazing_cos);
  if (static_cast<double>(grazing) < o.grazing_cos) grazing = std::nextafter(grazing, std::numeric_limits<float>::infinity());

  // Materials per label: the dark-material dropout probability (specular
  // surfaces add their incidence-dependent share per pixel).
  const size_t num_labels = labels.size();
  std::vector<double> dark_p(num_labels, 0.0);
  std::vector<uint8_t> specular(num_labels, 0);
  bool any_dropout = false;
  for (size_t k = 0; k < num_labels; ++k) {
    const Material& m = labels[k].material;
    if (m.ir_reflectance < o.dark_ir_threshold)
      dark_p[k] = o.dark_dropout * (1 - m.ir_reflectance / o.dark_ir_threshold);
    specular[k] = m.specular;
    any_dropout = any_dropout || dark_p[k] > 0 || m.specular;
  }
  // BlobField's lattice, hashed once (cell 7 px).
  constexpr int kCell = 7;
  const int nx = (W - 1) / kCell + 2, ny = (H - 1) / kCell + 2;
  std::vector<float> lattice;
  if (any_dropout) {
    lattice.resize(static_cast<size_t>(nx) * ny);
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx)
        lattice[static_cast<size_t>(cy) * nx + cx] = static_cast<float>(HashUniform(blob_seed, cx, cy));
  }
  // Per column: the ray's x / z and the blob cell.
  std::vector<float> ray_x(W), frac_x(W);
  std::vector<int> cell_x(W);
  for (int x = 0; x < W; ++x) {
    ray_x[x] = (x - view.cx) / view.fx;
    cell_x[x] = x / kCell;
    frac_x[x] = static_cast<float>(x % kCell) / kCell;
  }
  // Per row: the depth row padded by its edge values (a missing neighbour is
  // the pixel itself), pass (a)'s results, the surviving pixels.
  std::vector<float> pad(W + 2), far_a(W), cos_a(W), su_a(W), sv_a(W);
  std::vector<uint8_t> ok_a(W);
  std::vector<int> cand_x(W);
  std::vector<float> cand_z(W);
  std::vector<double> disparity(W), noise(W);
  for (int y = 0; y < H; ++y) {
    const float* zrow = r.depth.data() + static_cast<size_t>(y) * W;
    const float* zup = y > 0 ? zrow - W : zrow;
    const float* zdown = y + 1 < H ? zrow + W : zrow;
    const uint16_t* lrow = r.label.data() + static_cast<size_t>(y) * W;
    std::copy(zrow, zrow + W, pad.begin() + 1);
    pad[0] = zrow[0];
    pad[W + 1] = zrow[W - 1];
    const float ray_y = (y - view.cy) / view.fy;
    const float* zp = pad.data();

    // (a) Neighbourhood: discontinuities for flying pixels, slope for the
    // incidence angle; the projector's pixel coordinates.
    for (int x = 0; x < W; ++x) {
      const float zl = zp[x], z = zp[x + 1], zr = zp[x + 2], zu = zup[x], zd = zdown[x];
      float far = z;
      far = (std::abs(zl) <= kMaxFinite) & (zl - z > jump) & (zl > far) ? zl : far;
      far = (std::abs(zr) <= kMaxFinite) & (zr - z > jump) & (zr > far) ? zr : far;
      far = (std::abs(zu) <= kMaxFinite) & (zu - z > jump) & (zu > far) ? zu : far;
      far = (std::abs(zd) <= kMaxFinite) & (zd - z > jump) & (zd > far) ? zd : far;
      const bool gl = (std::abs(zl) <= kMaxFinite) & (std::abs(zl - z) < jump);
      const bool gr = (std::abs(zr) <= kMaxFinite) & (std::abs(zr - z) < jump);
      const bool gu = (std::abs(zu) <= kMaxFinite) & (std::abs(zu - z) < jump);
      const bool gd = (std::abs(zd) <= kMaxFinite) & (std::abs(zd - z) < jump);
      // slope(a, c) of the reference, every candidate computed (no branches).
      const float sx_both = (zr - zl) / 2, sx_r = zr - z, sx_l = z - zl;
      const float sy_both = (zd - zu) / 2, sy_d = zd - z, sy_u = z - zu;
      const float sx = gl & gr ? sx_both : gr ? sx_r : gl ? sx_l : 0.0f;
      const float sy = gu & gd ? sy_both : gd ? sy_d : gu ? sy_u : 0.0f;
      const float gx = sx * view.fx / z, gy = sy * view.fy / z;
      const float cos_inc = 1.0f / std::sqrt(1 + gx * gx + gy * gy);
      far_a[x] = far;
      cos_a[x] = cos_inc;
      ok_a[x] = (std::abs(z) <= kMaxFinite) & !(cos_inc < grazing);
      const float X = ray_x[x] * z, Y = ray_y * z;
      const float Xp = X - b;
      su_a[x] = view.fx * Xp / z + view.cx;
      sv_a[x] = view.fy * Y / z + view.cy;
    }

    // (b) Materials, projector shadows, flying pixels.
    int n = 0;
    for (int x = 0; x < W; ++x) {
      if (!ok_a[x]) continue;
      float z = zp[x + 1];
      const uint16_t lab = lrow[x];
      if (lab != kNoLabel && lab < num_labels) {
        double p = dark_p[lab];
        if (specular[lab]) p = std::max(p, o.specular_dropout * (0.5 + 0.5 * cos_a[x]));
        if (p > 0) {
          // BlobField(blob_seed, x, y, 7) from the lattice.
          const float* lat0 = lattice.data() + static_cast<size_t>(y / kCell) * nx;
          const float* lat1 = lat0 + nx;
          const float fy = static_cast<float>(y % kCell) / kCell;
          const int cx = cell_x[x];
          const float fx = frac_x[x];
          const float a = lat0[cx], bb = lat0[cx + 1], c = lat1[cx], d = lat1[cx + 1];
          const float blob = (a * (1 - fx) + bb * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
          if (blob < p) continue;
        }
      }
      // Projector shadow: is the point the first surface along the projector's ray?
      if (shadows) {
        const int u = static_cast<int>(LRoundHalfAway(su_a[x]));
        const int v = static_cast<int>(LRoundHalfAway(sv_a[x]));
        if (u >= 0 && u < W && v >= 0 && v < H) {
          const float zproj = proj.depth[static_cast<size_t>(v) * W + u];
          if (zproj < z - (0.01f + 0.01f * z)) continue;
        }
      }
      const float far = far_a[x];
      if (far > z && HashUniform(fly_seed, x, y) < o.flying_pixel_prob) {
        z += static_cast<float>(HashUniform(fly_seed, y + 7919, x)) * (far - z);
      }
      if (!(z > 0) || !std::isfinite(z)) continue;  // MeasureDepth's guard: no depth, no draw
      cand_x[n] = x;
      cand_z[n] = z;
      ++n;
    }

    // (c) The depth model (MeasureDepth) on the surviving pixels, in order:
    // noise-free disparities, the row's noise draws, then the rounded
    // disparity step (RoundHalfAway, branch-free) and its depth.
    for (int j = 0; j < n; ++j) disparity[j] = fb / static_cast<double>(cand_z[j]);
    for (int j = 0; j < n; ++j) noise[j] = rng.Normal();
    uint16_t* row = out.ptr<uint16_t>(y);
    for (int j = 0; j < n; ++j) {
      const double d = disparity[j] + o.sigma_disparity_px * noise[j];
      const double q = d * subpixel;
      if (!(std::abs(q) < 4.0e15)) continue;  // RoundHalfAway(q) is then outside [1, kmax]
      int64_t k = static_cast<int64_t>(q);
      const double f = q - static_cast<double>(k);
      k += static_cast<int64_t>(f >= 0.5) - static_cast<int64_t>(f <= -0.5);
      if (k >= 1 && k <= kmax) row[cand_x[j]] = steps.mm[static_cast<size_t>(k)];
    }
  }
  return out;
}

}  // namespace orpose::synth
