// A rendered multi-person scene for the refinement's tests and benchmark:
// the synthetic generator's dataset (datasets/generator.h, e.g.
// configs/synth/demo.yaml: 3 ceiling views, 3-4 people per frame) with its
// ground truth in the room frame and the 7x7 median-filtered depth in
// metres, as depth_decode writes it.
//
// SyntheticScoreMaps stands in for a TRAINED part model, which does not
// exist yet: each joint's map has a Gaussian blob (sigma 1 cell) at the true
// projection of that joint of every person in the view (or of one person),
// amplitude 8 for visible and 4 for occluded joints on a -4 floor; with Platt
// (A, B) = (-1, 0) that is a probability of 0.98 at a visible peak, 0.5 at an
// occluded one and 0.018 elsewhere. Nothing else here is a stand-in.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "io/status.h"
#include "stages/fusion/fusion.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose::mvrefine {

struct SceneSkeleton {
  int group = 0;
  int person_id = 0;
  fusion::Joints3 room;
  std::vector<std::array<int, kNumJoints>> visibility;  // per view: 0 outside, 1 occluded, 2 visible
};

struct SyntheticScene {
  std::string root;  // the dataset folder
  Recording rec;     // root/day1
  MvorAnnotations ann;
  std::vector<SceneSkeleton> persons;         // annotations3D in the room frame
  std::map<int, std::vector<cv::Mat>> depth;  // group -> per view CV_32FC1 metres, NaN invalid
};

// Generates the dataset of `synth_config` into `root` (replacing it) and loads it.
Status MakeSyntheticScene(const std::string& synth_config, const std::string& root, SyntheticScene* out);

// One level of `scale` (stride 6 / scale pixels), one mixture per joint;
// `only_person` (an index into persons) keeps one person's blobs.
ScoreMaps SyntheticScoreMaps(const SyntheticScene& scene, int group, int view, double scale = 0.75,
                             int only_person = -1);

}  // namespace orpose::mvrefine
