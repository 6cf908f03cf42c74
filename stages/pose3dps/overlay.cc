#include "stages/pose3dps/overlay.h"

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "io/joints.h"

namespace orpose {

void DrawSkeletons(const Pose3dpsModel& model, const std::vector<SkeletonCandidate>& candidates, int max_people,
                   cv::Mat* bgr) {
  // Model part index of every MVOR joint (-1 when the model lacks it).
  std::vector<int> part_of(kNumJoints, -1);
  for (int p = 0; p < model.num_parts(); ++p) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (model.parts[p].joint == kJointNames[j]) part_of[j] = p;
    }
  }
  auto side = [](int j) {
    const std::string name = kJointNames[j];
    return name.rfind("left_", 0) == 0 ? 1 : name.rfind("right_", 0) == 0 ? 2 : 0;
  };
  const cv::Scalar colours[3] = {{0, 220, 255}, {60, 220, 60}, {60, 60, 240}};  // BGR: centre, left, right
  const int n = std::min<int>(max_people, static_cast<int>(candidates.size()));
  for (int c = n - 1; c >= 0; --c) {  // best drawn last, on top
    const SkeletonCandidate& s = candidates[c];
    const int thick = c == 0 ? 3 : 2;
    auto at = [&](int j) { return cv::Point2d(s.joints[part_of[j]].u, s.joints[part_of[j]].v); };
    for (auto [a, b] : kSkeletonEdges) {
      if (part_of[a] < 0 || part_of[b] < 0) continue;
      const int sa = side(a), sb = side(b);
      cv::line(*bgr, at(a), at(b), colours[sa == sb ? sa : 0], thick, cv::LINE_AA);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      if (part_of[j] < 0) continue;
      const JointCandidate& jc = s.joints[part_of[j]];
      cv::circle(*bgr, at(j), thick + 1, colours[side(j)], cv::FILLED, cv::LINE_AA);
      if (jc.depth != DepthKind::kMeasured) {
        const double h = 0.5 * (jc.box.x2 - jc.box.x1) / model.parts[part_of[j]].filter_cols;
        cv::rectangle(*bgr, cv::Point2d(jc.u - h, jc.v - h), cv::Point2d(jc.u + h, jc.v + h),
                      jc.depth == DepthKind::kFilled ? cv::Scalar(255, 200, 0) : cv::Scalar(128, 128, 128), 1);
      }
    }
    if (part_of[kHead] >= 0) {
      char label[32];
      std::snprintf(label, sizeof label, "#%d %.2f", c + 1, s.score);
      const cv::Point2d p = at(kHead) + cv::Point2d(6, -6);
      cv::putText(*bgr, label, p, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(*bgr, label, p, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
}

}  // namespace orpose
