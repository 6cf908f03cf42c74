#include "datasets/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace orpose::synth {
namespace {

using V3f = Eigen::Vector3f;
using V3 = Eigen::Vector3d;

V3f Shade(const V3f& p, const V3f& n, const Material& m, const Lighting& L) {
  float s = L.ambient + L.sun1_intensity * std::max(0.0f, n.dot(L.sun1)) +
            L.sun2_intensity * std::max(0.0f, n.dot(L.sun2));
  const V3f d = L.lamp - p;
  const float r2 = d.squaredNorm();
  s += L.lamp_intensity * std::max(0.0f, n.dot(d) / std::sqrt(r2)) * 1.5f / (0.5f + r2);
  if (m.specular) s *= 1.0f + 0.25f * std::pow(std::max(0.0f, n.dot(L.sun1)), 8.0f);
  return (m.albedo * s).cwiseMin(1.0f);
}

// Adds a triangle with outward winding relative to `inside` (a point inside the convex piece).
void Tri(Mesh* m, int a, int b, int c, const V3f& inside, uint16_t label) {
  const V3f& pa = m->position[a];
  const V3f n = (m->position[b] - pa).cross(m->position[c] - pa);
  if (n.dot(pa - inside) < 0) std::swap(b, c);
  m->triangles.emplace_back(a, b, c);
  m->triangle_label.push_back(label);
}

int Vertex(Mesh* m, const V3& p, const V3& n, const Material& mat, const Lighting& L) {
  const V3f pf = p.cast<float>();
  m->position.push_back(pf);
  m->colour.push_back(Shade(pf, n.cast<float>().normalized(), mat, L));
  return static_cast<int>(m->position.size()) - 1;
}

void BoxMesh(const Primitive& p, const Material& mat, const Lighting& L, Mesh* m) {
  const Eigen::Matrix3d R = p.pose.linear();
  const V3 c = p.pose.translation();
  const uint16_t label = static_cast<uint16_t>(p.label);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sgn : {-1, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // Large faces are split into ~0.5 m cells so lighting and clipping stay good.
      const int nu = std::max(1, static_cast<int>(std::ceil(2 * p.half[u] / 0.5)));
      const int nv = std::max(1, static_cast<int>(std::ceil(2 * p.half[v] / 0.5)));
      V3 n = V3::Zero();
      n[axis] = sgn;
      const V3 nw = R * n;
      const int base = static_cast<int>(m->position.size());
      for (int i = 0; i <= nu; ++i)
        for (int k = 0; k <= nv; ++k) {
          V3 q;
          q[axis] = sgn * p.half[axis];
          q[u] = -p.half[u] + 2 * p.half[u] * i / nu;
          q[v] = -p.half[v] + 2 * p.half[v] * k / nv;
          Vertex(m, c + R * q, nw, mat, L);
        }
      const V3f inside = (c - nw).cast<float>();
      for (int i = 0; i < nu; ++i)
        for (int k = 0; k < nv; ++k) {
          const int a = base + i * (nv + 1) + k;
          Tri(m, a, a + nv + 1, a + nv + 2, inside, label);
          Tri(m, a, a + nv + 2, a + 1, inside, label);
        }
    }
  }
}

