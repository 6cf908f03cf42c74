#include "datasets/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/atomic_file.h"
#include "io/mvor_annotations.h"

namespace orpose::synth {

using nlohmann::json;

int JointStateAt(const Eigen::Vector3d& joint, double radius, int person, const PinholeView& view,
                 const RenderBuffers& full, const std::vector<Label>& labels, JointView* out) {
  const Eigen::Vector3f pc = view.R * joint.cast<float>() + view.t;
  out->z = pc.z();
  out->state = kJointOutside;
  if (pc.z() <= 0.05f) return out->state;
  out->uv = Eigen::Vector2d(view.fx * pc.x() / pc.z() + view.cx, view.fy * pc.y() / pc.z() + view.cy);
  const int u = static_cast<int>(std::lround(out->uv.x())), v = static_cast<int>(std::lround(out->uv.y()));
  if (u < 0 || v < 0 || u >= full.width || v >= full.height) return out->state;
  const size_t i = static_cast<size_t>(v) * full.width + u;
  const uint16_t lab = full.label[i];
  const bool same = lab != kNoLabel && labels[lab].kind == LabelKind::kPerson && labels[lab].person == person;
  out->state = same && std::abs(full.depth[i] - pc.z()) <= radius + kVisibilityTolerance ? kJointVisible
                                                                                         : kJointOccluded;
  return out->state;
}

bool PersonScreenRect(const Mesh& mesh, int tri_first, int tri_last, const PinholeView& view, int margin,
                      ScreenRect* rect) {
  float xmin = std::numeric_limits<float>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (int t = tri_first; t < tri_last; ++t) {
    for (int k = 0; k < 3; ++k) {
      // The same arithmetic as Rasterize's projection (renderer.cc Project).
      const Eigen::Vector3f p = view.R * mesh.position[mesh.triangles[t][k]] + view.t;
      if (!(p.z() >= kRasterNear)) return false;  // near-plane clipping can move vertices: no tight rect
      const float iz = 1.0f / p.z();
      const float sx = view.fx * p.x() * iz + view.cx, sy = view.fy * p.y() * iz + view.cy;
      xmin = std::min(xmin, sx);
      xmax = std::max(xmax, sx);
      ymin = std::min(ymin, sy);
      ymax = std::max(ymax, sy);
    }
  }
  if (!std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(ymin) || !std::isfinite(ymax) ||
      std::max({std::abs(xmin), std::abs(xmax), std::abs(ymin), std::abs(ymax)}) > 1e8f) {
    // No triangles, or absurd coordinates: let the caller use the whole image.
    if (tri_first >= tri_last) {
      *rect = {0, 0, -1, -1};
      return true;
    }
    return false;
  }
  rect->x0 = std::max(0, static_cast<int>(std::floor(xmin)) - margin);
  rect->y0 = std::max(0, static_cast<int>(std::floor(ymin)) - margin);
  rect->x1 = std::min(view.width - 1, static_cast<int>(std::ceil(xmax)) + margin);
  rect->y1 = std::min(view.height - 1, static_cast<int>(std::ceil(ymax)) + margin);
  if (rect->x0 > rect->x1 || rect->y0 > rect->y1) *rect = {0, 0, -1, -1};  // off-screen
  return true;
}

std::vector<PersonView> ComputeViewTruth(const Mesh& mesh, const std::vector<Label>& labels,
                                         const std::vector<PlacedPerson>& people, const PinholeView& view,
                                         const RenderBuffers& full, int min_visible_pixels,
                                         RenderBuffers* solo, bool full_image) {
  std::vector<PersonView> out;
  const size_t n = static_cast<size_t>(full.width) * full.height;
  for (const PlacedPerson& p : people) {
    PersonView pv;
    pv.person = p.id;
    for (int j = 0; j < kNumBodyJoints; ++j)
      JointStateAt(p.joints[j], kJointSurfaceRadius[j] * std::max(1.0, p.shape.build), p.id, view, full, labels,
                   &pv.joints[j]);
    // The solo render touches only pixels inside the person's projected
    // bounding box, so only that rectangle is cleared and scanned.
    ScreenRect r{0, 0, full.width - 1, full.height - 1};
    const bool tight = !full_image && full.width == view.width && full.height == view.height &&
                       PersonScreenRect(mesh, p.tri_first, p.tri_last, view, kPersonRectMargin, &r);
    if (!tight) {
      solo->Reset(full.width, full.height, false);
    } else {
      if (solo->width != full.width || solo->height != full.height || solo->depth.size() != n ||
          solo->label.size() != n || !solo->colour.empty())
        solo->Reset(full.width, full.height, false);
      for (int y = r.y0; y <= r.y1; ++y) {
        const size_t row = static_cast<size_t>(y) * full.width;
        std::fill(solo->depth.begin() + row + r.x0, solo->depth.begin() + row + r.x1 + 1,
                  std::numeric_limits<float>::infinity());
        std::fill(solo->label.begin() + row + r.x0, solo->label.begin() + row + r.x1 + 1, kNoLabel);
      }
    }
    if (r.x0 <= r.x1 && r.y0 <= r.y1) Rasterize(mesh, view, solo, p.tri_first, p.tri_last);
    int x0 = full.width, y0 = full.height, x1 = -1, y1 = -1;
    for (int y = r.y0; y <= r.y1; ++y) {
      const size_t row = static_cast<size_t>(y) * full.width;
      for (int x = r.x0; x <= r.x1; ++x) {
        const size_t i = row + x;
        const uint16_t lab = solo->label[i];
        if (lab == kNoLabel || !IsUpperBody(labels[lab].part)) continue;
        const bool head = IsHeadPart(labels[lab].part);
        const uint16_t seen = full.label[i];
        const bool visible = seen != kNoLabel && labels[seen].person == p.id;
        ++pv.upper_pixels;
        pv.upper_visible += visible;
        pv.head_pixels += head;
        pv.head_visible += head && visible;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
    }
    if (pv.upper_pixels == 0) continue;
    pv.bbox = {double(x0), double(y0), double(x1 - x0 + 1), double(y1 - y0 + 1)};
    pv.annotated = pv.upper_visible >= min_visible_pixels;
    const bool head_occluded = pv.head_pixels == 0 || pv.head_visible * 2 < pv.head_pixels ||
                               pv.joints[kHead].state == kJointOutside;
    pv.difficult = head_occluded || pv.upper_visible * 2 < pv.upper_pixels;
    out.push_back(pv);
  }
  return out;
}

namespace {

double Round(double v, double step) { return std::round(v / step) * step; }

json RowMajor(const Eigen::Matrix4d& M) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(M(r, c));
  return a;
}

}  // namespace

json MvorCamParams(const RigCalibration& rig) {
  json intr = json::array(), extr = json::array(), ids = json::array();
  const Eigen::Isometry3d cam1 = rig.cameras.at(0).cam_to_room;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    const CameraCalibration& c = rig.cameras[k];
    std::vector<double> dist = c.distortion;
    dist.resize(5, 0.0);
    // MVOR order is [k1 k2 k3 p1 p2] (io/calibration.h).
    intr.push_back({{"focallength", {c.K(0, 0), c.K(1, 1)}},
                    {"principalpoint", {c.K(0, 2), c.K(1, 2)}},
                    {"skew_value", c.K(0, 1)},
                    {"distortion", {dist[0], dist[1], dist[4], dist[2], dist[3]}},
                    {"imagesize", {c.width, c.height}},
                    {"serialnumber", "synthetic-" + c.name}});
    Eigen::Matrix4d E = (cam1.inverse(Eigen::Isometry) * c.cam_to_room).matrix();
    E.topRightCorner<3, 1>() *= 1000.0;
    extr.push_back(RowMajor(E));
    ids.push_back(c.name);
  }
  Eigen::Matrix4d F = cam1.matrix();
  F.topRightCorner<3, 1>() *= 1000.0;
  return {{"firstCamToRoomRef", RowMajor(F)}, {"intrinsics", intr}, {"extrinsics", extr}, {"ids", ids}};
}

