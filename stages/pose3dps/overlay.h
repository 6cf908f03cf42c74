// Skeleton overlays: the best candidates of a view-frame drawn on its colour
// image (the picture people look at before the numbers). Limbs as MVOR
// draws them (io/joints.h kSkeletonEdges): left side green, right side red,
// head-neck and hips yellow; each candidate's rank and score at its head;
// a cell-sized square per joint whose depth was filled (state_space.h) or
// missing, so depth fallbacks are visible.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "stages/pose3dps/detection.h"
#include "stages/pose3dps/model.h"

namespace orpose {

// Draws at most `max_people` candidates (best first) onto `bgr` in place.
void DrawSkeletons(const Pose3dpsModel& model, const std::vector<SkeletonCandidate>& candidates, int max_people,
                   cv::Mat* bgr);

}  // namespace orpose