void EllipsoidMesh(const V3& c, const Eigen::Matrix3d& R, const V3& r, int label, const Material& mat,
                   const Lighting& L, Mesh* m, int detail) {
  const int nlat = 6 * detail, nlon = 10 * detail;
  const int base = static_cast<int>(m->position.size());
  for (int i = 0; i <= nlat; ++i) {
    const double th = M_PI * i / nlat;
    for (int k = 0; k < nlon; ++k) {
      const double ph = 2 * M_PI * k / nlon;
      const V3 u(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      Vertex(m, c + R * r.cwiseProduct(u), R * u.cwiseQuotient(r), mat, L);
    }
  }
  const V3f inside = c.cast<float>();
  for (int i = 0; i < nlat; ++i)
    for (int k = 0; k < nlon; ++k) {
      const int a = base + i * nlon + k, b = base + i * nlon + (k + 1) % nlon;
      const int c2 = a + nlon, d = b + nlon;
      if (i > 0) Tri(m, a, b, d, inside, label);
      if (i + 1 < nlat) Tri(m, a, d, c2, inside, label);
    }
}

void ConeMesh(const Primitive& p, const Material& mat, const Lighting& L, Mesh* m, int detail) {
  const V3 axis = p.b - p.a;
  const double len = axis.norm();
  if (len < 1e-9) return;
  const V3 w = axis / len;
  const V3 u = (std::abs(w.x()) < 0.9 ? V3::UnitX() : V3::UnitY()).cross(w).normalized();
  const V3 v = w.cross(u);
  const int n = 10 * detail;
  const uint16_t label = static_cast<uint16_t>(p.label);
  const double slope = (p.r0 - p.r1) / len;
  const int base = static_cast<int>(m->position.size());
  for (int k = 0; k < n; ++k) {
    const double ph = 2 * M_PI * k / n;
    const V3 radial = std::cos(ph) * u + std::sin(ph) * v;
    const V3 nrm = radial + slope * w;
    Vertex(m, p.a + p.r0 * radial, nrm, mat, L);
    Vertex(m, p.b + p.r1 * radial, nrm, mat, L);
  }
  const V3f inside = ((p.a + p.b) / 2).cast<float>();
  for (int k = 0; k < n; ++k) {
    const int a0 = base + 2 * k, a1 = a0 + 1, b0 = base + 2 * ((k + 1) % n), b1 = b0 + 1;
    Tri(m, a0, b0, b1, inside, label);
    Tri(m, a0, b1, a1, inside, label);
  }
  if (p.shape == PrimitiveShape::kCappedCone) {
    const int ca = Vertex(m, p.a, -w, mat, L), cb = Vertex(m, p.b, w, mat, L);
    // Cap vertices need their own normals for lighting.
    const int cap0 = static_cast<int>(m->position.size());
    for (int k = 0; k < n; ++k) {
      const double ph = 2 * M_PI * k / n;
      const V3 radial = std::cos(ph) * u + std::sin(ph) * v;
      Vertex(m, p.a + p.r0 * radial, -w, mat, L);
      Vertex(m, p.b + p.r1 * radial, w, mat, L);
    }
    for (int k = 0; k < n; ++k) {
      const int a0 = cap0 + 2 * k, b0 = cap0 + 2 * ((k + 1) % n);
      Tri(m, ca, a0, b0, inside, label);
      Tri(m, cb, a0 + 1, b0 + 1, inside, label);
    }
  }
}

}  // namespace

