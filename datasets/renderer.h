// A z-buffered software rasteriser for the synthetic OR.
//
// Primitives are tessellated into triangle meshes (boxes, lat-long
// ellipsoids, capped cones; winding fixed outward, so back faces are culled)
// and lit once per frame in the room (Lambertian: ambient, two ceiling lights
// and the surgical lamp as a point light, Gouraud-interpolated), so every
// view of a frame shares the mesh. Rasterisation clips against the near
// plane, interpolates 1/z (exact perspective depth) and writes per pixel the
// camera-frame depth z (metres along the optical axis), the label index
// (scene.h: object, person, body part) and the shaded colour. Pixel (0, 0) is
// the centre of the top-left pixel (OpenCV, io/calibration.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "datasets/scene.h"
#include "io/calibration.h"

namespace orpose::synth {

inline constexpr uint16_t kNoLabel = 0xffff;
inline constexpr float kRasterNear = 0.05f;  // near clipping plane, m (camera z)

struct Mesh {
  std::vector<Eigen::Vector3f> position;  // room frame
  std::vector<Eigen::Vector3f> colour;    // lit linear RGB per vertex
  std::vector<Eigen::Vector3i> triangles;
  std::vector<uint16_t> triangle_label;

  void Append(const Mesh& other);
  int num_triangles() const { return static_cast<int>(triangles.size()); }
};

struct Lighting {
  float ambient = 0.32f;
  Eigen::Vector3f sun1 = Eigen::Vector3f(0.35f, 0.25f, 1.0f).normalized();
  float sun1_intensity = 0.45f;
  Eigen::Vector3f sun2 = Eigen::Vector3f(-0.5f, -0.3f, 1.0f).normalized();
  float sun2_intensity = 0.25f;
  Eigen::Vector3f lamp{0.0f, 0.0f, 2.0f};  // surgical lamp, point light over the table
  float lamp_intensity = 0.45f;
};

// Tessellates `p` (`detail` scales the number of segments) and lights it.
void TessellatePrimitive(const Primitive& p, const Material& m, const Lighting& light, Mesh* out,
                         int detail = 1);
Mesh TessellateAll(const std::vector<Primitive>& prims, const std::vector<Label>& labels,
                   const Lighting& light, int detail = 1);

// A pinhole view (distortion is not rendered: the generator writes
// apply_distortion: false calibrations).
struct PinholeView {
  int width = 640, height = 480;
  float fx = 570, fy = 570, cx = 319.5f, cy = 239.5f;
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();  // room -> camera
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  static PinholeView FromCalibration(const CameraCalibration& cam);
  // The same view moved by `offset` along its own axes (the projector).
  PinholeView Shifted(const Eigen::Vector3f& offset_cam) const;
};

struct RenderBuffers {
  int width = 0, height = 0;
  std::vector<float> depth;      // metres; +inf where nothing was hit
  std::vector<uint16_t> label;   // kNoLabel where nothing was hit
  std::vector<float> colour;     // RGB interleaved, linear [0, 1]; empty for depth-only renders
  void Reset(int w, int h, bool with_colour);
};

// Rasterises triangles [first, last) of `mesh` into `buf` (which keeps what
// is already there: call Reset first for a fresh image).
void Rasterize(const Mesh& mesh, const PinholeView& view, RenderBuffers* buf, int first = 0, int last = -1);

// A 64-bit digest of everything Rasterize reads from a mesh (positions,
// colours, triangles, labels).
uint64_t MeshFingerprint(const Mesh& mesh);

// The static layer: renders of a static mesh (the room and its furniture),
// cached by camera pose. Cameras do not move within a group and only people
// do, so a view-frame starts from a copy of the static layer and rasterises
// just the people on top; the z-test (a pixel is overwritten only by a
// strictly nearer surface, in draw order) makes that byte-identical to
// resetting and drawing the static mesh and then the people
// (tests/datasets/synth_test.cc checks it). Entries are keyed by the exact
// view (size, intrinsics, pose), whether colour is rendered and the mesh's
// fingerprint, so a moved camera or a changed mesh renders afresh. Thread-safe
// (the generator's workers share one per group); holds at most `capacity`
// layers, dropping the least recently used.
class StaticLayerCache {
 public:
  explicit StaticLayerCache(size_t capacity = 16) : capacity_(capacity) {}
  // `mesh` alone rendered from `view` into a fresh buffer (Reset, then
  // Rasterize); `fingerprint` is MeshFingerprint(mesh).
  std::shared_ptr<const RenderBuffers> Get(const Mesh& mesh, uint64_t fingerprint, const PinholeView& view,
                                           bool with_colour);
  int64_t hits() const;
  int64_t misses() const;

 private:
  struct Entry {
    PinholeView view;
    bool with_colour = false;
    uint64_t fingerprint = 0;
    uint64_t last_use = 0;
    std::shared_ptr<const RenderBuffers> buffers;
  };
  mutable std::mutex mu_;
  size_t capacity_;
  uint64_t clock_ = 0;
  int64_t hits_ = 0, misses_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace orpose::synth
