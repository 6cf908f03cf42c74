// The skeleton tree of the multi-view energy and its mean part lengths
// mu_ij (eq. 6.5, "computed over the entire training dataset").
//
// The graph G of §6.2.1 is the 3DPS tree (stages/pose3dps/model.h
// MvorTreeParents): head - neck - shoulders, shoulder - elbow - wrist,
// shoulder - hip (the drawing skeleton's hip-hip edge is not in the tree).
// Lengths are stored per child joint: lengths[j] = mean |P_j - P_parent(j)|.
//
// Built-in defaults: the means over the 1061 MVOR 3D poses
// (../data/mvor/camma_mvor_2018.json, annotations3D, joints labelled in both
// ends), used when no training file is given; tests/stages/mv_refine_dp_test.cc
// recomputes them from the file. The file format (written by `orpose train
// calibration`, train_calibration.h):
//   {"format": "orpose.part_lengths", "version": 1, "source": "...",
//    "lengths_m": {"neck": 0.119, "left_shoulder": 0.192, ...}}   // child -> length to its parent
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/joints.h"
#include "io/status.h"
#include "stages/fusion/fusion.h"

namespace orpose::mvrefine {

// parent[j] in the tree; -1 for the head (the root).
inline constexpr std::array<int, kNumJoints> kTreeParent = {
    -1, kHead, kNeck, kNeck, kLeftShoulder, kRightShoulder, kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow};

struct PartLengths {
  std::array<double, kNumJoints> to_parent{};  // metres; [kHead] unused
  std::string source;
};

// The MVOR means (see the header).
PartLengths DefaultPartLengths();

// Means over the poses in which both ends are present; an edge without any
// sample is an error.
Status MeanPartLengths(const std::vector<fusion::Joints3>& poses, PartLengths* out);

// Medians over the same poses (`orpose train calibration`'s default,
// train_calibration.h: robust to a few mislabelled or side-swapped joints,
// which move a mean by their whole error); the median of an even count is
// the mean of the two middle lengths. An edge without any sample is an error.
Status MedianPartLengths(const std::vector<fusion::Joints3>& poses, PartLengths* out);

Status ReadPartLengthsFile(const std::string& path, PartLengths* out);
Status WritePartLengthsFile(const std::string& path, const PartLengths& lengths);

}  // namespace orpose::mvrefine
