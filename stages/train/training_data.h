// Training data: the frames of an MVOR-style dataset (annotations JSON +
// recordings, as `orpose synth` writes and MVOR ships), loaded the way the
// pipeline sees them (depth decoded and 7x7 median filtered as depth_decode
// does, §6.2.4.2; the feature pyramid of stages/features through the part
// scoring adapter), optionally mirrored left/right; and the positives taken
// from them.
//
// A positive is one annotated person with at least min_joints labelled
// joints inside the image, taken at the pyramid level where the person is
// model_height_px tall: with the person's depth Z (median of the filtered
// depth at its labelled joints) a person of reference height H is fy H / Z
// pixels tall, so the level of scale s = model_height_px Z / (fy H) (the
// nearest pyramid level; level 0 when the person is smaller). Fixing the
// template size in cells at that level makes every template cover the same
// fraction of a person (FMP sizes part boxes from the data's person scale;
// with depth the scale is metric and does not shrink with foreshortening
// from a ceiling camera). Each joint's cell is its pixel at that level; the
// patch is the filter_cells x filter_cells features centred there (zero
// outside the level, as part scoring reads them), and its 3D position the
// state space's (state_space.h: the same cell depth and fill as inference).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "stages/part_scoring/feature_pyramid.h"
#include "stages/pose3dps/detection.h"
#include "stages/pose3dps/state_space.h"
#include "stages/train/train_options.h"

namespace orpose::train {

struct FrameEntry {
  int64_t image_id = 0;
  std::string recording;  // "day1"
  int view = -1;          // camera index in the recording
  int group = -1;         // group index in the recording
  std::vector<int> poses; // persons2d indices with enough labelled joints
  std::vector<int> boxes; // every annotation of the image (poses and box-only)
};

class Dataset {
 public:
  // Reads the annotations and opens every recording named by an image of
  // `recordings` (empty = all). Images whose recording, camera or frame is
  // missing are errors naming the annotation file and the image.
  static Status Open(const DatasetOptions& options, std::unique_ptr<Dataset>* out,
                     const std::vector<std::string>& recordings);
  const std::vector<FrameEntry>& frames() const { return frames_; }
  const MvorAnnotations& annotations() const { return ann_; }
  const Recording& recording(const std::string& name) const { return *recordings_.at(name); }
  const std::string& annotations_path() const { return ann_path_; }

 private:
  MvorAnnotations ann_;
  std::string ann_path_;
  std::map<std::string, std::unique_ptr<Recording>> recordings_;
  std::vector<FrameEntry> frames_;
};

struct LoadedFrame {
  cv::Mat bgr;      // CV_8UC3
  cv::Mat depth_m;  // CV_32FC1, NaN invalid, median filtered
  PinholeCamera cam;
  Eigen::Isometry3d cam_to_room = Eigen::Isometry3d::Identity();  // a reflection when flipped
  bool flipped = false;
  std::vector<std::array<Keypoint2D, kNumJoints>> poses;  // FrameEntry::poses order, mirrored + sides swapped
  std::vector<Box> boxes;                                 // every annotation's box (mirrored)
};

// Loads a frame as depth_decode (defaults) would give it. `flip` mirrors
// colour, depth, intrinsics and annotations and swaps left and right.
Status LoadFrame(const Dataset& data, const FrameEntry& entry, bool flip, LoadedFrame* out);

// The frame's feature pyramid as part scoring sees it.
Status FramePyramid(const LoadedFrame& frame, const features::FeatureOptions& options, FeaturePyramid* out);

// The features under a template of fr x fc cells centred on (row, col)
// (template_scorer.h's placement: origin (row - fr/2, col - fc/2)), zero
// outside the level. Appends fr*fc*D floats to `out`.
void ExtractPatch(const FeatureLevel& level, int row, int col, int fr, int fc, std::vector<float>* out);

struct PositiveExample {
  int frame = -1;         // index into Dataset::frames()
  bool flipped = false;
  int person = -1;        // index into FrameEntry::poses
  int level = -1;
  double scale = 1;
  std::vector<int> row, col;        // per joint, cells at the level
  std::vector<double> x, y, z;      // per joint, camera frame (NaN: no depth at the cell)
  std::vector<float> patches;       // per joint fr*fc*D, joint order
  bool has_3d() const;
};

// The positives of one loaded frame; `patch_cells` is the template side.
std::vector<PositiveExample> ExtractPositives(const LoadedFrame& frame, const FeaturePyramid& pyramid,
                                              const ModelShapeOptions& shape, int min_joints,
                                              const StateSpaceOptions& states);

// Serialisation of prepared positives and negative windows (the resumable
// cache): a header line with `key`, then the examples.
Status WritePositives(const std::string& path, const std::string& key, const std::vector<PositiveExample>& pos,
                      const std::vector<std::vector<float>>& windows);
Status ReadPositives(const std::string& path, const std::string& key, std::vector<PositiveExample>* pos,
                     std::vector<std::vector<float>>* windows);

}  // namespace orpose::train