void Mesh::Append(const Mesh& o) {
  const int base = static_cast<int>(position.size());
  position.insert(position.end(), o.position.begin(), o.position.end());
  colour.insert(colour.end(), o.colour.begin(), o.colour.end());
  for (const auto& t : o.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  triangle_label.insert(triangle_label.end(), o.triangle_label.begin(), o.triangle_label.end());
}

void TessellatePrimitive(const Primitive& p, const Material& mat, const Lighting& L, Mesh* m, int detail) {
  switch (p.shape) {
    case PrimitiveShape::kBox:
      BoxMesh(p, mat, L, m);
      break;
    case PrimitiveShape::kEllipsoid:
      EllipsoidMesh(p.pose.translation(), p.pose.linear(), p.half, p.label, mat, L, m, detail);
      break;
    case PrimitiveShape::kCappedCone:
      ConeMesh(p, mat, L, m, detail);
      break;
    case PrimitiveShape::kCapsule:
      ConeMesh(p, mat, L, m, detail);
      EllipsoidMesh(p.a, Eigen::Matrix3d::Identity(), V3::Constant(p.r0), p.label, mat, L, m, detail);
      EllipsoidMesh(p.b, Eigen::Matrix3d::Identity(), V3::Constant(p.r1), p.label, mat, L, m, detail);
      break;
  }
}

Mesh TessellateAll(const std::vector<Primitive>& prims, const std::vector<Label>& labels, const Lighting& L,
                   int detail) {
  Mesh m;
  for (const Primitive& p : prims) TessellatePrimitive(p, labels.at(p.label).material, L, &m, detail);
  return m;
}

PinholeView PinholeView::FromCalibration(const CameraCalibration& cam) {
  PinholeView v;
  v.width = cam.width;
  v.height = cam.height;
  v.fx = static_cast<float>(cam.K(0, 0));
  v.fy = static_cast<float>(cam.K(1, 1));
  v.cx = static_cast<float>(cam.K(0, 2));
  v.cy = static_cast<float>(cam.K(1, 2));
  const Eigen::Isometry3d room_to_cam = cam.cam_to_room.inverse(Eigen::Isometry);
  v.R = room_to_cam.linear().cast<float>();
  v.t = room_to_cam.translation().cast<float>();
  return v;
}

PinholeView PinholeView::Shifted(const Eigen::Vector3f& offset) const {
  PinholeView v = *this;
  v.t = t - offset;  // p_new = p_cam - offset
  return v;
}

void RenderBuffers::Reset(int w, int h, bool with_colour) {
  width = w;
  height = h;
  depth.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  label.assign(static_cast<size_t>(w) * h, kNoLabel);
  if (with_colour)
    colour.assign(static_cast<size_t>(w) * h * 3, 0.0f);
  else
    colour.clear();
}

namespace {

struct ClipVertex {
  V3f p;  // camera frame
  V3f c;
};

// A vertex in front of the near plane, projected: pixel coordinates, 1/z and its colour.
struct ScreenVertex {
  float sx, sy, iz;
  const V3f* c;
};

constexpr float kNear = kRasterNear;

inline ScreenVertex Project(const V3f& p, const V3f* c, const PinholeView& view) {
  ScreenVertex s;
  s.iz = 1.0f / p.z();
  s.sx = view.fx * p.x() * s.iz + view.cx;
  s.sy = view.fy * p.y() * s.iz + view.cy;
  s.c = c;
  return s;
}

// static_cast<int>(std::ceil(v)) and static_cast<int>(std::floor(v)),
// inline (without SSE4.1 std::ceil and std::floor are library calls).
inline int CeilToInt(float v) {
  if (!(std::abs(v) < 1.0e9f)) return static_cast<int>(std::ceil(v));
  const int t = static_cast<int>(v);  // truncation; exact below 1e9 (floats from 2^24 up are integers)
  return t + (static_cast<float>(t) < v);
}

inline int FloorToInt(float v) {
  if (!(std::abs(v) < 1.0e9f)) return static_cast<int>(std::floor(v));
  const int t = static_cast<int>(v);
  return t - (static_cast<float>(t) > v);
}

void RasterTriangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2, uint16_t label,
                    RenderBuffers* buf) {
  const float sx[3] = {v0.sx, v1.sx, v2.sx}, sy[3] = {v0.sy, v1.sy, v2.sy}, iz[3] = {v0.iz, v1.iz, v2.iz};
  // Signed area; front faces are counter-clockwise in the image (y down) after culling.
  const float area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
  if (!(area < 0)) return;  // back-facing or degenerate
  const float inv_area = 1.0f / area;
  const int x0 = std::max(0, CeilToInt(std::min({sx[0], sx[1], sx[2]})));
  const int x1 = std::min(buf->width - 1, FloorToInt(std::max({sx[0], sx[1], sx[2]})));
  const int y0 = std::max(0, CeilToInt(std::min({sy[0], sy[1], sy[2]})));
  const int y1 = std::min(buf->height - 1, FloorToInt(std::max({sy[0], sy[1], sy[2]})));
  if (x0 > x1 || y0 > y1) return;
  const bool colour = !buf->colour.empty();
  // Edge function e_i(x, y) for the edge opposite vertex i, normalised to barycentrics.
  float A[3], B[3], C[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    A[i] = (sy[j] - sy[k]) * inv_area;
    B[i] = (sx[k] - sx[j]) * inv_area;
    C[i] = (sx[j] * sy[k] - sx[k] * sy[j]) * inv_area;
  }
  const V3f& c0 = *v0.c;
  const V3f& c1 = *v1.c;
  const V3f& c2 = *v2.c;
  const float eps = -1e-5f;
  // One pixel whose barycentrics passed the edge test: the depth test and writes.
  auto shade = [&](size_t i, float w0, float w1, float w2) {
    const float inv = w0 * iz[0] + w1 * iz[1] + w2 * iz[2];
    const float z = 1.0f / inv;
    float& zb = buf->depth[i];
    if (z >= zb) return;
    zb = z;
    buf->label[i] = label;
    if (colour) {
      // Perspective-correct colour.
      const float a = w0 * iz[0] * z, b = w1 * iz[1] * z, c = w2 * iz[2] * z;
      float* out = &buf->colour[3 * i];
      for (int ch = 0; ch < 3; ++ch) out[ch] = a * c0[ch] + b * c1[ch] + c * c2[ch];
    }
  };
#if defined(__SSE2__)
  // Four rows at a time, one per SSE lane: each lane steps its row's
  // barycentrics by the same float additions as the scalar loop below (so the
  // same values and the same pixels pass), hiding the additions' latency.
  const __m128 step0 = _mm_set1_ps(A[0]), step1 = _mm_set1_ps(A[1]), step2 = _mm_set1_ps(A[2]);
  const __m128 eps4 = _mm_set1_ps(eps);
  for (int y = y0; y <= y1; y += 4) {
    const int rows = std::min(4, y1 - y + 1);
    alignas(16) float s0[4], s1[4], s2[4];
    for (int l = 0; l < 4; ++l) {
      const int yy = y + std::min(l, rows - 1);  // lanes past the last row repeat it (masked out)
      s0[l] = A[0] * x0 + B[0] * yy + C[0];
      s1[l] = A[1] * x0 + B[1] * yy + C[1];
      s2[l] = A[2] * x0 + B[2] * yy + C[2];
    }
    __m128 w0 = _mm_load_ps(s0), w1 = _mm_load_ps(s1), w2 = _mm_load_ps(s2);
    const int lanes = (1 << rows) - 1;
    const size_t row = static_cast<size_t>(y) * buf->width;
    for (int x = x0; x <= x1; ++x) {
      const __m128 outside =
          _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(w0, eps4), _mm_cmplt_ps(w1, eps4)), _mm_cmplt_ps(w2, eps4));
      int inside = ~_mm_movemask_ps(outside) & lanes;
      if (inside) {
        alignas(16) float u0[4], u1[4], u2[4];
        _mm_store_ps(u0, w0);
        _mm_store_ps(u1, w1);
        _mm_store_ps(u2, w2);
        do {
          const int l = __builtin_ctz(static_cast<unsigned>(inside));
          inside &= inside - 1;
          shade(row + static_cast<size_t>(l) * buf->width + x, u0[l], u1[l], u2[l]);
        } while (inside);
      }
      w0 = _mm_add_ps(w0, step0);
      w1 = _mm_add_ps(w1, step1);
      w2 = _mm_add_ps(w2, step2);
    }
  }