int64_t MvorJsonWriter::AddImage(int day, int cam, int frame, const std::string& file_name, const std::string& date,
                                 int width, int height) {
  const int64_t id = EncodeMvorImageId({day, cam, frame});
  images_.push_back({{"id", id}, {"file_name", file_name}, {"width", width}, {"height", height}, {"day_id", day},
                     {"cam_id", cam}, {"date_captured", date}, {"license", 1}});
  return id;
}

namespace {
std::string MultiviewId(const std::vector<int64_t>& ids) {
  std::string s;
  for (int64_t id : ids) s += (s.empty() ? "" : "_") + std::to_string(id);
  return s;
}
}  // namespace

void MvorJsonWriter::AddMultiview(const std::vector<int64_t>& ids) {
  json list = json::array();
  for (int64_t id : ids) list.push_back({{"id", id}});
  multiview_.push_back({{"id", MultiviewId(ids)}, {"images", list}});
}

void MvorJsonWriter::AddPerson2D(int64_t image_id, const PersonView& pv, const std::string& role) {
  json kp = json::array(), full = json::array();
  for (int j = 0; j < kNumBodyJoints; ++j) {
    const JointView& jv = pv.joints[j];
    const bool in = jv.state != kJointOutside;
    json& dst = j < kNumJoints ? kp : full;
    dst.push_back(in ? Round(jv.uv.x(), 0.01) : 0.0);
    dst.push_back(in ? Round(jv.uv.y(), 0.01) : 0.0);
    dst.push_back(jv.state);
  }
  annotations_.push_back({{"id", next_annotation_++},
                          {"image_id", image_id},
                          {"category_id", "1"},
                          {"person_id", pv.person},
                          {"person_role", role},
                          {"only_bbox", 0},
                          {"face_blurred", 0},
                          {"bbox", {pv.bbox[0], pv.bbox[1], pv.bbox[2], pv.bbox[3]}},
                          {"keypoints", kp},
                          // orpose additions: the other 6 joints (hands, knees,
                          // ankles) as x, y, v; the difficult flag and the
                          // measured upper-body occlusion.
                          {"keypoints_extra", full},
                          {"difficult", pv.difficult ? 1 : 0},
                          {"upper_body_occluded_fraction", Round(pv.UpperOccludedFraction(), 0.001)}});
}

