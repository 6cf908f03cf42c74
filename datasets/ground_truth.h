// Ground truth per view-frame from the renderer's buffers, and its MVOR-style
// JSON (io/mvor_annotations.h reads it back, so one evaluator serves
// synthetic and MVOR data).
//
// Visibility of a joint in a view: `outside` when it projects outside the
// image (or behind the camera); `visible` when the rendered surface at its
// pixel belongs to the same person and lies within the joint's surface radius
// (body_model.h kJointSurfaceRadius x build) plus kVisibilityTolerance of the
// joint's own depth; `occluded` otherwise (another object or person in front,
// or the person's own limb). Written as COCO/MVOR v: 0 outside (with x = y =
// 0, as MVOR writes unlabeled joints), 1 occluded, 2 visible.
//
// The tight upper-body box is the bounding box of the person's upper body
// (head, neck, trunk, arms, hands; scene.h IsUpperBody) rendered alone, so it
// covers occluded parts too. Difficult (the thesis's flag, Table 5.3): the
// head or more than 50 % of the upper body occluded, measured in pixels: the
// share of the person's solo upper-body (head) pixels that show the same
// person in the full render. A person whose head centre falls outside the
// image also counts as difficult.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "datasets/body_model.h"
#include "datasets/renderer.h"
#include "io/calibration.h"
#include "io/status.h"

namespace orpose::synth {

inline constexpr double kVisibilityTolerance = 0.05;  // metres
enum JointState : int { kJointOutside = 0, kJointOccluded = 1, kJointVisible = 2 };

// A person in a frame: its shape, its joints (room frame) and its triangles in the frame mesh.
struct PlacedPerson {
  int id = 0;
  BodyShape shape;
  BodyJoints joints;
  int tri_first = 0, tri_last = 0;
};

struct JointView {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double z = 0;  // camera-frame depth
  int state = kJointOutside;
};

struct PersonView {
  int person = 0;
  std::array<JointView, kNumBodyJoints> joints;
  std::array<double, 4> bbox{};  // x, y, w, h (pixels) of the solo upper body
  int upper_pixels = 0, upper_visible = 0, head_pixels = 0, head_visible = 0;
  bool annotated = false;  // enough of the upper body is visible to be annotated
  bool difficult = false;
  double UpperOccludedFraction() const { return upper_pixels ? 1.0 - double(upper_visible) / upper_pixels : 1.0; }
};

// State of one joint against the full render (see the header).
int JointStateAt(const Eigen::Vector3d& joint_room, double surface_radius, int person, const PinholeView& view,
                 const RenderBuffers& full, const std::vector<Label>& labels, JointView* out);

// Truth for every person in one view. `scratch` is reused for the solo
// renders; by default each person's solo render is cleared and scanned only
// inside its projected bounding box (PersonScreenRect; whole image when a
// vertex is behind the near plane), leaving stale pixels elsewhere in
// `scratch`. `full_image` selects the reference path (clear and scan the
// whole image per person); both give the same truth.
std::vector<PersonView> ComputeViewTruth(const Mesh& mesh, const std::vector<Label>& labels,
                                         const std::vector<PlacedPerson>& people, const PinholeView& view,
                                         const RenderBuffers& full, int min_visible_pixels,
                                         RenderBuffers* scratch, bool full_image = false);

// Inclusive pixel rectangle; empty when x0 > x1 or y0 > y1.
struct ScreenRect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};
inline constexpr int kPersonRectMargin = 2;  // px around the projected vertices
// The pixels Rasterize(mesh, view, ..., tri_first, tri_last) can write, grown
// by `margin` and clipped to the image. False (no tight rectangle) when a
// vertex lies in front of the near plane, where clipping moves vertices.
bool PersonScreenRect(const Mesh& mesh, int tri_first, int tri_last, const PinholeView& view, int margin,
                      ScreenRect* rect);

// MVOR `cameras_info.camParams` of a rig (mm, extrinsics[k]: camera k -> camera 1).
nlohmann::json MvorCamParams(const RigCalibration& rig);

// Accumulates the dataset's JSON.
class MvorJsonWriter {
 public:
  // Returns the image id (day*1e10 + cam*1e7 + frame).
  int64_t AddImage(int day, int cam, int frame, const std::string& file_name, const std::string& date,
                   int width, int height);
  void AddMultiview(const std::vector<int64_t>& ids);
  void AddPerson2D(int64_t image_id, const PersonView& pv, const std::string& role);
  // `cam1_to_room` converts the room joints into MVOR's camera-1 frame.
  void AddPerson3D(const std::vector<int64_t>& ids, const PlacedPerson& p, const Eigen::Isometry3d& cam1_to_room,
                   const std::vector<int>& views_visible);
  void SetCameras(const nlohmann::json& cam_params, const nlohmann::json& per_day);
  void SetDays(const std::vector<std::string>& day_names);
  Status Write(const std::string& path) const;
  int num_images() const { return static_cast<int>(images_.size()); }
  int num_annotations() const { return static_cast<int>(annotations_.size()); }

 private:
  nlohmann::json images_ = nlohmann::json::array(), annotations_ = nlohmann::json::array(),
                 annotations3d_ = nlohmann::json::array(), multiview_ = nlohmann::json::array();
  nlohmann::json cameras_, per_day_cameras_, days_ = nlohmann::json::object();
  int64_t next_annotation_ = 0, next_3d_ = 0;
};

}  // namespace orpose::synth