#else
  for (int y = y0; y <= y1; ++y) {
    float w0 = A[0] * x0 + B[0] * y + C[0], w1 = A[1] * x0 + B[1] * y + C[1], w2 = A[2] * x0 + B[2] * y + C[2];
    const size_t row = static_cast<size_t>(y) * buf->width;
    for (int x = x0; x <= x1; ++x, w0 += A[0], w1 += A[1], w2 += A[2]) {
      if (w0 < eps || w1 < eps || w2 < eps) continue;
      shade(row + x, w0, w1, w2);
    }
  }
#endif
}

}  // namespace

void Rasterize(const Mesh& mesh, const PinholeView& view, RenderBuffers* buf, int first, int last) {
  if (last < 0) last = mesh.num_triangles();
  if (first >= last) return;
  // Every vertex the triangles use is transformed (and, in front of the near
  // plane, projected) once, not once per triangle: the same arithmetic, so
  // the same pixels.
  int vmin = std::numeric_limits<int>::max(), vmax = -1;
  for (int t = first; t < last; ++t)
    for (int k = 0; k < 3; ++k) {
      vmin = std::min(vmin, mesh.triangles[t][k]);
      vmax = std::max(vmax, mesh.triangles[t][k]);
    }
  const int nv = vmax - vmin + 1;
  thread_local std::vector<V3f> cam;
  thread_local std::vector<ScreenVertex> screen;
  cam.resize(nv);
  screen.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const V3f p = view.R * mesh.position[vmin + v] + view.t;
    cam[v] = p;
    if (p.z() >= kNear) screen[v] = Project(p, &mesh.colour[vmin + v], view);
  }
  for (int t = first; t < last; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const int i0 = tri[0] - vmin, i1 = tri[1] - vmin, i2 = tri[2] - vmin;
    const int behind = (cam[i0].z() < kNear) + (cam[i1].z() < kNear) + (cam[i2].z() < kNear);
    if (behind == 3) continue;
    const uint16_t label = mesh.triangle_label[t];
    if (behind == 0) {
      RasterTriangle(screen[i0], screen[i1], screen[i2], label, buf);
      continue;
    }
    // Sutherland–Hodgman against z = kNear: at most a quad, drawn as two triangles.
    ClipVertex in[3];
    for (int i = 0; i < 3; ++i) {
      in[i].p = cam[tri[i] - vmin];
      in[i].c = mesh.colour[tri[i]];
    }
    ClipVertex poly[4];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      const ClipVertex& a = in[i];
      const ClipVertex& b = in[(i + 1) % 3];
      const bool ain = a.p.z() >= kNear, bin = b.p.z() >= kNear;
      if (ain) poly[n++] = a;
      if (ain != bin) {
        const float s = (kNear - a.p.z()) / (b.p.z() - a.p.z());
        poly[n].p = a.p + s * (b.p - a.p);
        poly[n].c = a.c + s * (b.c - a.c);
        ++n;
      }
    }
    ScreenVertex sv[4];
    for (int i = 0; i < n; ++i) sv[i] = Project(poly[i].p, &poly[i].c, view);
    if (n >= 3) RasterTriangle(sv[0], sv[1], sv[2], label, buf);
    if (n == 4) RasterTriangle(sv[0], sv[2], sv[3], label, buf);
  }
}