void MvorJsonWriter::AddPerson3D(const std::vector<int64_t>& ids, const PlacedPerson& p,
                                 const Eigen::Isometry3d& cam1_to_room, const std::vector<int>& views) {
  const Eigen::Isometry3d room_to_cam1 = cam1_to_room.inverse(Eigen::Isometry);
  json k3 = json::array(), room = json::array();
  for (int j = 0; j < kNumBodyJoints; ++j) {
    const Eigen::Vector3d c = room_to_cam1 * p.joints[j] * 1000.0;
    const Eigen::Vector3d r = p.joints[j] * 1000.0;
    if (j < kNumJoints + 2) {
      for (int a = 0; a < 3; ++a) k3.push_back(Round(c[a], 0.01));
      k3.push_back(2);
    }
    for (int a = 0; a < 3; ++a) room.push_back(Round(r[a], 0.01));
    room.push_back(2);
  }
  annotations3d_.push_back({{"id", std::to_string(next_3d_++)},
                            {"image_ids", MultiviewId(ids)},
                            {"person_id", p.id},
                            {"ref_camera", 0},
                            {"keypoints3D", k3},
                            // orpose addition: all 16 joints (body_model.h order), mm, room frame.
                            {"keypoints3D_room", room},
                            {"views_visible", views}});
}

void MvorJsonWriter::SetCameras(const json& cam_params, const json& per_day) {
  cameras_ = cam_params;
  per_day_cameras_ = per_day;
}

void MvorJsonWriter::SetDays(const std::vector<std::string>& names) {
  days_ = json::object();
  for (size_t i = 0; i < names.size(); ++i) days_[names[i]] = static_cast<int>(i) + 1;
}

Status MvorJsonWriter::Write(const std::string& path) const {
  json joints = json::array(), full = json::array();
  for (int j = 0; j < kNumBodyJoints; ++j) (j < kNumJoints ? joints : full).push_back(kBodyJointNames[j]);
  json all = json::array();
  for (const char* n : kBodyJointNames) all.push_back(n);
  json root = {
      {"info", {{"description", "orpose synthetic OR dataset (datasets/, MVOR-compatible)"}, {"version", "1.0"}}},
      {"licenses", json::array()},
      {"categories",
       {{{"id", "1"}, {"name", "person"}, {"supercategory", "person"}, {"keypoints", joints},
         {"keypoints_extra", full}, {"keypoints3D_room", all},
         {"skeleton", {{1, 2}, {2, 4}, {4, 8}, {4, 6}, {8, 10}, {2, 3}, {3, 5}, {3, 7}, {7, 9}, {5, 6}}}}}},
      {"dataset_info", {{"datasetid_2_num", days_}}},
      {"cameras_info", {{"camParams", cameras_}, {"camParams_per_day", per_day_cameras_}}},
      {"images", images_},
      {"multiview_images", multiview_},
      {"annotations", annotations_},
      {"annotations3D", annotations3d_}};
  return WriteFileAtomic(path, root.dump());
}

}  // namespace orpose::synth
