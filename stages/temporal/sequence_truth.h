// Ground truth of one recorded sequence for the temporal experiments
// (thesis §4.3.1: "the 3D Euclidean distances between the positions of the
// optimized body parts and their ground-truth positions in all frames"):
// per frame group, every annotated person's ten joints in the room frame.
//
// Read from MVOR-style annotations (io/mvor_annotations.h; the synthetic
// generator writes the same file): `annotations3D[i].keypoints3D` are in
// camera 1's frame (MVOR's convention) and are moved to the room frame with
// the recording's calibration of camera "cam1". A group's annotations are
// found by its multi-view frame id (MultiviewFrameId, stages/fusion); the 2D
// visibility of each joint in each view is kept for the detector stand-in
// (oracle_detector.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "io/status.h"
#include "stages/temporal/blobs.h"
#include "stages/temporal/sequence_tracker.h"

namespace orpose::temporal {

struct TruthPerson {
  Pose3 room = MissingPose();              // NaN = unlabeled
  std::vector<std::array<Keypoint2D, kNumJoints>> views;  // per camera index; v = 0 when not annotated there
};

struct SequenceTruth {
  std::string annotations_path;
  int num_cameras = 0;
  std::vector<std::map<int, TruthPerson>> frames;  // [group] person_id -> person
  int num_annotated_frames() const;
};

// `day` 0: from the recording's name (MultiviewFrameId). Groups without an
// annotation are empty. Errors name the file (and the field, from the reader).
Status ReadSequenceTruth(const std::string& annotations_path, const Recording& recording, int day,
                         SequenceTruth* out);
// The same from already parsed annotations.
Status SequenceTruthFromMvor(const MvorAnnotations& mvor, const std::string& path, const Recording& recording,
                             int day, SequenceTruth* out);

// The given poses of §4.2 ("provided manually") from the ground truth: every
// person annotated (with at least one joint) in group `first`, its pose
// there, and its pose in group `last` when annotated there (fixed_last).
// Person ids are the annotations' person_id; source "annotation".
std::vector<PersonEndpoints> EndpointsFromTruth(const SequenceTruth& truth, int first, int last);

}  // namespace orpose::temporal