namespace {

struct Fnv64 {
  uint64_t h = 0xcbf29ce484222325ULL;
  void Add(const void* p, size_t n) {
    // 8 bytes at a time (a mixing step per word), the tail bytewise.
    const auto* b = static_cast<const unsigned char*>(p);
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      uint64_t w;
      std::memcpy(&w, b + i, 8);
      h = (h ^ w) * 0x100000001b3ULL;
      h ^= h >> 29;
    }
    for (; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  }
  template <typename T>
  void AddVector(const std::vector<T>& v) {
    const uint64_t n = v.size();
    Add(&n, sizeof n);
    if (!v.empty()) Add(v.data(), v.size() * sizeof(T));
  }
};

bool SameView(const PinholeView& a, const PinholeView& b) {
  // Exact (bitwise) equality: the cached pixels are those of exactly this view.
  return a.width == b.width && a.height == b.height && std::memcmp(&a.fx, &b.fx, sizeof(float)) == 0 &&
         std::memcmp(&a.fy, &b.fy, sizeof(float)) == 0 && std::memcmp(&a.cx, &b.cx, sizeof(float)) == 0 &&
         std::memcmp(&a.cy, &b.cy, sizeof(float)) == 0 && std::memcmp(a.R.data(), b.R.data(), 9 * sizeof(float)) == 0 &&
         std::memcmp(a.t.data(), b.t.data(), 3 * sizeof(float)) == 0;
}

}  // namespace

uint64_t MeshFingerprint(const Mesh& mesh) {
  static_assert(sizeof(Eigen::Vector3f) == 12 && sizeof(Eigen::Vector3i) == 12, "packed Eigen vectors");
  Fnv64 f;
  f.AddVector(mesh.position);
  f.AddVector(mesh.colour);
  f.AddVector(mesh.triangles);
  f.AddVector(mesh.triangle_label);
  return f.h;
}

std::shared_ptr<const RenderBuffers> StaticLayerCache::Get(const Mesh& mesh, uint64_t fingerprint,
                                                           const PinholeView& view, bool with_colour) {
  std::lock_guard<std::mutex> lock(mu_);
  ++clock_;
  for (Entry& e : entries_) {
    if (e.fingerprint == fingerprint && e.with_colour == with_colour && SameView(e.view, view)) {
      e.last_use = clock_;
      ++hits_;
      return e.buffers;
    }
  }
  ++misses_;
  // Rendered under the lock: once per camera pose, and the other workers
  // need the same layer anyway.
  auto buf = std::make_shared<RenderBuffers>();
  buf->Reset(view.width, view.height, with_colour);
  Rasterize(mesh, view, buf.get());
  if (entries_.size() >= capacity_ && !entries_.empty()) {
    auto oldest = std::min_element(entries_.begin(), entries_.end(),
                                   [](const Entry& a, const Entry& b) { return a.last_use < b.last_use; });
    entries_.erase(oldest);
  }
  Entry e;
  e.view = view;
  e.with_colour = with_colour;
  e.fingerprint = fingerprint;
  e.last_use = clock_;
  e.buffers = std::move(buf);
  entries_.push_back(e);
  return entries_.back().buffers;
}

int64_t StaticLayerCache::hits() const {
  std::lock_guard<std::mutex> lock(mu_);
  return hits_;
}

int64_t StaticLayerCache::misses() const {
  std::lock_guard<std::mutex> lock(mu_);
  return misses_;
}

}  // namespace orpose::synth
