#include "stages/train/training_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "io/atomic_file.h"
#include "io/depth_image.h"
#include "stages/depth_decode/depth_convert.h"
#include "stages/depth_decode/depth_decode.h"
#include "stages/depth_decode/median_filter.h"
#include "stages/features/feature_set.h"
#include "stages/part_scoring/feature_adapter.h"

namespace orpose::train {
namespace fs = std::filesystem;

Status Dataset::Open(const DatasetOptions& options, std::unique_ptr<Dataset>* out,
                     const std::vector<std::string>& recordings) {
  auto data = std::make_unique<Dataset>();
  data->ann_path_ = (fs::path(options.root) / options.annotations).string();
  ORPOSE_RETURN_IF_ERROR(ReadMvorAnnotations(data->ann_path_, &data->ann_));
  const std::set<std::string> wanted(recordings.begin(), recordings.end());
  // (recording, camera) -> stem -> group
  std::map<std::pair<std::string, int>, std::map<std::string, int>> stems;
  for (size_t i = 0; i < data->ann_.images.size(); ++i) {
    const MvorImage& img = data->ann_.images[i];
    const std::string at = data->ann_path_ + ": images[" + std::to_string(i) + "] (" + img.file_name + ")";
    const fs::path file(img.file_name);
    auto it = file.begin();
    if (it == file.end()) return Status::Error(at + ": file_name is empty");
    const std::string rec_name = it->string();
    if (!wanted.empty() && !wanted.count(rec_name)) continue;
    const std::string camera = (++it) != file.end() ? it->string() : "";
    if (!data->recordings_.count(rec_name)) {
      auto rec = std::make_unique<Recording>();
      Status st = Recording::Open((fs::path(options.root) / rec_name).string(), rec.get());
      if (!st.ok()) return Status::Error(at + ": recording '" + rec_name + "': " + st.message());
      data->recordings_[rec_name] = std::move(rec);
    }
    const Recording& rec = *data->recordings_[rec_name];
    int view = -1;
    for (int c = 0; c < rec.num_cameras(); ++c) {
      if (rec.calibration().cameras[c].name == camera) view = c;
    }
    if (view < 0) return Status::Error(at + ": the recording '" + rec_name + "' has no camera '" + camera + "'");
    auto& by_stem = stems[{rec_name, view}];
    if (by_stem.empty()) {
      for (int g = 0; g < rec.num_groups(); ++g) {
        if (const FrameRef* f = rec.Frame(g, view)) by_stem[f->stem] = g;
      }
    }
    const std::string stem = file.stem().string();
    auto g = by_stem.find(stem);
    if (g == by_stem.end()) {
      return Status::Error(at + ": frame '" + stem + "' is not in recording '" + rec_name + "' camera '" + camera + "'");
    }
    FrameEntry e;
    e.image_id = img.id;
    e.recording = rec_name;
    e.view = view;
    e.group = g->second;
    for (int p : data->ann_.PersonsInImage(img.id)) {
      e.boxes.push_back(p);
      const MvorPerson2D& person = data->ann_.persons2d[p];
      if (person.only_bbox) continue;
      int labelled = 0;
      for (const Keypoint2D& k : person.keypoints) labelled += k.v > 0;
      if (labelled >= options.min_joints) e.poses.push_back(p);
    }
    data->frames_.push_back(std::move(e));
  }
  if (data->frames_.empty()) {
    return Status::Error(data->ann_path_ + ": no image of the recordings asked for");
  }
  *out = std::move(data);
  return Status::Ok();
}

Status LoadFrame(const Dataset& data, const FrameEntry& entry, bool flip, LoadedFrame* out) {
  const Recording& rec = data.recording(entry.recording);
  const FrameRef* f = rec.Frame(entry.group, entry.view);
  if (!f) return Status::Error(entry.recording + ": group " + std::to_string(entry.group) + ": missing view");
  const CameraCalibration& cal = rec.calibration().cameras[entry.view];
  ORPOSE_RETURN_IF_ERROR(ReadColorImage(f->color_path, &out->bgr, cal.width, cal.height));
  cv::Mat raw;
  ORPOSE_RETURN_IF_ERROR(ReadDepthImage(f->depth_path, &raw, cal.width, cal.height));
  const DepthDecodeOptions dd;  // the pipeline's defaults: same range, same 7x7 median
  InvalidateOutOfRange(ValidRawRange(rec.info().depth_units, dd.min_depth_m, dd.max_depth_m), &raw);
  cv::Mat filtered;
  MedianFilterDepth(raw, dd.median_window, 1, &filtered);
  out->depth_m = RawToMetres(filtered, rec.info().depth_units);
  out->cam = {cal.K(0, 0), cal.K(1, 1), cal.K(0, 2), cal.K(1, 2), cal.K(0, 1)};
  out->cam_to_room = cal.cam_to_room;
  out->flipped = flip;
  out->poses.clear();
  out->boxes.clear();
  const double W = cal.width;
  for (int p : entry.poses) out->poses.push_back(data.annotations().persons2d[p].keypoints);
  for (int p : entry.boxes) {
    const auto& b = data.annotations().persons2d[p].bbox;
    out->boxes.push_back({b[0], b[1], b[0] + b[2], b[1] + b[3]});
  }
  if (!flip) return Status::Ok();
  cv::flip(out->bgr, out->bgr, 1);
  cv::flip(out->depth_m, out->depth_m, 1);
  // u' = W - 1 - u (pixel centres at integers): cx' = W - 1 - cx, skew flips;
  // the camera frame is mirrored in x, a reflection of the room pose.
  out->cam.cx = W - 1 - out->cam.cx;
  out->cam.skew = -out->cam.skew;
  Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  out->cam_to_room.linear() = out->cam_to_room.linear() * mirror;
  for (auto& pose : out->poses) {
    for (Keypoint2D& k : pose) {
      if (k.v > 0) k.x = W - 1 - k.x;
    }
    for (auto [l, r] : kLeftRightPairs) std::swap(pose[l], pose[r]);
  }
  for (Box& b : out->boxes) b = {W - b.x2, b.y1, W - b.x1, b.y2};
  return Status::Ok();
}

Status FramePyramid(const LoadedFrame& frame, const features::FeatureOptions& options, FeaturePyramid* out) {
  features::FeatureInput in{frame.bgr, frame.depth_m, {frame.cam.fx, frame.cam.fy, frame.cam.cx, frame.cam.cy}};
  features::FeaturePyramid pyr;
  ORPOSE_RETURN_IF_ERROR(features::ComputeFeaturePyramid(in, options, 1, &pyr));
  return ScoringPyramidFromFeatures(pyr, out);
}

void ExtractPatch(const FeatureLevel& level, int row, int col, int fr, int fc, std::vector<float>* out) {
  const int D = level.dims();
  const size_t at = out->size();
  out->resize(at + static_cast<size_t>(fr) * fc * D, 0.0f);
  float* dst = out->data() + at;
  for (int dr = 0; dr < fr; ++dr) {
    const int r = row - fr / 2 + dr;
    if (r < 0 || r >= level.rows()) continue;
    for (int dc = 0; dc < fc; ++dc) {
      const int c = col - fc / 2 + dc;
      if (c < 0 || c >= level.cols()) continue;
      std::memcpy(dst + (static_cast<size_t>(dr) * fc + dc) * D, level.cell(r, c), sizeof(float) * D);
    }
  }
}

bool PositiveExample::has_3d() const {
  for (size_t j = 0; j < z.size(); ++j) {
    if (!std::isfinite(z[j])) return false;
  }
  return !z.empty();
}

std::vector<PositiveExample> ExtractPositives(const LoadedFrame& frame, const FeaturePyramid& pyramid,
                                              const ModelShapeOptions& shape, int min_joints,
                                              const StateSpaceOptions& state_options) {
  std::vector<PositiveExample> out;
  std::map<int, StateSpace> states;  // per level, built when needed
  const int fcells = shape.filter_cells;
  for (size_t p = 0; p < frame.poses.size(); ++p) {
    const auto& pose = frame.poses[p];
    // The person's depth: median of the filtered depth at its labelled joints.
    std::vector<float> zs;
    for (const Keypoint2D& k : pose) {
      if (k.v <= 0) continue;
      const int u = static_cast<int>(std::lround(k.x)), v = static_cast<int>(std::lround(k.y));
      if (u < 0 || v < 0 || u >= frame.depth_m.cols || v >= frame.depth_m.rows) continue;
      const float z = frame.depth_m.at<float>(v, u);
      if (std::isfinite(z) && z > 0) zs.push_back(z);
    }
    if (static_cast<int>(zs.size()) < 2) continue;
    std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
    const double Z = zs[zs.size() / 2];
    const double target = shape.model_height_px * Z / (frame.cam.fy * shape.reference_height_m);
    int best = 0;
    for (size_t l = 1; l < pyramid.levels.size(); ++l) {
      if (std::abs(std::log(pyramid.levels[l].scale / target)) < std::abs(std::log(pyramid.levels[best].scale / target))) {
        best = static_cast<int>(l);
      }
    }
    const FeatureLevel& level = pyramid.levels[best];
    PositiveExample e;
    e.person = static_cast<int>(p);
    e.flipped = frame.flipped;
    e.level = best;
    e.scale = level.scale;
    bool ok = true;
    int labelled = 0;
    for (int j = 0; j < kNumJoints && ok; ++j) {
      const Keypoint2D& k = pose[j];
      if (k.v <= 0) {
        ok = false;  // FMP trains on fully labelled poses (min_joints < 10 keeps them out here too)
        break;
      }
      ++labelled;
      // Inverse of u = (c + 0.5) cs / s - 0.5 (feature_pyramid.h).
      const int c = static_cast<int>(std::lround((k.x + 0.5) * level.scale / pyramid.cell_size - 0.5));
      const int r = static_cast<int>(std::lround((k.y + 0.5) * level.scale / pyramid.cell_size - 0.5));
      if (r < 0 || c < 0 || r >= level.rows() || c >= level.cols()) ok = false;
      e.row.push_back(r);
      e.col.push_back(c);
    }
    if (!ok || labelled < min_joints) continue;
    auto it = states.find(best);
    if (it == states.end()) {
      it = states.emplace(best, BuildStateSpace(frame.depth_m, frame.cam, level.rows(), level.cols(), level.scale,
                                                pyramid.cell_size, state_options)).first;
    }
    const StateSpace& ss = it->second;
    for (int j = 0; j < kNumJoints; ++j) {
      const int s = e.row[j] * ss.cols + e.col[j];
      e.x.push_back(ss.x[s]);
      e.y.push_back(ss.y[s]);
      e.z.push_back(ss.z[s]);
      ExtractPatch(level, e.row[j], e.col[j], fcells, fcells, &e.patches);
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {
template <class T>
void Put(std::string* s, const T& v) {
  s->append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void PutVec(std::string* s, const std::vector<T>& v) {
  Put(s, static_cast<uint64_t>(v.size()));
  s->append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}
struct Reader {
  const std::string& s;
  size_t at = 0;
  bool ok = true;
  template <class T>
  void Get(T* v) {
    if (at + sizeof(T) > s.size()) {
      ok = false;
      return;
    }
    std::memcpy(v, s.data() + at, sizeof(T));
    at += sizeof(T);
  }
  template <class T>
  void GetVec(std::vector<T>* v) {
    uint64_t n = 0;
    Get(&n);
    if (!ok || at + n * sizeof(T) > s.size()) {
      ok = false;
      return;
    }
    v->resize(n);
    std::memcpy(v->data(), s.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};
constexpr const char* kMagic = "orpose.train.positives/1\n";
}  // namespace

Status WritePositives(const std::string& path, const std::string& key, const std::vector<PositiveExample>& pos,
                      const std::vector<std::vector<float>>& windows) {
  std::string s = std::string(kMagic) + key + "\n";
  Put(&s, static_cast<uint64_t>(pos.size()));
  for (const PositiveExample& e : pos) {
    Put(&s, e.frame);
    Put(&s, static_cast<uint8_t>(e.flipped));
    Put(&s, e.person);
    Put(&s, e.level);
    Put(&s, e.scale);
    PutVec(&s, e.row);
    PutVec(&s, e.col);
    PutVec(&s, e.x);
    PutVec(&s, e.y);
    PutVec(&s, e.z);
    PutVec(&s, e.patches);
  }
  Put(&s, static_cast<uint64_t>(windows.size()));
  for (const auto& w : windows) PutVec(&s, w);
  return WriteFileAtomic(path, s);
}

Status ReadPositives(const std::string& path, const std::string& key, std::vector<PositiveExample>* pos,
                     std::vector<std::vector<float>>* windows) {
  std::string s;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(path, &s));
  const std::string head = std::string(kMagic) + key + "\n";
  if (s.compare(0, head.size(), head) != 0) return Status::Error(path + ": made for other data or options");
  Reader r{s, head.size()};
  uint64_t n = 0;
  r.Get(&n);
  pos->clear();
  for (uint64_t i = 0; i < n && r.ok; ++i) {
    PositiveExample e;
    uint8_t flipped = 0;
    r.Get(&e.frame);
    r.Get(&flipped);
    e.flipped = flipped;
    r.Get(&e.person);
    r.Get(&e.level);
    r.Get(&e.scale);
    r.GetVec(&e.row);
    r.GetVec(&e.col);
    r.GetVec(&e.x);
    r.GetVec(&e.y);
    r.GetVec(&e.z);
    r.GetVec(&e.patches);
    pos->push_back(std::move(e));
  }
  r.Get(&n);
  windows->assign(r.ok ? n : 0, {});
  for (uint64_t i = 0; i < n && r.ok; ++i) r.GetVec(&(*windows)[i]);
  if (!r.ok) return Status::Error(path + ": truncated");
  return Status::Ok();
}

}  // namespace orpose::train
