#include "stages/temporal/oracle_detector.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core.hpp>

#include "io/depth_image.h"

namespace orpose::temporal {

void OracleDetectorOptions::Describe(OptionsDescriber& d) {
  d.Field("surface_tolerance_m", &surface_tolerance_m,
          "a part is seen when the measured depth at its pixel is within this of the joint's depth (metres)")
      .Range(0, 2);
  d.Field("window_px", &window_px, "half-size of the median depth window around the joint's pixel").Range(0, 20);
  d.Field("miss_rate", &miss_rate, "probability that a seen part gets no blob").Range(0, 1);
  d.Field("centroid_sigma_m", &centroid_sigma_m, "standard deviation of a blob centroid's jitter (metres)")
      .Range(0, 1);
  d.Field("clutter_per_frame", &clutter_per_frame, "mean number of mislabelled blobs per frame").Range(0, 100);
  d.Field("seed", &seed, "random seed (same seed, same blobs)");
}

namespace {

// Median of the valid readings (metres) in the window; NaN when none.
double MedianDepth(const cv::Mat& depth, double units, int u, int v, int w) {
  std::vector<uint16_t> vals;
  for (int y = std::max(0, v - w); y <= std::min(depth.rows - 1, v + w); ++y) {
    const uint16_t* row = depth.ptr<uint16_t>(y);
    for (int x = std::max(0, u - w); x <= std::min(depth.cols - 1, u + w); ++x) {
      if (row[x] != 0) vals.push_back(row[x]);
    }
  }
  if (vals.empty()) return std::nan("");
  std::nth_element(vals.begin(), vals.begin() + vals.size() / 2, vals.end());
  return vals[vals.size() / 2] * units;
}

}  // namespace

void NormaliseBlobConfidences(std::vector<std::vector<Blob>>* blobs) {
  for (auto& list : *blobs) {
    double top = 0;
    for (const Blob& b : list) top = std::max(top, b.confidence);
    if (top <= 0) continue;
    for (Blob& b : list) b.confidence /= top;
  }
}

Status OracleBlobs(const SequenceTruth& truth, const Recording& rec, const OracleDetectorOptions& o,
                   std::vector<std::vector<Blob>>* blobs, OracleStats* stats) {
  OracleStats st;
  const int groups = rec.num_groups();
  blobs->assign(static_cast<size_t>(groups) * kNumJoints, {});
  for (int g = 0; g < groups && g < static_cast<int>(truth.frames.size()); ++g) {
    std::vector<const TruthPerson*> persons;
    for (const auto& [id, person] : truth.frames[g]) persons.push_back(&person);
    if (persons.empty()) continue;
    std::mt19937_64 rng(static_cast<uint64_t>(o.seed) * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(g));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    auto jitter = [&]() {
      const double x = normal(rng), y = normal(rng), z = normal(rng);  // sequenced: argument order is unspecified
      const double sd = o.centroid_sigma_m;
      return Eigen::Vector3d(x * sd, y * sd, z * sd);
    };
    // Surface points of every seen (person, joint), for the blobs and the clutter.
    std::vector<Eigen::Vector3d> surfaces;
    std::vector<std::vector<bool>> seen(persons.size(), std::vector<bool>(kNumJoints, false));
    for (int c = 0; c < rec.num_cameras(); ++c) {
      const FrameRef* f = rec.Frame(g, c);
      if (!f) continue;
      const CameraCalibration& cam = rec.calibration().cameras[c];
      cv::Mat depth;
      Status rs = ReadDepthImage(f->depth_path, &depth, cam.width, cam.height);
      if (!rs.ok()) return rs;
      for (size_t pi = 0; pi < persons.size(); ++pi) {
        for (int j = 0; j < kNumJoints; ++j) {
          if (!HasJoint(persons[pi]->room, j)) continue;
          const Eigen::Vector3d pc = cam.RoomToCamera(persons[pi]->room[j]);
          const Eigen::Vector2d uv = cam.ProjectCamera(pc);
          if (!uv.allFinite()) continue;
          const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
          if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
          const double z = MedianDepth(depth, rec.info().depth_units, u, v, o.window_px);
          if (!std::isfinite(z) || std::abs(z - pc.z()) > o.surface_tolerance_m) continue;
          const Eigen::Vector3d surface = cam.CameraToRoom(cam.Backproject(uv.x(), uv.y(), z));
          surfaces.push_back(surface);
          seen[pi][j] = true;
          if (uniform(rng) < o.miss_rate) continue;
          Blob b;
          b.centroid = surface + jitter();
          b.confidence = 0.5 + 0.5 * uniform(rng);
          (*blobs)[static_cast<size_t>(g) * kNumJoints + j].push_back(b);
          ++st.blobs;
        }
      }
    }
    for (size_t pi = 0; pi < persons.size(); ++pi) {
      for (int j = 0; j < kNumJoints; ++j) {
        if (!HasJoint(persons[pi]->room, j)) continue;
        ++st.parts;
        st.seen += seen[pi][j] ? 1 : 0;
      }
    }
    if (!surfaces.empty() && o.clutter_per_frame > 0) {
      std::poisson_distribution<int> count(o.clutter_per_frame);
      const int n = count(rng);
      for (int k = 0; k < n; ++k) {
        const size_t s = std::min(surfaces.size() - 1, static_cast<size_t>(uniform(rng) * surfaces.size()));
        const int part = std::min(kNumJoints - 1, static_cast<int>(uniform(rng) * kNumJoints));
        Blob b;
        b.centroid = surfaces[s] + jitter();
        b.confidence = 0.05 + 0.35 * uniform(rng);
        (*blobs)[static_cast<size_t>(g) * kNumJoints + part].push_back(b);
        ++st.blobs;
        ++st.clutter;
      }
    }
  }
  NormaliseBlobConfidences(blobs);
  if (stats) *stats = st;
  return Status::Ok();
}

}  // namespace orpose::temporal
