#include "stages/mv_refine/synthetic_scene.h"

#include <cmath>
#include <filesystem>

#include "datasets/generator.h"
#include "datasets/synth_config.h"
#include "io/depth_image.h"
#include "stages/depth_decode/median_filter.h"

namespace orpose::mvrefine {

Status MakeSyntheticScene(const std::string& synth_config, const std::string& root, SyntheticScene* out) {
  synth::SynthOptions o;
  ORPOSE_RETURN_IF_ERROR(synth::LoadSynthConfig(synth_config, &o));
  std::filesystem::remove_all(root);
  ORPOSE_RETURN_IF_ERROR(synth::GenerateDataset(o, root, nullptr));
  SyntheticScene s;
  s.root = root;
  ORPOSE_RETURN_IF_ERROR(Recording::Open(root + "/day1", &s.rec));
  ORPOSE_RETURN_IF_ERROR(ReadMvorAnnotations(root + "/annotations.json", &s.ann));
  const Recording& rec = s.rec;
  const CameraCalibration* cam1 = rec.calibration().Find("cam1");
  if (!cam1) return Status::Error("'" + root + "/day1': no camera cam1 (the MVOR frame of the annotations)");
  for (int g = 0; g < rec.num_groups(); ++g) {
    std::vector<cv::Mat> views;
    for (int c = 0; c < rec.num_cameras(); ++c) {
      cv::Mat raw, med, m;
      const FrameRef* f = rec.Frame(g, c);
      if (!f) return Status::Error("group " + std::to_string(g) + " lacks camera " + std::to_string(c));
      ORPOSE_RETURN_IF_ERROR(ReadDepthImage(f->depth_path, &raw));
      MedianFilterDepth(raw, 7, 1, &med);
      med.convertTo(m, CV_32FC1, rec.info().depth_units);
      m.setTo(std::nanf(""), med == 0);
      views.push_back(m);
    }
    s.depth[g] = views;
  }
  for (const MvorPerson3D& p : s.ann.persons3d) {
    MvorImageId id;
    if (p.image_ids.empty() || !DecodeMvorImageId(p.image_ids[0], &id)) return Status::Error("bad 3D image ids");
    SceneSkeleton sk;
    sk.person_id = p.person_id;
    sk.group = -1;
    for (int g = 0; g < rec.num_groups(); ++g)
      if (std::stoi(rec.Frame(g, 0)->stem) == id.frame) sk.group = g;
    if (sk.group < 0) return Status::Error("3D person " + p.id + ": no group of the recording has its frame");
    for (int j = 0; j < kNumJoints; ++j) sk.room[j] = cam1->CameraToRoom(p.joints[j].position);
    for (int64_t image : p.image_ids) {
      std::array<int, kNumJoints> vis{};
      for (int k : s.ann.PersonsInImage(image)) {
        const MvorPerson2D& p2 = s.ann.persons2d[k];
        if (p2.person_id != p.person_id) continue;
        for (int j = 0; j < kNumJoints; ++j) vis[j] = p2.keypoints[j].v;
      }
      sk.visibility.push_back(vis);
    }
    s.persons.push_back(sk);
  }
  *out = std::move(s);
  return Status::Ok();
}

ScoreMaps SyntheticScoreMaps(const SyntheticScene& s, int group, int view, double scale, int only_person) {
  const CameraCalibration& cam = s.rec.calibration().cameras[view];
  ScoreMaps m;
  m.cell_size = 6;
  m.model_hash = "synthetic-gaussian-blobs";
  const double stride = m.cell_size / scale;
  ScoreLevel lv;
  lv.scale = scale;
  lv.rows = static_cast<int>(std::floor(cam.height / stride));
  lv.cols = static_cast<int>(std::floor(cam.width / stride));
  for (int j = 0; j < kNumJoints; ++j) {
    m.joints.push_back(kJointNames[j]);
    m.mixtures.push_back(1);
    cv::Mat map(lv.rows, lv.cols, CV_32FC1, cv::Scalar(-4.0f));
    for (size_t pi = 0; pi < s.persons.size(); ++pi) {
      const SceneSkeleton& p = s.persons[pi];
      if (only_person >= 0 && static_cast<int>(pi) != only_person) continue;
      if (p.group != group || p.visibility[view][j] == 0) continue;
      const Eigen::Vector2d uv = cam.Project(p.room[j]);
      if (!uv.allFinite()) continue;
      const double amp = p.visibility[view][j] == 2 ? 8.0 : 4.0;
      const double cx = (uv.x() + 0.5) / stride - 0.5, cy = (uv.y() + 0.5) / stride - 0.5;
      for (int r = 0; r < lv.rows; ++r)
        for (int c = 0; c < lv.cols; ++c) {
          const double d2 = (c - cx) * (c - cx) + (r - cy) * (r - cy);
          map.at<float>(r, c) = std::max(map.at<float>(r, c), static_cast<float>(amp * std::exp(-d2 / 2) - 4));
        }
    }
    lv.maps.push_back(map);
  }
  m.levels.push_back(lv);
  return m;
}

}  // namespace orpose::mvrefine
